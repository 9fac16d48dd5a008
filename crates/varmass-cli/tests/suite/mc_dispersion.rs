//! Issue 11: `varmass mc`, Monte Carlo dispersion by `[[dispersion]]`.
//! The bundled `mc-tsiolkovsky` against its closed forms (statistics within
//! their standard errors, and every sample's burnout speed w ln 4); the same
//! seed gives byte-identical outputs on 1 and 2 threads; a sample draws the
//! same values whatever the number of samples; a failing sample is recorded
//! and the others go on; a dispersion of zero width is the plain run; bad
//! dispersions are refused at their place with nothing written; a Ctrl-C
//! keeps the samples done.

use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

use crate::common::{example, place, position, relative, scratch, varmass_in, Scratch};

/// The table as rows of cells (no cell of these tests holds a comma).
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&fs::read_to_string(dir.join("mc_summary.json")).unwrap()).unwrap()
}

/// Runs `mc` on `file` in a fresh folder with `args`, into `out`; expects success.
fn mc(tag: &str, file: &Path, args: &[&str]) -> Scratch {
    let dir = scratch(tag);
    let mut all = vec!["mc", file.to_str().unwrap(), "--out", "out"];
    all.extend_from_slice(args);
    let ran = varmass_in(&dir, &all);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(ran.stdout.contains("monte carlo:"), "{}", ran.stdout);
    dir
}

#[test]
fn mc_tsiolkovsky_matches_its_closed_forms_within_standard_errors() {
    let samples = 2000.0f64;
    let dir = mc(
        "closed",
        &example("mc-tsiolkovsky"),
        &["--samples", "2000", "--seed", "3", "--threads", "2"],
    );
    let s = summary(&dir.join("out"));
    assert_eq!(s["kind"], "monte_carlo");
    assert_eq!(
        (s["completed"].as_u64(), s["failed"].as_u64()),
        (Some(2000), Some(0))
    );
    let ln4 = 4f64.ln();
    let stat = |name: &str, key: &str| s["outputs"][name][key].as_f64().unwrap();
    // v_f = w ln 4 with w ~ N(2000, 20): normal, mean 2000 ln 4, sd 20 ln 4.
    let (mean, sd) = (2000.0 * ln4, 20.0 * ln4);
    assert!((stat("burnout.v", "mean") - mean).abs() < 4.0 * stat("burnout.v", "standard_error"));
    let sd_error = sd / (2.0 * samples).sqrt();
    assert!((stat("burnout.v", "sd") - sd).abs() < 4.0 * sd_error);
    assert!(relative(stat("burnout.v", "standard_error"), sd / samples.sqrt()) < 0.05);
    assert!(relative(stat("burnout.v", "nominal"), mean) < 1e-12);
    // t_f = ln 4 / alpha with alpha ~ U(0.04, 0.06).
    let (a, b) = (0.04f64, 0.06f64);
    let inverse_mean = (b / a).ln() / (b - a);
    let t_mean = ln4 * inverse_mean;
    let t_sd = ln4 * (1.0 / (a * b) - inverse_mean * inverse_mean).sqrt();
    assert!((stat("burnout.t", "mean") - t_mean).abs() < 4.0 * stat("burnout.t", "standard_error"));
    assert!(relative(stat("burnout.t", "sd"), t_sd) < 0.06);
    // The inputs' own statistics.
    let w = &s["inputs"][0];
    assert_eq!(w["key"], "parameters.w");
    let w_mean = w["statistics"]["mean"].as_f64().unwrap();
    assert!((w_mean - 2000.0).abs() < 4.0 * w["statistics"]["standard_error"].as_f64().unwrap());
    // Every sample: its burnout speed is its own w ln 4, its time ln 4 / alpha.
    let (header, rows) = table(&dir.join("out/samples.csv"));
    assert_eq!(rows.len(), 2000);
    let (iw, ia) = (
        column(&header, "parameters.w"),
        column(&header, "parameters.alpha"),
    );
    let (iv, it) = (
        column(&header, "burnout.v [m/s]"),
        column(&header, "burnout.t [s]"),
    );
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0], k.to_string());
        let value = |i: usize| row[i].parse::<f64>().unwrap();
        assert!(relative(value(iv), value(iw) * ln4) < 1e-9, "sample {k}");
        assert!(relative(value(it), ln4 / value(ia)) < 1e-9, "sample {k}");
        assert!((0.04..=0.06).contains(&value(ia)));
    }
}

#[test]
fn mc_same_seed_gives_identical_outputs_on_one_and_two_threads() {
    let file = example("mc-tsiolkovsky");
    let one = mc(
        "one",
        &file,
        &["--samples", "300", "--seed", "11", "--threads", "1"],
    );
    let two = mc(
        "two",
        &file,
        &["--samples", "300", "--seed", "11", "--threads", "2"],
    );
    let csv = |d: &Scratch| fs::read(d.join("out/samples.csv")).unwrap();
    let json = |d: &Scratch| fs::read(d.join("out/mc_summary.json")).unwrap();
    assert_eq!(csv(&one), csv(&two));
    assert_eq!(json(&one), json(&two));
    // Another seed draws other values.
    let other = mc(
        "other",
        &file,
        &["--samples", "300", "--seed", "12", "--threads", "2"],
    );
    assert_ne!(csv(&one), csv(&other));
    // A sample draws the same values in a shorter run: the first 100 rows.
    let short = mc(
        "short",
        &file,
        &["--samples", "100", "--seed", "11", "--threads", "2"],
    );
    let text = String::from_utf8(csv(&one)).unwrap();
    let first: Vec<&str> = text.lines().take(101).collect();
    let short_text = String::from_utf8(csv(&short)).unwrap();
    assert_eq!(short_text.lines().collect::<Vec<_>>(), first);
}

#[test]
fn mc_records_a_failing_sample_and_goes_on() {
    // A dry mass of 250 +- 400 kg: negative draws are refused by the kind.
    let dir = scratch("failing");
    let text = fs::read_to_string(example("mc-tsiolkovsky")).unwrap()
        + "\n[[dispersion]]\nkey = \"parameters.dry\"\ndistribution = \"normal\"\nsd = 400.0\n";
    fs::write(dir.join("s.toml"), text).unwrap();
    let ran = varmass_in(&dir, &["mc", "s.toml", "--samples", "200", "--out", "out"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let s = summary(&dir.join("out"));
    let failed = s["failed"].as_u64().unwrap();
    assert!(failed > 10 && failed < 190, "{failed} failed");
    assert_eq!(s["succeeded"].as_u64().unwrap() + failed, 200);
    let (header, rows) = table(&dir.join("out/samples.csv"));
    let (idry, ifail, iv) = (
        column(&header, "parameters.dry"),
        column(&header, "failure"),
        column(&header, "burnout.v [m/s]"),
    );
    let mut counted = 0;
    for row in &rows {
        let dry: f64 = row[idry].parse().unwrap();
        if row[ifail].is_empty() {
            assert!(!row[iv].is_empty());
        } else {
            counted += 1;
            assert!(row[iv].is_empty());
            assert!(dry <= 0.0 || dry + 750.0 <= 0.0, "{dry}: {}", row[ifail]);
        }
    }
    assert_eq!(counted, failed);
    let reason = s["failures"][0]["reason"].as_str().unwrap();
    assert!(reason.starts_with("bad input: "), "{reason}");
    assert_eq!(
        s["outputs"]["burnout.v"]["count"].as_u64(),
        Some(200 - failed)
    );
    assert!(ran.stdout.contains("failed: sample"), "{}", ran.stdout);
}

#[test]
fn mc_of_zero_width_is_the_plain_run() {
    let dir = scratch("zero");
    let text = fs::read_to_string(example("mc-tsiolkovsky"))
        .unwrap()
        .replace("sd = 20.0 ", "sd = 0.0 ")
        .replace("low = 0.04 ", "low = 0.0499999 ")
        .replace("high = 0.06 ", "high = 0.0500001 ");
    fs::write(dir.join("s.toml"), &text).unwrap();
    let run = varmass_in(&dir, &["run", "s.toml", "--json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let run: Value = serde_json::from_str(&run.stdout).unwrap();
    let ran = varmass_in(&dir, &["mc", "s.toml", "--samples", "5", "--out", "out"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let s = summary(&dir.join("out"));
    // The nominal column is the plain run, bit for bit.
    for name in ["x", "v", "m"] {
        assert_eq!(
            s["outputs"][format!("final.{name}")]["nominal"],
            run["final"]["state"][name]
        );
    }
    // sd = 0: every sample draws the mean exactly.
    let (header, rows) = table(&dir.join("out/samples.csv"));
    let iw = column(&header, "parameters.w");
    assert!(rows.iter().all(|r| r[iw] == "2000"));
}

/// Writes `text` as `s.toml`, runs `mc` (and `check`) on it, and expects exit
/// 2 at the place of `needle` with every one of `needles` in the message,
/// and nothing written: an existing previous output stays as it was.
fn refused(tag: &str, text: &str, needle: &str, needles: &[&str]) {
    let dir = scratch(tag);
    fs::write(dir.join("s.toml"), text).unwrap();
    let (line, column) = place(text, needle);
    let before = mc("before", &example("mc-tsiolkovsky"), &["--samples", "3"]);
    let out = before.join("out");
    let old = fs::read(out.join("samples.csv")).unwrap();
    for command in ["check", "mc"] {
        let mut args = vec![command, "s.toml"];
        if command == "mc" {
            args.extend(["--samples", "10", "--out", out.to_str().unwrap()]);
        }
        let ran = varmass_in(&dir, &args);
        assert_eq!(ran.code, 2, "{command}: {}", ran.stderr);
        assert_eq!(position(&ran.stderr), (line, column), "{}", ran.stderr);
        for n in needles {
            assert!(ran.stderr.contains(n), "expected {n:?} in {}", ran.stderr);
        }
        assert!(!ran.stderr.contains("panicked"), "{}", ran.stderr);
    }
    assert_eq!(fs::read(out.join("samples.csv")).unwrap(), old);
}

fn with_entry(entry: &str) -> String {
    let base = fs::read_to_string(example("tsiolkovsky-free")).unwrap();
    format!("{base}\n[[dispersion]]\n{entry}")
}

#[test]
fn mc_refuses_bad_dispersions_at_their_place() {
    refused(
        "missing",
        &with_entry("key = \"parameters.ww\"\ndistribution = \"normal\"\nsd = 1.0\n"),
        "\"parameters.ww\"",
        &["no value `parameters.ww`", "did you mean `parameters.w`?"],
    );
    refused(
        "nearest",
        &with_entry(
            "key = \"particle.stream.0.rate.alpha\"\ndistribution = \"normal\"\nsd = 1.0\n",
        ),
        "\"particle.stream.0",
        &["did you mean `particle.streams[0].rate.alpha`?"],
    );
    refused(
        "negative",
        &with_entry("key = \"parameters.w\"\ndistribution = \"normal\"\nsd = -1.0\n"),
        "-1.0",
        &["standard deviation must not be negative"],
    );
    refused(
        "bounds",
        &with_entry(
            "key = \"parameters.w\"\ndistribution = \"truncated_normal\"\nsd = 10.0\nlow = 2100.0\n",
        ),
        "2100.0",
        &["exclude the mean 2000"],
    );
    refused(
        "formula",
        &with_entry("key = \"particle.mass\"\ndistribution = \"normal\"\nsd = 1.0\n"),
        "\"particle.mass\"",
        &["holds a string, not a number"],
    );
    refused(
        "unknown",
        &with_entry("key = \"parameters.w\"\ndistribution = \"normal\"\nsd = 1.0\nlow = 3.0\n"),
        "low = 3.0",
        &["`low` is not a parameter of a normal distribution"],
    );
    refused(
        "twice",
        &(with_entry("key = \"parameters.w\"\ndistribution = \"normal\"\nsd = 1.0\n")
            + "[[dispersion]]\nkey = \"parameters.w\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 2.0\n"),
        "\"parameters.w\"\ndistribution = \"uniform\"",
        &["already drawn by dispersion entry 1"],
    );
}

#[test]
fn mc_without_dispersion_or_with_bad_arguments_is_bad_input() {
    let dir = scratch("arguments");
    let file = example("tsiolkovsky-free");
    let ran = varmass_in(&dir, &["mc", file.to_str().unwrap(), "--samples", "3"]);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert!(
        ran.stderr.contains("no [[dispersion]] section"),
        "{}",
        ran.stderr
    );
    let file = example("mc-tsiolkovsky");
    for bad in [["--samples", "0"], ["--threads", "0"]] {
        let mut args = vec!["mc", file.to_str().unwrap(), "--samples", "3"];
        args.extend(bad);
        let ran = varmass_in(&dir, &args);
        assert_eq!(ran.code, 2, "{bad:?}: {}", ran.stderr);
    }
}

#[cfg(target_os = "linux")]
#[test]
fn mc_interrupted_keeps_the_samples_done() {
    let dir = scratch("interrupt");
    let child = Command::new(env!("CARGO_BIN_EXE_varmass"))
        .args(["mc", example("mc-tsiolkovsky").to_str().unwrap()])
        .args(["--samples", "5000000", "--threads", "2", "--out", "out"])
        .current_dir(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let table_file = dir.join(format!(".out.varmass-tmp-{}/samples.csv", child.id()));
    let start = Instant::now();
    while fs::metadata(&table_file).map_or(0, |m| m.len()) < 100_000 {
        assert!(start.elapsed() < Duration::from_secs(60), "no rows");
        std::thread::sleep(Duration::from_millis(20));
    }
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("keeping those done"), "{stderr}");
    let s = summary(&dir.join("out"));
    assert_eq!(s["interrupted"], true);
    let completed = s["completed"].as_u64().unwrap();
    assert!(completed > 100 && completed < 5_000_000, "{completed}");
    let (_, rows) = table(&dir.join("out/samples.csv"));
    assert_eq!(rows.len() as u64, completed);
    assert!(rows.iter().enumerate().all(|(k, r)| r[0] == k.to_string()));
}

#[test]
fn mc_has_columns_for_events_the_nominal_run_does_not_reach() {
    // x_f = w (ln 4)^2 / (2 alpha) = 38436 m nominally: `far` (x = 40 km
    // before burnout) is reached only by the samples that burn out beyond it.
    let dir = scratch("unreached");
    let text = fs::read_to_string(example("mc-tsiolkovsky")).unwrap()
        + "\n[[events]]\nname = \"far\"\nwhen = \"x - 40000\"\ndirection = \"rising\"\n";
    fs::write(dir.join("s.toml"), text).unwrap();
    let ran = varmass_in(&dir, &["mc", "s.toml", "--samples", "200", "--out", "out"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let s = summary(&dir.join("out"));
    let far = &s["outputs"]["far.t"];
    assert!(far["nominal"].is_null(), "{far}");
    let count = far["count"].as_u64().unwrap();
    assert!(count > 10 && count < 190, "{count}");
    let (header, rows) = table(&dir.join("out/samples.csv"));
    let (ifar, ix) = (
        column(&header, "far.x [m]"),
        column(&header, "burnout.x [m]"),
    );
    for row in &rows {
        let burnout_x: f64 = row[ix].parse().unwrap();
        assert_eq!(row[ifar].is_empty(), burnout_x < 40000.0, "{burnout_x}");
        if !row[ifar].is_empty() {
            assert!(relative(row[ifar].parse().unwrap(), 40000.0) < 1e-9);
        }
    }
    assert!(s["notes"].as_array().unwrap().is_empty(), "{}", s["notes"]);
}

#[test]
fn mc_choice_writes_the_values_as_the_entry_does_with_their_weights() {
    let dir = scratch("choice");
    let text = fs::read_to_string(example("tsiolkovsky-free")).unwrap()
        + "\n[[dispersion]]\nkey = \"parameters.w\"\ndistribution = \"choice\"\n\
           values = [1900, 2000, 2100]\nweights = [1.0, 2.0, 1.0]\n";
    fs::write(dir.join("s.toml"), text).unwrap();
    let ran = varmass_in(&dir, &["mc", "s.toml", "--samples", "400", "--out", "out"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let (header, rows) = table(&dir.join("out/samples.csv"));
    let (iw, iv) = (
        column(&header, "parameters.w"),
        column(&header, "burnout.v [m/s]"),
    );
    let mut counts = [0usize; 3];
    for row in &rows {
        let w: f64 = row[iw].parse().unwrap();
        let slot = [1900.0, 2000.0, 2100.0].iter().position(|&c| c == w);
        counts[slot.unwrap_or_else(|| panic!("drew {w}"))] += 1;
        let v: f64 = row[iv].parse().unwrap();
        assert!(relative(v, w * 4f64.ln()) < 1e-9, "{w}: {v}");
    }
    for (count, p) in counts.iter().zip([0.25, 0.5, 0.25]) {
        let se = (p * (1.0 - p) / 400.0f64).sqrt();
        assert!((*count as f64 / 400.0 - p).abs() < 4.0 * se, "{counts:?}");
    }
    let s = summary(&dir.join("out"));
    assert_eq!(s["failed"].as_u64(), Some(0));
    assert_eq!(
        s["inputs"][0]["parameters"],
        "1900, 2000, 2100 with weights 1, 2, 1"
    );
}
