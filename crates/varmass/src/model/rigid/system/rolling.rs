//! Non-rolling axes (theory (V.84)): the attitude of a body integrated as
//! the attitude of axes N that share a body axis a but do not turn about
//! it, and the body's roll angle φ about a.
//!
//! The body axes are N turned by φ about a: R = R_N R_a(φ) and
//! q = q_N ⊗ (cos φ/2, a sin φ/2), with
//! R_a(φ) v = v cos φ + (a × v) sin φ + a (a · v)(1 − cos φ). The state
//! holds q_N, the body's angular velocity in N axes ω_N = R_a(φ) ω, and φ.
//! With p = a · ω_N, the spin (the same in both axes, as R_a(φ) a = a), the
//! axes N turn at Ω = ω_N − p a, and
//!
//!   q̇_N = ½ q_N ⊗ (0, Ω),   φ̇ = p,   ω̇_N = R_a(φ) ω′ + p a × ω_N,
//!
//! ω′ the body-axes angular acceleration of the balance ((V.14)/(V.15)).
//! This is an exact change of variables for any body: the balance is still
//! evaluated in body axes, from the body's attitude and ω. What it buys is
//! for a body whose mass, streams and loads are symmetric about a: there
//! ω̇_N and q̇_N do not depend on φ, so a fast spin (a finned rocket's
//! roll) no longer turns the state's components at the spin rate, and the
//! integrator's steps follow the slower pitch and yaw motion.

use crate::math::{Quat, Vec3};

/// The roll of body axes in non-rolling axes at one state: the axis, cos φ
/// and sin φ, and ω in N axes.
#[derive(Debug, Clone, Copy)]
pub(super) struct Roll {
    axis: Vec3,
    cos: f64,
    sin: f64,
    /// The body's angular velocity in N axes, rad/s.
    omega_n: Vec3,
    /// The roll's quaternion (cos φ/2, a sin φ/2).
    quaternion: Quat,
}

impl Roll {
    /// The roll φ about the unit `axis` with ω `omega_n` in N axes.
    #[inline]
    pub(super) fn new(axis: Vec3, phi_rad: f64, omega_n: Vec3) -> Self {
        let (sin_half, cos_half) = sin_cos(0.5 * phi_rad);
        let quaternion = Quat::from_parts(cos_half, axis * sin_half);
        Self {
            axis,
            cos: cos_half * cos_half - sin_half * sin_half,
            sin: 2.0 * sin_half * cos_half,
            omega_n,
            quaternion,
        }
    }

    /// The body's attitude q_N ⊗ (cos φ/2, a sin φ/2).
    #[inline]
    pub(super) fn body_quaternion(&self, non_rolling: Quat) -> Quat {
        non_rolling * self.quaternion
    }

    /// R_a(sign φ) v (Rodrigues).
    #[inline]
    fn turn(&self, v: Vec3, sign: f64) -> Vec3 {
        let a = self.axis;
        v * self.cos + a.cross(&v) * (sign * self.sin) + a * (a.dot(&v) * (1.0 - self.cos))
    }

    /// N components of a body-axes vector: R_a(φ) v.
    #[inline]
    pub(super) fn in_non_rolling_axes(&self, v: Vec3) -> Vec3 {
        self.turn(v, 1.0)
    }

    /// Body components of an N-axes vector: R_a(−φ) v.
    #[inline]
    pub(super) fn in_body_axes(&self, v: Vec3) -> Vec3 {
        self.turn(v, -1.0)
    }

    /// The spin p = a · ω_N, rad/s: φ̇.
    #[inline]
    pub(super) fn spin_rad_s(&self) -> f64 {
        self.axis.dot(&self.omega_n)
    }

    /// The angular velocity of the N axes, Ω = ω_N − p a, N axes, rad/s.
    #[inline]
    pub(super) fn axes_rate_rad_s(&self) -> Vec3 {
        self.omega_n - self.axis * self.spin_rad_s()
    }

    /// ω̇_N = R_a(φ) ω′ + p a × ω_N from the body-axes ω′.
    #[inline]
    pub(super) fn state_rate(&self, body_rate: Vec3) -> Vec3 {
        self.in_non_rolling_axes(body_rate) + self.axis.cross(&self.omega_n) * self.spin_rad_s()
    }

    /// The body-axes ω′ from the state's ω̇_N (the inverse of
    /// [`state_rate`](Self::state_rate)).
    #[inline]
    pub(super) fn body_rate(&self, state_rate: Vec3) -> Vec3 {
        self.in_body_axes(state_rate - self.axis.cross(&self.omega_n) * self.spin_rad_s())
    }
}

/// sin x and cos x, to a few units in the last place. Written here because
/// the right-hand side of a spinning rocket takes it at every call for roll
/// angles of hundreds of radians, where libm's `sin_cos` (about 100
/// instructions there) costs a few per cent of the whole flight.
///
/// The reduction is Cody–Waite by π/2 with fdlibm's first split of π/2
/// (33 bits, so k · PIO2_HI is exact for |k| < 2^20, and the rest): r =
/// x − k π/2 to about k · 1e-26 rad, far below the state's own error in φ
/// (rtol |φ|). Beyond |x| = 1e6 it is libm's. The kernels on [−π/4, π/4]
/// are fdlibm's `__kernel_sin` and `__kernel_cos` polynomials, error below
/// 1 ulp, whose coefficients and split are taken from fdlibm as musl carries
/// them (`src/math/__sin.c`, `__cos.c`, `__rem_pio2.c`) under its notice:
/// "Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
/// Developed at SunPro, a Sun Microsystems, Inc. business. Permission to
/// use, copy, modify, and distribute this software is freely granted,
/// provided that this notice is preserved."
#[inline]
// The constants as fdlibm prints them (each rounds to the f64 it names).
#[allow(clippy::excessive_precision)]
fn sin_cos(x: f64) -> (f64, f64) {
    // π/2 as fdlibm splits it: its first 33 bits (k · PIO2_HI is exact
    // for |k| < 2^20) and the rest.
    const PIO2_HI: f64 = 1.570_796_326_734_125_614_17e0;
    const PIO2_LO: f64 = 6.077_100_506_506_192_249_32e-11;
    const S: [f64; 6] = [
        -1.666_666_666_666_663_243_48e-1,
        8.333_333_333_322_489_461_24e-3,
        -1.984_126_982_985_794_931_34e-4,
        2.755_731_370_707_006_767_89e-6,
        -2.505_076_025_340_686_341_95e-8,
        1.589_690_995_211_550_102_21e-10,
    ];
    const C: [f64; 6] = [
        4.166_666_666_666_660_190_37e-2,
        -1.388_888_888_887_410_957_49e-3,
        2.480_158_728_947_672_941_78e-5,
        -2.755_731_435_139_066_330_35e-7,
        2.087_572_321_298_174_827_90e-9,
        -1.135_964_755_778_819_482_65e-11,
    ];
    if x.is_nan() || x.abs() >= 1e6 {
        return x.sin_cos();
    }
    // The nearest integer by the 1.5 · 2^52 shift (|k| < 2^20 here): two
    // additions where `round` is a call into libm.
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let k = (x * std::f64::consts::FRAC_2_PI + SHIFT) - SHIFT;
    let r = (x - k * PIO2_HI) - k * PIO2_LO;
    let z = r * r;
    let sin = r + r * z * (S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])))));
    let tail = z * z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
    let half_z = 0.5 * z;
    let w = 1.0 - half_z;
    let cos = w + (((1.0 - w) - half_z) + tail);
    // The quadrant k mod 4.
    match (k as i64).rem_euclid(4) {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

#[cfg(test)]
mod tests {
    use super::{sin_cos, Roll};

    #[test]
    fn sin_cos_agrees_with_libm_to_a_few_units_in_the_last_place() {
        let mut worst = 0.0_f64;
        for i in -200_000..=200_000 {
            // Through ±2000 rad, and the quadrants' edges.
            let x = i as f64 * 0.01 + 1e-3 * (i as f64).sin();
            let (s, c) = sin_cos(x);
            let (ls, lc) = x.sin_cos();
            worst = worst.max((s - ls).abs()).max((c - lc).abs());
        }
        // A few units in the last place of values of at most 1.
        assert!(worst < 4e-16, "{worst:e}");
        for x in [
            0.0,
            1e-300,
            -1e-8,
            std::f64::consts::FRAC_PI_4,
            9.9e5,
            -1e6,
            1e12,
            f64::NAN,
        ] {
            let (s, c) = sin_cos(x);
            let (ls, lc) = x.sin_cos();
            assert!(
                (s - ls).abs() <= 1e-15 || (s.is_nan() && ls.is_nan()),
                "{x}: {s} {ls}"
            );
            assert!(
                (c - lc).abs() <= 1e-15 || (c.is_nan() && lc.is_nan()),
                "{x}: {c} {lc}"
            );
        }
    }
    use crate::math::{Quat, UnitQuat, Vec3};

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).norm() <= 1e-14 * (1.0 + b.norm())
    }

    #[test]
    fn the_roll_turns_body_vectors_about_the_axis_as_the_quaternion_does() {
        let axis = Vec3::new(0.3, -0.4, 0.8).normalize();
        let roll = Roll::new(axis, 2.3, Vec3::new(0.1, 0.2, 0.3));
        let q = UnitQuat::new_normalize(roll.body_quaternion(Quat::identity()));
        let v = Vec3::new(1.5, -0.7, 0.2);
        assert!(close(roll.in_non_rolling_axes(v), q * v));
        assert!(close(roll.in_body_axes(roll.in_non_rolling_axes(v)), v));
        assert!(close(roll.in_non_rolling_axes(axis), axis));
    }

    #[test]
    fn the_state_rate_and_the_body_rate_are_inverse_and_the_axes_do_not_spin() {
        let axis = Vec3::new(0.0, 0.0, 1.0);
        let roll = Roll::new(axis, -7.9, Vec3::new(0.4, -0.1, 20.0));
        assert!(roll.axes_rate_rad_s().z.abs() < 1e-15);
        assert_eq!(roll.spin_rad_s(), 20.0);
        let rate = Vec3::new(3.0, -2.0, 0.5);
        assert!(close(roll.body_rate(roll.state_rate(rate)), rate));
    }
}
