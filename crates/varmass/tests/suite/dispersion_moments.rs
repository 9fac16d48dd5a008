//! The dispersion's distributions against their closed forms: the sample
//! mean within 4 standard errors of the exact mean, the sample variance
//! within 4 of its own standard errors (from the sample's fourth central
//! moment) of the exact variance, the median within 4 of its standard
//! error; bounds respected; bad parameters refused.

use varmass::dispersion::{
    normal::{standard_normal_cdf, standard_normal_quantile},
    Dispersion, Distribution, DistributionError, Statistics,
};

/// Samples drawn per distribution.
const SAMPLES: u64 = 20_000;

/// Draws `SAMPLES` values of `distribution` (entry 0 of a one-entry
/// dispersion, seed `seed`, samples 0..SAMPLES).
fn draws(distribution: &Distribution, seed: u64) -> Vec<f64> {
    let dispersion = Dispersion::new(vec![distribution.clone()], &[]).unwrap();
    (0..SAMPLES)
        .map(|k| dispersion.draw_vec(seed, k)[0])
        .collect()
}

/// Checks the sample mean and variance of `values` against `mean` and `sd`.
fn assert_moments(name: &str, values: &[f64], mean: f64, sd: f64) {
    let n = values.len() as f64;
    let stats = Statistics::of(values).unwrap();
    let mean_error = (stats.mean - mean).abs();
    assert!(
        mean_error < 4.0 * stats.standard_error,
        "{name}: mean {} vs {mean} (SE {})",
        stats.mean,
        stats.standard_error
    );
    let variance = stats.sd * stats.sd;
    let m4 = values.iter().map(|v| (v - stats.mean).powi(4)).sum::<f64>() / n;
    let variance_se = ((m4 - variance * variance) / n).sqrt();
    assert!(
        (variance - sd * sd).abs() < 4.0 * variance_se,
        "{name}: variance {variance} vs {} (SE {variance_se})",
        sd * sd
    );
}

#[test]
fn normal_mean_sd_and_median_match_within_standard_errors() {
    let d = Distribution::normal(2500.0, 25.0).unwrap();
    assert_eq!((d.mean(), d.sd()), (2500.0, 25.0));
    let values = draws(&d, 11);
    assert_moments("normal", &values, 2500.0, 25.0);
    let stats = Statistics::of(&values).unwrap();
    // The median's standard error: sqrt(pi / 2) sd / sqrt(n).
    let median_se = (std::f64::consts::PI / 2.0).sqrt() * 25.0 / (SAMPLES as f64).sqrt();
    assert!((stats.percentiles[2] - 2500.0).abs() < 4.0 * median_se);
    // The 5th and 95th percentiles, near mean -/+ 1.645 sd (within 3 %
    // of the distance from the mean).
    let z95 = standard_normal_quantile(0.95);
    assert!((stats.percentiles[3] - (2500.0 + 25.0 * z95)).abs() < 0.03 * 25.0 * z95);
    assert!((stats.percentiles[1] - (2500.0 - 25.0 * z95)).abs() < 0.03 * 25.0 * z95);
}

#[test]
fn zero_deviation_gives_the_mean_every_time() {
    let d = Distribution::normal(3.25, 0.0).unwrap();
    assert!(draws(&d, 1).iter().all(|&v| v == 3.25));
}

#[test]
fn uniform_triangular_and_lognormal_match_their_closed_forms() {
    let uniform = Distribution::uniform(2.0, 5.0).unwrap();
    assert!((uniform.mean() - 3.5).abs() < 1e-15);
    assert!((uniform.sd() - 3.0 / 12f64.sqrt()).abs() < 1e-15);
    let values = draws(&uniform, 3);
    assert!(values.iter().all(|&v| (2.0..=5.0).contains(&v)));
    assert_moments("uniform", &values, 3.5, 3.0 / 12f64.sqrt());

    let triangular = Distribution::triangular(1.0, 2.0, 6.0).unwrap();
    let exact_mean = 3.0;
    let exact_sd = ((1.0 + 4.0 + 36.0 - 2.0 - 6.0 - 12.0) / 18.0f64).sqrt();
    assert!((triangular.mean() - exact_mean).abs() < 1e-15);
    assert!((triangular.sd() - exact_sd).abs() < 1e-15);
    let values = draws(&triangular, 4);
    assert!(values.iter().all(|&v| (1.0..=6.0).contains(&v)));
    assert_moments("triangular", &values, exact_mean, exact_sd);
    // The CDF at the mode is (mode - low) / (high - low) = 1/5.
    let below = values.iter().filter(|&&v| v < 2.0).count() as f64 / SAMPLES as f64;
    let se = (0.2 * 0.8 / SAMPLES as f64).sqrt();
    assert!((below - 0.2).abs() < 4.0 * se, "{below}");

    let lognormal = Distribution::lognormal(12.0, 0.6).unwrap();
    assert!((lognormal.mean() - 12.0).abs() < 1e-12 * 12.0);
    assert!((lognormal.sd() - 0.6).abs() < 1e-12 * 0.6);
    let values = draws(&lognormal, 5);
    assert!(values.iter().all(|&v| v > 0.0));
    assert_moments("lognormal", &values, 12.0, 0.6);
}

#[test]
fn truncated_normal_stays_in_bounds_with_the_truncated_moments() {
    // Truncated at -0.5 sd and +2 sd about its mean.
    let (mean, sd, low, high) = (10.0, 2.0, 9.0, 14.0);
    let d = Distribution::truncated_normal(mean, sd, low, high).unwrap();
    let (alpha, beta) = ((low - mean) / sd, (high - mean) / sd);
    let phi = |x: f64| (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt();
    let kept = standard_normal_cdf(beta) - standard_normal_cdf(alpha);
    let exact_mean = mean + sd * (phi(alpha) - phi(beta)) / kept;
    let exact_variance = sd
        * sd
        * (1.0 + (alpha * phi(alpha) - beta * phi(beta)) / kept
            - ((phi(alpha) - phi(beta)) / kept).powi(2));
    assert!((d.mean() - exact_mean).abs() < 1e-12 * exact_mean);
    assert!((d.sd() - exact_variance.sqrt()).abs() < 1e-12);
    let values = draws(&d, 6);
    assert!(values.iter().all(|&v| (low..=high).contains(&v)));
    assert_moments(
        "truncated normal",
        &values,
        exact_mean,
        exact_variance.sqrt(),
    );
    // One bound only.
    let half = Distribution::truncated_normal(0.0, 1.0, 0.0, f64::INFINITY).unwrap();
    let values = draws(&half, 7);
    assert!(values.iter().all(|&v| v >= 0.0));
    let half_mean = (2.0 / std::f64::consts::PI).sqrt();
    assert_moments(
        "half normal",
        &values,
        half_mean,
        (1.0 - half_mean * half_mean).sqrt(),
    );
}

#[test]
fn choice_draws_each_value_with_its_weight() {
    let d = Distribution::choice(vec![1.0, 2.0, 4.0], Some(vec![1.0, 2.0, 1.0])).unwrap();
    assert!((d.mean() - 2.25).abs() < 1e-15);
    let values = draws(&d, 8);
    for (value, p) in [(1.0, 0.25), (2.0, 0.5), (4.0, 0.25)] {
        let share = values.iter().filter(|&&v| v == value).count() as f64 / SAMPLES as f64;
        let se = (p * (1.0 - p) / SAMPLES as f64).sqrt();
        assert!((share - p).abs() < 4.0 * se, "{value}: {share}");
    }
    assert_moments("choice", &values, d.mean(), d.sd());
}

#[test]
fn bad_parameters_are_refused_with_their_reason() {
    assert_eq!(
        Distribution::normal(1.0, -0.5),
        Err(DistributionError::NegativeDeviation { sd: -0.5 })
    );
    assert!(matches!(
        Distribution::truncated_normal(5.0, 1.0, 6.0, 9.0),
        Err(DistributionError::BoundsExcludeMean { .. })
    ));
    assert!(matches!(
        Distribution::uniform(3.0, 3.0),
        Err(DistributionError::EmptyRange { .. })
    ));
    assert!(matches!(
        Distribution::triangular(0.0, 4.0, 3.0),
        Err(DistributionError::ModeOutside { .. })
    ));
    assert!(matches!(
        Distribution::lognormal(0.0, 1.0),
        Err(DistributionError::NonPositiveMean { .. })
    ));
    assert!(matches!(
        Distribution::normal(f64::NAN, 1.0),
        Err(DistributionError::NotFinite { name: "mean", .. })
    ));
    assert_eq!(
        Distribution::choice(vec![], None),
        Err(DistributionError::EmptyChoice)
    );
    assert!(matches!(
        Distribution::choice(vec![1.0, 2.0], Some(vec![1.0])),
        Err(DistributionError::WeightCount { .. })
    ));
    assert!(matches!(
        Distribution::choice(vec![1.0, 2.0], Some(vec![1.0, -1.0])),
        Err(DistributionError::BadWeight { index: 1, .. })
    ));
    assert!(matches!(
        Distribution::choice(vec![1.0, 2.0], Some(vec![0.0, 0.0])),
        Err(DistributionError::BadWeight { .. })
    ));
}
