//! The dispersion's random streams: sample k draws the same values however
//! the samples are ordered or split over threads, an entry's value does not
//! move when entries are added after it, different samples and seeds give
//! different values, and correlated pairs have the correlation asked for.
//! Also the statistics' stated rules (Welford in order, type-7 percentiles).

use varmass::dispersion::{
    percentile, Correlation, Dispersion, DispersionError, Distribution, RunningMoments,
    SampleStream, Statistics,
};

fn two_entries() -> Dispersion {
    Dispersion::new(
        vec![
            Distribution::normal(0.0, 1.0).unwrap(),
            Distribution::uniform(-1.0, 1.0).unwrap(),
        ],
        &[],
    )
    .unwrap()
}

#[test]
fn a_sample_draws_the_same_bits_in_any_order_and_on_any_thread() {
    let dispersion = two_entries();
    let forward: Vec<Vec<f64>> = (0..200).map(|k| dispersion.draw_vec(42, k)).collect();
    let mut backward: Vec<Vec<f64>> = (0..200).rev().map(|k| dispersion.draw_vec(42, k)).collect();
    backward.reverse();
    assert_eq!(forward, backward);
    // Interleaved over 3 threads.
    let threaded: Vec<(u64, Vec<f64>)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..3u64)
            .map(|t| {
                let dispersion = &dispersion;
                scope.spawn(move || {
                    (0..200u64)
                        .filter(|k| k % 3 == t)
                        .map(|k| (k, dispersion.draw_vec(42, k)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    for (k, values) in threaded {
        assert_eq!(values, forward[k as usize], "sample {k}");
    }
}

#[test]
fn adding_an_entry_after_others_leaves_their_draws_alone() {
    let shorter = two_entries();
    let longer = Dispersion::new(
        vec![
            Distribution::normal(0.0, 1.0).unwrap(),
            Distribution::uniform(-1.0, 1.0).unwrap(),
            Distribution::lognormal(3.0, 1.0).unwrap(),
        ],
        &[],
    )
    .unwrap();
    for k in 0..50 {
        assert_eq!(shorter.draw_vec(9, k)[..], longer.draw_vec(9, k)[..2]);
    }
}

#[test]
fn samples_and_seeds_give_different_and_uncorrelated_numbers() {
    let n = 20_000u64;
    let mut stream = SampleStream::new(1, 0);
    let first = stream.uniform(0);
    assert_ne!(first, SampleStream::new(2, 0).uniform(0));
    assert_ne!(first, SampleStream::new(1, 1).uniform(0));
    assert_ne!(first, stream.uniform(1));
    assert_eq!(first, stream.uniform(0));
    // Neighbouring samples: correlation within 4 / sqrt(n) of zero.
    let u: Vec<f64> = (0..=n)
        .map(|k| SampleStream::new(5, k).uniform(0))
        .collect();
    let mean = u.iter().sum::<f64>() / u.len() as f64;
    assert!((mean - 0.5).abs() < 4.0 * (1.0 / 12.0 / n as f64).sqrt());
    let covariance: f64 = u
        .windows(2)
        .map(|w| (w[0] - 0.5) * (w[1] - 0.5))
        .sum::<f64>()
        / n as f64;
    let correlation = covariance * 12.0;
    assert!(correlation.abs() < 4.0 / (n as f64).sqrt(), "{correlation}");
    assert!(u.iter().all(|&x| x > 0.0 && x < 1.0));
}

fn sample_correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

#[test]
fn a_correlated_pair_has_the_coefficient_asked_for() {
    let n = 20_000u64;
    let rho = 0.7;
    let dispersion = Dispersion::new(
        vec![
            Distribution::normal(100.0, 5.0).unwrap(),
            Distribution::uniform(0.0, 1.0).unwrap(),
            Distribution::lognormal(2.0, 0.5).unwrap(),
        ],
        &[Correlation {
            first: 2,
            second: 0,
            coefficient: rho,
        }],
    )
    .unwrap();
    let draws: Vec<Vec<f64>> = (0..n).map(|k| dispersion.draw_vec(3, k)).collect();
    let normal: Vec<f64> = draws.iter().map(|d| d[0]).collect();
    let uniform: Vec<f64> = draws.iter().map(|d| d[1]).collect();
    let log_of_lognormal: Vec<f64> = draws.iter().map(|d| d[2].ln()).collect();
    // The standard error of a sample correlation: (1 - rho^2) / sqrt(n).
    let se = (1.0 - rho * rho) / (n as f64).sqrt();
    let r = sample_correlation(&normal, &log_of_lognormal);
    assert!((r - rho).abs() < 4.0 * se, "{r}");
    let r = sample_correlation(&normal, &uniform);
    assert!(r.abs() < 4.0 / (n as f64).sqrt(), "{r}");
    // The marginals are unchanged by the pairing.
    let stats = Statistics::of(&normal).unwrap();
    assert!((stats.mean - 100.0).abs() < 4.0 * stats.standard_error);
    let stats = Statistics::of(&draws.iter().map(|d| d[2]).collect::<Vec<_>>()).unwrap();
    assert!((stats.mean - 2.0).abs() < 4.0 * stats.standard_error);
}

#[test]
fn bad_correlations_are_refused() {
    let entries = || {
        vec![
            Distribution::normal(0.0, 1.0).unwrap(),
            Distribution::normal(0.0, 1.0).unwrap(),
            Distribution::choice(vec![1.0, 2.0], None).unwrap(),
        ]
    };
    let pair = |first, second, coefficient| Correlation {
        first,
        second,
        coefficient,
    };
    assert_eq!(
        Dispersion::new(entries(), &[pair(0, 1, 1.5)]),
        Err(DispersionError::CoefficientRange { coefficient: 1.5 })
    );
    assert_eq!(
        Dispersion::new(entries(), &[pair(0, 0, 0.5)]),
        Err(DispersionError::SelfCorrelation { index: 0 })
    );
    assert_eq!(
        Dispersion::new(entries(), &[pair(0, 2, 0.5)]),
        Err(DispersionError::Discrete { index: 2 })
    );
    assert_eq!(
        Dispersion::new(entries(), &[pair(0, 5, 0.5)]),
        Err(DispersionError::NoSuchEntry { index: 5, count: 3 })
    );
    assert_eq!(
        Dispersion::new(entries(), &[pair(0, 1, 0.5), pair(1, 0, 0.2)]),
        Err(DispersionError::InTwoPairs { index: 1 })
    );
}

#[test]
fn statistics_follow_their_stated_rules() {
    // Type-7 percentiles of 1, 2, 3, 4.
    let sorted = [1.0, 2.0, 3.0, 4.0];
    assert_eq!(percentile(&sorted, 50.0), 2.5);
    assert!((percentile(&sorted, 1.0) - 1.03).abs() < 1e-15);
    assert!((percentile(&sorted, 99.0) - 3.97).abs() < 1e-15);
    assert_eq!(percentile(&sorted, 100.0), 4.0);
    assert_eq!(percentile(&[7.0], 5.0), 7.0);
    // Welford against the two-pass formulas, on values with a large offset.
    let values: Vec<f64> = (0..1000).map(|k| 1e9 + (k as f64 * 0.37).sin()).collect();
    let mut moments = RunningMoments::default();
    values.iter().for_each(|&v| moments.push(v));
    let mean = values.iter().sum::<f64>() / 1000.0;
    let sd = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 999.0).sqrt();
    assert!((moments.mean() - mean).abs() < 1e-15 * mean);
    assert!((moments.sd() - sd).abs() < 1e-6 * sd);
    let stats = Statistics::of(&[3.0, f64::NAN, 1.0, 2.0]).unwrap();
    assert_eq!((stats.count, stats.mean, stats.sd), (3, 2.0, 1.0));
    assert_eq!(
        (stats.min, stats.max, stats.percentiles[2]),
        (1.0, 3.0, 2.0)
    );
    assert!((stats.standard_error - 1.0 / 3f64.sqrt()).abs() < 1e-15);
    assert!(Statistics::of(&[f64::NAN]).is_none());
}
