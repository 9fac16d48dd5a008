//! Closed-form solutions of the theory (`theory.md` §4 and §6, and the
//! closed forms derived here for §3 and §5), as pure functions.
//!
//! Nothing in this module integrates an ODE: every function evaluates a
//! formula (a few use an adaptive Gauss–Legendre quadrature of a smooth,
//! explicitly written integrand, and say so). They exist so that the model
//! (`crate::model`) and its tests have an independent reference. Units are SI
//! throughout; equation numbers such as (8.28) cite chapter 8 of
//! J. Awrejcewicz, *Classical Mechanics: Dynamics* (Springer, 2012), as
//! restated in the project's `theory.md`.
//!
//! Files, by topic:
//! - [`tsiolkovsky`]: the first and second problems of Tsiolkovsky
//!   (8.25)–(8.48) for the constant-rate and the exponential burn law, and the
//!   multi-stage rocket equation;
//! - [`streams`]: a particle that absorbs and expels mass at once (8.16), with
//!   constant rates, in one dimension;
//! - [`rope`]: Example 8.1, a rope unwinding from a drum, the chapter's model
//!   and the exact one (theory §6.1);
//! - [`chain`]: Example 8.2, a body pulling a chain off a heap, the chapter's
//!   model and the exact one (theory §6.2);
//! - [`rigid`]: the rigid body of variable mass, (8.58) and (8.59).
//!
//! Every function validates its parameters and returns
//! [`AnalyticError::InvalidParameter`], naming the offending parameter, rather
//! than returning a NaN or panicking.

pub mod chain;
pub mod rigid;
pub mod rope;
pub mod streams;
pub mod tsiolkovsky;

mod special;

#[cfg(test)]
mod test_support;

pub use chain::{
    chain_chapter_height_at_time_m, chain_rest_height_m, chain_rest_time_s,
    chain_speed_at_height_m_s, chain_time_at_height_s, ChainHeap,
};
pub use rigid::{
    axisymmetric_torque_free, fixed_axis_jet, AxisymmetricSpin, AxisymmetricState, FixedAxisJet,
    FixedAxisState,
};
pub use rope::{
    rope_angular_speed_rad_s, rope_chapter_printed_angular_speed_rad_s, rope_energy,
    rope_exact_motion, rope_exact_unwinding_time_s, DrumRope, DrumRopeEnergy, DrumRopeState,
};
pub use streams::{absorbing_expelling_particle, AbsorbingExpellingParticle, ParticleState};
pub use tsiolkovsky::{
    burnout_time_s, first_problem_state, instant_burn_ceiling_m, mass_kg, multistage_delta_v_m_s,
    multistage_delta_v_per_stage_m_s, rocket_equation_delta_v_m_s, second_problem_state,
    second_problem_summary, velocity_gain_m_s, BurnLaw, Rocket, RocketState, SecondProblemSummary,
    Stage,
};

/// Which of the two models of a worked example of the chapter to evaluate
/// (theory §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExampleVariant {
    /// The model as the chapter prints it (Example 8.1: the moment on the drum
    /// is the hanging rope's weight times r; Example 8.2: only the body's
    /// weight acts).
    Chapter,
    /// The exact model of theory §6 (the errata: the rope's tension; the
    /// lifted chain's weight).
    Exact,
}

/// Why a closed form could not be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AnalyticError {
    /// A parameter (or the time, angle or height asked about) is outside the
    /// domain where the formula holds.
    #[error("invalid parameter `{name}` = {value}: {requirement}")]
    InvalidParameter {
        /// The parameter's name, as spelled in the Rust API.
        name: &'static str,
        /// The value that was given.
        value: f64,
        /// What the formula needs of it.
        requirement: &'static str,
    },
    /// The adaptive quadrature did not reach its tolerance (the integrand is
    /// too close to a singularity).
    #[error(
        "quadrature of `{what}` did not converge (estimated relative error {estimated_error})"
    )]
    QuadratureDidNotConverge {
        /// The quantity being integrated.
        what: &'static str,
        /// The last error estimate, relative to the integral.
        estimated_error: f64,
    },
}

/// Result type of this module.
pub type Result<T> = std::result::Result<T, AnalyticError>;

/// Checks a condition on a parameter, returning the typed error if it fails.
pub(crate) fn require(
    ok: bool,
    name: &'static str,
    value: f64,
    requirement: &'static str,
) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(AnalyticError::InvalidParameter {
            name,
            value,
            requirement,
        })
    }
}

/// Requires a finite value.
pub(crate) fn require_finite(name: &'static str, value: f64) -> Result<()> {
    require(value.is_finite(), name, value, "must be finite")
}

/// Requires a finite value > 0.
pub(crate) fn require_positive(name: &'static str, value: f64) -> Result<()> {
    require(
        value.is_finite() && value > 0.0,
        name,
        value,
        "must be finite and > 0",
    )
}

/// Requires a finite value >= 0.
pub(crate) fn require_non_negative(name: &'static str, value: f64) -> Result<()> {
    require(
        value.is_finite() && value >= 0.0,
        name,
        value,
        "must be finite and >= 0",
    )
}
