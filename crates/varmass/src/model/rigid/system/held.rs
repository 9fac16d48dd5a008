//! The right-hand side with the attitude held and nothing flowing: a
//! particle of constant mass (theory (V.29)).
//!
//! With ω = 0 and ω' = 0 (V.29) and no stream running (q = 0 for every
//! stream), every flux term of (V.14)/(V.15) vanishes — Σ s q w, M^W, the
//! jet damping Σ s q p × (ω × p), J, L and İ_B ω — and so do the
//! transport terms ω × (m v + ω × S) and ω' × S. The translational balance
//! is m v' = f with f = Rᵀ F the forces in body axes, B's inertial
//! acceleration R (v' + ω × v) = F / m, and the attitude, ω and the
//! element masses stand still: q̇ = ½ q ⊗ (0, ω) = 0, ṁ_e = 0. The
//! couples and the angular balance play no part (ω' is held at zero). This
//! is the general path's result to round-off (R Rᵀ = 1 up to it), without
//! the frame's rotations, the streams' loop or the balance's temporaries;
//! `tests/suite/rigid_body_held_attitude.rs` compares the two.

use super::RigidBodySystem;
use crate::math::Vec3;
use crate::model::Kinematics;

impl RigidBodySystem {
    /// Whether the right-hand side at `y` may take [`held_particle`]
    /// (Self::held_particle): a free body whose attitude is held, with ω = 0
    /// in `y`, no stream running and no load switched on (a load's force
    /// is in body axes and its kinematics need the whole frame).
    #[inline]
    pub(super) fn holds_as_particle(&self, y: &[f64]) -> bool {
        let l = &self.layout;
        self.attitude_held
            && l.translation.is_some()
            && l.attitude.is_some()
            && y[l.omega..l.omega + 3].iter().all(|&w| w == 0.0)
            && !self.active.iter().any(|&a| a)
            && self.factor[self.config.forces.len() + self.config.moments.len()..]
                .iter()
                .all(|&f| f == 0.0)
    }

    /// The right-hand side of a held body with nothing flowing (module
    /// docs): ẋ_B = v, v̇_B = Σ factor · F(centre of mass) / m, and zero
    /// for the attitude, ω and the element masses. Call only where
    /// [`holds_as_particle`](Self::holds_as_particle).
    pub(super) fn held_particle(&self, t: f64, y: &[f64], out: &mut [f64]) {
        let l = &self.layout;
        let (Some(i), Some(a)) = (l.translation, l.attitude) else {
            unreachable!("holds_as_particle checked a free body");
        };
        let masses = &y[l.masses..l.len];
        let (mass, first_moment) = self.assembly.mass_and_first_moment(masses);
        let centre_b = if mass > 0.0 {
            first_moment / mass
        } else {
            Vec3::zeros()
        };
        // The centre of mass, inertial: x_B + R c, with R the unit
        // quaternion's rotation (v' = c + 2 w (u × c) + 2 u × (u × c)).
        let (w, u) = (y[a], Vec3::new(y[a + 1], y[a + 2], y[a + 3]));
        let scale = 1.0 / (w * w + u.norm_squared()).sqrt();
        let (w, u) = (w * scale, u * scale);
        // Non-rolling axes (V.84): a centre off the axis turns with the roll
        // (one on it, as a rocket's, is where N puts it).
        let centre_b = match (l.roll, self.config.non_rolling_axis) {
            (Some(r), Some(axis)) if axis.cross(&centre_b) != Vec3::zeros() => {
                super::Roll::new(axis, y[r], Vec3::zeros()).in_non_rolling_axes(centre_b)
            }
            _ => centre_b,
        };
        let uc = u.cross(&centre_b);
        let rotated = centre_b + (uc * w + u.cross(&uc)) * 2.0;
        let velocity = Vec3::new(y[i + 3], y[i + 4], y[i + 5]);
        let centre = Kinematics {
            t_s: t,
            position_m: Vec3::new(y[i], y[i + 1], y[i + 2]) + rotated,
            velocity_m_s: velocity,
            mass_kg: mass,
        };
        let mut force = Vec3::zeros();
        for (f, &factor) in self.config.forces.iter().zip(&self.factor) {
            if factor != 0.0 {
                force += f.force_n(&centre) * factor;
            }
        }
        let accel = force / mass;
        for j in 0..3 {
            out[i + j] = velocity[j];
            out[i + 3 + j] = accel[j];
            out[l.omega + j] = 0.0;
        }
        out[a..a + 4].fill(0.0);
        if let Some(r) = l.roll {
            out[r] = 0.0;
        }
        out[l.masses..l.len].fill(0.0);
    }
}

impl RigidBodySystem {
    /// The right-hand side at (t, y) into `out` by the general balance
    /// ((V.14)/(V.15) with (V.28), (V.29)), never taking the held
    /// particle's shortcut of the integrator's right-hand side (module
    /// docs): for checking one against the other. No allocation.
    pub fn general_rhs(&self, t: f64, y: &[f64], out: &mut [f64]) {
        self.balance(t, y, out, super::AxisLoad::default(), false);
    }
}
