//! The standard normal distribution's CDF Φ and its inverse Φ⁻¹, in double
//! precision.
//!
//! Φ(x) = erfc(−x/√2) / 2 with the `libm` crate's `erfc` (a port of musl's,
//! accurate to about 1 ulp), so the lower tail keeps its relative precision.
//! Φ⁻¹(p) is Wichura's algorithm AS 241 (PPND16, *Applied Statistics* 37(3),
//! 477–484, 1988): rational approximations on three ranges, relative error
//! about 1e-16.

/// Φ(x), the probability that a standard normal variable is at most `x`.
pub fn standard_normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

/// 1 − Φ(x), computed without cancellation in the upper tail.
pub fn standard_normal_upper_tail(x: f64) -> f64 {
    0.5 * libm::erfc(x / std::f64::consts::SQRT_2)
}

/// Φ⁻¹(p) for p in (0, 1); −∞ at 0 and below, +∞ at 1 and above, NaN for NaN.
pub fn standard_normal_quantile(p: f64) -> f64 {
    if p.is_nan() {
        return f64::NAN;
    }
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180625 - q * q;
        return q * horner(&A, r) / horner(&B, r);
    }
    let tail = if q < 0.0 { p } else { 1.0 - p };
    standard_normal_quantile_from_tail(tail, q < 0.0)
}

/// Φ⁻¹ given the smaller tail probability `tail` (p or 1 − p, in (0, 0.5]),
/// `lower` when it is the lower tail: the upper tail keeps its precision
/// when the caller has 1 − p exactly.
pub fn standard_normal_quantile_from_tail(tail: f64, lower: bool) -> f64 {
    if tail.is_nan() {
        return f64::NAN;
    }
    if tail <= 0.0 {
        return if lower {
            f64::NEG_INFINITY
        } else {
            f64::INFINITY
        };
    }
    if tail > 0.075 {
        // The central range (|p − 1/2| <= 0.425) of AS 241.
        let p = if lower { tail } else { 1.0 - tail };
        let q = p - 0.5;
        if q.abs() <= 0.425 {
            let r = 0.180625 - q * q;
            return q * horner(&A, r) / horner(&B, r);
        }
    }
    let r = (-tail.ln()).sqrt();
    let value = if r <= 5.0 {
        let r = r - 1.6;
        horner(&C, r) / horner(&D, r)
    } else {
        let r = r - 5.0;
        horner(&E, r) / horner(&F, r)
    };
    if lower {
        -value
    } else {
        value
    }
}

/// c[0] + c[1] r + ... + c[7] r⁷.
fn horner(c: &[f64; 8], r: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * r + k)
}

// The coefficients of AS 241 (PPND16), lowest power first, with the digits
// the paper prints (more than an f64 holds: they round to the nearest).
#[allow(clippy::excessive_precision)]
const A: [f64; 8] = [
    3.387_132_872_796_366_608,
    1.331_416_678_917_843_774_5e2,
    1.971_590_950_306_551_442_7e3,
    1.373_169_376_550_946_112_5e4,
    4.592_195_393_154_987_145_7e4,
    6.726_577_092_700_870_085_3e4,
    3.343_057_558_358_812_810_5e4,
    2.509_080_928_730_122_672_7e3,
];
#[allow(clippy::excessive_precision)]
const B: [f64; 8] = [
    1.0,
    4.231_333_070_160_091_125_2e1,
    6.871_870_074_920_579_083e2,
    5.394_196_021_424_751_107_7e3,
    2.121_379_430_158_659_586_7e4,
    3.930_789_580_009_271_061e4,
    2.872_908_573_572_194_267_4e4,
    5.226_495_278_852_854_561e3,
];
#[allow(clippy::excessive_precision)]
const C: [f64; 8] = [
    1.423_437_110_749_683_577_34,
    4.630_337_846_156_545_295_9,
    5.769_497_221_460_691_405_5,
    3.647_848_324_763_204_605_04,
    1.270_458_252_452_368_382_58,
    2.417_807_251_774_506_117_7e-1,
    2.272_384_498_926_918_458_33e-2,
    7.745_450_142_783_414_076_4e-4,
];
#[allow(clippy::excessive_precision)]
const D: [f64; 8] = [
    1.0,
    2.053_191_626_637_758_821_87,
    1.676_384_830_183_803_849_4,
    6.897_673_349_851_000_045_5e-1,
    1.481_039_764_274_800_745_9e-1,
    1.519_866_656_361_645_719_66e-2,
    5.475_938_084_995_344_946e-4,
    1.050_750_071_644_416_843_24e-9,
];
#[allow(clippy::excessive_precision)]
const E: [f64; 8] = [
    6.657_904_643_501_103_777_2,
    5.463_784_911_164_114_369_9,
    1.784_826_539_917_291_335_8,
    2.965_605_718_285_048_912_3e-1,
    2.653_218_952_657_612_309_3e-2,
    1.242_660_947_388_078_438_6e-3,
    2.711_555_568_743_487_578_15e-5,
    2.010_334_399_292_288_132_65e-7,
];
#[allow(clippy::excessive_precision)]
const F: [f64; 8] = [
    1.0,
    5.998_322_065_558_879_376_9e-1,
    1.369_298_809_227_358_053_1e-1,
    1.487_536_129_085_061_485_25e-2,
    7.868_691_311_456_132_591e-4,
    1.846_318_317_510_054_681_8e-5,
    1.421_511_758_316_445_888_7e-7,
    2.044_263_103_389_939_785_64e-15,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantile_inverts_the_cdf_across_the_range() {
        for &x in &[-37.0, -8.0, -3.0, -1.2, -0.3, 0.0] {
            let back = standard_normal_quantile(standard_normal_cdf(x));
            assert!((back - x).abs() <= 1e-13 * x.abs().max(1.0), "{x}: {back}");
        }
        // Above the mean through the upper tail's own probability (1 - p
        // itself loses digits as p nears 1).
        for &x in &[0.7, 2.0, 5.5, 9.0, 30.0] {
            let tail = standard_normal_upper_tail(x);
            let back = standard_normal_quantile_from_tail(tail.min(0.5), tail > 0.5);
            assert!((back - x).abs() <= 1e-13 * x, "{x}: {back}");
        }
        assert_eq!(standard_normal_quantile(0.5), 0.0);
        assert!((standard_normal_quantile(0.975) - 1.959_963_984_540_054).abs() < 1e-15);
    }
}
