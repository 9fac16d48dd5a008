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

use std::sync::Arc;

use varmass::integrate::{DynState, EventSpec, OdeSystem, OutputMode, Solver, State};
use varmass::model::{
    simulate, simulate_observed, Action, Augmented, EventAction, EventTrigger, Function, Integral,
    Model, ModelError, ModelEvent, ModelObserver, QuantitySpec, RunOutcome, RunStop,
    ScalarFunction, ScenarioEvent,
};

use crate::error::SolveFailure;
use crate::formula::Formula;
use crate::kinds::{grid, solve_failure, ForwardingObserver};
use crate::simulation::{
    ActionSpec, Additions, Quantity, RunEnd, RunObserver, RunSettings, Scope, Trigger, UserEvents,
};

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
    fn start(&mut self) -> (f64, DynState) {
        self.fired.iter_mut().for_each(|f| *f = false);
        self.model.start()
    }

    fn event(&self, index: usize) -> ModelEvent<'_> {
        match self.user(index) {
            Some(i) => ModelEvent {
                name: self.events.name(i),
                action: if self.events.spec(i).terminal {
                    EventAction::Stop
                } else {
                    EventAction::Record
                },
            },
            None => self.model.event(index),
        }
    }

    fn fired(&mut self, index: usize, t: f64, y: &mut DynState) {
        match self.user(index) {
            Some(i) => {
                if let Some(flag) = self.fired.get_mut(i) {
                    *flag = true;
                }
            }
            None => self.model.fired(index, t, y),
        }
    }

    fn prepare(&mut self, t: f64, y: &DynState) {
        self.model.prepare(t, y);
    }

    fn check(&self, t: f64, y: &DynState) -> Result<(), varmass::model::InvariantViolation> {
        self.model.check(t, y)
    }

    fn pending(&self, t: f64, y: &DynState) -> Option<usize> {
        self.model.pending(t, y).or_else(|| {
            self.events
                .due_at(t, &self.fired)
                .map(|i| i + self.model.event_count())
        })
    }

    fn state_names(&self) -> Vec<String> {
        self.model.state_names()
    }
    fn quantities(&self) -> Vec<QuantitySpec> {
        self.model.quantities()
    }
    fn evaluate_quantities(&mut self, t: f64, y: &DynState, out: &mut [f64]) {
        self.model.evaluate_quantities(t, y, out);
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
    fn start(&mut self) -> (f64, DynState) {
        self.0.start()
    }
    fn event(&self, index: usize) -> ModelEvent<'_> {
        self.0.event(index)
    }
    fn fired(&mut self, index: usize, t: f64, y: &mut DynState) {
        self.0.fired(index, t, y);
    }
    fn prepare(&mut self, t: f64, y: &DynState) {
        self.0.prepare(t, y);
    }
    fn pending(&self, t: f64, y: &DynState) -> Option<usize> {
        self.0.pending(t, y)
    }
    fn check(&self, t: f64, y: &DynState) -> Result<(), varmass::model::InvariantViolation> {
        self.0.check(t, y)
    }
    fn state_names(&self) -> Vec<String> {
        self.0.state_names()
    }
    fn quantities(&self) -> Vec<QuantitySpec> {
        self.0.quantities()
    }
    fn evaluate_quantities(&mut self, t: f64, y: &DynState, out: &mut [f64]) {
        self.0.evaluate_quantities(t, y, out);
    }
}

/// A model kept from run to run with its solver and its events' scope:
/// repeated runs (`varmass bench`) build neither again, so that a run
/// allocates only for what it reports (its events and its end). The model
/// carries the scenario's integrals and events ([`Augmented`]).
pub struct ModelRunner<M> {
    /// The model, with the scenario's additions.
    model: Augmented<M>,
    /// Its quantities, named once (a Monte Carlo sample asks for them a
    /// few times, each a copy of ~60 names and units).
    quantities: Vec<Quantity>,
    solver: Option<Solver<DynState>>,
    scope: Option<Scope>,
    fired: Vec<bool>,
}

/// The [`Simulation`](crate::simulation::Simulation) methods every kind
/// built on a [`ModelRunner`] shares (its variables, events, quantities,
/// model actions and the scenario's additions), for a kind whose struct has the fields `runner`
/// (the `ModelRunner`) and `variables` (its `Vec<Quantity>`). Expanded
/// inside the kind's `impl Simulation`.
#[macro_export]
macro_rules! model_kind_methods {
    () => {
        fn variables(&self) -> &[$crate::simulation::Quantity] {
            &self.variables
        }

        fn event_names(&self) -> Vec<String> {
            self.runner.event_names()
        }

        fn quantities(&self) -> &[$crate::simulation::Quantity] {
            self.runner.quantities()
        }

        fn check_action(
            &self,
            action: &varmass::model::ModelAction,
        ) -> std::result::Result<(), String> {
            self.runner.check_action(action)
        }

        fn augment(
            &mut self,
            additions: $crate::simulation::Additions,
        ) -> std::result::Result<(), String> {
            self.runner
                .augment_variables(additions, &mut self.variables)
        }

        fn takes_events(&self) -> bool {
            true
        }
    };
}

/// A formula as the library's [`ScalarFunction`], over the values layout of
/// [`Augmented::value_names`] (which the scenario's namespace follows).
struct FormulaFunction {
    formula: Formula,
    /// Index of the first quantity in the values.
    first_quantity: usize,
}

impl ScalarFunction for FormulaFunction {
    #[inline]
    fn value(&self, values: &[f64]) -> f64 {
        self.formula.eval(values)
    }
    fn reads_quantities(&self) -> bool {
        self.formula
            .slots()
            .iter()
            .any(|&s| s >= self.first_quantity)
    }
}

impl<M: Model + Clone> ModelRunner<M> {
    /// A runner of `model`.
    pub fn new(model: M) -> Self {
        let model = augment_with_nothing(model);
        Self {
            quantities: model.quantities(),
            model,
            solver: None,
            scope: None,
            fired: Vec::new(),
        }
    }

    /// The library model inside.
    pub fn inner(&self) -> &M {
        self.model.model()
    }

    /// The names of the model's events, each once, in the model's order.
    pub fn event_names(&self) -> Vec<String> {
        let model = self.model.model();
        let mut names: Vec<String> = Vec::new();
        for index in 0..model.event_count() {
            let name = model.event(index).name;
            if !names.iter().any(|n| n == name) {
                names.push(name.to_string());
            }
        }
        names
    }

    /// The model's quantities.
    pub fn quantities(&self) -> &[Quantity] {
        &self.quantities
    }

    /// [`augment`](Self::augment) for a kind's [`Simulation::augment`](crate::simulation::Simulation::augment):
    /// the integrals join `variables`.
    pub fn augment_variables(
        &mut self,
        additions: Additions,
        variables: &mut Vec<Quantity>,
    ) -> Result<(), String> {
        let added: Vec<Quantity> = additions
            .integrals
            .iter()
            .map(|i| i.quantity.clone())
            .collect();
        self.augment(additions).map_err(|e| e.to_string())?;
        variables.extend(added);
        Ok(())
    }

    /// Whether the model can carry out `action`.
    pub fn check_action(&self, action: &varmass::model::ModelAction) -> Result<(), String> {
        self.model
            .model()
            .check_action(action)
            .map_err(|e| e.to_string())
    }

    /// Adds the scenario's integrals and events to the model. Nothing to
    /// add to a model that has nothing added leaves it as it is (a copy of
    /// it augmented with nothing is the same model; a Monte Carlo sample of
    /// a flight spared a copy of its rigid body).
    pub fn augment(&mut self, additions: Additions) -> Result<(), ModelError> {
        if additions.integrals.is_empty()
            && additions.events.is_empty()
            && self.model.adds_nothing()
        {
            self.solver = None;
            return Ok(());
        }
        let model = self.model.model().clone();
        let first_quantity = 1 + model.state_names().len() + additions.integrals.len();
        let function = |formula: &Formula| -> Function {
            Arc::new(FormulaFunction {
                formula: formula.clone(),
                first_quantity,
            })
        };
        let integrals = additions
            .integrals
            .iter()
            .map(|i| Integral {
                name: i.quantity.name.clone(),
                unit: i.quantity.unit.clone(),
                integrand: function(&i.integrand),
                initial_value: i.initial_value,
            })
            .collect();
        let events = additions
            .events
            .iter()
            .map(|e| {
                let trigger = match &e.trigger {
                    Trigger::Zero { formula, crossing } => EventTrigger::Zero {
                        function: function(formula),
                        crossing: *crossing,
                    },
                    Trigger::At(time_s) => EventTrigger::Time { time_s: *time_s },
                    Trigger::Extremum { formula, extremum } => EventTrigger::Extremum {
                        function: function(formula),
                        extremum: *extremum,
                    },
                    Trigger::After { event, delay_s } => EventTrigger::After {
                        event: event.clone(),
                        delay_s: *delay_s,
                    },
                };
                let mut actions: Vec<Action> = e
                    .actions
                    .iter()
                    .map(|a| match a {
                        ActionSpec::Set { variable, value } => Action::Set {
                            variable: variable.clone(),
                            value: function(value),
                        },
                        ActionSpec::Model(action) => Action::Model(action.clone()),
                        ActionSpec::Stop => Action::Stop,
                    })
                    .collect();
                if e.terminal && !actions.iter().any(|a| matches!(a, Action::Stop)) {
                    actions.push(Action::Stop);
                }
                ScenarioEvent {
                    name: e.name.clone(),
                    trigger,
                    actions,
                    limit: e.limit,
                }
            })
            .collect();
        self.model = Augmented::new(model, integrals, events)?;
        self.quantities = self.model.quantities();
        self.solver = None;
        Ok(())
    }

    /// Runs the model as [`run_model`] does, with the scenario's `events`,
    /// reusing the solver (when the settings are the same) and the scope.
    /// The events given here (a library user's) are appended to the
    /// model's; the scenario's own are in the model already.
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
                let (t0, y0) = self.model.start();
                empty.insert(
                    Solver::<DynState>::new(settings.options)
                        .map_err(|e| solve_failure(&e.into(), variables, (t0, &y0)))?,
                )
            }
        };
        if events.is_empty() {
            return run_augmented(
                &mut self.model,
                solver,
                t_end,
                (variables, self.quantities.len()),
                settings,
                observer,
            );
        }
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

/// `model` with nothing added. [`Augmented::new`] without additions fails
/// only for a state longer than the capacity, which the model's own build
/// refuses: never reached, and a bug if it were.
fn augment_with_nothing<M: Model>(model: M) -> Augmented<M> {
    match Augmented::new(model, Vec::new(), Vec::new()) {
        Ok(model) => model,
        Err(e) => panic!("a built model could not be run: {e}"),
    }
}

/// Forwards a model run's samples, with quantities, to a [`RunObserver`].
struct ModelForward<'o> {
    inner: &'o mut dyn RunObserver,
    mode: OutputMode,
    grid: Vec<f64>,
}

impl ModelObserver for ModelForward<'_> {
    fn mode(&self) -> OutputMode {
        self.mode
    }
    fn grid(&self) -> &[f64] {
        &self.grid
    }
    fn wants_quantities(&self) -> bool {
        self.inner.wants_samples()
    }
    fn sample_quantities(&self) -> Option<&[usize]> {
        self.inner.sample_quantities()
    }
    fn sample(&mut self, t: f64, y: &DynState, quantities: &[f64]) {
        self.inner.sample(t, y.as_slice(), quantities);
    }
}

/// Runs the augmented model from its initial state, with samples (and
/// quantities) when `observer` wants them, then reports its events. A
/// model to which the scenario added nothing runs on its own (measured:
/// about 1200 instructions per solve of scenario A saved). `names` are the
/// state variables and the count of the model's quantities (the same with
/// the additions as without).
fn run_augmented<M: Model + Clone>(
    model: &mut Augmented<M>,
    solver: &mut Solver<DynState>,
    t_end: f64,
    names: (&[Quantity], usize),
    settings: &RunSettings,
    observer: &mut dyn RunObserver,
) -> Result<RunEnd, SolveFailure> {
    let variables = names.0;
    if model.adds_nothing() {
        let (outcome, quantities) =
            run_observed(model.model_mut(), solver, t_end, names, settings, observer)?;
        report_events(&outcome, observer);
        return Ok(end_of(&outcome, quantities, Vec::new()));
    }
    let (outcome, quantities) = run_observed(model, solver, t_end, names, settings, observer)?;
    if let Some((t, why)) = model.failure() {
        return Err(SolveFailure {
            message: why.clone(),
            t: *t,
            state: variables
                .iter()
                .zip(outcome.y.as_slice())
                .map(|(q, v)| (q.name.clone(), q.unit.clone(), *v))
                .collect(),
        });
    }
    report_events(&outcome, observer);
    Ok(end_of(&outcome, quantities, model.actions_run().to_vec()))
}

/// Runs `model` from its initial state with samples (and quantities) when
/// `observer` wants them, and gives the outcome (its events not yet
/// reported) with the quantities at its end (empty when no samples are
/// wanted). `names` are the state variables and the count of the model's
/// quantities.
fn run_observed<M: Model + Clone>(
    model: &mut M,
    solver: &mut Solver<DynState>,
    t_end: f64,
    (variables, quantity_count): (&[Quantity], usize),
    settings: &RunSettings,
    observer: &mut dyn RunObserver,
) -> Result<(RunOutcome, Vec<f64>), SolveFailure> {
    // The initial time only for a grid of samples (a bench solve wants
    // none), and the initial state only for a failure's message: `start`
    // costs a reset of the model, which `simulate_observed` does anyway.
    let (mode, times) = match (observer.wants_samples(), settings.grid_step_s) {
        (false, _) => (OutputMode::EventsOnly, Vec::new()),
        (true, None) => (OutputMode::EveryStep, Vec::new()),
        (true, Some(step)) => (OutputMode::Grid, grid((model.start().0, t_end), step)),
    };
    let wants = observer.wants_samples();
    let outcome = {
        let mut forward = ModelForward {
            inner: observer,
            mode,
            grid: times,
        };
        simulate_observed(model, solver, t_end, &mut forward)
    }
    .map_err(|e| {
        let (t0, y0) = model.start();
        solve_failure(&e, variables, (t0, &y0))
    })?;
    completed(&outcome, variables)?;
    let mut quantities = Vec::new();
    if wants {
        quantities.resize(quantity_count, 0.0);
        model.evaluate_quantities(outcome.t, &outcome.y, &mut quantities);
    }
    Ok((outcome, quantities))
}

/// A run that ended at the library's phase limit ([`RunStop::PhaseLimit`]:
/// events that change the model kept firing, more than
/// [`MAX_PHASES`](varmass::model::MAX_PHASES) phases or an event that
/// re-arms as soon as it is applied) did not reach its end: its answer
/// would be incomplete, so it is a failure (exit code 1) with the time and
/// state where it stopped, as CVODE fails past its step limit.
fn completed(outcome: &RunOutcome, variables: &[Quantity]) -> Result<(), SolveFailure> {
    if outcome.stop != RunStop::PhaseLimit {
        return Ok(());
    }
    let first = outcome.events.first().map_or(outcome.t, |hit| hit.t);
    // The event that fired most, by name.
    let mut counts: Vec<(&str, usize)> = Vec::new();
    for hit in &outcome.events {
        match counts.iter_mut().find(|(name, _)| *name == hit.name) {
            Some((_, count)) => *count += 1,
            None => counts.push((&hit.name, 1)),
        }
    }
    let most = counts
        .iter()
        .min_by_key(|(_, count)| std::cmp::Reverse(*count)) // the first of the most
        .map_or(String::new(), |(name, count)| {
            format!(" (`{name}` {count} times)")
        });
    Err(SolveFailure {
        message: format!(
            "the events kept firing: {} events{most} from t = {} s, and the run stopped before its end \
             (an event that fires again as soon as it is applied, or more than {} phases); \
             its answer would be incomplete",
            outcome.events.len(),
            crate::number::format_number(first),
            varmass::model::MAX_PHASES
        ),
        t: outcome.t,
        state: variables
            .iter()
            .zip(outcome.y.as_slice())
            .map(|(q, v)| (q.name.clone(), q.unit.clone(), *v))
            .collect(),
    })
}

/// Reports a run's events to `observer`, in time order.
fn report_events(outcome: &RunOutcome, observer: &mut dyn RunObserver) {
    for hit in &outcome.events {
        observer.event(&hit.name, hit.t, hit.y.as_slice(), &hit.quantities);
    }
}

/// The [`RunEnd`] of a library run.
fn end_of(
    outcome: &RunOutcome,
    quantities: Vec<f64>,
    actions: Vec<varmass::model::ActionRecord>,
) -> RunEnd {
    RunEnd {
        t: outcome.t,
        state: outcome.y.as_slice().to_vec(),
        stop: match &outcome.stop {
            RunStop::TimeLimit => "end_time".to_string(),
            RunStop::Event { name } => name.clone(),
            RunStop::PhaseLimit => "phase_limit".to_string(),
            // A stop of a newer library: its debug form names it.
            other => format!("{other:?}"),
        },
        stats: outcome.stats,
        quantities,
        actions,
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
    let (t0, y0) = model.start();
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
    let (t0, y0) = model.start();
    let outcome = {
        let mut forward =
            ForwardingObserver::samples_only(observer, (t0, t_end), settings.grid_step_s);
        simulate(model, solver, t_end, &mut forward)
    }
    .map_err(|e| solve_failure(&e, variables, (t0, &y0)))?;
    completed(&outcome, variables)?;
    for hit in &outcome.events {
        observer.event(&hit.name, hit.t, hit.y.as_slice(), &[]);
    }
    Ok(end_of(&outcome, Vec::new(), Vec::new()))
}
