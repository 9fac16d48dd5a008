//! One aerodynamic surface and the force and moment its local stream puts
//! on the body: RocketPy's generic law (V.56) plus the fins' roll moment
//! (V.57) of theory §9.3.
//!
//! Body axes: x and y across the body, z along its axis towards the nose;
//! axis coordinates (positions) are z coordinates. Nothing here allocates.

use super::body::{NoseCone, Tail};
use super::error::AeroError;
use super::fins::{EllipticalFins, FinConstants, FinPlanform, TrapezoidalFins};
use crate::math::Vec3;

/// The air at the body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Air {
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Speed of sound, m/s.
    pub speed_of_sound_m_s: f64,
}

/// The motion of the body relative to the air, in body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyMotion {
    /// Velocity relative to the air of the body point on the axis at
    /// `center_of_mass_m`, body axes, m/s (v − v_wind, rotated into the body).
    pub air_velocity_m_s: Vec3,
    /// Angular velocity ω, body axes, rad/s.
    pub angular_velocity_rad_s: Vec3,
    /// Axis coordinate of the centre of mass, m: the moments are about this
    /// point. Any point of the axis will do (RocketPy uses the centre of
    /// dry mass) if `air_velocity_m_s` is that point's velocity.
    pub center_of_mass_m: f64,
}

/// A force and its moment, body axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Load {
    /// Force, N.
    pub force_n: Vec3,
    /// Moment about the centre of mass of [`BodyMotion`], N m.
    pub moment_n_m: Vec3,
}

impl std::ops::Add for Load {
    type Output = Load;
    fn add(self, other: Load) -> Load {
        Load {
            force_n: self.force_n + other.force_n,
            moment_n_m: self.moment_n_m + other.moment_n_m,
        }
    }
}

impl std::ops::AddAssign for Load {
    fn add_assign(&mut self, other: Load) {
        *self = *self + other;
    }
}

/// One lifting surface of a rocket.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Surface {
    /// A nose cone (V.51).
    Nose(NoseCone),
    /// A tail, flare or transition (V.52).
    Tail(Tail),
    /// A trapezoidal fin set (V.53).
    TrapezoidalFins(TrapezoidalFins),
    /// An elliptical fin set (V.54).
    EllipticalFins(EllipticalFins),
}

impl From<NoseCone> for Surface {
    fn from(nose: NoseCone) -> Self {
        Surface::Nose(nose)
    }
}

impl From<Tail> for Surface {
    fn from(tail: Tail) -> Self {
        Surface::Tail(tail)
    }
}

impl From<TrapezoidalFins> for Surface {
    fn from(fins: TrapezoidalFins) -> Self {
        Surface::TrapezoidalFins(fins)
    }
}

impl From<EllipticalFins> for Surface {
    fn from(fins: EllipticalFins) -> Self {
        Surface::EllipticalFins(fins)
    }
}

impl Surface {
    /// Checks the surface's geometry.
    pub fn validate(&self) -> Result<(), AeroError> {
        match self {
            Surface::Nose(nose) => nose.validate(),
            Surface::Tail(tail) => tail.validate(),
            Surface::TrapezoidalFins(fins) => fins.validate(),
            Surface::EllipticalFins(fins) => fins.validate(),
        }
    }

    /// The fins' derived quantities, `None` for a body of revolution.
    pub fn fin_planform(&self) -> Option<FinPlanform> {
        match self {
            Surface::TrapezoidalFins(fins) => Some(fins.planform()),
            Surface::EllipticalFins(fins) => Some(fins.planform()),
            Surface::Nose(_) | Surface::Tail(_) => None,
        }
    }

    /// CNα at Mach `mach`, per radian, referred to π r_ref².
    pub fn normal_force_slope(&self, mach: f64, reference_radius_m: f64) -> f64 {
        self.slope_given(self.fin_planform().as_ref(), mach, reference_radius_m)
    }

    /// CNα with the fins' planform already computed (`None` for a body).
    pub(crate) fn slope_given(
        &self,
        planform: Option<&FinPlanform>,
        mach: f64,
        reference_radius_m: f64,
    ) -> f64 {
        match (self, planform) {
            (Surface::Nose(nose), _) => nose.normal_force_slope(mach, reference_radius_m),
            (Surface::Tail(tail), _) => tail.normal_force_slope(mach, reference_radius_m),
            (_, Some(fins)) => fins.normal_force_slope(mach, reference_radius_m),
            (Surface::TrapezoidalFins(fins), None) => {
                fins.planform().normal_force_slope(mach, reference_radius_m)
            }
            (Surface::EllipticalFins(fins), None) => {
                fins.planform().normal_force_slope(mach, reference_radius_m)
            }
        }
    }

    /// Axis coordinate of the centre of pressure, m (the same at every Mach
    /// number in Barrowman's method as RocketPy has it).
    pub fn center_of_pressure_m(&self) -> f64 {
        match self {
            Surface::Nose(nose) => nose.center_of_pressure_m(),
            Surface::Tail(tail) => tail.center_of_pressure_m(),
            Surface::TrapezoidalFins(fins) => fins.center_of_pressure_m(),
            Surface::EllipticalFins(fins) => fins.center_of_pressure_m(),
        }
    }

    /// The force and moment of this surface's local stream, (V.56), (V.57).
    ///
    /// The air meets the surface's centre of pressure, r = (0, 0, z_cp − z_cm)
    /// from the centre of mass, at the local stream velocity
    /// s = −(v + ω × r) (v the air velocity of the centre of mass). With
    /// s_⊥ = (s_x, s_y) ≠ 0 and the total angle of attack
    /// α_t = arccos(−s_z/|s|), the normal force is
    /// N = ½ ρ |s|² A_ref CNα(M) α_t along s_⊥/|s_⊥|, with M = |s|/a, and its
    /// moment about the centre of mass is r × N. Pitch and yaw damping come
    /// from the ω × r in s (RocketPy has no separate C_mq). Fins add the roll
    /// moment (V.57) about z, whatever s_⊥.
    ///
    /// As in RocketPy the coefficient is linear in α_t up to π (no sin α_t,
    /// no stall) and the body tube itself carries no lift.
    pub fn load(&self, motion: &BodyMotion, air: &Air, reference_radius_m: f64) -> Load {
        self.constants(reference_radius_m).load(motion, air)
    }

    /// What the surface's load needs that depends on its geometry and the
    /// reference radius alone ([`super::Aerodynamics`] keeps them).
    pub(crate) fn constants(&self, reference_radius_m: f64) -> SurfaceConstants {
        let lift = match self.fin_planform() {
            Some(planform) => Lift::Fins(planform.constants(reference_radius_m)),
            None => Lift::Body {
                // A body's CNα does not depend on the Mach number.
                slope: self.normal_force_slope(0.0, reference_radius_m),
            },
        };
        SurfaceConstants {
            center_of_pressure_m: self.center_of_pressure_m(),
            reference_area_m2: std::f64::consts::PI * reference_radius_m * reference_radius_m,
            lift,
        }
    }
}

/// Up to this sine of the angle of attack [`attack_angle_rad`] sums the
/// arcsine's series; beyond it, `atan2`.
const ASIN_SERIES_LIMIT: f64 = 0.125;

/// The arcsine's series coefficients c_n = (2n)! / (4ⁿ (n!)² (2n + 1)),
/// n = 1 … 7: arcsin x = x (1 + Σ c_n x²ⁿ).
const ASIN_SERIES: [f64; 7] = [
    1.0 / 6.0,
    3.0 / 40.0,
    5.0 / 112.0,
    35.0 / 1152.0,
    63.0 / 2816.0,
    231.0 / 13312.0,
    143.0 / 10240.0,
];

/// min(α_t, π − α_t) of (V.56) for a stream of lateral speed
/// |s_⊥| = `lateral_m_s` > 0, axial component s_z = `axial_m_s` and speed
/// |s| = `speed_m_s`: since sin α_t = |s_⊥|/|s| whichever side the stream
/// comes from, it is arcsin(|s_⊥|/|s|) = atan2(|s_⊥|, |s_z|), in [0, π/2].
///
/// For x = |s_⊥|/|s| ≤ 1/8 (all but the steepest angles) it is the series
/// x (1 + Σ_{n=1}^{7} c_n x²ⁿ), whose remainder, relative to arcsin x, is at
/// most c_8 x¹⁶ / (1 − x²) ≤ 4.2e-17 (c_8 = 6435/557056 ≈ 0.0116): below half
/// an ulp, so the result is arcsin x to a few ulps of round-off (tested
/// against `atan2` to 1e-15 relative). Beyond, `atan2(|s_⊥|, |s_z|)`. Unlike
/// arccos(−s_z/|s|) near 0 or π, neither loses digits at small angles.
#[inline]
pub(crate) fn attack_angle_rad(lateral_m_s: f64, axial_m_s: f64, speed_m_s: f64) -> f64 {
    let sine = lateral_m_s / speed_m_s;
    if sine <= ASIN_SERIES_LIMIT {
        let x2 = sine * sine;
        let c = &ASIN_SERIES;
        let tail =
            c[0] + x2 * (c[1] + x2 * (c[2] + x2 * (c[3] + x2 * (c[4] + x2 * (c[5] + x2 * c[6])))));
        sine + sine * x2 * tail
    } else {
        lateral_m_s.atan2(axial_m_s.abs())
    }
}

/// How a surface's CNα depends on the Mach number.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Lift {
    /// A body of revolution: a constant CNα, per radian.
    Body { slope: f64 },
    /// A fin set, with its roll moment.
    Fins(FinConstants),
}

/// A surface reduced to what its load (V.56), (V.57) needs: its centre of
/// pressure, the reference area and its CNα(M) (with the fins' roll
/// coefficients), computed once from the geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SurfaceConstants {
    /// Axis coordinate of the centre of pressure, m.
    pub(crate) center_of_pressure_m: f64,
    reference_area_m2: f64,
    lift: Lift,
}

impl SurfaceConstants {
    /// [`Surface::load`] (V.56), (V.57). Allocates nothing.
    #[inline]
    pub(crate) fn load(&self, motion: &BodyMotion, air: &Air) -> Load {
        let lever_m = Vec3::new(
            0.0,
            0.0,
            self.center_of_pressure_m - motion.center_of_mass_m,
        );
        let stream_m_s = -(motion.air_velocity_m_s + motion.angular_velocity_rad_s.cross(&lever_m));
        let lateral_squared = stream_m_s.x * stream_m_s.x + stream_m_s.y * stream_m_s.y;
        let speed_m_s = (lateral_squared + stream_m_s.z * stream_m_s.z).sqrt();
        if speed_m_s == 0.0 {
            return Load::default();
        }
        let mach = speed_m_s / air.speed_of_sound_m_s;
        let (slope, roll_n_m) = match &self.lift {
            Lift::Body { slope } => (*slope, 0.0),
            Lift::Fins(fins) => fins.slope_and_roll_moment(
                mach,
                speed_m_s,
                air.density_kg_m3,
                motion.angular_velocity_rad_s.z,
            ),
        };
        let mut load = Load::default();
        let lateral_m_s = lateral_squared.sqrt();
        if lateral_m_s > 0.0 {
            // α_t, or π − α_t when the stream comes from behind (V.56):
            // the normal force vanishes at α_t = π instead of jumping there.
            let attack_rad = attack_angle_rad(lateral_m_s, stream_m_s.z, speed_m_s);
            let normal_n = 0.5
                * air.density_kg_m3
                * speed_m_s
                * speed_m_s
                * self.reference_area_m2
                * slope
                * attack_rad;
            let per_lateral = normal_n / lateral_m_s;
            load.force_n = Vec3::new(per_lateral * stream_m_s.x, per_lateral * stream_m_s.y, 0.0);
            load.moment_n_m = lever_m.cross(&load.force_n);
        }
        load.moment_n_m.z += roll_n_m;
        load
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The series and `atan2` branches of [`attack_angle_rad`] agree with
    /// atan2(|s_⊥|, |s_z|) to 1e-15 relative, from either side of the body,
    /// and with the former min(arccos, π − arccos) where that is accurate.
    #[test]
    fn attack_angle_matches_atan2() {
        let mut worst: f64 = 0.0;
        for i in 0..=20_000 {
            // α_t from 1e-9 rad to π − 1e-9, dense near 0 and the series' limit.
            let fraction = f64::from(i) / 20_000.0;
            let alpha = 1e-9 * (std::f64::consts::PI / 1e-9).powf(fraction);
            let alpha = alpha.min(std::f64::consts::PI - 1e-9);
            for speed in [0.3, 37.0, 290.0] {
                let (lateral, axial) = (speed * alpha.sin(), -speed * alpha.cos());
                let total = (lateral * lateral + axial * axial).sqrt();
                let got = attack_angle_rad(lateral, axial, total);
                let reference = lateral.atan2(axial.abs());
                worst = worst.max(((got - reference) / reference).abs());
                if (0.2..3.0).contains(&alpha) {
                    let old = (-axial / total).clamp(-1.0, 1.0).acos();
                    let old = old.min(std::f64::consts::PI - old);
                    assert!(((got - old) / old).abs() < 1e-13, "{alpha} {got} {old}");
                }
            }
        }
        assert!(worst < 1e-15, "worst relative error {worst:e}");
    }
}
