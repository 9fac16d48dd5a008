//! Errors of model configuration: every one names the parameter at fault.

/// A model that cannot be built as configured.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A quantity that must be positive (or non-negative) is not.
    #[error("{parameter} must be {expected}, got {value}")]
    OutOfRange {
        /// The parameter, as a path such as `streams[0].rate_kg_s`.
        parameter: String,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// The dry mass is above the total mass.
    #[error("dry mass {dry_mass_kg} kg exceeds the total mass {mass_kg} kg")]
    DryMassAboveTotal {
        /// Dry mass, kg.
        dry_mass_kg: f64,
        /// Total mass, kg.
        mass_kg: f64,
    },
    /// The streams and separations would take the mass below the dry mass
    /// by more than round-off ([`mass_round_off_kg`]).
    #[error(
        "{parameter}: expelling {expelled_kg} kg and dropping {dropped_kg} kg from {mass_kg} kg \
         would leave {} kg, {} kg below the dry mass {dry_mass_kg} kg",
        .mass_kg - .expelled_kg - .dropped_kg,
        .dry_mass_kg - (.mass_kg - .expelled_kg - .dropped_kg)
    )]
    MassBelowDry {
        /// The parameter that drives it there.
        parameter: String,
        /// Total expelled by all streams, kg.
        expelled_kg: f64,
        /// Total dropped at separations, kg.
        dropped_kg: f64,
        /// Initial mass, kg.
        mass_kg: f64,
        /// Dry mass, kg.
        dry_mass_kg: f64,
    },
    /// Two parameters contradict each other.
    #[error("{parameter}: {reason}")]
    Inconsistent {
        /// The parameter.
        parameter: String,
        /// Why.
        reason: String,
    },
    /// A reference to something that does not exist.
    #[error("{parameter} refers to {name:?}, which does not exist")]
    UnknownReference {
        /// The parameter.
        parameter: String,
        /// The name or index referred to.
        name: String,
    },
    /// More state components than a [`crate::integrate::DynState`] holds.
    #[error("the model needs {needed} state components; at most {capacity} are supported")]
    TooLarge {
        /// Components needed.
        needed: usize,
        /// Components available.
        capacity: usize,
    },
}

/// The round-off a budget of masses may carry, kg: 8 units in the last
/// place of `scale_kg`, the sum of the masses that enter it (the initial
/// mass, the expelled and the dropped masses). A budget such as
/// m − Σ expelled − Σ dropped >= m_dry is met when it fails by at most
/// this much: a dry mass of 1e-12 kg below 0.6 kg with a reservoir of
/// 0.6 − 1e-12 kg leaves 9.99978e-13 kg, short by 2.2e-17 kg of round-off.
pub fn mass_round_off_kg(scale_kg: f64) -> f64 {
    8.0 * f64::EPSILON * scale_kg.abs()
}

/// Checks that `value` is positive and finite.
pub(crate) fn positive(parameter: impl Into<String>, value: f64) -> Result<(), ModelError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(ModelError::OutOfRange {
            parameter: parameter.into(),
            value,
            expected: "positive and finite",
        })
    }
}

/// Checks that `value` is non-negative and finite.
pub(crate) fn non_negative(parameter: impl Into<String>, value: f64) -> Result<(), ModelError> {
    if value >= 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(ModelError::OutOfRange {
            parameter: parameter.into(),
            value,
            expected: "non-negative and finite",
        })
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(parameter: impl Into<String>, value: f64) -> Result<(), ModelError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ModelError::OutOfRange {
            parameter: parameter.into(),
            value,
            expected: "finite",
        })
    }
}
