//! A model with a scenario's additions: integrals carried as extra state
//! components (theory (V.5)), events of its own (zeros of a function, times,
//! extrema of a quantity (V.6), delays after other events), and the actions
//! its events carry out (V.7): set state variables, act on the model (start
//! or stop a stream, switch a force, drop a mass), end the run.
//!
//! Functions read one values slice, laid out as
//! [`Augmented::value_names`] lists it: `t`, the model's state, the
//! integrals, then the model's quantities ([`Model::quantities`]). The
//! quantities are evaluated only when a function that reads them is called
//! (a quantity costs nothing where nothing asks for it).
//!
//! An event that acts, or that another event follows, is terminal for the
//! integrator: the solve ends there, the actions run, and the integration
//! restarts from the changed state. An event's `Set` actions are evaluated
//! together on the state at the event (simultaneous assignment), then
//! written in order.

use std::sync::Arc;

use super::error::ModelError;
use super::simulation::{Model, ModelAction, QuantitySpec};
use crate::integrate::{Crossing, DynState, EventSpec, State, DYN_CAPACITY};

mod events;

/// A real function of the values slice [`Augmented::value_names`] lays out.
/// It must not allocate: it runs in the step loop.
pub trait ScalarFunction: Send + Sync {
    /// The value.
    fn value(&self, values: &[f64]) -> f64;
    /// Whether it reads the model's quantities (the values after the state
    /// and the integrals). When none of the called functions does, the
    /// quantities are not evaluated.
    fn reads_quantities(&self) -> bool {
        true
    }
}

impl<F: Fn(&[f64]) -> f64 + Send + Sync> ScalarFunction for F {
    fn value(&self, values: &[f64]) -> f64 {
        self(values)
    }
}

/// A shared [`ScalarFunction`].
pub type Function = Arc<dyn ScalarFunction>;

/// I(t) = I(t0) + ∫ f dt, integrated with the state (theory (V.5)): the
/// solver controls its error like any other component's.
#[derive(Clone)]
pub struct Integral {
    /// Its name, as a state variable.
    pub name: String,
    /// Its unit (that of the integrand times s).
    pub unit: String,
    /// The integrand f.
    pub integrand: Function,
    /// I(t0).
    pub initial_value: f64,
}

/// Which extremum an [`Trigger::Extremum`] event finds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Extremum {
    /// dQ/dt falls through zero.
    Maximum,
    /// dQ/dt rises through zero.
    Minimum,
    /// Either.
    Either,
}

/// What sets off a scenario event.
#[derive(Clone)]
#[non_exhaustive]
pub enum Trigger {
    /// A zero of a function, crossed in a direction.
    Zero {
        /// The function.
        function: Function,
        /// Which crossings count.
        crossing: Crossing,
    },
    /// A time, s (once).
    Time {
        /// The time, s.
        time_s: f64,
    },
    /// An extremum of a quantity Q: a zero of dQ/dt (theory (V.6)).
    Extremum {
        /// Q.
        function: Function,
        /// Which.
        extremum: Extremum,
    },
    /// `delay_s` after each firing of the event(s) named `event` (a model's
    /// or the scenario's); 0 acts at the same instant.
    After {
        /// The name of the event followed.
        event: String,
        /// The delay, s (>= 0).
        delay_s: f64,
    },
}

/// What an event does.
#[derive(Clone)]
#[non_exhaustive]
pub enum Action {
    /// Sets a state variable (or an integral) to a function of the values
    /// at the event.
    Set {
        /// The variable's name.
        variable: String,
        /// Its new value.
        value: Function,
    },
    /// Acts on the model.
    Model(ModelAction),
    /// Ends the run (after the actions before it).
    Stop,
}

/// A scenario event: a trigger and its actions, in order.
#[derive(Clone)]
pub struct ScenarioEvent {
    /// Its name (not one of the model's).
    pub name: String,
    /// What sets it off.
    pub trigger: Trigger,
    /// What it does, in order (none: it is only recorded).
    pub actions: Vec<Action>,
    /// At most this many firings in a run (`None`: no limit). A limited
    /// event is terminal for the integrator, so that the count holds
    /// within a phase too.
    pub limit: Option<u32>,
}

impl ScenarioEvent {
    /// An event without actions or limit.
    pub fn new(name: &str, trigger: Trigger) -> Self {
        Self {
            name: name.to_string(),
            trigger,
            actions: Vec::new(),
            limit: None,
        }
    }

    /// With these actions.
    pub fn actions(mut self, actions: Vec<Action>) -> Self {
        self.actions = actions;
        self
    }

    /// Fires at most `count` times.
    pub fn limit(mut self, count: u32) -> Self {
        self.limit = Some(count);
        self
    }
}

/// An action that ran.
///
/// Its texts are shared (`Arc<str>`): a phase's snapshot of the model
/// copies the log of the actions so far, so a run of n events with actions
/// copies O(n²) records; shared, a copy is a count, not an allocation (a
/// run of 10 000 events took 8.7 s with `String`s).
#[derive(Debug, Clone, PartialEq)]
pub struct ActionRecord {
    /// The event that ran it.
    pub event: Arc<str>,
    /// When, s.
    pub t: f64,
    /// What it did, in words (with the value set, for a `Set`).
    pub action: Arc<str>,
}

#[derive(Clone)]
enum Resolved {
    Set { index: usize, value: Function },
    Model(ModelAction),
    Stop,
}

#[derive(Clone)]
struct Entry {
    name: String,
    trigger: Trigger,
    actions: Vec<Resolved>,
    stops: bool,
    limit: Option<u32>,
}

/// A [`Model`] with integrals, scenario events and actions (see the module
/// documentation). Build it with [`Augmented::new`]; run it with
/// [`simulate`](super::simulate) like any model.
#[derive(Clone)]
pub struct Augmented<M> {
    model: M,
    /// Length of the model's state.
    n: usize,
    integrals: Vec<Integral>,
    /// Shared by every copy of the model (a phase's snapshot, say): they
    /// never change after [`Augmented::new`].
    events: Arc<[Entry]>,
    quantity_names: Arc<[QuantitySpec]>,
    /// [t, state, integrals, quantities].
    values: Vec<f64>,
    integrands_read_quantities: bool,
    /// For each event of the system (the model's, then the scenario's), the
    /// scenario events that follow it.
    followers: Vec<Vec<usize>>,
    /// Per scenario event: fired (time events fire once).
    fired: Vec<bool>,
    /// Per scenario event: how many times it fired in this run.
    counts: Vec<u32>,
    /// Per scenario event: an extremum found at a phase boundary (the rate
    /// changed sign across a transition), due now.
    due: Vec<bool>,
    /// Per scenario event: when it is due (`After`), s; infinite when not armed.
    armed_s: Vec<f64>,
    log: Vec<ActionRecord>,
    failure: Option<(f64, String)>,
    /// The events' specifications for the current phase.
    specs: Vec<EventSpec>,
    start_time_s: f64,
}

impl<M: Model> Augmented<M> {
    /// `model` with `integrals` after its state and `events` after its
    /// events. Refuses unknown names (an event followed, a variable set, a
    /// stream or force acted on), names taken twice, actions the model
    /// cannot carry out, and a state too long.
    pub fn new(
        mut model: M,
        integrals: Vec<Integral>,
        events: Vec<ScenarioEvent>,
    ) -> Result<Self, ModelError> {
        let state_names = model.state_names();
        let n = state_names.len();
        if n + integrals.len() > DYN_CAPACITY {
            return Err(ModelError::TooLarge {
                needed: n + integrals.len(),
                capacity: DYN_CAPACITY,
            });
        }
        let mut variables = state_names;
        for (i, integral) in integrals.iter().enumerate() {
            if variables.contains(&integral.name) {
                return Err(ModelError::Inconsistent {
                    parameter: format!("integrals[{i}]"),
                    reason: format!("the name {:?} is taken", integral.name),
                });
            }
            if !integral.initial_value.is_finite() {
                return Err(ModelError::OutOfRange {
                    parameter: format!("integrals[{i}].initial_value"),
                    value: integral.initial_value,
                    expected: "finite",
                });
            }
            variables.push(integral.name.clone());
        }
        let model_events: Vec<String> = (0..model.event_count())
            .map(|i| model.event(i).name.to_string())
            .collect();
        let mut entries = Vec::with_capacity(events.len());
        for (j, event) in events.iter().enumerate() {
            let p = format!("events[{j}]");
            if model_events.contains(&event.name)
                || events[..j].iter().any(|e| e.name == event.name)
            {
                return Err(ModelError::Inconsistent {
                    parameter: format!("{p}.name"),
                    reason: format!("the event name {:?} is taken", event.name),
                });
            }
            match &event.trigger {
                Trigger::Time { time_s } if !time_s.is_finite() => {
                    return Err(ModelError::OutOfRange {
                        parameter: format!("{p}.at"),
                        value: *time_s,
                        expected: "finite",
                    })
                }
                Trigger::After {
                    event: followed,
                    delay_s,
                } => {
                    if !(delay_s.is_finite() && *delay_s >= 0.0) {
                        return Err(ModelError::OutOfRange {
                            parameter: format!("{p}.delay"),
                            value: *delay_s,
                            expected: "finite and >= 0",
                        });
                    }
                    if !model_events.contains(followed)
                        && !events.iter().any(|e| &e.name == followed)
                    {
                        return Err(ModelError::UnknownReference {
                            parameter: format!("{p}.after"),
                            name: followed.clone(),
                        });
                    }
                }
                _ => {}
            }
            let mut actions = Vec::with_capacity(event.actions.len());
            for action in &event.actions {
                actions.push(match action {
                    Action::Set { variable, value } => {
                        let index =
                            variables
                                .iter()
                                .position(|v| v == variable)
                                .ok_or_else(|| ModelError::UnknownReference {
                                    parameter: format!("{p}.actions.set"),
                                    name: variable.clone(),
                                })?;
                        Resolved::Set {
                            index,
                            value: value.clone(),
                        }
                    }
                    Action::Model(a) => {
                        model.check_action(a)?;
                        Resolved::Model(a.clone())
                    }
                    Action::Stop => Resolved::Stop,
                });
            }
            entries.push(Entry {
                name: event.name.clone(),
                trigger: event.trigger.clone(),
                stops: actions.iter().any(|a| matches!(a, Resolved::Stop)),
                actions,
                limit: event.limit,
            });
        }
        let all_names: Vec<String> = model_events
            .iter()
            .cloned()
            .chain(entries.iter().map(|e| e.name.clone()))
            .collect();
        let mut followers = vec![Vec::new(); all_names.len()];
        for (j, entry) in entries.iter().enumerate() {
            if let Trigger::After { event, .. } = &entry.trigger {
                for (i, name) in all_names.iter().enumerate() {
                    if name == event {
                        followers[i].push(j);
                    }
                }
            }
        }
        let quantity_names = model.quantities();
        let (t0, _) = model.start();
        let count = entries.len();
        let integrands_read_quantities = integrals.iter().any(|i| i.integrand.reads_quantities());
        let mut augmented = Self {
            values: vec![0.0; 1 + n + integrals.len() + quantity_names.len()],
            n,
            integrals,
            events: entries.into(),
            quantity_names: quantity_names.into(),
            integrands_read_quantities,
            followers,
            fired: vec![false; count],
            counts: vec![0; count],
            due: vec![false; count],
            armed_s: vec![f64::INFINITY; count],
            log: Vec::new(),
            failure: None,
            specs: Vec::new(),
            start_time_s: t0,
            model,
        };
        augmented.refresh_specs();
        Ok(augmented)
    }

    /// The model inside.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The model inside, to run it on its own when nothing was added
    /// ([`Self::adds_nothing`]): the same run without this layer's cost.
    pub fn model_mut(&mut self) -> &mut M {
        &mut self.model
    }

    /// Whether no integral and no scenario event was added: a run of the
    /// model alone is then the same run.
    pub fn adds_nothing(&self) -> bool {
        self.integrals.is_empty() && self.events.is_empty()
    }

    /// The names of the values functions read, in order: `t`, the state
    /// variables, the integrals, the quantities.
    pub fn value_names(&self) -> Vec<String> {
        let mut names = vec!["t".to_string()];
        names.extend(self.state_names());
        names.extend(self.quantity_names.iter().map(|q| q.name.clone()));
        names
    }

    /// The integrals, in state order after the model's variables.
    pub fn integrals(&self) -> &[Integral] {
        &self.integrals
    }

    /// The actions that ran in the last run, in order.
    pub fn actions_run(&self) -> &[ActionRecord] {
        &self.log
    }

    /// Why the last run stopped early, when an action could not be carried
    /// out (time, s, and the reason); the run ended there.
    pub fn failure(&self) -> Option<&(f64, String)> {
        self.failure.as_ref()
    }

    /// The model's part of an augmented state.
    #[inline]
    fn model_state(&self, y: &DynState) -> DynState {
        if self.integrals.is_empty() {
            *y
        } else {
            DynState::from_slice(&y.as_slice()[..self.n]).unwrap_or(*y)
        }
    }

    /// Fills the values slice at (t, y), with the quantities when asked.
    fn fill(&mut self, t: f64, y: &DynState, quantities: bool) {
        let len = y.as_slice().len();
        self.values[0] = t;
        self.values[1..1 + len].copy_from_slice(y.as_slice());
        if quantities && !self.quantity_names.is_empty() {
            let sub = self.model_state(y);
            let (_, rest) = self.values.split_at_mut(1 + len);
            self.model.evaluate_quantities(t, &sub, rest);
        }
    }

    /// Index of the first scenario event in the system.
    fn first(&self) -> usize {
        self.model.event_count()
    }

    /// The scenario event of system event `index`, if it is one (the last
    /// index, after them, is the failure stop).
    fn scenario(&self, index: usize) -> Option<usize> {
        index
            .checked_sub(self.first())
            .filter(|j| *j < self.events.len())
    }

    fn failure_index(&self) -> usize {
        self.first() + self.events.len()
    }
}
