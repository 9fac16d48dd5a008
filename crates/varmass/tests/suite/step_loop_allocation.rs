//! Issue 2: the step loop allocates nothing. A counting global allocator
//! counts the allocations made on the test's own thread while a solve runs;
//! after one warm-up solve on the same `Solver` (which sizes its event
//! buffers), a solve with the `()` observer must allocate 0 times, for
//! `[f64; N]` and `DynState` states, with state and time events firing
//! (several in one step), for every method.

use varmass::integrate::{
    Crossing, DynState, EventSpec, Method, OdeSystem, Options, Solver, State, StopReason,
};

use crate::counting::allocations_during;

/// The harmonic oscillator x'' = -x with a driven third component
/// z' = cos t, and six events: x = 0 either way and x = -1e-9 (always in
/// the same step as the first), v = 0 falling, x = 0.5 rising, a
/// non-terminal time event at 3.3 s and a terminal one at 20 s.
struct Oscillator;

const EVENTS: [EventSpec; 6] = [
    EventSpec {
        kind: varmass::integrate::EventKind::State(Crossing::Either),
        terminal: false,
    },
    EventSpec {
        kind: varmass::integrate::EventKind::State(Crossing::Either),
        terminal: false,
    },
    EventSpec {
        kind: varmass::integrate::EventKind::State(Crossing::Falling),
        terminal: false,
    },
    EventSpec {
        kind: varmass::integrate::EventKind::State(Crossing::Rising),
        terminal: false,
    },
    EventSpec {
        kind: varmass::integrate::EventKind::Time { time_s: 3.3 },
        terminal: false,
    },
    EventSpec {
        kind: varmass::integrate::EventKind::Time { time_s: 20.0 },
        terminal: true,
    },
];

fn rhs<S: State>(t: f64, y: &S, dydt: &mut S) {
    let (y, d) = (y.as_slice(), dydt.as_mut_slice());
    d[0] = y[1];
    d[1] = -y[0];
    d[2] = t.cos();
}

fn event_value<S: State>(index: usize, y: &S) -> f64 {
    let y = y.as_slice();
    match index {
        0 => y[0],
        1 => y[0] + 1e-9,
        2 => y[1],
        _ => y[0] - 0.5,
    }
}

impl OdeSystem for Oscillator {
    type State = [f64; 3];
    fn rhs(&mut self, t: f64, y: &[f64; 3], dydt: &mut [f64; 3]) {
        rhs(t, y, dydt);
    }
    fn event_count(&self) -> usize {
        EVENTS.len()
    }
    fn event_spec(&self, index: usize) -> EventSpec {
        EVENTS[index]
    }
    fn event_value(&mut self, index: usize, _t: f64, y: &[f64; 3]) -> f64 {
        event_value(index, y)
    }
}

/// The same system on a run-time-sized state.
struct DynOscillator;

impl OdeSystem for DynOscillator {
    type State = DynState;
    fn rhs(&mut self, t: f64, y: &DynState, dydt: &mut DynState) {
        rhs(t, y, dydt);
    }
    fn event_count(&self) -> usize {
        EVENTS.len()
    }
    fn event_spec(&self, index: usize) -> EventSpec {
        EVENTS[index]
    }
    fn event_value(&mut self, index: usize, _t: f64, y: &DynState) -> f64 {
        event_value(index, y)
    }
}

/// Warm-up over [0, 0.5] (no event fires there), then the counted solve
/// over [0, 30], which stops at the terminal time event at 20 s.
fn check<Sys: OdeSystem>(label: &str, options: Options, sys: &mut Sys, y0: Sys::State) {
    let mut solver = Solver::new(options).unwrap();
    let warm_up = solver.solve(sys, 0.0, y0, 0.5, &mut ()).unwrap();
    assert_eq!(warm_up.stop, StopReason::EndTime);
    let (count, out) = allocations_during(|| solver.solve(sys, 0.0, y0, 30.0, &mut ()));
    let out = out.unwrap();
    assert_eq!(out.stop, StopReason::Event { index: 5 }, "{label}");
    assert_eq!(out.t, 20.0);
    let x = out.y.as_slice()[0];
    assert!((x - 20f64.cos()).abs() < 1e-6, "{label}: x(20) = {x}");
    eprintln!(
        "{label}: {} steps, {} RHS and {} event evaluations, {count} allocations",
        out.stats.steps_accepted, out.stats.rhs_evals, out.stats.event_evals
    );
    assert_eq!(count, 0, "{label}: {count} allocations in the solve");
}

#[test]
fn solve_allocates_nothing_after_warm_up() {
    let methods = [
        ("DOP853", Options::new(Method::Dop853, 1e-10, 1e-10)),
        ("DOPRI5", Options::new(Method::Dopri5, 1e-8, 1e-8)),
        ("RK4", Options::fixed(Method::Rk4, 0.01)),
    ];
    let y0 = [1.0, 0.0, 0.0];
    for (name, options) in methods {
        check(&format!("{name}, [f64; 3]"), options, &mut Oscillator, y0);
        let dyn_y0 = DynState::from_slice(&y0).unwrap();
        check(
            &format!("{name}, DynState"),
            options,
            &mut DynOscillator,
            dyn_y0,
        );
    }
}

/// The counter works: a solve into a `Recorder` does allocate.
#[test]
fn counting_allocator_sees_recorder_allocations() {
    let mut solver = Solver::new(Options::default()).unwrap();
    let mut rec = varmass::integrate::Recorder::every_step();
    let (count, out) =
        allocations_during(|| solver.solve(&mut Oscillator, 0.0, [1.0, 0.0, 0.0], 30.0, &mut rec));
    out.unwrap();
    assert!(count > 0);
}
