//! The particle's invariants ([`Model::check`](crate::model::Model::check)),
//! checked by the phase driver at every event and at the end of a run.
//!
//! - `m >= dry_mass`: expulsion never takes the mass below the dry mass
//!   (the budget is checked when the particle is built); a mass dropped by
//!   an action ([`ModelAction::DropMass`](crate::model::ModelAction::DropMass))
//!   may take it that much lower, and never to zero.
//! - `0 <= transferred <= reservoir` for every stream: a stream never
//!   reverses, nor moves more than its reservoir holds (the chain lifted
//!   off a heap, the propellant of a stage).
//! - no burn that could not be applied in closed form
//!   (`particle_system/impulse.rs`).
//!
//! The kinetic energy ½ m |v|² is not negative while m is not, so it needs
//! no check of its own.
//!
//! Tolerance: 1e-6 of the masses in play (the initial mass, every finite
//! reservoir and the mass now). m + Σ ± transferred is conserved by every
//! Runge–Kutta step to round-off, but a transferred mass is an integral
//! carrying the integration's own error, which at a loose tolerance and
//! at the kink of a rate such as λ max(v, 0) reaches the level of rtol
//! times the mass (measured: 4e-4 of the lifted chain at rtol = 1e-3);
//! a failure beyond a millionth of the masses is no round-off.

use super::ParticleSystem;
use crate::integrate::DynState;
use crate::model::simulation::{at_least, InvariantViolation};

/// The relative tolerance of the invariants (module docs).
const TOLERANCE: f64 = 1e-6;

impl ParticleSystem {
    /// [`Model::check`](crate::model::Model::check) for the particle (module docs).
    pub(super) fn check_invariants(&self, y: &DynState) -> Result<(), InvariantViolation> {
        if let Some(reason) = &self.impulse_failure {
            return Err(InvariantViolation::new(
                "a burn within round-off of t has a closed form",
                reason.clone(),
            ));
        }
        let m = y[self.mass];
        let reservoirs: f64 = self
            .config
            .streams
            .iter()
            .filter_map(|s| s.reservoir_kg)
            .filter(|r| r.is_finite())
            .sum();
        let tolerance = TOLERANCE * (self.config.mass_kg + reservoirs + m.abs());
        let dry = self.config.dry_mass_kg - self.action_dropped_kg;
        if !(m > 0.0) || !at_least(m, dry, tolerance) {
            return Err(InvariantViolation::new(
                "m >= dry_mass > 0",
                format!(
                    "m = {m} kg, dry mass {dry} kg{}",
                    if self.action_dropped_kg > 0.0 {
                        " after the masses the actions dropped"
                    } else {
                        ""
                    }
                ),
            ));
        }
        for (k, stream) in self.config.streams.iter().enumerate() {
            let moved = y[self.transferred + k];
            let reservoir = stream.reservoir_kg.unwrap_or(f64::INFINITY);
            if !at_least(moved, 0.0, tolerance) || !at_least(reservoir, moved, tolerance) {
                return Err(InvariantViolation::new(
                    "0 <= transferred <= reservoir",
                    format!(
                        "transferred_{} = {moved} kg, reservoir {reservoir} kg",
                        stream.name
                    ),
                ));
            }
        }
        Ok(())
    }
}
