//! `examples/mc-calisto.toml` (Calisto with the stochastic inputs of
//! RocketPy's MonteCarlo) against RocketPy 1.13.0's MonteCarlo of the same
//! inputs, stored in `bench/results/rocketpy_mc_calisto/summary.json` (made
//! by `bench/rocketpy_mc_calisto.py`): the mean and the standard deviation
//! of the apogee and of the landing point agree within their combined
//! standard errors. The standard error of a mean is σ/√n, of a standard
//! deviation σ/√(2(n − 1)) (a normal's); the two runs are independent, so a
//! difference's standard error is the root of the sum of their squares, and
//! a z of at most 3 is asked. The same run's plots are checked to be
//! written.

use std::fs;

use serde_json::Value;

use crate::common::{example, repository, scratch, varmass_in};

/// The largest difference allowed, in combined standard errors.
const MAX_Z: f64 = 3.0;

/// Samples of the varmass run (about 10 s on two threads, release build).
const SAMPLES: u64 = 1000;

/// RocketPy's statistics of one output: (count, mean, sd).
fn rocketpy(summary: &Value, name: &str) -> (f64, f64, f64) {
    let s = &summary["statistics"][name];
    let get = |key: &str| {
        s[key]
            .as_f64()
            .unwrap_or_else(|| panic!("no {key} of {name} in RocketPy's summary"))
    };
    (get("count"), get("mean"), get("sd"))
}

/// varmass's statistics of one output: (count, mean, sd).
fn varmass(summary: &Value, name: &str) -> (f64, f64, f64) {
    let s = &summary["outputs"][name];
    let get = |key: &str| {
        s[key]
            .as_f64()
            .unwrap_or_else(|| panic!("no {key} of {name} in mc_summary.json"))
    };
    (get("count"), get("mean"), get("sd"))
}

/// The z of the difference of the means and of the standard deviations of
/// two independent samples given as (count, mean, sd).
fn z_scores(a: (f64, f64, f64), b: (f64, f64, f64)) -> (f64, f64) {
    let mean_error = (a.2 * a.2 / a.0 + b.2 * b.2 / b.0).sqrt();
    let sd_error = (a.2 * a.2 / (2.0 * (a.0 - 1.0)) + b.2 * b.2 / (2.0 * (b.0 - 1.0))).sqrt();
    ((a.1 - b.1).abs() / mean_error, (a.2 - b.2).abs() / sd_error)
}

#[test]
fn z_scores_combine_the_standard_errors_of_both_samples() {
    // Equal counts and sds: the mean's error is σ√(2/n), the sd's σ/√(n − 1).
    let (z_mean, z_sd) = z_scores((101.0, 10.0, 2.0), (101.0, 10.4, 2.0));
    let expected = 0.4 / (2.0 * (2.0 / 101.0f64).sqrt());
    assert!((z_mean - expected).abs() <= 1e-12 * expected, "{z_mean}");
    assert_eq!(z_sd, 0.0);
    let (_, z_sd) = z_scores((101.0, 0.0, 2.0), (101.0, 0.0, 2.2));
    let sd_error = ((4.0 + 4.84) / 200.0f64).sqrt();
    assert!((z_sd - 0.2 / sd_error).abs() <= 1e-12 * z_sd, "{z_sd}");
}

#[test]
fn calisto_dispersion_agrees_with_rocketpy_monte_carlo_in_apogee_and_landing_point() {
    let path = repository().join("bench/results/rocketpy_mc_calisto/summary.json");
    let reference: Value = serde_json::from_str(&fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(reference["versions"]["rocketpy"], "1.13.0");
    let dir = scratch("mc_rocketpy");
    let file = example("mc-calisto");
    let samples = SAMPLES.to_string();
    let ran = varmass_in(
        &dir,
        &[
            "mc",
            file.to_str().unwrap(),
            "--samples",
            &samples,
            "--threads",
            "2",
            "--out",
            "out",
        ],
    );
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let out = dir.join("out");
    let summary: Value =
        serde_json::from_str(&fs::read_to_string(out.join("mc_summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["failed"].as_u64(),
        Some(0),
        "{}",
        summary["failures"]
    );
    let mut report = String::new();
    let mut worst: f64 = 0.0;
    for (ours, theirs) in [
        ("flight.apogee.height_m", "apogee_agl"),
        ("flight.landing.east_m", "x_impact"),
        ("flight.landing.north_m", "y_impact"),
    ] {
        let a = varmass(&summary, ours);
        let b = rocketpy(&reference, theirs);
        assert_eq!(a.0, SAMPLES as f64, "{ours}: every sample has it");
        let (z_mean, z_sd) = z_scores(a, b);
        worst = worst.max(z_mean).max(z_sd);
        report.push_str(&format!(
            "{ours}: varmass mean {:.3} sd {:.3} (n {}), RocketPy mean {:.3} sd {:.3} (n {}): z {z_mean:.2}, {z_sd:.2}\n",
            a.1, a.2, a.0, b.1, b.2, b.0
        ));
    }
    assert!(
        worst <= MAX_Z,
        "differences beyond {MAX_Z} standard errors:\n{report}"
    );
    for stem in ["mc_histograms", "mc_landing", "mc_running_mean"] {
        for extension in ["svg", "png"] {
            let plot = out.join(format!("{stem}.{extension}"));
            let size = fs::metadata(&plot).map(|m| m.len()).unwrap_or(0);
            assert!(size > 10_000, "{} has {size} bytes", plot.display());
        }
    }
}
