//! Numerical integration of initial-value problems y' = f(t, y).
//!
//! Explicit Runge–Kutta methods after Hairer, Nørsett & Wanner, *Solving
//! Ordinary Differential Equations I* (2nd ed., 1993): DOP853 (the default)
//! and DOPRI5 with Hairer's error norms, step-size controller (with PI
//! stabilisation), automatic initial step (HINIT), FSAL and Hairer's test
//! for stiffness; classical RK4 with a fixed step for teaching and
//! reference. For stiff problems, the Rosenbrock method RODAS of Hairer &
//! Wanner, *Solving ODEs II* (2nd ed., 1996), with a finite-difference
//! Jacobian (theory §10); a solve of a system that may turn stiff
//! ([`OdeSystem::stiff`]) switches to it ([`Options::stiff_method`]) when
//! Hairer's test finds the explicit steps held by stability. Every solve
//! reports its right-hand-side evaluations and accepted and rejected
//! steps.
//!
//! Events are zeros of functions g(t, y), located with Brent's method on the
//! method's continuous extension, or fixed times hit exactly by shortening a
//! step. DOP853's dense output costs 3 evaluations and is built only for
//! steps where it is used (an event or a grid time inside the step).
//!
//! The module knows nothing of mass or mechanics: a model is any
//! [`OdeSystem`]. States are fixed-size ([`State`]), so the step loop
//! allocates nothing.

mod dop853_coefficients;
mod events;
mod hinit;
mod linear;
mod options;
mod outcome;
mod rodas;
mod root;
mod solver;
mod stages;
mod state;
mod stiffness;
mod system;

pub use options::{Controller, Method, Options, OptionsError, StepControl, MIN_RTOL};
pub use outcome::{Outcome, SolveError, Stats, StopReason};
pub use solver::Solver;
pub use state::{CapacityError, DynState, State, DYN_CAPACITY};
pub use system::{
    Crossing, EventKind, EventRecord, EventSpec, NoObserver, Observer, OdeSystem, OutputMode,
    Recorder,
};
