//! Issue 2: scenarios A and B of `shared/bench/SCENARIOS.md` written as plain
//! ODEs, solved by the engine with its events.

use varmass::integrate::{Crossing, EventSpec, OdeSystem, Options, Recorder, Solver, StopReason};

/// Scenario A in (x, v, m): burn with m' = -alpha m, then coast.
struct ScenarioA {
    burning: bool,
}

const G: f64 = 9.81;
const W: f64 = 2000.0;
const ALPHA: f64 = 0.05;
const M00: f64 = 1000.0;
const M0: f64 = 250.0;

fn t_burnout() -> f64 {
    (M00 / M0).ln() / ALPHA
}

impl OdeSystem for ScenarioA {
    type State = [f64; 3];
    fn rhs(&mut self, _t: f64, y: &[f64; 3], dydt: &mut [f64; 3]) {
        if self.burning {
            let mdot = -ALPHA * y[2];
            *dydt = [y[1], -mdot * W / y[2] - G, mdot];
        } else {
            *dydt = [y[1], -G, 0.0];
        }
    }
    fn event_count(&self) -> usize {
        1
    }
    fn event_spec(&self, _index: usize) -> EventSpec {
        if self.burning {
            EventSpec::time(t_burnout(), true)
        } else {
            EventSpec::state(Crossing::Falling, true)
        }
    }
    fn event_value(&mut self, _index: usize, _t: f64, y: &[f64; 3]) -> f64 {
        y[1]
    }
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn scenario_a_apogee_matches_closed_form_within_budget() {
    let mut solver = Solver::new(Options::new(Default::default(), 1e-10, 1e-10)).unwrap();
    let mut sys = ScenarioA { burning: true };
    let tf = t_burnout();
    let burn = solver
        .solve(&mut sys, 0.0, [0.0, 0.0, M00], 10.0 * tf, &mut ())
        .unwrap();
    assert_eq!(burn.stop, StopReason::Event { index: 0 });
    assert_eq!(burn.t, tf);
    sys.burning = false;
    let coast = solver
        .solve(&mut sys, burn.t, burn.y, burn.t + 1e4, &mut ())
        .unwrap();
    assert_eq!(coast.stop, StopReason::Event { index: 0 });
    let lam = (M00 / M0).ln();
    let vf = lam * (ALPHA * W - G) / ALPHA;
    let x3f = lam * lam * (ALPHA * W - G) / (2.0 * ALPHA * ALPHA);
    let apogee = x3f + vf * vf / (2.0 * G);
    let t_apogee = tf + vf / G;
    let evals = burn.stats.rhs_evals + coast.stats.rhs_evals;
    eprintln!(
        "A: burnout v {} (rel err {:.2e}), apogee {} (rel err {:.2e}), t {} (rel err {:.2e}), evals {} (burn {} + coast {})",
        burn.y[1],
        rel(burn.y[1], vf),
        coast.y[0],
        rel(coast.y[0], apogee),
        coast.t,
        rel(coast.t, t_apogee),
        evals,
        burn.stats.rhs_evals,
        coast.stats.rhs_evals
    );
    assert!(rel(burn.y[1], vf) < 1e-9);
    assert!(rel(burn.y[2], M0) < 1e-9);
    assert!(rel(coast.y[0], apogee) < 1e-9);
    assert!(rel(coast.t, t_apogee) < 1e-9);
    assert!(evals <= 190, "{evals} evaluations, SciPy's DOP853 used 190");
}

/// Scenario B: planar ascent with inverse-square gravity and drag.
struct ScenarioB {
    burning: bool,
}

const G0: f64 = 9.80665;
const RE: f64 = 6_371_000.0;
const THRUST: f64 = 25_000.0;
const ISP: f64 = 250.0;

impl OdeSystem for ScenarioB {
    type State = [f64; 5];
    fn rhs(&mut self, _t: f64, s: &[f64; 5], d: &mut [f64; 5]) {
        let [_, y, vx, vy, m] = *s;
        let g = G0 * (RE / (RE + y)).powi(2);
        let rho = 1.225 * (-y / 8500.0).exp();
        let k = 0.5 * rho * 0.3 * 1.0 * (vx * vx + vy * vy).sqrt();
        let (thrust, mdot) = if self.burning {
            (THRUST, THRUST / (ISP * G0))
        } else {
            (0.0, 0.0)
        };
        let (se, ce) = 85f64.to_radians().sin_cos();
        *d = [
            vx,
            vy,
            (thrust * ce - k * vx) / m,
            (thrust * se - k * vy) / m - g,
            -mdot,
        ];
    }
    fn event_count(&self) -> usize {
        if self.burning {
            0
        } else {
            2
        }
    }
    fn event_spec(&self, index: usize) -> EventSpec {
        EventSpec::state(Crossing::Falling, index == 0)
    }
    fn event_value(&mut self, index: usize, _t: f64, s: &[f64; 5]) -> f64 {
        if index == 0 {
            s[1]
        } else {
            s[3]
        }
    }
}

#[test]
fn scenario_b_impact_and_apogee_match_reference() {
    let mut solver = Solver::new(Options::new(Default::default(), 1e-9, 1e-9)).unwrap();
    let mut sys = ScenarioB { burning: true };
    let burn = solver
        .solve(&mut sys, 0.0, [0.0, 0.0, 0.0, 0.0, 1500.0], 60.0, &mut ())
        .unwrap();
    sys.burning = false;
    let mut rec = Recorder::events_only();
    let coast = solver
        .solve(&mut sys, 60.0, burn.y, 5000.0, &mut rec)
        .unwrap();
    assert_eq!(coast.stop, StopReason::Event { index: 0 });
    assert_eq!(rec.events.len(), 2);
    let apogee = rec.events[0];
    assert_eq!(apogee.index, 1);
    let evals = burn.stats.rhs_evals + coast.stats.rhs_evals;
    eprintln!(
        "B: burnout {:?}; apogee y {} at t {}; impact t {} x {}; evals {}",
        burn.y, apogee.y[1], apogee.t, coast.t, coast.y[0], evals
    );
    assert!((burn.y[4] - 888.170272213).abs() < 1e-6);
    assert!((apogee.t - 96.7128696851).abs() < 1e-7);
    assert!((apogee.y[1] - 19559.4001132).abs() < 1e-6);
    assert!((coast.t - 174.257789130).abs() < 1e-7);
    assert!((coast.y[0] - 7102.37699918).abs() < 1e-6);
    assert!(evals as f64 <= 478.0 * 1.05, "{evals} evaluations");
}
