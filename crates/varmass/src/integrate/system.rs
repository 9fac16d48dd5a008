//! What the integrators integrate: a right-hand side with optional events, and
//! what they report back to an observer.

use super::state::State;

/// Which sign change of an event function counts as the event.
///
/// A crossing is a change from one strict sign to zero or the other sign
/// across one accepted step: `Falling` is g > 0 before and g <= 0 after,
/// `Rising` is g < 0 before and g >= 0 after, "before" and "after" in the
/// direction of integration (a solve backwards in time sees g(t) = t - 1 as
/// falling). A function that starts at zero does not fire until it has left
/// zero and come back, so a solve restarted at a terminal event does not see
/// that event again; two sign changes of one function within one step
/// cancel and are not seen. An event function that returns NaN never fires.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crossing {
    /// From negative to zero or positive.
    Rising,
    /// From positive to zero or negative.
    Falling,
    /// Either direction.
    Either,
}

/// How an event is detected.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EventKind {
    /// A zero of [`OdeSystem::event_value`], located on the dense output.
    State(Crossing),
    /// The instant t = `time_s`, hit exactly: the integrator shortens the step
    /// that would pass it so that the step ends on it.
    Time {
        /// The time of the event, s.
        time_s: f64,
    },
}

/// One event of a system: how it is detected, and whether it stops the solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventSpec {
    /// Detection.
    pub kind: EventKind,
    /// A terminal event ends the solve at the event; the caller may then
    /// restart from the event state, with a changed system if it likes.
    pub terminal: bool,
}

impl EventSpec {
    /// A state event on a zero of the event function.
    pub fn state(crossing: Crossing, terminal: bool) -> Self {
        Self {
            kind: EventKind::State(crossing),
            terminal,
        }
    }

    /// A time event at `time_s`.
    pub fn time(time_s: f64, terminal: bool) -> Self {
        Self {
            kind: EventKind::Time { time_s },
            terminal,
        }
    }
}

/// An initial-value problem y' = f(t, y) with optional events.
///
/// Implementations must not allocate in [`rhs`](Self::rhs) or
/// [`event_value`](Self::event_value): they run in the step loop.
pub trait OdeSystem {
    /// The state vector.
    type State: State;

    /// Writes f(t, y) into `dydt`.
    fn rhs(&mut self, t: f64, y: &Self::State, dydt: &mut Self::State);

    /// Number of events; indices `0..event_count()` name them. Read once at
    /// the start of each solve (a system whose events change, at burnout
    /// say, ends the solve with a terminal event and starts a new one).
    fn event_count(&self) -> usize {
        0
    }

    /// How event `index` is detected, and whether it is terminal.
    fn event_spec(&self, _index: usize) -> EventSpec {
        EventSpec::state(Crossing::Either, false)
    }

    /// The value of state event `index`'s function at (t, y); the event is a
    /// zero of it. Not called for time events.
    fn event_value(&mut self, _index: usize, _t: f64, _y: &Self::State) -> f64 {
        0.0
    }

    /// The first break point of the right-hand side strictly after `t` in
    /// the direction of integration `direction` (+1 forwards, −1
    /// backwards), if any: a time at which f is continuous but not smooth
    /// (a node of a linearly interpolated thrust curve). The adaptive
    /// integrator ends a step on it instead of stepping across it, as on a
    /// time event but without reporting anything, so that no step straddles
    /// the kink (where the error estimate fails and steps are rejected).
    /// A jump of f is not a break point: it needs an event and a restart.
    /// By default, none.
    fn next_break(&self, _t: f64, _direction: f64) -> Option<f64> {
        None
    }

    /// Whether the solve starting at (t, y) may turn stiff: its Jacobian
    /// may come to have eigenvalues λ with |λ| far above the rate at which
    /// the solution changes, so that an explicit method's steps are held
    /// to |hλ| of a few by stability, not accuracy (theory §10). Read once
    /// at the start of each solve: an adaptive explicit solve of such a
    /// system tests every step for stiffness (V.81) and, once it finds it,
    /// goes on with the options' [`stiff_method`](super::Options::stiff_method)
    /// (RODAS by default). By default, false.
    fn stiff(&self, _t: f64, _y: &Self::State) -> bool {
        false
    }

    /// Whether component `index` stays constant through the solve starting
    /// at `y`: f_index(t, y') = 0 at every (t, y') the solve can reach. The
    /// implicit method's finite-difference Jacobian then leaves out its row
    /// and column, which change nothing (theory (V.79)), and saves its
    /// evaluation. Read once at the start of each solve that uses it. By
    /// default, false (every component is differentiated).
    fn constant_component(&self, _y: &Self::State, _index: usize) -> bool {
        false
    }

    /// [`event_value`](Self::event_value) at a point where the integrator
    /// already holds the derivative, `dydt` = f(t, y) (the end of an
    /// accepted step: the FSAL stage). A system whose event function needs
    /// f (the rate of a quantity, for an extremum) may use it instead of
    /// evaluating the right-hand side again; it must return what
    /// `event_value` returns. By default, `event_value`.
    fn event_value_with_derivative(
        &mut self,
        index: usize,
        t: f64,
        y: &Self::State,
        _dydt: &Self::State,
    ) -> f64 {
        self.event_value(index, t, y)
    }
}

/// An event that happened during a solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventRecord<S> {
    /// Index of the event in the system.
    pub index: usize,
    /// Time of the event, s.
    pub t: f64,
    /// State at the event (from the dense output, or the step end).
    pub y: S,
    /// Whether it ended the solve.
    pub terminal: bool,
}

/// Which points of the solution an [`Observer`] receives through
/// [`Observer::sample`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputMode {
    /// The start and the end of every accepted step.
    EveryStep,
    /// The times of [`Observer::grid`] that fall in the span (dense output).
    Grid,
    /// No samples; events only.
    EventsOnly,
}

/// Receives the solution as it is computed.
pub trait Observer<S> {
    /// Which samples to deliver.
    fn mode(&self) -> OutputMode {
        OutputMode::EventsOnly
    }

    /// Output times for [`OutputMode::Grid`], ordered in the direction of
    /// integration.
    fn grid(&self) -> &[f64] {
        &[]
    }

    /// One sample of the solution.
    fn sample(&mut self, _t: f64, _y: &S) {}

    /// The sample at the end of an accepted step, with the derivative
    /// f(t, y) there (the method's last stage, computed for the next step
    /// anyway), for an observer that reads quantities made of it. The
    /// default forgets the derivative and calls [`sample`](Self::sample).
    fn sample_with_derivative(&mut self, t: f64, y: &S, _derivative: &S) {
        self.sample(t, y);
    }

    /// One event, in time order.
    fn event(&mut self, _record: &EventRecord<S>) {}
}

/// The observer that keeps nothing: events are still reported in the outcome
/// when terminal. [`NoObserver`] says the same by name.
impl<S> Observer<S> for () {}

/// An observer that keeps nothing, for a solve or a run whose outcome is
/// all that is wanted: `simulate(&mut model, &mut solver, t_end, &mut
/// NoObserver)`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoObserver;

impl<S> Observer<S> for NoObserver {}

/// An observer that stores every sample and event in memory.
#[derive(Debug, Clone)]
pub struct Recorder<S> {
    /// What to record.
    pub mode: OutputMode,
    /// Output times for [`OutputMode::Grid`].
    pub grid: Vec<f64>,
    /// Recorded (t, y) samples.
    pub samples: Vec<(f64, S)>,
    /// Recorded events, in time order.
    pub events: Vec<EventRecord<S>>,
}

impl<S> Recorder<S> {
    /// A recorder of every step (and every event).
    pub fn every_step() -> Self {
        Self::with_mode(OutputMode::EveryStep)
    }

    /// A recorder of the given grid of times (and every event).
    pub fn on_grid(grid: Vec<f64>) -> Self {
        Self {
            grid,
            ..Self::with_mode(OutputMode::Grid)
        }
    }

    /// A recorder of events only.
    pub fn events_only() -> Self {
        Self::with_mode(OutputMode::EventsOnly)
    }

    fn with_mode(mode: OutputMode) -> Self {
        Self {
            mode,
            grid: Vec::new(),
            samples: Vec::new(),
            events: Vec::new(),
        }
    }
}

impl<S: State> Observer<S> for Recorder<S> {
    fn mode(&self) -> OutputMode {
        self.mode
    }
    fn grid(&self) -> &[f64] {
        &self.grid
    }
    fn sample(&mut self, t: f64, y: &S) {
        self.samples.push((t, *y));
    }
    fn event(&mut self, record: &EventRecord<S>) {
        self.events.push(*record);
    }
}
