//! The scenario kinds: each reads its own section of the file (named like
//! the kind) into a [`Simulation`](crate::simulation::Simulation). A new kind is one entry in [`KINDS`]
//! and one module; see `docs/scenarios.md` and the crate's README notes.
//!
//! Also the pieces every kind needs to drive the library's solver: an
//! [`Observer`] that forwards samples and named events to a
//! [`RunObserver`], and the translation of a [`SolveError`] into a
//! [`SolveFailure`] with the time and named state.

pub mod bridge;
pub mod chain;
pub mod drum;
pub mod laws;
pub mod model;
pub mod non_finite;
pub mod ode;
pub mod particle;
pub mod refusal;
pub mod rigid_body;
pub mod rocket;
pub mod rocket_flight;

use varmass::integrate::{DynState, EventRecord, Observer, OutputMode, SolveError, State};

use crate::error::SolveFailure;
use std::path::Path;

use crate::scenario::reader::Result;
use crate::scenario::{self, KindEntry, Scenario};
use crate::simulation::{Quantity, RunObserver};
use crate::source::Source;

/// Every kind the command line knows.
pub const KINDS: &[KindEntry] = &[
    KindEntry {
        name: "ode",
        summary: "a system of ordinary differential equations given as formulas",
        keys: ode::KEYS,
        read: ode::read,
    },
    KindEntry {
        name: "particle",
        summary: "a particle of variable mass in 1-D or 3-D: mass streams, forces, separations",
        keys: particle::KEYS,
        read: particle::read,
    },
    KindEntry {
        name: "rocket",
        summary: "a rocket of one or more stages: dry mass, propellant, exhaust speed or Isp, burn law",
        keys: rocket::KEYS,
        read: rocket::read,
    },
    KindEntry {
        name: "chain",
        summary: "a body thrown up pulling a chain off a heap (Example 8.2), exact or as the chapter has it",
        keys: chain::KEYS,
        read: chain::read,
    },
    KindEntry {
        name: "drum",
        summary: "a rope unwinding from a drum (Example 8.1), exact or as the chapter has it",
        keys: drum::KEYS,
        read: drum::read,
    },
    KindEntry {
        name: "rigid_body",
        summary: "a rigid body of variable mass on a fixed point, a fixed axis or in free flight",
        keys: rigid_body::KEYS,
        read: rigid_body::read,
    },
    KindEntry {
        name: "rocket_flight",
        summary: "a rocket's 6-DOF flight from the rail to the ground: motor, surfaces, drag curves, parachutes",
        keys: rocket_flight::KEYS,
        read: rocket_flight::read,
    },
];

/// Reads and checks the scenario file at `path`, of any kind in [`KINDS`].
pub fn load(path: &Path) -> Result<Scenario> {
    scenario::read(&Source::read(path)?, KINDS)
}

/// Reads and checks a scenario from its text, of any kind in [`KINDS`].
pub fn load_source(source: &Source) -> Result<Scenario> {
    scenario::read(source, KINDS)
}

/// Reads and checks a scenario from its parsed document (see
/// [`scenario::read_document`]), of any kind in [`KINDS`].
pub fn load_document(
    source: &Source,
    root: &toml::Spanned<toml::de::DeTable<'_>>,
) -> Result<Scenario> {
    scenario::read_document(source, root, KINDS)
}

/// The top table of a parsed scenario file, with the shared sections and
/// every kind's section allowed (for readers of one part of the file:
/// `[[dispersion]]`, the `[[events]]`' names, an override's key).
pub fn top_table<'a>(
    source: &'a Source,
    root: &'a toml::Spanned<toml::de::DeTable<'a>>,
) -> Result<scenario::reader::Table<'a>> {
    let mut allowed: Vec<&str> = scenario::SHARED_SECTIONS.to_vec();
    allowed.extend(KINDS.iter().map(|k| k.name));
    scenario::reader::Table::root(source, root, &allowed)
}

/// Passes a solve's samples and events on to a [`RunObserver`], naming each
/// event with `name_of(index)`.
pub struct ForwardingObserver<'o, 'n, F: Fn(usize) -> &'n str> {
    inner: &'o mut dyn RunObserver,
    mode: OutputMode,
    grid: Vec<f64>,
    name_of: F,
    forward_events: bool,
    names: std::marker::PhantomData<&'n str>,
}

impl<'o, 'n, F: Fn(usize) -> &'n str> ForwardingObserver<'o, 'n, F> {
    /// Samples at every step, or on a grid from `t0` to `t_end` every
    /// `grid_step_s`, or none if `inner` wants none.
    pub fn new(
        inner: &'o mut dyn RunObserver,
        span: (f64, f64),
        grid_step_s: Option<f64>,
        name_of: F,
    ) -> Self {
        let (mode, grid) = match (inner.wants_samples(), grid_step_s) {
            (false, _) => (OutputMode::EventsOnly, Vec::new()),
            (true, None) => (OutputMode::EveryStep, Vec::new()),
            (true, Some(step)) => (OutputMode::Grid, grid(span, step)),
        };
        Self {
            inner,
            mode,
            grid,
            name_of,
            forward_events: true,
            names: std::marker::PhantomData,
        }
    }
}

impl<'o> ForwardingObserver<'o, 'static, fn(usize) -> &'static str> {
    /// Forwards samples only: for a model whose driver returns its events
    /// (by name, in time order) after the run, to be passed on then.
    pub fn samples_only(
        inner: &'o mut dyn RunObserver,
        span: (f64, f64),
        grid_step_s: Option<f64>,
    ) -> Self {
        let mut observer = Self::new(inner, span, grid_step_s, |_| "");
        observer.forward_events = false;
        observer
    }
}

/// The times t0, t0 + h, ..., up to and including t_end (in the direction
/// of integration).
pub fn grid((t0, t_end): (f64, f64), step_s: f64) -> Vec<f64> {
    let length = (t_end - t0).abs();
    if step_s.is_nan() || step_s <= 0.0 || !length.is_finite() {
        return vec![t0, t_end];
    }
    let direction = if t_end >= t0 { 1.0 } else { -1.0 };
    let count = (length / step_s).floor() as usize;
    let mut times: Vec<f64> = (0..=count)
        .map(|k| t0 + direction * step_s * k as f64)
        .collect();
    if times
        .last()
        .is_some_and(|&t| (t - t_end).abs() > 1e-12 * length.max(1.0))
    {
        times.push(t_end);
    }
    times
}

impl<'n, S: State, F: Fn(usize) -> &'n str> Observer<S> for ForwardingObserver<'_, 'n, F> {
    fn mode(&self) -> OutputMode {
        self.mode
    }
    fn grid(&self) -> &[f64] {
        &self.grid
    }
    fn sample(&mut self, t: f64, y: &S) {
        self.inner.sample(t, y.as_slice(), &[]);
    }
    fn event(&mut self, record: &EventRecord<S>) {
        if !self.forward_events {
            return;
        }
        let name = (self.name_of)(record.index);
        self.inner.event(name, record.t, record.y.as_slice(), &[]);
    }
}

/// What a failure says when the explicit method found the problem stiff
/// (Hairer's test, theory (V.81)).
const STIFF: &str = "the problem looks stiff; try method = \"rodas\" in [integrator]";

/// The failure of a solve, with the time and the state by name.
pub fn solve_failure(
    error: &SolveError<DynState>,
    variables: &[Quantity],
    start: (f64, &DynState),
) -> SolveFailure {
    let (message, t, y) = match error {
        SolveError::Options(e) => (format!("bad integrator settings: {e}"), start.0, start.1),
        SolveError::StepSizeTooSmall {
            t,
            y,
            step_s,
            looks_stiff,
        } => (
            if *looks_stiff {
                format!("the step size fell to {step_s:e} s: {STIFF}")
            } else {
                format!("the step size fell to {step_s:e} s: the problem may be singular or stiff there")
            },
            *t,
            y,
        ),
        SolveError::TooManySteps {
            t,
            y,
            max_steps,
            looks_stiff,
        } => (
            if *looks_stiff {
                format!("more than {max_steps} steps: {STIFF}")
            } else {
                format!("more than {max_steps} steps (raise `max_steps` in [integrator], or loosen the tolerances)")
            },
            *t,
            y,
        ),
        SolveError::NonFiniteDerivative { t, y } => (non_finite::NON_FINITE.to_string(), *t, y),
        SolveError::Invariant { t, y, invariant } => (
            format!("the model's invariant {invariant} fails, so its state is no answer"),
            *t,
            y,
        ),
        SolveError::NonFiniteInput { t, y } => (
            "the initial state or the time span is not finite".to_string(),
            *t,
            y,
        ),
        // A failure of a newer library: its own message, at the start.
        other => (other.to_string(), start.0, start.1),
    };
    SolveFailure {
        message,
        t,
        state: variables
            .iter()
            .zip(y.as_slice())
            .map(|(q, v)| (q.name.clone(), q.unit.clone(), *v))
            .collect(),
    }
}
