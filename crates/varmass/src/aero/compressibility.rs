//! The Prandtl–Glauert compressibility factor β(M) of RocketPy, (V.50) of
//! theory §9.3.

/// The Mach number below which β = √(1 − M²) (RocketPy's subsonic branch).
pub const SUBSONIC_LIMIT_MACH: f64 = 0.8;

/// The Mach number from which β = √(M² − 1) (RocketPy's supersonic branch).
pub const SUPERSONIC_LIMIT_MACH: f64 = 1.1;

/// RocketPy's piecewise Prandtl–Glauert factor, (V.50):
///
/// β = √(1 − M²) for M < 0.8, β = √(1 − 0.8²) = 0.6 for 0.8 ≤ M < 1.1,
/// β = √(M² − 1) for M ≥ 1.1.
///
/// The transonic plateau keeps β away from zero at M = 1, where
/// √|1 − M²| vanishes and a slope divided by it would be infinite. The
/// price is a jump at M = 1.1, from 0.6 to √0.21 = 0.458: varmass keeps
/// it, to reproduce RocketPy, and a solver stepping across M = 1.1 sees a
/// discontinuous right-hand side (an event at M = 1.1 restarts cleanly).
/// The Mach number is taken as given: a negative one is treated as |M|.
pub fn prandtl_glauert_beta(mach: f64) -> f64 {
    let mach = mach.abs();
    if mach < SUBSONIC_LIMIT_MACH {
        (1.0 - mach * mach).sqrt()
    } else if mach < SUPERSONIC_LIMIT_MACH {
        (1.0 - SUBSONIC_LIMIT_MACH * SUBSONIC_LIMIT_MACH).sqrt()
    } else {
        (mach * mach - 1.0).sqrt()
    }
}

/// β(M)² of [`prandtl_glauert_beta`] without its square root: 1 − M²,
/// 1 − 0.8², or M² − 1 on the same three branches (V.50), for the fins'
/// normal-force slope, which needs β only squared.
#[inline]
pub(crate) fn prandtl_glauert_beta_squared(mach: f64) -> f64 {
    let mach = mach.abs();
    if mach < SUBSONIC_LIMIT_MACH {
        1.0 - mach * mach
    } else if mach < SUPERSONIC_LIMIT_MACH {
        1.0 - SUBSONIC_LIMIT_MACH * SUBSONIC_LIMIT_MACH
    } else {
        mach * mach - 1.0
    }
}
