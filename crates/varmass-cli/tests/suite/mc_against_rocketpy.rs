//! `examples/mc-calisto.toml` (Calisto with the stochastic inputs of
//! RocketPy's MonteCarlo) against RocketPy 1.13.0's MonteCarlo of the same
//! inputs, stored in `bench/results/rocketpy_mc_calisto/summary.json` (made
//! by `bench/rocketpy_mc_calisto.py`): the mean and the standard deviation
//! of the apogee and of the landing point agree within their combined
//! standard errors. The standard error of a mean is σ/√n, of a standard
//! deviation σ/√(2(n − 1)) (a normal's); the two runs are independent, so a
//! difference's standard error is the root of the sum of their squares, and
//! a z of at most 3 is asked. Sharper, flight by flight: the slope of the
//! landing point's north on the rail's inclination, and of its east on the
//! heading (least squares, with their standard errors), agree the same
//! way; RocketPy's flown inclinations are replayed from its seed
//! (`flown_inclination.csv`, as its inputs log holds a later draw). The same
//! run's plots are checked to be written.

use std::fs;
use std::path::Path;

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

/// The columns `names` of the CSV file at `path` (no quoted cells), as
/// numbers, one vector per name.
fn csv_columns(path: &Path, names: &[&str]) -> Vec<Vec<f64>> {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at: Vec<usize> = names
        .iter()
        .map(|n| {
            header
                .iter()
                .position(|h| h == n)
                .unwrap_or_else(|| panic!("no column {n} in {}", path.display()))
        })
        .collect();
    let mut columns = vec![Vec::new(); names.len()];
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        for (column, &i) in columns.iter_mut().zip(&at) {
            column.push(cells[i].parse::<f64>().unwrap());
        }
    }
    columns
}

/// The least-squares slope of `y` on `x` and its standard error.
fn slope(x: &[f64], y: &[f64]) -> (f64, f64) {
    let count = x.len() as f64;
    let mean_x = x.iter().sum::<f64>() / count;
    let mean_y = y.iter().sum::<f64>() / count;
    let squares: f64 = x.iter().map(|v| (v - mean_x).powi(2)).sum();
    let products: f64 = x
        .iter()
        .zip(y)
        .map(|(u, v)| (u - mean_x) * (v - mean_y))
        .sum();
    let slope = products / squares;
    let residuals: f64 = x
        .iter()
        .zip(y)
        .map(|(u, v)| (v - mean_y - slope * (u - mean_x)).powi(2))
        .sum();
    (slope, (residuals / (count - 2.0) / squares).sqrt())
}

#[test]
fn slope_of_points_on_a_line_is_exact_with_no_error() {
    let x = [1.0, 2.0, 4.0, 7.0];
    let y: Vec<f64> = x.iter().map(|v| 3.0 - 2.5 * v).collect();
    let (b, error) = slope(&x, &y);
    assert!(
        (b + 2.5).abs() <= 1e-14 * 2.5 && error <= 1e-14,
        "{b} {error}"
    );
    // Scatter about the line: y = x + (+1, −1, −1, +1) on x = 0, 1, 2, 3
    // gives the slope 1, residual variance 4/2, Sxx 5: error √(2/5).
    let (b, error) = slope(&[0.0, 1.0, 2.0, 3.0], &[1.0, 0.0, 1.0, 4.0]);
    assert!((b - 1.0).abs() <= 1e-14 && (error - 0.4f64.sqrt()).abs() <= 1e-14);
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
    let results = repository().join("bench/results/rocketpy_mc_calisto");
    let theirs = csv_columns(
        &results.join("flights.csv"),
        &["heading", "x_impact", "y_impact"],
    );
    let flown = csv_columns(
        &results.join("flown_inclination.csv"),
        &["inclination_flown"],
    );
    let ours = csv_columns(
        &out.join("samples.csv"),
        &[
            "rocket_flight.rail.inclination",
            "rocket_flight.rail.heading",
            "flight.landing.east_m",
            "flight.landing.north_m",
        ],
    );
    for (what, a, b) in [
        (
            "landing north per degree of inclination",
            slope(&ours[0], &ours[3]),
            slope(&flown[0], &theirs[2]),
        ),
        (
            "landing east per degree of heading",
            slope(&ours[1], &ours[2]),
            slope(&theirs[0], &theirs[1]),
        ),
    ] {
        let z = (a.0 - b.0).abs() / a.1.hypot(b.1);
        worst = worst.max(z);
        report.push_str(&format!(
            "{what}: varmass {:.3} ± {:.3} m, RocketPy {:.3} ± {:.3} m: z {z:.2}\n",
            a.0, a.1, b.0, b.1
        ));
    }
    eprint!("{report}");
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
