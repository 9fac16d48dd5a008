//! Issue 10: the Calisto flight's step loop allocates nothing. With the
//! counting allocator of `counting.rs`: the flight's right-hand side
//! (rigid body, motor, aerodynamics, parachutes) evaluated along the whole
//! flight allocates 0 times, and a whole flight rail → landing allocates
//! the same number of times at two tolerances whose step counts differ
//! several-fold, so that its allocations belong to the events and phases
//! (the event records the driver returns), none to the steps.

use varmass::flight::{APOGEE, LANDING};
use varmass::integrate::{DynState, EventSpec, Method, OdeSystem, Options, Solver};
use varmass::model::{simulate, Model, ModelEvent, RunOutcome};

use crate::calisto::{calisto_with_parachutes, BENCH_TOLERANCE, T_END_S};
use crate::counting::allocations_during;

fn solver(tolerance: f64) -> Solver<DynState> {
    Solver::new(Options::new(Method::Dop853, tolerance, tolerance)).unwrap()
}

fn names(run: &RunOutcome) -> Vec<&str> {
    run.events.iter().map(|e| e.name.as_str()).collect()
}

/// The flight's model with every right-hand side and event function
/// evaluation counted by the counting allocator: the driver and the
/// solver see the model itself.
struct Counted<M> {
    inner: M,
    evaluations: u64,
    allocations: u64,
}

impl<M: Model> Counted<M> {
    fn count<R>(&mut self, f: impl FnOnce(&mut M) -> R) -> R {
        let inner = &mut self.inner;
        let (n, r) = allocations_during(|| f(inner));
        self.evaluations += 1;
        self.allocations += n;
        r
    }
}

impl<M: Model> OdeSystem for Counted<M> {
    type State = DynState;
    fn rhs(&mut self, t: f64, y: &DynState, dydt: &mut DynState) {
        self.count(|m| m.rhs(t, y, dydt));
    }
    fn next_break(&self, t: f64, direction: f64) -> Option<f64> {
        self.inner.next_break(t, direction)
    }
    fn stiff(&self, t: f64, y: &DynState) -> bool {
        self.inner.stiff(t, y)
    }
    fn constant_component(&self, y: &DynState, index: usize) -> bool {
        self.inner.constant_component(y, index)
    }
    fn event_count(&self) -> usize {
        self.inner.event_count()
    }
    fn event_spec(&self, index: usize) -> EventSpec {
        self.inner.event_spec(index)
    }
    fn event_value(&mut self, index: usize, t: f64, y: &DynState) -> f64 {
        self.count(|m| m.event_value(index, t, y))
    }
    fn event_value_with_derivative(
        &mut self,
        index: usize,
        t: f64,
        y: &DynState,
        dydt: &DynState,
    ) -> f64 {
        self.count(|m| m.event_value_with_derivative(index, t, y, dydt))
    }
}

impl<M: Model> Model for Counted<M> {
    fn start(&mut self) -> (f64, DynState) {
        self.inner.start()
    }
    fn event(&self, index: usize) -> ModelEvent<'_> {
        self.inner.event(index)
    }
    fn fired(&mut self, index: usize, t: f64, y: &mut DynState) {
        self.inner.fired(index, t, y)
    }
    fn pending(&self, t: f64, y: &DynState) -> Option<usize> {
        self.inner.pending(t, y)
    }
    fn prepare(&mut self, t: f64, y: &DynState) {
        self.inner.prepare(t, y)
    }
    fn state_names(&self) -> Vec<String> {
        self.inner.state_names()
    }
}

#[test]
fn calisto_right_hand_side_and_event_functions_allocate_nothing_in_flight() {
    let built = calisto_with_parachutes().build().unwrap();
    let mut counted = Counted {
        inner: built.model,
        evaluations: 0,
        allocations: 0,
    };
    let run = simulate(&mut counted, &mut solver(BENCH_TOLERANCE), T_END_S, &mut ()).unwrap();
    assert_eq!(names(&run).last(), Some(&LANDING));
    assert!(names(&run).contains(&"main"), "{:?}", names(&run));
    eprintln!(
        "{} right-hand side and event function evaluations, rail to landing: {} allocations",
        counted.evaluations, counted.allocations
    );
    assert!(counted.evaluations > run.stats.rhs_evals as u64);
    assert_eq!(counted.allocations, 0);
}

#[test]
fn calisto_flight_allocations_do_not_grow_with_the_steps() {
    let mut built = calisto_with_parachutes().build().unwrap();
    let mut count_at = |tolerance: f64| {
        let mut solver = solver(tolerance);
        // Warm-up on the same solver (sizes its buffers).
        simulate(&mut built.model, &mut solver, T_END_S, &mut ()).unwrap();
        let (count, run) =
            allocations_during(|| simulate(&mut built.model, &mut solver, T_END_S, &mut ()));
        let run = run.unwrap();
        eprintln!(
            "tolerance {tolerance:e}: {} steps, {} phases, {} events {:?}: {count} allocations",
            run.stats.steps_accepted,
            run.phases,
            run.events.len(),
            names(&run)
        );
        (count, run)
    };
    let (loose, loose_run) = count_at(BENCH_TOLERANCE);
    let (tight, tight_run) = count_at(1e-12);
    assert!(
        tight_run.stats.steps_accepted > 4 * loose_run.stats.steps_accepted,
        "{} and {} steps",
        tight_run.stats.steps_accepted,
        loose_run.stats.steps_accepted
    );
    // The same events (the burn's end may be named after the curve or the
    // propellant, at the same instant).
    assert_eq!(loose_run.events.len(), tight_run.events.len());
    assert!(names(&loose_run).contains(&APOGEE));
    assert_eq!(loose, tight, "allocations {loose} and {tight}");
}
