//! The interface between the command line and a kind of model: what a
//! scenario kind (`ode` now; the particle, rocket and rigid body later)
//! provides so that `run`, `check`, `bench` and the outputs work for it.
//!
//! A kind reads its own section of the scenario file into a value that
//! implements [`Simulation`]. The command line owns everything around it:
//! the parameters, the user's `[[events]]` (handed to the model as
//! [`UserEvents`], which the model's systems must include), the diagnostics,
//! the integrator settings, and every output.
//!
//! Formulas see one values slice laid out as a [`Scope`]: slot 0 is `t`,
//! slots 1..=n the state variables in state order, then any derived
//! quantities the model offers. (Parameters are constants folded into the
//! formulas when they are parsed.)

use varmass::integrate::{Crossing, EventSpec, Options, Stats};
pub use varmass::model::ActionRecord;
use varmass::model::{Extremum, ModelAction};

use crate::error::SolveFailure;
use crate::formula::Formula;

/// A named quantity with its unit (SI, as text: "m/s"; empty if none):
/// the library's [`QuantitySpec`](varmass::model::QuantitySpec), which
/// names state variables, published quantities and diagnostics alike.
pub use varmass::model::QuantitySpec as Quantity;

/// How a run is to be solved.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSettings {
    /// Integrator settings, with the command line's overrides applied.
    pub options: Options,
    /// Sample the trajectory at this interval (dense output) rather than at
    /// every step, s.
    pub grid_step_s: Option<f64>,
}

/// Receives a run as it happens: samples (when wanted) and events, each
/// with the full state.
pub trait RunObserver {
    /// Whether [`sample`](Self::sample) is wanted; when false the model
    /// solves with events only (the fastest path, used by `bench`).
    fn wants_samples(&self) -> bool;
    /// The quantities [`sample`](Self::sample) reads, as indices into
    /// [`Simulation::quantities`], when not all of them (the others are not
    /// evaluated at samples and hold stale values); events carry them all.
    /// `None` (the default): all of them.
    fn sample_quantities(&self) -> Option<&[usize]> {
        None
    }
    /// One point of the trajectory, with the model's quantities
    /// ([`Simulation::quantities`]; empty when the kind has none).
    fn sample(&mut self, t: f64, state: &[f64], quantities: &[f64]);
    /// One event, named as the scenario or the model names it, with the
    /// state and the quantities there.
    fn event(&mut self, name: &str, t: f64, state: &[f64], quantities: &[f64]);
}

/// An observer that wants nothing.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoObserver;

impl RunObserver for NoObserver {
    fn wants_samples(&self) -> bool {
        false
    }
    fn sample(&mut self, _t: f64, _state: &[f64], _quantities: &[f64]) {}
    fn event(&mut self, _name: &str, _t: f64, _state: &[f64], _quantities: &[f64]) {}
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub struct RunEnd {
    /// Final time, s.
    pub t: f64,
    /// Final state, in state order.
    pub state: Vec<f64>,
    /// Why it stopped: `"end_time"` or the name of the terminal event.
    pub stop: String,
    /// Solver counters over the whole run (all phases).
    pub stats: Stats,
    /// The model's quantities at the end (empty when it has none).
    pub quantities: Vec<f64>,
    /// The actions that events ran, in order.
    pub actions: Vec<ActionRecord>,
}

/// A scenario's model, ready to run (again and again: `bench` runs it many
/// times, so `run` must start from the initial state every time).
pub trait Simulation {
    /// The scenario kind, as written in `[scenario] kind`.
    fn kind(&self) -> &'static str;
    /// The state variables, in state order.
    fn variables(&self) -> &[Quantity];
    /// Start and end of the time span, s (for the progress bar).
    fn span(&self) -> (f64, f64);
    /// Quantities to plot by default (names of variables or diagnostics).
    fn default_plots(&self) -> Vec<String> {
        self.variables().iter().map(|q| q.name.clone()).collect()
    }
    /// The names of the model's own events (a stream's emptying, a
    /// separation, a watch, `unwound`), each once, in the model's order: a
    /// scenario's `[[events]]` may not reuse them.
    fn event_names(&self) -> Vec<String> {
        Vec::new()
    }
    /// The quantities the model publishes (after the state in every
    /// formula's namespace, and in the outputs).
    fn quantities(&self) -> &[Quantity] {
        &[]
    }
    /// Checks that the model can carry out `action` (a stream or force of
    /// that name exists), with the reason when not.
    fn check_action(&self, action: &ModelAction) -> Result<(), String> {
        Err(format!(
            "the {} kind cannot {}",
            self.kind(),
            action.describe()
        ))
    }
    /// Reads the action table of a `switch_stream` action (`switch_stream`
    /// naming the stream, its new `rate` and/or `velocity`, read as the
    /// kind reads a stream's) into the model action. A kind without
    /// streams refuses it.
    fn stream_switch(
        &self,
        table: &crate::scenario::reader::Table<'_>,
        _context: &crate::scenario::Context<'_>,
    ) -> crate::scenario::reader::Result<ModelAction> {
        Err(table.error(format!(
            "the {} kind has no streams that an action can switch",
            self.kind()
        )))
    }
    /// Adds the scenario's integrals and events (with their actions) to the
    /// model, for kinds built on a library model: the integrals join the
    /// variables. A kind that cannot says why.
    fn augment(&mut self, additions: Additions) -> Result<(), String> {
        if additions.integrals.is_empty() && additions.events.iter().all(UserEvent::is_plain) {
            return Ok(());
        }
        Err(format!(
            "integrals, event actions and `extremum`/`after` events need a model kind, not {}",
            self.kind()
        ))
    }
    /// Whether the scenario's `[[events]]` go to [`augment`](Self::augment)
    /// (true) or to [`run`](Self::run) as [`UserEvents`].
    fn takes_events(&self) -> bool {
        false
    }
    /// Remarks on a finished run for its reader (the summary's `notes`).
    fn notes(&self, _summary: &crate::output::summary::Summary) -> Vec<String> {
        Vec::new()
    }
    /// The columns (variables or quantities) of the east, north and height
    /// coordinates of a path to draw in `path.svg`, when the kind has one.
    fn path_columns(&self) -> Option<[&'static str; 3]> {
        None
    }
    /// The kind's own summary of its last run (a flight's apogee, maxima
    /// and landing), when it has one.
    fn report(&self) -> Option<crate::output::summary::KindReport> {
        None
    }
    /// The numbers of [`report`](Self::report)'s JSON by their paths under
    /// its name (`flight.apogee.height_m`, `flight.parachutes[0].open.t_s`),
    /// in its order, to `out`: what the Monte Carlo table reads, which a
    /// kind may write without building the JSON.
    fn report_numbers(&self, out: &mut dyn FnMut(&str, f64)) {
        if let Some(report) = self.report() {
            let mut path = report.name;
            json_numbers(&mut path, &report.json, out);
        }
    }
    /// Runs from the initial state, reporting to `observer`. The model's
    /// systems include `events` after their own events.
    fn run(
        &mut self,
        settings: &RunSettings,
        events: &UserEvents,
        observer: &mut dyn RunObserver,
    ) -> Result<RunEnd, SolveFailure>;
}

/// The numbers under `value` by their paths (`path` holds the path of
/// `value`, and is left as it was).
pub(crate) fn json_numbers(
    path: &mut String,
    value: &serde_json::Value,
    out: &mut dyn FnMut(&str, f64),
) {
    use serde_json::Value;
    let length = path.len();
    match value {
        Value::Number(n) => {
            if let Some(v) = n.as_f64() {
                out(path, v);
            }
        }
        Value::Object(map) => {
            for (key, child) in map {
                path.push('.');
                path.push_str(key);
                json_numbers(path, child, out);
                path.truncate(length);
            }
        }
        Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                path.push('[');
                path.push_str(&i.to_string());
                path.push(']');
                json_numbers(path, child, out);
                path.truncate(length);
            }
        }
        _ => {}
    }
}

/// The values slice formulas read: `t`, the state, derived quantities.
/// Holds its buffer, so filling it allocates nothing.
#[derive(Debug, Clone)]
pub struct Scope {
    values: Vec<f64>,
    state_len: usize,
}

impl Scope {
    /// A scope for `state_len` state variables and `derived_len` derived
    /// quantities after them.
    pub fn new(state_len: usize, derived_len: usize) -> Self {
        Self {
            values: vec![0.0; 1 + state_len + derived_len],
            state_len,
        }
    }

    /// Sets `t` and the state.
    #[inline]
    pub fn set(&mut self, t: f64, state: &[f64]) {
        self.values[0] = t;
        let n = self.state_len.min(state.len());
        self.values[1..1 + n].copy_from_slice(&state[..n]);
    }

    /// The derived quantities' slots, to fill after [`set`](Self::set).
    pub fn derived_mut(&mut self, derived_len: usize) -> &mut [f64] {
        let start = self.values.len() - derived_len.min(self.values.len());
        &mut self.values[start..]
    }

    /// Every value, in namespace order.
    #[inline]
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Sets the value of `slot` (a diagnostic's, once computed); a slot
    /// beyond the scope is ignored.
    #[inline]
    pub fn set_slot(&mut self, slot: usize, value: f64) {
        if let Some(v) = self.values.get_mut(slot) {
            *v = value;
        }
    }
}

/// An integral of the scenario (`[integrals]`).
#[derive(Debug, Clone)]
pub struct IntegralSpec {
    /// Its name and unit.
    pub quantity: Quantity,
    /// The integrand.
    pub integrand: Formula,
    /// Its value at the start.
    pub initial_value: f64,
}

/// What the scenario adds to a model: integrals and events with actions.
#[derive(Debug, Clone, Default)]
pub struct Additions {
    /// `[integrals]`, in file order.
    pub integrals: Vec<IntegralSpec>,
    /// `[[events]]`, in file order.
    pub events: Vec<UserEvent>,
}

/// One action of an event.
#[derive(Debug, Clone)]
pub enum ActionSpec {
    /// Sets a state variable (or an integral) to a formula's value at the event.
    Set {
        /// The variable.
        variable: String,
        /// The value (boxed: it is much larger than the other actions).
        value: Box<Formula>,
    },
    /// Acts on the model.
    Model(ModelAction),
    /// Ends the run.
    Stop,
}

/// What makes a user event happen.
#[derive(Debug, Clone)]
pub enum Trigger {
    /// A zero of a formula, crossed in a direction.
    Zero {
        /// The event function (boxed: it is much larger than a time).
        formula: Box<Formula>,
        /// Which crossings count.
        crossing: Crossing,
    },
    /// A fixed time, s.
    At(f64),
    /// An extremum of a formula's value (V.6).
    Extremum {
        /// The quantity (boxed: it is much larger than a time).
        formula: Box<Formula>,
        /// Which extremum.
        extremum: Extremum,
    },
    /// A delay after each firing of another event (the model's or the
    /// scenario's).
    After {
        /// The event followed.
        event: String,
        /// The delay, s.
        delay_s: f64,
    },
}

/// One `[[events]]` entry of a scenario.
#[derive(Debug, Clone)]
pub struct UserEvent {
    /// Its name, as the summary shows it.
    pub name: String,
    /// What makes it happen.
    pub trigger: Trigger,
    /// Whether it ends the run.
    pub terminal: bool,
    /// What it does (besides ending the run when terminal), in order.
    pub actions: Vec<ActionSpec>,
    /// At most this many firings (`limit`), if limited.
    pub limit: Option<u32>,
}

impl UserEvent {
    /// An event that only records (or stops): a zero or a time, no actions.
    pub fn is_plain(&self) -> bool {
        self.actions.is_empty()
            && self.limit.is_none()
            && matches!(self.trigger, Trigger::Zero { .. } | Trigger::At(_))
    }
}

/// The scenario's own events, for a model to add to its systems.
#[derive(Debug, Clone)]
pub struct UserEvents {
    /// The events, in file order.
    pub events: Vec<UserEvent>,
    /// A scope of the model's layout, for the model's systems to copy.
    pub scope: Scope,
}

impl UserEvents {
    /// Number of events.
    pub fn len(&self) -> usize {
        self.events.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.events.is_empty()
    }

    /// How event `index` is detected, for [`varmass::integrate::OdeSystem::event_spec`].
    pub fn spec(&self, index: usize) -> EventSpec {
        match self.events.get(index) {
            Some(UserEvent {
                trigger: Trigger::Zero { crossing, .. },
                terminal,
                ..
            }) => EventSpec::state(*crossing, *terminal),
            Some(UserEvent {
                trigger: Trigger::At(time_s),
                terminal,
                ..
            }) => EventSpec::time(*time_s, *terminal),
            _ => EventSpec::state(Crossing::Either, false),
        }
    }

    /// The first event `at` exactly `t_s` that `fired` does not mark
    /// (the solver does not see an event due at the very start of a solve).
    pub fn due_at(&self, t_s: f64, fired: &[bool]) -> Option<usize> {
        self.events.iter().enumerate().position(|(i, e)| {
            matches!(e.trigger, Trigger::At(time_s) if time_s == t_s)
                && !fired.get(i).copied().unwrap_or(false)
        })
    }

    /// The name of event `index`.
    pub fn name(&self, index: usize) -> &str {
        self.events.get(index).map_or("", |e| e.name.as_str())
    }

    /// The value of event `index`'s function, with `scope` already set to
    /// (t, state) (and derived quantities, if any).
    #[inline]
    pub fn value(&self, index: usize, scope: &Scope) -> f64 {
        match self.events.get(index).map(|e| &e.trigger) {
            Some(Trigger::Zero { formula, .. }) => formula.eval(scope.values()),
            _ => 0.0,
        }
    }
}
