//! The phase driver: runs a model through its events.
//!
//! A model's events are of three kinds ([`EventAction`]): some are only
//! recorded (an apogee on the way to impact), some change the system and the
//! integration restarts from the event state (a stream running dry, a stage
//! separating), and some end the run. The integrator sees the last two as
//! terminal events; after a transition the driver restarts it with a fresh
//! initial step, since the right-hand side is discontinuous there.

mod observe;

pub use self::observe::ModelObserver;
use self::observe::{Collect, Plain};
use super::error::ModelError;
use super::stream::{RateLaw, StreamVelocity};
use crate::integrate::{
    DynState, EventRecord, Observer, OdeSystem, SolveError, Solver, State, Stats, StopReason,
};

/// What happens when a model's event fires.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventAction {
    /// Recorded; the integration goes on.
    Record,
    /// The model changes ([`Model::fired`]); the integration restarts.
    Transition,
    /// The model changes ([`Model::fired`]), then the run ends.
    Stop,
}

/// An event of a model as the driver sees it: its name and what it does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelEvent<'a> {
    /// Name (`burnout`, `apogee`, `impact`, `staging`, ...).
    pub name: &'a str,
    /// What it does when it fires.
    pub action: EventAction,
}

/// A system of variable mass that the driver can run.
///
/// The driver ([`simulate`]) calls [`start`](Self::start) once, then for
/// each phase [`pending`](Self::pending) until it is `None`,
/// [`prepare`](Self::prepare) and the solver, and [`fired`](Self::fired)
/// for every event reported; nothing else is required of a caller.
pub trait Model: OdeSystem<State = DynState> {
    /// Returns the model to its configuration as built (streams, forces and
    /// events as at the start) and gives the initial time (s) and state:
    /// the beginning of every run.
    fn start(&mut self) -> (f64, DynState);
    /// Event `index`: its name and action.
    fn event(&self, index: usize) -> ModelEvent<'_>;
    /// Event `index` fired at time `t`: called once for every event
    /// reported, in order. A [`EventAction::Record`] event is only noted
    /// (it must not be reported again as pending) and leaves `y` alone; a
    /// transition or stop changes the model and, for a discrete change
    /// such as dropping a stage, the state `y`.
    fn fired(&mut self, index: usize, t: f64, y: &mut DynState);
    /// An event that already holds at (t, y) and has not been applied: one
    /// that coincided with another terminal event (two reservoirs running
    /// dry together, a separation at the instant of burnout), or one due at
    /// the start time. The driver asks before every phase and applies each
    /// in turn.
    fn pending(&self, _t: f64, _y: &DynState) -> Option<usize> {
        None
    }
    /// Readies the model for an integration that starts at (t, y): a model
    /// whose events depend on the starting state (the predicted end of a
    /// burn) sets them from it. The driver calls it before every phase;
    /// whoever integrates a model with [`Solver::solve`] directly must call
    /// it first.
    fn prepare(&mut self, _t: f64, _y: &DynState) {}
    /// Checks the model's invariants at (t, y): masses not below zero nor
    /// below the dry mass, reservoirs that have not given more than they
    /// held, a rope no longer than itself (each model says which, with the
    /// round-off it allows). The driver calls it at every event (the state
    /// before and after its change) and at the end of the run, never in
    /// the step loop; a failure ends the run with
    /// [`SolveError::Invariant`] instead of an answer that would be wrong
    /// (a state that breaks one is no solution of the model, however it
    /// came about: a step far too long, an event missed). A terminal
    /// event's state is checked after its change (which may settle the
    /// integration's error there), a recorded event's as it is. Allocates
    /// only when it fails.
    fn check(&self, _t: f64, _y: &DynState) -> Result<(), InvariantViolation> {
        Ok(())
    }
    /// Names of the state components, in order.
    fn state_names(&self) -> Vec<String>;
    /// The quantities the model publishes (accelerations, thrusts, forces,
    /// energies, ...), in the order [`evaluate_quantities`](Self::evaluate_quantities)
    /// writes them. Fixed once the model is built.
    fn quantities(&self) -> Vec<QuantitySpec> {
        Vec::new()
    }
    /// Writes the published quantities at (t, y) into `out` (of the length
    /// of [`quantities`](Self::quantities)), for the model as it is now
    /// (its streams and forces switched as the events so far left them).
    /// Not called by the step loop unless a scenario's function reads a
    /// quantity.
    fn evaluate_quantities(&mut self, _t: f64, _y: &DynState, _out: &mut [f64]) {}
    /// [`evaluate_quantities`](Self::evaluate_quantities) for a reader of
    /// some of them: each quantity whose flag in `wanted` (one per
    /// quantity) is true is written as `evaluate_quantities` writes it; the
    /// others may be left as they were. `derivative`, when given, is the
    /// right-hand side at (t, y) (the integrator's last stage), which a
    /// model may take for the quantities made of it (accelerations) instead
    /// of evaluating its own: the same numbers, up to the round-off of a
    /// right-hand side that takes a shortcut (the rigid body's held
    /// attitude, (V.29)). The default writes them all.
    fn evaluate_wanted_quantities(
        &mut self,
        t: f64,
        y: &DynState,
        derivative: Option<&DynState>,
        wanted: &[bool],
        out: &mut [f64],
    ) {
        let _ = (derivative, wanted);
        self.evaluate_quantities(t, y, out);
    }
    /// Checks that the model can carry out `action` (the names it refers
    /// to exist), so that a scenario is refused before it runs.
    fn check_action(&self, action: &ModelAction) -> Result<(), ModelError> {
        Err(ModelError::Inconsistent {
            parameter: "actions".into(),
            reason: format!("this model cannot {}", action.describe()),
        })
    }
    /// Carries out `action` at time `t` on the model and, when it changes
    /// the state (a dropped mass), on `y`. Called by [`Augmented`](super::Augmented)
    /// at an event; the integration restarts afterwards.
    fn act(&mut self, action: &ModelAction, t: f64, y: &mut DynState) -> Result<(), ModelError> {
        let _ = (t, y);
        self.check_action(action)
    }
}

/// The invariants every state must keep, whatever the model: a finite
/// time and state (a NaN or an infinity reached between the solver's
/// checks of the derivative, at an event's change, say, is no answer), then
/// the model's own ([`Model::check`]).
fn invariants<M: Model>(model: &M, t: f64, y: &DynState) -> Result<(), InvariantViolation> {
    if let Some((k, value)) = y
        .as_slice()
        .iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
    {
        return Err(InvariantViolation::new(
            "the state is finite",
            // Names only on failure (they allocate).
            match model.state_names().get(k) {
                Some(name) => format!("`{name}` is {value}"),
                None => format!("component {k} is {value}"),
            },
        ));
    }
    if !t.is_finite() {
        return Err(InvariantViolation::new(
            "the time is finite",
            format!("t = {t}"),
        ));
    }
    model.check(t, y)
}

/// A model's invariant that fails ([`Model::check`]): which one, and by how
/// much.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{name}` ({detail})")]
pub struct InvariantViolation {
    /// The invariant, as a short formula (`m >= dry_mass`).
    pub name: &'static str,
    /// The values that break it, in words with units.
    pub detail: String,
}

impl InvariantViolation {
    /// The violation of `name`, with `detail`.
    pub fn new(name: &'static str, detail: String) -> Self {
        Self { name, detail }
    }

    /// The driver's failure for it at (t, y).
    pub fn at(self, t: f64, y: DynState) -> Box<SolveError<DynState>> {
        Box::new(SolveError::Invariant {
            t,
            y,
            invariant: self.to_string(),
        })
    }
}

/// Whether `value` lies at or above `bound`, allowing a shortfall of
/// `tolerance` (the round-off a model states with each invariant).
pub(crate) fn at_least(value: f64, bound: f64, tolerance: f64) -> bool {
    value >= bound - tolerance
}

/// A quantity published by a model: its name (as formulas, CSV columns and
/// the summary use it) and its SI unit.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct QuantitySpec {
    /// Name.
    pub name: String,
    /// SI unit as text ("m/s2", "N"; empty when dimensionless).
    pub unit: String,
}

impl QuantitySpec {
    /// A quantity named `name` in `unit`.
    pub fn new(name: impl Into<String>, unit: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            unit: unit.into(),
        }
    }
}

/// A change that an event makes to a model (theory (V.7)): the actions
/// that belong to the model rather than to the state alone.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum ModelAction {
    /// Starts the stream of that name (its law's clock starts now).
    StartStream(String),
    /// Stops the stream of that name.
    StopStream(String),
    /// Multiplies the force of that name by `factor` from now on (0 turns
    /// it off, 1 restores it; a parachute opening is a drag force turned
    /// on, a reefed canopy a factor between).
    SetForceFactor {
        /// The force's name.
        name: String,
        /// The factor (finite, >= 0).
        factor: f64,
    },
    /// Switches the stream of that name to another rate law and/or
    /// velocity from now on (a throttle-down, a sustainer phase, a change
    /// of nozzle): its law's clock restarts now, it keeps the mass it has
    /// moved and its reservoir, and it runs unless the reservoir is empty.
    SwitchStream {
        /// The stream's name.
        name: String,
        /// The new rate law, if it changes.
        rate: Option<RateLaw>,
        /// The new velocity of its mass, if it changes.
        velocity: Option<StreamVelocity>,
    },
    /// Stops a rigid body's rotation in free flight and holds its attitude
    /// from now on (theory (V.29)): the descent under a canopy, where the
    /// body moves as a particle carrying its mass and forces (three
    /// degrees of freedom, as RocketPy flies a rocket under its parachute).
    HoldAttitude,
    /// Drops `mass_kg` with the body's velocity (a separation: the velocity
    /// does not change, the momentum of the part leaves with it).
    DropMass {
        /// Mass dropped, kg.
        mass_kg: f64,
    },
    /// Drops the mass element of that name (a separation of a part of a
    /// rigid body, theory (V.24)): its mass becomes zero and its streams
    /// stop; the part leaves with the velocity of its own place in the body,
    /// so the velocity of the body origin and the angular velocity do not
    /// change.
    DropElement {
        /// The element's name.
        name: String,
    },
}

impl ModelAction {
    /// What it does, in words ("start the stream `sustainer`").
    pub fn describe(&self) -> String {
        match self {
            Self::StartStream(name) => format!("start the stream `{name}`"),
            Self::StopStream(name) => format!("stop the stream `{name}`"),
            Self::SetForceFactor { name, factor } => {
                format!("set the factor of the force `{name}` to {factor}")
            }
            Self::SwitchStream {
                name,
                rate,
                velocity,
            } => {
                let mut text = format!("switch the stream `{name}`");
                if let Some(rate) = rate {
                    text.push_str(&format!(" to the rate law {rate:?}"));
                }
                match velocity {
                    Some(StreamVelocity::Relative(w)) => text.push_str(&format!(
                        " with the relative velocity [{}, {}, {}] m/s",
                        w.x, w.y, w.z
                    )),
                    Some(StreamVelocity::Absolute(u)) => text.push_str(&format!(
                        " with the absolute velocity [{}, {}, {}] m/s",
                        u.x, u.y, u.z
                    )),
                    Some(velocity) => text.push_str(&format!(" with the velocity {velocity:?}")),
                    None => {}
                }
                text
            }
            Self::HoldAttitude => "stop the rotation and hold the attitude".to_string(),
            Self::DropMass { mass_kg } => format!("drop {mass_kg} kg"),
            Self::DropElement { name } => format!("drop the element `{name}`"),
        }
    }
}

/// An event of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct EventHit {
    /// The model's index of the event.
    pub index: usize,
    /// Its name.
    pub name: String,
    /// Time, s.
    pub t: f64,
    /// State at the event, before the event's change is applied.
    pub y: DynState,
    /// The model's quantities there ([`Model::quantities`]), before the
    /// change; empty unless the run was asked for them
    /// ([`ModelObserver::wants_quantities`]).
    pub quantities: Vec<f64>,
}

/// Why a run ended.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum RunStop {
    /// The time limit was reached.
    TimeLimit,
    /// An event that ends the run fired.
    Event {
        /// Its name.
        name: String,
    },
    /// The run stopped after [`MAX_PHASES`] phases, or at events that kept
    /// re-arming at one instant, before the time limit.
    PhaseLimit,
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// Events in time order.
    pub events: Vec<EventHit>,
    /// Final time, s.
    pub t: f64,
    /// Final state (after the last event's change).
    pub y: DynState,
    /// Why it ended.
    pub stop: RunStop,
    /// Integrator counters, summed over the phases.
    pub stats: Stats,
    /// Number of integration phases (1 + transitions).
    pub phases: u32,
}

/// The driver's test for a time already reached at `now_s`: `time_s` lies
/// at most 4 ε max(|now|, 1 s) after it, so no step could reach it (t + h
/// rounds to t). Every model's `pending` and the instant-burn rules use
/// this one test, so that they agree on what "now" is.
pub(crate) fn reached(time_s: f64, now_s: f64) -> bool {
    time_s <= now_s + round_off_s(now_s)
}

/// The round-off of a time `now_s` that [`reached`] allows, s.
pub(crate) fn round_off_s(now_s: f64) -> f64 {
    4.0 * f64::EPSILON * now_s.abs().max(1.0)
}

/// Most phases in one run, against a model whose transitions never end.
pub const MAX_PHASES: u32 = 10_000;

/// Runs `model` from its initial state until an event ends the run or `t_end`.
/// A solver failure is returned boxed (the state it carries is large and the
/// path is cold).
/// The model is [started](Model::start) first. Samples go to `observer`
/// (state after each transition's change is the first sample of the next
/// phase, so a dropped mass shows as a step in the trajectory).
pub fn simulate<M: Model, O: Observer<DynState>>(
    model: &mut M,
    solver: &mut Solver<DynState>,
    t_end: f64,
    observer: &mut O,
) -> Result<RunOutcome, Box<SolveError<DynState>>> {
    drive(model, solver, t_end, &mut Plain(observer), None)
}

/// Refreshes the observer's copy of the model at the start of a phase.
type Snapshot<M> = fn(&mut Option<M>, &M);

/// [`simulate`] reporting to a [`ModelObserver`]: when it
/// [wants them](ModelObserver::wants_quantities), every sample and event
/// carries the model's quantities, evaluated on a copy of the model taken at
/// the start of each phase (a clone per phase, none in the step loop).
pub fn simulate_observed<M: Model + Clone, O: ModelObserver>(
    model: &mut M,
    solver: &mut Solver<DynState>,
    t_end: f64,
    observer: &mut O,
) -> Result<RunOutcome, Box<SolveError<DynState>>> {
    let copy: Snapshot<M> = |slot, model| match slot {
        Some(snapshot) => snapshot.clone_from(model),
        None => *slot = Some(model.clone()),
    };
    let wants = observer.wants_quantities();
    drive(model, solver, t_end, observer, wants.then_some(copy))
}

/// The phase driver of [`simulate`] and [`simulate_observed`]; with
/// `snapshot`, samples and events carry the model's quantities.
fn drive<M: Model, O: ModelObserver>(
    model: &mut M,
    solver: &mut Solver<DynState>,
    t_end: f64,
    observer: &mut O,
    snapshot: Option<Snapshot<M>>,
) -> Result<RunOutcome, Box<SolveError<DynState>>> {
    let (mut t, mut y) = model.start();
    let mut stats = Stats::default();
    let wants = snapshot.is_some();
    let count = if wants { model.quantities().len() } else { 0 };
    let mut collect = Collect {
        inner: observer,
        events: Vec::new(),
        last_sample: None,
        snapshot: None,
        buffer: vec![0.0; count],
        wanted: None,
    };
    if let Some(read) = collect.inner.sample_quantities().filter(|_| wants) {
        let mut flags = vec![false; count];
        for &i in read {
            if let Some(flag) = flags.get_mut(i) {
                *flag = true;
            }
        }
        collect.wanted = Some(flags);
    }
    let mut phases = 0;
    let mut hits = Vec::new();
    // Every way out checks the model's invariants at the final state
    // (`Model::check`).
    let finish = |model: &M, hits, t, y, stop, stats, phases| match invariants(model, t, &y) {
        Ok(()) => Ok(RunOutcome {
            events: hits,
            t,
            y,
            stop,
            stats,
            phases,
        }),
        Err(violation) => Err(violation.at(t, y)),
    };
    let check = |model: &M, t: f64, y: &DynState| invariants(model, t, y).map_err(|v| v.at(t, *y));
    loop {
        // Events that already hold here (due at the start, or simultaneous
        // with the terminal event that ended the last phase).
        let mut settled = 0;
        while let Some(index) = model.pending(t, &y) {
            let action = model.event(index).action;
            collect.inner.event(&EventRecord {
                index,
                t,
                y,
                terminal: action != EventAction::Record,
            });
            let mut quantities = vec![0.0; count];
            if wants {
                model.evaluate_quantities(t, &y, &mut quantities);
            }
            hits.push(EventHit {
                index,
                name: model.event(index).name.to_string(),
                t,
                y,
                quantities,
            });
            model.fired(index, t, &mut y);
            if action == EventAction::Stop {
                let name = model.event(index).name.to_string();
                return finish(model, hits, t, y, RunStop::Event { name }, stats, phases);
            }
            check(model, t, &y)?;
            settled += 1;
            if settled > model.event_count() {
                // Each pending event must settle when applied; one that
                // does not would loop for ever.
                return finish(model, hits, t, y, RunStop::PhaseLimit, stats, phases);
            }
        }
        if phases >= MAX_PHASES {
            return finish(model, hits, t, y, RunStop::PhaseLimit, stats, phases);
        }
        phases += 1;
        model.prepare(t, &y);
        if let Some(copy) = snapshot {
            copy(&mut collect.snapshot, model);
        }
        let outcome = solver.solve(model, t, y, t_end, &mut collect)?;
        stats += outcome.stats;
        let first_new = hits.len();
        for (index, te, ye, quantities) in collect.events.drain(..) {
            let event = model.event(index);
            let name = event.name.to_string();
            if event.action == EventAction::Record {
                // A terminal event is checked after its change below (a
                // model may settle round-off there, such as the integrated
                // error of a burnt mass at a closed-form burnout).
                check(model, te, &ye)?;
                // Noted now; the terminal ones fire below, on the state
                // the phase ended with.
                let mut noted = ye;
                model.fired(index, te, &mut noted);
            }
            hits.push(EventHit {
                index,
                name,
                t: te,
                y: ye,
                quantities,
            });
        }
        t = outcome.t;
        y = outcome.y;
        if outcome.stop == StopReason::EndTime {
            return finish(model, hits, t, y, RunStop::TimeLimit, stats, phases);
        }
        // The terminal event and any reported with it at the same instant
        // (the solver gives them all the terminal event's time): apply each
        // that changes the model, in order; the first that stops ends the run.
        let mut stop = None;
        for hit in &hits[first_new..] {
            let index = hit.index;
            let action = model.event(index).action;
            if action == EventAction::Record {
                continue;
            }
            model.fired(index, t, &mut y);
            check(model, t, &y)?;
            if action == EventAction::Stop && stop.is_none() {
                stop = Some(hit.name.clone());
            }
        }
        if let Some(name) = stop {
            return finish(model, hits, t, y, RunStop::Event { name }, stats, phases);
        }
        if t == t_end {
            return finish(model, hits, t, y, RunStop::TimeLimit, stats, phases);
        }
    }
}
