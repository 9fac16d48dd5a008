//! What a solve returns: where it stopped and why, its statistics, or a typed
//! failure that carries the time and state where it happened.

use super::options::OptionsError;

/// The end of a failure's message when the problem looked stiff.
fn stiff_hint(looks_stiff: &bool) -> &'static str {
    if *looks_stiff {
        "; the problem looks stiff: try the implicit method Method::Rodas"
    } else {
        ""
    }
}

/// Counters of one solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Right-hand-side evaluations, including those of the initial-step
    /// choice and of the dense output.
    pub rhs_evals: u64,
    /// Accepted steps.
    pub steps_accepted: u64,
    /// Rejected steps.
    pub steps_rejected: u64,
    /// Evaluations of event functions.
    pub event_evals: u64,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, other: Self) {
        self.rhs_evals += other.rhs_evals;
        self.steps_accepted += other.steps_accepted;
        self.steps_rejected += other.steps_rejected;
        self.event_evals += other.event_evals;
    }
}

/// Why a solve stopped (a value, not an error).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum StopReason {
    /// The end of the time span was reached.
    EndTime,
    /// A terminal event fired.
    Event {
        /// Index of the event in the system.
        index: usize,
    },
}

/// The end of a successful solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome<S> {
    /// Time where the solve stopped, s.
    pub t: f64,
    /// State there.
    pub y: S,
    /// Why it stopped.
    pub stop: StopReason,
    /// Counters.
    pub stats: Stats,
    /// The last step size the controller proposed, s (signed): a natural
    /// first step when restarting after an event.
    pub next_step_s: f64,
}

/// A solve that could not go on. Every kind carries the time and state where
/// it happened.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SolveError<S: std::fmt::Debug> {
    /// The settings are unusable.
    #[error("bad integrator settings: {0}")]
    Options(#[from] OptionsError),
    /// The step size fell below the minimum or below round-off.
    #[error("step size {step_s:e} s too small at t = {t} s (state {y:?}): the problem may be singular or stiff there{}", stiff_hint(.looks_stiff))]
    StepSizeTooSmall {
        /// Time, s.
        t: f64,
        /// State.
        y: S,
        /// The step that was too small, s.
        step_s: f64,
        /// Hairer's test found the problem stiff (theory (V.81)): an
        /// explicit method's steps were held by stability.
        looks_stiff: bool,
    },
    /// More steps than allowed.
    #[error("more than {max_steps} steps, stopped at t = {t} s (state {y:?}){}", stiff_hint(.looks_stiff))]
    TooManySteps {
        /// Time, s.
        t: f64,
        /// State.
        y: S,
        /// The limit.
        max_steps: u64,
        /// Hairer's test found the problem stiff (theory (V.81)).
        looks_stiff: bool,
    },
    /// The right-hand side returned a NaN or an infinity: at (t, y), or in
    /// the stages of a step from (t, y), the last finite point, that still
    /// failed when retried (adaptive steps) down to round-off.
    #[error("the right-hand side returned a NaN or an infinity at or just after t = {t} s (state {y:?})")]
    NonFiniteDerivative {
        /// Time, s.
        t: f64,
        /// State.
        y: S,
    },
    /// A check of the system's own failed at an event or at the end: a
    /// model's invariant (a mass below its dry mass, a reservoir that gave
    /// more than it held, a rope longer than itself; `model::Model::check`).
    /// The answer there would be wrong, so it is not given.
    #[error("the invariant {invariant} fails at t = {t} s (state {y:?})")]
    Invariant {
        /// Time, s.
        t: f64,
        /// State.
        y: S,
        /// Which invariant, and by how much it fails, in words.
        invariant: String,
    },
    /// The initial state holds a NaN or an infinity, or the time span is not finite.
    #[error("non-finite initial state or time span at t = {t} s (state {y:?})")]
    NonFiniteInput {
        /// Time, s.
        t: f64,
        /// State.
        y: S,
    },
}
