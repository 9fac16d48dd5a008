//! A rigid body's stream whose burn would end within round-off of the
//! start is refused when the body is built
//! (`RigidBody::refuse_an_instant_burn`).

use super::{BodyRate, BodyStream, RigidBody};
use crate::model::error::ModelError;
use crate::model::{RateLaw, StreamKind};

impl RigidBody {
    /// Refuses a stream whose burn would end within round-off of the start
    /// (4 ε max(|t0|, 1 s), the driver's test for a time already reached):
    /// the integrator cannot step through it, so its mass would never move,
    /// and a rigid body has no closed form across an instant burn (its
    /// angular momentum, the jet's moment and the moving centre of mass all
    /// change with it; the particle's is (V.83)). A constant rate's
    /// duration, a table's last time; for q = α M, the time
    /// ln(M / (M − m_e)) / α it takes to drain the element alone.
    pub(super) fn refuse_an_instant_burn(
        &self,
        p: &str,
        e: usize,
        s: &BodyStream,
    ) -> Result<(), ModelError> {
        let t0 = self.start_time_s;
        let round_off = crate::model::simulation::round_off_s(t0);
        let element = self.elements[e].mass_kg;
        let total = self.dry.mass_kg + self.elements.iter().map(|el| el.mass_kg).sum::<f64>();
        let duration = match &s.rate {
            BodyRate::Law(RateLaw::Exponential { alpha_per_s })
                if s.kind == StreamKind::Expel && element > 0.0 && element < total =>
            {
                Some(-(-element / total).ln_1p() / alpha_per_s)
            }
            BodyRate::Law(law) if law.total_mass_kg().is_some_and(|m| m > 0.0) => law.end_time_s(),
            _ => None,
        };
        match duration {
            Some(d) if d <= round_off => Err(ModelError::Inconsistent {
                parameter: format!("{p}.rate"),
                reason: format!(
                    "its burn would last {d:e} s, within round-off of the start ({round_off:e} s): \
                     no step can resolve it and a rigid body has no closed form across an \
                     instant burn; give it a longer duration (or a smaller rate constant)"
                ),
            }),
            _ => Ok(()),
        }
    }
}
