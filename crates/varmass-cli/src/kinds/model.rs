//! Running a library [`Model`] (particle, rocket, rigid body) as a
//! [`Simulation`](crate::simulation::Simulation): the scenario's own events
//! are appended to the model's ([`WithUserEvents`]), the phase driver
//! [`simulate`] runs it, samples go to the run's observer as they come and
//! the named events after the run, in time order.
//!
//! A model kind then only reads its section into a `Model`, names its state
//! variables (with units, in the model's state order) and calls
//! [`run_model`] from its `Simulation::run` — or keeps a [`ModelRunner`],
//! which holds the model, its solver and its events' scope from run to run,
//! so that a repeated run (`varmass bench`) allocates only for what it
//! reports (measured: 7 allocations per run of scenario A, against 26 with
//! a copied model and a new solver each time; `tests/suite/particle_run_allocation.rs`).

use varmass::integrate::{DynState, EventSpec, OdeSystem, Solver, State};
use varmass::model::{simulate, EventAction, Model, RunStop};

use crate::error::SolveFailure;
use crate::kinds::{solve_failure, ForwardingObserver};
use crate::simulation::{Quantity, RunEnd, RunObserver, RunSettings, Scope, UserEvents};

/// A model with the scenario's events after its own. A user event is
/// recorded, or ends the run when terminal; it does not change the model.
/// A user event `at` the start time (which the solver does not see) is
/// handed to the driver as pending, once.
pub struct WithUserEvents<'e, M> {
    /// The model.
    pub model: M,
    events: &'e UserEvents,
    scope: Scope,
    /// Which user events have been reported in this run.
    fired: Vec<bool>,
}

impl<'e, M: Model> WithUserEvents<'e, M> {
    /// `model` with `events` appended.
    pub fn new(model: M, events: &'e UserEvents) -> Self {
        Self {
            model,
            events,
            scope: events.scope.clone(),
            fired: vec![false; events.len()],
        }
    }

    /// The user event of system event `index`, if it is one.
    fn user(&self, index: usize) -> Option<usize> {
        index.checked_sub(self.model.event_count())
    }
}

impl<M: Model> OdeSystem for WithUserEvents<'_, M> {
    type State = DynState;

    #[inline]
    fn rhs(&mut self, t: f64, y: &DynState, dydt: &mut DynState) {
        self.model.rhs(t, y, dydt);
    }

    fn event_count(&self) -> usize {
        self.model.event_count() + self.events.len()
    }

    fn event_spec(&self, index: usize) -> EventSpec {
        match self.user(index) {
            Some(i) => self.events.spec(i),
            None => self.model.event_spec(index),
        }
    }

    #[inline]
    fn event_value(&mut self, index: usize, t: f64, y: &DynState) -> f64 {
        match self.user(index) {
            Some(i) => {
                self.scope.set(t, y.as_slice());
                self.events.value(i, &self.scope)
            }
            None => self.model.event_value(index, t, y),
        }
    }
}

impl<M: Model> Model for WithUserEvents<'_, M> {
    fn initial(&self) -> (f64, DynState) {
        self.model.initial()
    }

    fn event_name(&self, index: usize) -> &str {
        match self.user(index) {
            Some(i) => self.events.name(i),
            None => self.model.event_name(index),
        }
    }

    fn event_action(&self, index: usize) -> EventAction {
        match self.user(index) {
            Some(i) if self.events.spec(i).terminal => EventAction::Stop,
            Some(_) => EventAction::Record,
            None => self.model.event_action(index),
        }
    }

    fn apply(&mut self, index: usize, t: f64, y: &mut DynState) {
        if self.user(index).is_none() {
            self.model.apply(index, t, y);
        }
    }

    fn reset(&mut self) {
        self.model.reset();
        self.fired.iter_mut().for_each(|f| *f = false);
    }

    fn prepare(&mut self, t: f64, y: &DynState) {
        self.model.prepare(t, y);
    }

    fn pending(&self, t: f64, y: &DynState) -> Option<usize> {
        self.model.pending(t, y).or_else(|| {
            self.events
                .due_at(t, &self.fired)
                .map(|i| i + self.model.event_count())
        })
    }

    fn note_fired(&mut self, index: usize) {
        match self.user(index) {
            Some(i) => {
                if let Some(flag) = self.fired.get_mut(i) {
                    *flag = true;
                }
            }
            None => self.model.note_fired(index),
        }
    }

    fn state_names(&self) -> Vec<String> {
        self.model.state_names()
    }
}

/// A model borrowed for one run, so that a [`WithUserEvents`] can wrap a
/// model that lives on in its [`ModelRunner`] (no copy of it per run).
pub struct Borrowed<'m, M>(pub &'m mut M);

impl<M: Model> OdeSystem for Borrowed<'_, M> {
    type State = DynState;

    #[inline]
    fn rhs(&mut self, t: f64, y: &DynState, dydt: &mut DynState) {
        self.0.rhs(t, y, dydt);
    }

    fn event_count(&self) -> usize {
        self.0.event_count()
    }

    fn event_spec(&self, index: usize) -> EventSpec {
        self.0.event_spec(index)
    }

    #[inline]
    fn event_value(&mut self, index: usize, t: f64, y: &DynState) -> f64 {
        self.0.event_value(index, t, y)
    }
}

impl<M: Model> Model for Borrowed<'_, M> {
    fn initial(&self) -> (f64, DynState) {
        self.0.initial()
    }
    fn event_name(&self, index: usize) -> &str {
        self.0.event_name(index)
    }
    fn event_action(&self, index: usize) -> EventAction {
        self.0.event_action(index)
    }
    fn apply(&mut self, index: usize, t: f64, y: &mut DynState) {
        self.0.apply(index, t, y);
    }
    fn reset(&mut self) {
        self.0.reset();
    }
    fn prepare(&mut self, t: f64, y: &DynState) {
        self.0.prepare(t, y);
    }
    fn pending(&self, t: f64, y: &DynState) -> Option<usize> {
        self.0.pending(t, y)
    }
    fn note_fired(&mut self, index: usize) {
        self.0.note_fired(index);
    }
    fn state_names(&self) -> Vec<String> {
        self.0.state_names()
    }
}

/// A model kept from run to run with its solver and its events' scope:
/// repeated runs (`varmass bench`) build neither again, so that a run
/// allocates only for what it reports (its events and its end).
pub struct ModelRunner<M> {
    /// The model.
    pub model: M,
    solver: Option<Solver<DynState>>,
    scope: Option<Scope>,
    fired: Vec<bool>,
}

impl<M: Model> ModelRunner<M> {
    /// A runner of `model`.
    pub fn new(model: M) -> Self {
        Self {
            model,
            solver: None,
            scope: None,
            fired: Vec::new(),
        }
    }

    /// The names of the model's events, each once, in the model's order.
    pub fn event_names(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for index in 0..self.model.event_count() {
            let name = self.model.event_name(index);
            if !names.iter().any(|n| n == name) {
                names.push(name.to_string());
            }
        }
        names
    }

    /// Runs the model as [`run_model`] does, with the scenario's `events`,
    /// reusing the solver (when the settings are the same) and the scope.
    pub fn run(
        &mut self,
        t_end: f64,
        variables: &[Quantity],
        settings: &RunSettings,
        events: &UserEvents,
        observer: &mut dyn RunObserver,
    ) -> Result<RunEnd, SolveFailure> {
        if self
            .solver
            .as_ref()
            .is_some_and(|s| *s.options() != settings.options)
        {
            self.solver = None;
        }
        let solver = match &mut self.solver {
            Some(solver) => solver,
            empty => {
                let (t0, y0) = self.model.initial();
                empty.insert(
                    Solver::<DynState>::new(settings.options)
                        .map_err(|e| solve_failure(&e.into(), variables, (t0, &y0)))?,
                )
            }
        };
        let scope = match self.scope.take() {
            Some(scope) if scope.values().len() == events.scope.values().len() => scope,
            _ => events.scope.clone(),
        };
        let mut fired = std::mem::take(&mut self.fired);
        fired.clear();
        fired.resize(events.len(), false);
        let mut system = WithUserEvents {
            model: Borrowed(&mut self.model),
            events,
            scope,
            fired,
        };
        let end = run_with_solver(&mut system, solver, t_end, variables, settings, observer);
        self.scope = Some(system.scope);
        self.fired = system.fired;
        end
    }
}

/// Runs `model` (from its initial state, after a reset) to `t_end` or its
/// first stopping event, with the scenario's `events`, reporting samples
/// and then the named events to `observer`. `variables` name the state
/// components, for the summary and for a failure's message.
pub fn run_model<M: Model>(
    model: &mut WithUserEvents<'_, M>,
    t_end: f64,
    variables: &[Quantity],
    settings: &RunSettings,
    observer: &mut dyn RunObserver,
) -> Result<RunEnd, SolveFailure> {
    let (t0, y0) = model.initial();
    let mut solver = Solver::<DynState>::new(settings.options)
        .map_err(|e| solve_failure(&e.into(), variables, (t0, &y0)))?;
    run_with_solver(model, &mut solver, t_end, variables, settings, observer)
}

/// [`run_model`] with a given solver (kept between runs by a
/// [`ModelRunner`]).
pub fn run_with_solver<M: Model>(
    model: &mut WithUserEvents<'_, M>,
    solver: &mut Solver<DynState>,
    t_end: f64,
    variables: &[Quantity],
    settings: &RunSettings,
    observer: &mut dyn RunObserver,
) -> Result<RunEnd, SolveFailure> {
    let (t0, y0) = model.initial();
    let outcome = {
        let mut forward =
            ForwardingObserver::samples_only(observer, (t0, t_end), settings.grid_step_s);
        simulate(model, solver, t_end, &mut forward)
    }
    .map_err(|e| solve_failure(&e, variables, (t0, &y0)))?;
    for hit in &outcome.events {
        observer.event(&hit.name, hit.t, hit.y.as_slice());
    }
    Ok(RunEnd {
        t: outcome.t,
        state: outcome.y.as_slice().to_vec(),
        stop: match &outcome.stop {
            RunStop::TimeLimit => "end_time".to_string(),
            RunStop::Event { name } => name.clone(),
            RunStop::PhaseLimit => "phase_limit".to_string(),
        },
        stats: outcome.stats,
    })
}
