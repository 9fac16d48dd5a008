//! The phase driver: runs a model through its events.
//!
//! A model's events are of three kinds ([`EventAction`]): some are only
//! recorded (an apogee on the way to impact), some change the system and the
//! integration restarts from the event state (a stream running dry, a stage
//! separating), and some end the run. The integrator sees the last two as
//! terminal events; after a transition the driver restarts it with a fresh
//! initial step, since the right-hand side is discontinuous there.

use crate::integrate::{
    DynState, EventRecord, Observer, OdeSystem, OutputMode, SolveError, Solver, State, Stats,
    StopReason,
};

/// What happens when a model's event fires.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventAction {
    /// Recorded; the integration goes on.
    Record,
    /// The model changes ([`Model::apply`]); the integration restarts.
    Transition,
    /// The model changes ([`Model::apply`]), then the run ends.
    Stop,
}

/// A system of variable mass that the driver can run.
pub trait Model: OdeSystem<State = DynState> {
    /// The initial time (s) and state.
    fn initial(&self) -> (f64, DynState);
    /// The name of event `index` (`burnout`, `apogee`, `impact`, `staging`, ...).
    fn event_name(&self, index: usize) -> &str;
    /// What event `index` does.
    fn event_action(&self, index: usize) -> EventAction;
    /// Applies event `index` at time `t` to the model and, for a discrete
    /// change such as dropping a stage, to the state.
    fn apply(&mut self, index: usize, t: f64, y: &mut DynState);
    /// Returns the model to its initial configuration, so that it can run again.
    fn reset(&mut self);
    /// An event that already holds at (t, y) and has not been applied: one
    /// that coincided with another terminal event (two reservoirs running
    /// dry together, a separation at the instant of burnout), or one due at
    /// the start time. The driver asks before every phase and applies each
    /// in turn.
    fn pending(&self, _t: f64, _y: &DynState) -> Option<usize> {
        None
    }
    /// Tells the model that event `index` has been reported (a recorded
    /// event is not applied, but must not be reported again as pending).
    fn note_fired(&mut self, _index: usize) {}
    /// Readies the model for an integration that starts at (t, y): a model
    /// whose events depend on the starting state (the predicted end of a
    /// burn) sets them from it. The driver calls it before every phase;
    /// whoever integrates a model with [`Solver::solve`] directly must call
    /// it first.
    fn prepare(&mut self, _t: f64, _y: &DynState) {}
    /// Names of the state components, in order.
    fn state_names(&self) -> Vec<String>;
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
}

/// Why a run ended.
#[derive(Debug, Clone, PartialEq, Eq)]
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

/// Most phases in one run, against a model whose transitions never end.
pub const MAX_PHASES: u32 = 10_000;

/// Forwards samples and events to the caller's observer and keeps the events.
struct Collect<'a, O> {
    inner: &'a mut O,
    events: Vec<(usize, f64, DynState)>,
    /// The last sample delivered.
    last_sample: Option<(f64, DynState)>,
}

impl<O: Observer<DynState>> Observer<DynState> for Collect<'_, O> {
    fn mode(&self) -> OutputMode {
        self.inner.mode()
    }
    fn grid(&self) -> &[f64] {
        self.inner.grid()
    }
    fn sample(&mut self, t: f64, y: &DynState) {
        // A restarted phase begins where the last one ended; skip that
        // repeat unless the transition really changed the state (a dropped
        // stage shows as a step), ignoring round-off such as the clamp of a
        // stream's transferred mass to its reservoir.
        if let Some((t_last, y_last)) = &self.last_sample {
            let same = *t_last == t
                && y_last
                    .as_slice()
                    .iter()
                    .zip(y.as_slice())
                    .all(|(a, b)| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300));
            if same {
                return;
            }
        }
        self.last_sample = Some((t, *y));
        self.inner.sample(t, y);
    }
    fn event(&mut self, record: &EventRecord<DynState>) {
        self.events.push((record.index, record.t, record.y));
        self.inner.event(record);
    }
}

/// Runs `model` from its initial state until an event ends the run or `t_end`.
/// A solver failure is returned boxed (the state it carries is large and the
/// path is cold).
/// The model is [`reset`](Model::reset) first. Samples go to `observer`
/// (state after each transition's change is the first sample of the next
/// phase, so a dropped mass shows as a step in the trajectory).
pub fn simulate<M: Model, O: Observer<DynState>>(
    model: &mut M,
    solver: &mut Solver<DynState>,
    t_end: f64,
    observer: &mut O,
) -> Result<RunOutcome, Box<SolveError<DynState>>> {
    model.reset();
    let (mut t, mut y) = model.initial();
    let mut stats = Stats::default();
    let mut collect = Collect {
        inner: observer,
        events: Vec::new(),
        last_sample: None,
    };
    let mut phases = 0;
    let mut hits = Vec::new();
    let finish = |hits, t, y, stop, stats, phases| RunOutcome {
        events: hits,
        t,
        y,
        stop,
        stats,
        phases,
    };
    loop {
        // Events that already hold here (due at the start, or simultaneous
        // with the terminal event that ended the last phase).
        let mut settled = 0;
        while let Some(index) = model.pending(t, &y) {
            let action = model.event_action(index);
            collect.inner.event(&EventRecord {
                index,
                t,
                y,
                terminal: action != EventAction::Record,
            });
            hits.push(EventHit {
                index,
                name: model.event_name(index).to_string(),
                t,
                y,
            });
            model.note_fired(index);
            if action != EventAction::Record {
                model.apply(index, t, &mut y);
            }
            if action == EventAction::Stop {
                let name = model.event_name(index).to_string();
                return Ok(finish(hits, t, y, RunStop::Event { name }, stats, phases));
            }
            settled += 1;
            if settled > model.event_count() {
                // Each pending event must settle when applied; one that
                // does not would loop for ever.
                return Ok(finish(hits, t, y, RunStop::PhaseLimit, stats, phases));
            }
        }
        if phases >= MAX_PHASES {
            return Ok(finish(hits, t, y, RunStop::PhaseLimit, stats, phases));
        }
        phases += 1;
        model.prepare(t, &y);
        let outcome = solver.solve(model, t, y, t_end, &mut collect)?;
        stats += outcome.stats;
        let first_new = hits.len();
        for (index, te, ye) in collect.events.drain(..) {
            model.note_fired(index);
            hits.push(EventHit {
                index,
                name: model.event_name(index).to_string(),
                t: te,
                y: ye,
            });
        }
        t = outcome.t;
        y = outcome.y;
        if outcome.stop == StopReason::EndTime {
            return Ok(finish(hits, t, y, RunStop::TimeLimit, stats, phases));
        }
        // The terminal event and any reported with it at the same instant
        // (the solver gives them all the terminal event's time): apply each
        // that changes the model, in order; the first that stops ends the run.
        let mut stop = None;
        for hit in &hits[first_new..] {
            let index = hit.index;
            let action = model.event_action(index);
            if hit.t != t || action == EventAction::Record {
                continue;
            }
            model.apply(index, t, &mut y);
            if action == EventAction::Stop && stop.is_none() {
                stop = Some(model.event_name(index).to_string());
            }
        }
        if let Some(name) = stop {
            return Ok(finish(hits, t, y, RunStop::Event { name }, stats, phases));
        }
        if t == t_end {
            return Ok(finish(hits, t, y, RunStop::TimeLimit, stats, phases));
        }
    }
}
