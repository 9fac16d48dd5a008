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
//! - A chain lifted off a heap ([`ChainHeap`](crate::model::ChainHeap)),
//!   while its stream runs as it started: `transferred = λ (x − x0)`. Its
//!   links join at the rate λ max(v, 0) and the run ends at the first
//!   apogee, so v >= 0 until then and the lifted mass is λ times the
//!   height gained. To 1 % of the lifted mass: the kink of the rate at v =
//!   0 breaks this linear invariant within the step that crosses the
//!   apogee, by the integration's error (measured on the bundled chain
//!   examples: 2.3e-3 at rtol = atol = 0.1, 4e-4 at 1e-3, 3e-13 at 1e-12;
//!   DOPRI5 with fixed steps of 0.1 s: 2.2e-4, of 0.2 s: 0.23, RK4 with
//!   steps of 0.5 s: 0.79). A coarser check than the others: it catches a
//!   step far too long, not every wrong answer.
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

/// The relative tolerance of the mass invariants (module docs).
const TOLERANCE: f64 = 1e-6;

/// The relative tolerance of the lifted chain's invariant (module docs).
const CHAIN_TOLERANCE: f64 = 1e-2;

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
        if m.is_nan() || m <= 0.0 || !at_least(m, dry, tolerance) {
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
        self.check_lifted_chain(y)
    }

    /// The same system, checking the lifted chain's invariant for a chain
    /// of `density_kg_m` (module docs): only for a chain whose run ends at
    /// its first apogee.
    pub(crate) fn lifted_chain(mut self, density_kg_m: f64) -> Self {
        self.lifted_chain_density_kg_m = Some(density_kg_m);
        self
    }

    /// The lifted chain's invariant (module docs).
    fn check_lifted_chain(&self, y: &DynState) -> Result<(), InvariantViolation> {
        let (Some(density), Some((_, k))) = (self.lifted_chain_density_kg_m, &self.heap) else {
            return Ok(());
        };
        let k = *k;
        if !self.active[k] || self.started_at_s[k] != self.config.start_time_s {
            return Ok(());
        }
        let lifted = y[self.transferred + k];
        let expected = density * (y[0] - self.config.position_m.z);
        if (lifted - expected).abs() > CHAIN_TOLERANCE * lifted.abs().max(expected.abs()) {
            return Err(InvariantViolation::new(
                "transferred_chain = chain_density (x - x0)",
                format!("transferred_chain = {lifted} kg, chain_density (x - x0) = {expected} kg"),
            ));
        }
        Ok(())
    }
}
