//! Issue 2: regression tests for the defects found in the review of the
//! engine against Hairer's `dop853.f` / `dopri5.f`, one test per defect.

use varmass::integrate::{
    Crossing, DynState, EventSpec, Method, OdeSystem, Options, Recorder, SolveError, Solver,
    StepControl,
};

/// y' = 1 (so that every method integrates it exactly), with one cubic state
/// event y³ - root³ and any number of time events.
struct Line {
    root: f64,
    time_events: Vec<f64>,
}

impl OdeSystem for Line {
    type State = [f64; 1];
    fn rhs(&mut self, _t: f64, _y: &[f64; 1], dydt: &mut [f64; 1]) {
        dydt[0] = 1.0;
    }
    fn event_count(&self) -> usize {
        1 + self.time_events.len()
    }
    fn event_spec(&self, index: usize) -> EventSpec {
        match index {
            0 => EventSpec::state(Crossing::Rising, false),
            i => EventSpec::time(self.time_events[i - 1], false),
        }
    }
    fn event_value(&mut self, _index: usize, _t: f64, y: &[f64; 1]) -> f64 {
        y[0].powi(3) - self.root.powi(3)
    }
}

/// The event tolerance was scaled by |t| at the end of the step, so a root
/// near t = 0 inside a long step was located to 5e-10 instead of 1e-12.
#[test]
fn event_near_zero_in_a_long_step_is_located_to_1e_12() {
    let options = Options {
        initial_step_s: Some(1000.0),
        ..Options::new(Default::default(), 1e-12, 1e-12)
    };
    let mut solver = Solver::new(options).unwrap();
    let mut rec = Recorder::events_only();
    let mut sys = Line {
        root: 0.7,
        time_events: vec![],
    };
    let out = solver
        .solve(&mut sys, 0.0, [0.0], 1000.0, &mut rec)
        .unwrap();
    assert_eq!(out.stats.steps_accepted, 1, "one step over the whole span");
    assert_eq!(rec.events.len(), 1);
    let dt = rec.events[0].t - 0.7;
    assert!(dt.abs() <= 1e-12, "event off by {dt:e}");
}

/// A time event within round-off of the current time (here 1 ulp after
/// another time event, and 2 ulp after the start of a restart) was skipped,
/// and the step size collapsed to that ulp, so the solve then failed with
/// `StepSizeTooSmall`.
#[test]
fn time_events_within_round_off_are_reported_and_the_solve_goes_on() {
    let next_after_half = f64::from_bits(0.5f64.to_bits() + 1);
    let t0 = 1.0;
    let near_start = t0 + 2.0 * f64::EPSILON;
    let mut sys = Line {
        root: 10.0,
        time_events: vec![0.5, next_after_half],
    };
    let mut solver = Solver::new(Options::default()).unwrap();
    let mut rec = Recorder::events_only();
    let out = solver.solve(&mut sys, 0.0, [0.0], 1.0, &mut rec).unwrap();
    assert_eq!(out.t, 1.0);
    let times: Vec<(usize, f64)> = rec.events.iter().map(|e| (e.index, e.t)).collect();
    assert_eq!(times, vec![(1, 0.5), (2, next_after_half)]);

    sys.time_events = vec![near_start];
    let mut rec = Recorder::events_only();
    let out = solver.solve(&mut sys, t0, out.y, 2.0, &mut rec).unwrap();
    assert_eq!(out.t, 2.0);
    assert!((out.y[0] - 2.0).abs() <= 1e-14, "y(2) = {}", out.y[0]);
    assert_eq!(rec.events.len(), 1);
    assert_eq!((rec.events[0].index, rec.events[0].t), (1, near_start));
}

/// The harmonic oscillator x'' = -x with non-terminal time events.
struct Oscillator {
    time_events: Vec<f64>,
}

impl OdeSystem for Oscillator {
    type State = [f64; 2];
    fn rhs(&mut self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        *dydt = [y[1], -y[0]];
    }
    fn event_count(&self) -> usize {
        self.time_events.len()
    }
    fn event_spec(&self, index: usize) -> EventSpec {
        EventSpec::time(self.time_events[index], false)
    }
}

/// After a step shortened to land on a non-terminal time event, the next
/// step grew from the short one (at most 6 times per step), costing about
/// two extra steps per event; it now goes on with the step the controller
/// had chosen. Events placed just after natural step ends cost one short
/// step each at most.
#[test]
fn short_landing_step_does_not_shrink_the_next_steps() {
    let mut solver = Solver::new(Options::new(Method::Dop853, 1e-10, 1e-10)).unwrap();
    let mut rec = Recorder::every_step();
    let mut sys = Oscillator {
        time_events: vec![],
    };
    let base = solver
        .solve(&mut sys, 0.0, [1.0, 0.0], 10.0, &mut rec)
        .unwrap();
    let ends: Vec<f64> = rec.samples.iter().map(|s| s.0).collect();
    sys.time_events = [3, 8, 13, 18]
        .iter()
        .map(|&k| ends[k] + 0.02 * (ends[k + 1] - ends[k]))
        .collect();
    let out = solver
        .solve(&mut sys, 0.0, [1.0, 0.0], 10.0, &mut ())
        .unwrap();
    eprintln!(
        "accepted steps: {} without events, {} with 4 time events",
        base.stats.steps_accepted, out.stats.steps_accepted
    );
    assert!(out.stats.steps_accepted <= base.stats.steps_accepted + 4);
    assert!((out.y[0] - 10f64.cos()).abs() < 1e-9);
}

/// `min_step_s` was applied to steps shortened to land on a stop and to the
/// automatic first step, so a time event closer than the minimum step (or a
/// first-step guess below it) failed the solve with `StepSizeTooSmall`.
#[test]
fn min_step_does_not_forbid_landing_on_a_near_stop() {
    let options = Options {
        min_step_s: 0.01,
        ..Options::new(Method::Dop853, 1e-8, 1e-8)
    };
    let mut solver = Solver::new(options).unwrap();
    let mut sys = Line {
        root: 1.5,
        time_events: vec![0.001, 0.005],
    };
    let mut rec = Recorder::events_only();
    let out = solver.solve(&mut sys, 0.0, [0.0], 2.0, &mut rec).unwrap();
    assert_eq!(out.t, 2.0);
    let times: Vec<f64> = rec.events.iter().map(|e| e.t).collect();
    assert_eq!(times.len(), 3);
    assert_eq!((times[0], times[1]), (0.001, 0.005));
    assert!((times[2] - 1.5).abs() <= 1e-12);
    // A span shorter than the minimum step is one landing step.
    let out = solver.solve(&mut sys, 0.0, [0.0], 0.0005, &mut ()).unwrap();
    assert_eq!(out.stats.steps_accepted, 1);
    assert!((out.y[0] - 0.0005).abs() <= 1e-18);
}

/// y' = 1 for t <= 0.5, NaN after.
struct UndefinedAfterHalf;

impl OdeSystem for UndefinedAfterHalf {
    type State = [f64; 1];
    fn rhs(&mut self, t: f64, _y: &[f64; 1], dydt: &mut [f64; 1]) {
        dydt[0] = if t <= 0.5 { 1.0 } else { f64::NAN };
    }
}

/// A right-hand side that turns NaN was reported as `StepSizeTooSmall`
/// after the adaptive retries, and with fixed steps as a
/// `NonFiniteDerivative` carrying the NaN state of the failed step; it is
/// now `NonFiniteDerivative` at the last finite point in both cases.
#[test]
fn nan_derivative_is_reported_as_such_at_the_last_finite_point() {
    for options in [
        Options::default(),
        Options::new(Method::Dopri5, 1e-8, 1e-8),
        Options::fixed(Method::Dop853, 0.03),
        Options::fixed(Method::Rk4, 0.03),
    ] {
        let mut solver = Solver::new(options).unwrap();
        let err = solver
            .solve(&mut UndefinedAfterHalf, 0.0, [0.0], 2.0, &mut ())
            .unwrap_err();
        let SolveError::NonFiniteDerivative { t, y } = err else {
            panic!("{:?}: {err:?}", options.method);
        };
        assert!(
            y[0].is_finite() && t <= 0.5,
            "{options:?}: t = {t}, y = {y:?}"
        );
        assert!((y[0] - t).abs() <= 1e-12, "{options:?}: t = {t}, y = {y:?}");
        if options.step_control == StepControl::Adaptive {
            assert!(t > 0.5 - 1e-12, "{options:?}: t = {t}");
        } else {
            assert!(t > 0.5 - 0.03, "{options:?}: t = {t}");
        }
    }
}

/// A system whose number of events changes during a solve (here: from 1 to
/// 2 once the right-hand side has run) made the solver index past its event
/// buffers and panic. The count is now read once per solve.
struct GrowingEvents {
    calls: u64,
}

impl OdeSystem for GrowingEvents {
    type State = [f64; 1];
    fn rhs(&mut self, _t: f64, _y: &[f64; 1], dydt: &mut [f64; 1]) {
        self.calls += 1;
        dydt[0] = 1.0;
    }
    fn event_count(&self) -> usize {
        if self.calls == 0 {
            1
        } else {
            2
        }
    }
    fn event_spec(&self, _index: usize) -> EventSpec {
        EventSpec::state(Crossing::Rising, false)
    }
    fn event_value(&mut self, index: usize, _t: f64, y: &[f64; 1]) -> f64 {
        y[0] - 0.25 * (index + 1) as f64
    }
}

#[test]
fn event_count_changing_during_a_solve_does_not_panic() {
    let mut solver = Solver::new(Options::default()).unwrap();
    let mut rec = Recorder::events_only();
    let out = solver
        .solve(&mut GrowingEvents { calls: 0 }, 0.0, [0.0], 1.0, &mut rec)
        .unwrap();
    assert_eq!(out.t, 1.0);
    assert_eq!(rec.events.len(), 1);
    assert!((rec.events[0].t - 0.25).abs() <= 1e-12);
}

/// A state with no components (a model that only watches the clock through
/// its events) made the error norms 0/0 = NaN, and the adaptive solves
/// failed with `NonFiniteDerivative`.
struct Clock;

impl OdeSystem for Clock {
    type State = DynState;
    fn rhs(&mut self, _t: f64, _y: &DynState, _dydt: &mut DynState) {}
    fn event_count(&self) -> usize {
        1
    }
    fn event_spec(&self, _index: usize) -> EventSpec {
        EventSpec::state(Crossing::Rising, false)
    }
    fn event_value(&mut self, _index: usize, t: f64, _y: &DynState) -> f64 {
        t - 0.5
    }
}

#[test]
fn empty_state_integrates() {
    for method in [Method::Dop853, Method::Dopri5] {
        let mut solver = Solver::new(Options::new(method, 1e-8, 1e-8)).unwrap();
        let mut rec = Recorder::events_only();
        let out = solver
            .solve(&mut Clock, 0.0, DynState::zeros(0).unwrap(), 1.0, &mut rec)
            .unwrap();
        assert_eq!(out.t, 1.0);
        assert_eq!(rec.events.len(), 1);
        assert!((rec.events[0].t - 0.5).abs() <= 1e-12);
    }
}

/// y' = 1 up to t = 1e-3, infinite after.
struct InfiniteAfter;

impl OdeSystem for InfiniteAfter {
    type State = [f64; 1];
    fn rhs(&mut self, t: f64, _y: &[f64; 1], dydt: &mut [f64; 1]) {
        dydt[0] = if t <= 1e-3 { 1.0 } else { f64::INFINITY };
    }
}

/// When f at HINIT's Euler probe was infinite, the first step came out 0 and
/// the solve failed at once with `StepSizeTooSmall { step_s: 0 }`; the probe
/// step is now kept, and the failure is found where it is.
#[test]
fn infinite_derivative_at_the_initial_step_probe() {
    let mut solver = Solver::new(Options::default()).unwrap();
    let err = solver
        .solve(&mut InfiniteAfter, 0.0, [1.0], 1.0, &mut ())
        .unwrap_err();
    let SolveError::NonFiniteDerivative { t, y } = err else {
        panic!("{err:?}");
    };
    assert!(t <= 1e-3 && t > 1e-3 - 1e-12, "t = {t}");
    assert!((y[0] - 1.0 - t).abs() < 1e-12);
}
