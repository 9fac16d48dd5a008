//! Issue 2: events. Several roots of different event functions in one step
//! in time order; time events hit exactly; non-terminal events recorded
//! while the solve goes on; a terminal event and a restart with a changed
//! system against a closed form; location to |dt| <= 1e-12 max(1, |t|);
//! rising / falling / either; backward integration and time reversal.

use std::f64::consts::PI;

use varmass::integrate::{
    Crossing, EventSpec, Method, OdeSystem, Options, Recorder, Solver, StopReason,
};

/// Location requirement of the issue.
fn assert_located(t: f64, exact: f64, what: &str) {
    let dt = t - exact;
    assert!(
        dt.abs() <= 1e-12 * exact.abs().max(1.0),
        "{what}: at {t}, exact {exact}, off by {dt:e}"
    );
}

/// Any right-hand side, with a list of events given as closures of (t, y).
struct WithEvents<const N: usize> {
    rhs: fn(f64, &[f64; N]) -> [f64; N],
    specs: Vec<EventSpec>,
    values: Vec<fn(f64, &[f64; N]) -> f64>,
}

impl<const N: usize> OdeSystem for WithEvents<N> {
    type State = [f64; N];
    fn rhs(&mut self, t: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        *dydt = (self.rhs)(t, y);
    }
    fn event_count(&self) -> usize {
        self.specs.len()
    }
    fn event_spec(&self, index: usize) -> EventSpec {
        self.specs[index]
    }
    fn event_value(&mut self, index: usize, t: f64, y: &[f64; N]) -> f64 {
        (self.values[index])(t, y)
    }
}

fn oscillator(_t: f64, y: &[f64; 2]) -> [f64; 2] {
    [y[1], -y[0]]
}

#[test]
fn several_roots_in_one_step_are_reported_in_time_order() {
    // y' = 1 is integrated exactly, so one step of length 1 covers [0, 1];
    // four different event functions have their roots inside it, listed
    // out of time order.
    let mut sys = WithEvents::<1> {
        rhs: |_, _| [1.0],
        specs: vec![
            EventSpec::state(Crossing::Rising, false),
            EventSpec::state(Crossing::Rising, false),
            EventSpec::state(Crossing::Falling, false),
            EventSpec::state(Crossing::Either, false),
        ],
        values: vec![
            |_, y| y[0] - 0.7,
            |_, y| y[0] - 0.2,
            |_, y| (2.0 * y[0]).cos(), // falls through 0 at pi/4
            |t, y| y[0] * t - 0.5,     // t² = 0.5
        ],
    };
    let options = Options {
        initial_step_s: Some(1.0),
        ..Options::new(Method::Dop853, 1e-12, 1e-12)
    };
    let mut solver = Solver::new(options).unwrap();
    let mut rec = Recorder::events_only();
    let out = solver.solve(&mut sys, 0.0, [0.0], 1.0, &mut rec).unwrap();
    assert_eq!(out.stats.steps_accepted, 1, "all roots in one step");
    assert_eq!(out.stop, StopReason::EndTime);
    let indices: Vec<usize> = rec.events.iter().map(|e| e.index).collect();
    assert_eq!(indices, vec![1, 0, 3, 2]);
    let exact = [0.2, 0.7, 0.5f64.sqrt(), PI / 4.0];
    for (event, exact) in rec.events.iter().zip(exact) {
        assert_located(event.t, exact, "root in one step");
        assert!(!event.terminal);
    }
}

#[test]
fn time_events_are_hit_exactly() {
    // 0.3 and 0.7 are not multiples of any step: the steps are cut to end
    // on them. A terminal time event ends the solve at exactly its time.
    for method in [Method::Dop853, Method::Dopri5] {
        let mut sys = WithEvents::<2> {
            rhs: oscillator,
            specs: vec![EventSpec::time(0.3, false), EventSpec::time(2.7, true)],
            values: vec![|_, _| 0.0, |_, _| 0.0],
        };
        let mut solver = Solver::new(Options::new(method, 1e-10, 1e-10)).unwrap();
        let mut rec = Recorder::every_step();
        let out = solver
            .solve(&mut sys, 0.0, [1.0, 0.0], 10.0, &mut rec)
            .unwrap();
        assert_eq!(out.stop, StopReason::Event { index: 1 });
        assert_eq!(out.t, 2.7);
        assert_eq!(rec.events.len(), 2);
        assert_eq!((rec.events[0].index, rec.events[0].t), (0, 0.3));
        assert_eq!((rec.events[1].index, rec.events[1].t), (1, 2.7));
        // The event times are step ends: the every-step output has them.
        assert!(rec.samples.iter().any(|s| s.0 == 0.3));
        assert_eq!(rec.samples.last().unwrap().0, 2.7);
        for event in &rec.events {
            let err = (event.y[0] - event.t.cos()).abs();
            assert!(err < 1e-9, "{method:?}: x({}) off by {err:e}", event.t);
        }
    }
    // The same with fixed steps that do not divide the times.
    let mut sys = WithEvents::<2> {
        rhs: oscillator,
        specs: vec![EventSpec::time(0.3, false)],
        values: vec![|_, _| 0.0],
    };
    let mut solver = Solver::new(Options::fixed(Method::Rk4, 0.07)).unwrap();
    let mut rec = Recorder::events_only();
    solver
        .solve(&mut sys, 0.0, [1.0, 0.0], 1.0, &mut rec)
        .unwrap();
    assert_eq!(rec.events[0].t, 0.3);
}

#[test]
fn non_terminal_events_are_recorded_and_the_solve_goes_on() {
    let mut sys = WithEvents::<2> {
        rhs: oscillator,
        specs: vec![EventSpec::state(Crossing::Either, false)],
        values: vec![|_, y| y[0]],
    };
    let mut solver = Solver::new(Options::new(Method::Dop853, 1e-12, 1e-12)).unwrap();
    let mut rec = Recorder::events_only();
    let out = solver
        .solve(&mut sys, 0.0, [1.0, 0.0], 10.0, &mut rec)
        .unwrap();
    assert_eq!(out.stop, StopReason::EndTime);
    assert_eq!(out.t, 10.0);
    assert!((out.y[0] - 10f64.cos()).abs() < 1e-10);
    let times: Vec<f64> = rec.events.iter().map(|e| e.t).collect();
    assert_eq!(times.len(), 3, "{times:?}");
    for (k, &t) in times.iter().enumerate() {
        assert_located(t, PI / 2.0 + k as f64 * PI, "zero of cos");
    }
}

/// x'' = -omega² x.
struct Spring {
    omega: f64,
}

impl OdeSystem for Spring {
    type State = [f64; 2];
    fn rhs(&mut self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        *dydt = [y[1], -self.omega * self.omega * y[0]];
    }
    fn event_count(&self) -> usize {
        1
    }
    fn event_spec(&self, _index: usize) -> EventSpec {
        EventSpec::state(Crossing::Falling, true)
    }
    fn event_value(&mut self, _index: usize, _t: f64, y: &[f64; 2]) -> f64 {
        y[0]
    }
}

#[test]
fn terminal_event_and_restart_with_a_changed_system_keep_the_accuracy() {
    // x'' = -x from (1, 0) until x falls through 0 (t = pi/2, v = -1); then
    // the spring stiffens to omega = 2: x = -sin(2 (t - pi/2)) / 2.
    let tol = 1e-12;
    let mut solver = Solver::new(Options::new(Method::Dop853, tol, tol)).unwrap();
    let mut sys = Spring { omega: 1.0 };
    let first = solver
        .solve(&mut sys, 0.0, [1.0, 0.0], 10.0, &mut ())
        .unwrap();
    assert_eq!(first.stop, StopReason::Event { index: 0 });
    assert_located(first.t, PI / 2.0, "first zero");
    assert!(first.y[0] <= 0.0, "the event state lies past the crossing");
    assert!((first.y[1] + 1.0).abs() < 1e-12, "v = {}", first.y[1]);
    // Restart; the same event must not fire again at the start.
    sys.omega = 2.0;
    let options = Options {
        initial_step_s: Some(first.next_step_s.abs()),
        ..Options::new(Method::Dop853, tol, tol)
    };
    let mut restarted = Solver::new(options).unwrap();
    let t_end = first.t + 4.0;
    let mut rec = Recorder::events_only();
    let second = restarted
        .solve(&mut sys, first.t, first.y, t_end, &mut rec)
        .unwrap();
    assert_eq!(second.stop, StopReason::Event { index: 0 });
    // x falls through 0 again after a full period of the stiff spring.
    assert_located(second.t, PI / 2.0 + PI, "zero after the restart");
    let x = |t: f64| -(2.0 * (t - PI / 2.0)).sin() / 2.0;
    let v = |t: f64| -(2.0 * (t - PI / 2.0)).cos();
    let err = (second.y[0] - x(second.t))
        .abs()
        .max((second.y[1] - v(second.t)).abs());
    eprintln!(
        "restart: first event at {} (off {:.1e}), second at {} (off {:.1e}), state error {err:.1e}",
        first.t,
        first.t - PI / 2.0,
        second.t,
        second.t - 1.5 * PI
    );
    assert!(err < 1e-11, "state after the restart off by {err:e}");
    assert!(t_end > second.t);
}

#[test]
fn events_are_located_to_1e_12_relative() {
    // y' = 3 (t - t0)² has a cubic solution, which DOP853's 7th-degree
    // continuous extension reproduces: the location error is the root
    // finder's. Roots at t0 + cbrt(2), near 0 and near 100.
    for t0 in [0.0, 100.0] {
        let mut sys = WithEvents::<2> {
            rhs: |_, y| [3.0 * y[1] * y[1], 1.0],
            specs: vec![EventSpec::state(Crossing::Rising, false)],
            values: vec![|_, y| y[0] - 2.0],
        };
        let mut solver = Solver::new(Options::default()).unwrap();
        let mut rec = Recorder::events_only();
        // y[1] = t - t0
        solver
            .solve(&mut sys, t0, [0.0, 0.0], t0 + 10.0, &mut rec)
            .unwrap();
        assert_eq!(rec.events.len(), 1);
        assert_located(rec.events[0].t, t0 + 2f64.cbrt(), "cubic root");
    }
    // The oscillator's zeros pi/2 + k pi up to t = 60, at rtol = atol = 1e-13.
    let mut sys = WithEvents::<2> {
        rhs: oscillator,
        specs: vec![EventSpec::state(Crossing::Either, false)],
        values: vec![|_, y| y[0]],
    };
    let mut solver = Solver::new(Options::new(Method::Dop853, 1e-13, 1e-13)).unwrap();
    let mut rec = Recorder::events_only();
    solver
        .solve(&mut sys, 0.0, [1.0, 0.0], 60.0, &mut rec)
        .unwrap();
    assert_eq!(rec.events.len(), 19);
    let worst = rec
        .events
        .iter()
        .enumerate()
        .map(|(k, e)| (e.t - (PI / 2.0 + k as f64 * PI)).abs() / e.t.max(1.0))
        .fold(0.0, f64::max);
    eprintln!("oscillator zeros to t = 60: worst |dt| / max(1, t) = {worst:.1e}");
    for (k, e) in rec.events.iter().enumerate() {
        assert_located(e.t, PI / 2.0 + k as f64 * PI, "oscillator zero");
    }
}

#[test]
fn rising_falling_and_either_fire_on_their_crossings_only() {
    // y = sin t on [0, 3.5 pi]; the same function g = y watched three ways.
    // g starts at 0, which is no crossing.
    let mut sys = WithEvents::<2> {
        rhs: oscillator,
        specs: vec![
            EventSpec::state(Crossing::Rising, false),
            EventSpec::state(Crossing::Falling, false),
            EventSpec::state(Crossing::Either, false),
        ],
        values: vec![|_, y| y[0], |_, y| y[0], |_, y| y[0]],
    };
    let mut solver = Solver::new(Options::new(Method::Dop853, 1e-12, 1e-12)).unwrap();
    let mut rec = Recorder::events_only();
    solver
        .solve(&mut sys, 0.0, [0.0, 1.0], 3.5 * PI, &mut rec)
        .unwrap();
    let got: Vec<usize> = rec.events.iter().map(|e| e.index).collect();
    // Falling at pi, rising at 2 pi, falling at 3 pi; "either" at all three,
    // after the other at the same time (same root, higher index).
    assert_eq!(got, vec![1, 2, 0, 2, 1, 2]);
    let exact = [PI, PI, 2.0 * PI, 2.0 * PI, 3.0 * PI, 3.0 * PI];
    for (e, exact) in rec.events.iter().zip(exact) {
        assert_located(e.t, exact, "zero of sin");
        // Reported on the far side of the crossing.
        match e.index {
            0 => assert!(e.y[0] >= 0.0),
            1 => assert!(e.y[0] <= 0.0),
            _ => {}
        }
    }
}

#[test]
fn backward_integration_locates_events_in_its_direction() {
    // y' = y from y(2) = e² back to t = 0. Going backwards y decreases, so
    // y = e is a falling crossing (in the direction of integration) at t = 1;
    // the rising watch of the same function stays silent. At rtol = 1e-14
    // the solution's own error stays below the location requirement.
    let e = std::f64::consts::E;
    let mut sys = WithEvents::<1> {
        rhs: |_, y| [y[0]],
        specs: vec![
            EventSpec::state(Crossing::Falling, false),
            EventSpec::state(Crossing::Rising, false),
            EventSpec::time(0.5, false),
        ],
        values: vec![
            |_, y| y[0] - std::f64::consts::E,
            |_, y| y[0] - std::f64::consts::E,
            |_, _| 0.0,
        ],
    };
    let mut solver = Solver::new(Options::new(Method::Dop853, 1e-14, 1e-14)).unwrap();
    let mut rec = Recorder::every_step();
    let out = solver.solve(&mut sys, 2.0, [e * e], 0.0, &mut rec).unwrap();
    assert_eq!(out.t, 0.0);
    assert!((out.y[0] - 1.0).abs() < 1e-13, "y(0) = {}", out.y[0]);
    assert!(rec.samples.windows(2).all(|w| w[1].0 < w[0].0));
    let got: Vec<(usize, f64)> = rec.events.iter().map(|e| (e.index, e.t)).collect();
    assert_eq!(got.len(), 2, "{got:?}");
    assert_eq!(got[0].0, 0);
    assert_located(got[0].1, 1.0, "y = e backwards");
    assert_eq!(got[1], (2, 0.5));
    assert!((rec.events[1].y[0] - 0.5f64.exp()).abs() < 1e-12);
}

#[test]
fn time_reversal_returns_the_oscillator_to_its_start() {
    for (method, tol, bound) in [
        (Method::Dop853, 1e-12, 1e-10),
        (Method::Dopri5, 1e-10, 1e-8),
    ] {
        let mut free = WithEvents::<2> {
            rhs: oscillator,
            specs: vec![],
            values: vec![],
        };
        let mut solver = Solver::new(Options::new(method, tol, tol)).unwrap();
        let there = solver
            .solve(&mut free, 0.0, [1.0, 0.0], 20.0, &mut ())
            .unwrap();
        let back = solver
            .solve(&mut free, 20.0, there.y, 0.0, &mut ())
            .unwrap();
        assert_eq!(back.t, 0.0);
        let err = (back.y[0] - 1.0).abs().max(back.y[1].abs());
        eprintln!(
            "{method:?} at tol {tol:e}: forward {} + back {} evaluations, |y(0) - y0| = {err:.1e}",
            there.stats.rhs_evals, back.stats.rhs_evals
        );
        assert!(err < bound, "{method:?}: back at {:?}", back.y);
    }
}
