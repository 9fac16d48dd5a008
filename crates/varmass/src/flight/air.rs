//! The air a rocket meets, as its aerodynamic load (V.64) and its report
//! (V.71) both see it: at the centre of mass c, in body axes,
//! v_a = Rᵀ (v_B − w(h)) + ω × c with h = z_B + (R c)_z, the density and
//! speed of sound at h, and the power-on drag curve until the thrust
//! curve ends.

use std::sync::Arc;

use crate::aero::{Aerodynamics, Air, BodyMotion, Load, Propulsion};
use crate::environment::{Environment, Wind};
use crate::math::Vec3;
use crate::model::rigid::BodyKinematics;

/// The rocket's aerodynamics in its environment.
pub(super) struct RocketAir {
    /// The rocket's surfaces and drag curves.
    pub aerodynamics: Arc<Aerodynamics>,
    /// Atmosphere, wind and the site.
    pub environment: Arc<Environment>,
    /// The end of the thrust curve, s (power-on drag before it).
    pub burn_end_s: f64,
    /// Whether the wind is a constant zero (no look-up, no rotation).
    calm: bool,
}

impl RocketAir {
    /// The air of `aerodynamics` in `environment`, power-on until `burn_end_s`.
    pub fn new(aerodynamics: Aerodynamics, environment: Arc<Environment>, burn_end_s: f64) -> Self {
        let calm = matches!(environment.wind(),
            Wind::Constant(w) if w.east_north_up_m_s() == Vec3::zeros());
        Self {
            aerodynamics: Arc::new(aerodynamics),
            environment,
            burn_end_s,
            calm,
        }
    }

    /// The body's motion through the air, the air at the centre of mass's
    /// height, and the drag curve in use (module docs). Allocates nothing.
    #[inline]
    pub fn at(&self, k: &BodyKinematics<'_>) -> (BodyMotion, Air, Propulsion) {
        let c = k.centre_of_mass_m;
        // The height of the centre of mass: z + (R c)_z, the third row of R.
        let height = k.position_m.z + k.rotation.row(2).transpose().dot(&c);
        let (density_kg_m3, speed_of_sound_m_s) =
            self.environment.density_and_speed_of_sound(height);
        let ground_air_m_s = if self.calm {
            k.velocity_m_s
        } else {
            k.velocity_m_s - self.environment.wind_at(height).east_north_up_m_s()
        };
        // Rᵀ applied without forming it.
        let velocity = k.rotation.tr_mul(&ground_air_m_s) + k.angular_velocity_rad_s.cross(&c);
        let propulsion = if k.t_s < self.burn_end_s {
            Propulsion::PowerOn
        } else {
            Propulsion::PowerOff
        };
        (
            BodyMotion {
                air_velocity_m_s: velocity,
                angular_velocity_rad_s: k.angular_velocity_rad_s,
                center_of_mass_m: c.z,
            },
            Air {
                density_kg_m3,
                speed_of_sound_m_s,
            },
            propulsion,
        )
    }

    /// The aerodynamic load (V.64) at `k`: force in body axes, moment about
    /// the centre of mass.
    #[inline]
    pub fn load(&self, k: &BodyKinematics<'_>) -> Load {
        let (motion, air, propulsion) = self.at(k);
        self.aerodynamics.load(&motion, &air, propulsion)
    }
}
