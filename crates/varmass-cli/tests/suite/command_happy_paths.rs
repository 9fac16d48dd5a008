//! Issue 4: the happy paths of `run`, `check`, `examples` and `bench`, the
//! output folder and its atomic replacement, and `--help` on every command.

use crate::common;

use std::f64::consts::PI;
use std::fs;

use crate::common::{example, relative, scratch, varmass, varmass_in};
use serde_json::Value;

fn run_json(name: &str) -> Value {
    let path = example(name);
    let ran = varmass(&["run", path.to_str().unwrap(), "--json"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    serde_json::from_str(&ran.stdout).expect("--json prints JSON")
}

fn number(v: &Value, pointer: &str) -> f64 {
    v.pointer(pointer)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("{pointer} missing in {v}"))
}

#[test]
fn oscillator_matches_its_closed_form() {
    let s = run_json("ode-oscillator");
    assert_eq!(s["scenario"], "harmonic oscillator");
    assert_eq!(s["final"]["stop"], "end_time");
    assert!(relative(number(&s, "/final/state/x"), 20f64.cos()) < 1e-9);
    assert!(relative(number(&s, "/final/state/v"), -2.0 * 20f64.sin()) < 1e-9);
    assert!(relative(number(&s, "/final/diagnostics/energy"), 2.0) < 1e-9);
    let events = s["events"].as_array().unwrap();
    assert_eq!(events.len(), 6);
    let mut previous = 0.0;
    for (k, e) in events.iter().enumerate() {
        let t = e["t"].as_f64().unwrap();
        assert!(t > previous, "events in time order");
        previous = t;
        let (name, want) = if k % 2 == 0 {
            ("falling_zero", PI / 4.0 + PI * (k / 2) as f64)
        } else {
            ("lowest_point", PI / 2.0 + PI * (k / 2) as f64)
        };
        assert_eq!(e["name"], name);
        assert!(relative(t, want) < 1e-9, "{name} at {t}, expected {want}");
    }
    let stats = &s["stats"];
    assert!(stats["rhs_evals"].as_u64().unwrap() > 0);
    assert!(stats["steps_accepted"].as_u64().unwrap() > 0);
    assert!(stats["steps_rejected"].as_u64().is_some());
}

#[test]
fn raindrop_matches_its_closed_form() {
    let s = run_json("ode-raindrop");
    let (g, tau, m0) = (9.81, 2.0, 1e-6);
    let one_plus_s: f64 = 1.0 + 10.0 / tau;
    let v = g * tau / 4.0 * (one_plus_s - one_plus_s.powi(-3));
    let x = g * tau * tau / 4.0 * (one_plus_s.powi(2) / 2.0 + one_plus_s.powi(-2) / 2.0 - 1.0);
    assert!(relative(number(&s, "/final/state/v"), v) < 1e-9);
    assert!(relative(number(&s, "/final/state/x"), x) < 1e-9);
    assert!(relative(number(&s, "/final/state/m"), m0 * one_plus_s.powi(3)) < 1e-9);
    assert_eq!(s["events"][0]["name"], "doubled");
    let doubled = tau * (2f64.cbrt() - 1.0);
    assert!(relative(number(&s, "/events/0/t"), doubled) < 1e-9);
}

#[test]
fn tsiolkovsky_burn_stops_at_burnout_on_the_closed_form() {
    let s = run_json("ode-tsiolkovsky-burn");
    let (g, w, alpha, full, dry): (f64, f64, f64, f64, f64) = (9.81, 2000.0, 0.05, 1000.0, 250.0);
    let t_b = (full / dry).ln() / alpha;
    assert_eq!(s["final"]["stop"], "burnout");
    assert_eq!(s["events"][0]["name"], "burnout");
    assert!(relative(number(&s, "/final/t"), t_b) < 1e-9);
    assert!(
        relative(
            number(&s, "/final/state/v"),
            w * (full / dry).ln() - g * t_b
        ) < 1e-9
    );
    assert!(
        relative(
            number(&s, "/final/state/x"),
            (alpha * w - g) * t_b * t_b / 2.0
        ) < 1e-9
    );
    assert!(relative(number(&s, "/final/state/m"), dry) < 1e-9);
}

#[test]
fn run_prints_a_text_summary() {
    let path = example("ode-tsiolkovsky-burn");
    let ran = varmass(&["run", path.to_str().unwrap()]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(
        ran.stdout.contains("burnout  t = 27.72588722 s"),
        "{}",
        ran.stdout
    );
    assert!(ran.stdout.contains("final (burnout)"), "{}", ran.stdout);
    assert!(
        ran.stdout.contains("right-hand-side evaluations"),
        "{}",
        ran.stdout
    );
}

#[test]
fn tolerance_overrides_change_the_work() {
    let path = example("ode-oscillator");
    let file = path.to_str().unwrap();
    let tight = varmass(&["run", file, "--json"]);
    let loose = varmass(&["run", file, "--json", "--rtol", "1e-4", "--atol", "1e-4"]);
    let evals = |text: &str| -> u64 {
        let v: Value = serde_json::from_str(text).unwrap();
        v["stats"]["rhs_evals"].as_u64().unwrap()
    };
    assert!(evals(&loose.stdout) < evals(&tight.stdout));
    let bad = varmass(&["run", file, "--rtol", "-1"]);
    assert_eq!(bad.code, 2, "{}", bad.stderr);
}

#[test]
fn out_writes_trajectory_summary_and_plots() {
    let dir = scratch("out");
    let path = example("ode-oscillator");
    let ran = varmass_in(&dir, &["run", path.to_str().unwrap(), "--out", "result"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let out = dir.join("result");
    let csv = fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("t [s],x [m],v [m/s],energy [J/kg]"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > 50);
    assert_eq!(rows[0], [0.0, 1.0, 0.0, 2.0]);
    let last = rows.last().unwrap();
    assert_eq!(last[0], 10.0);
    assert!(relative(last[1], 20f64.cos()) < 1e-9);
    for row in &rows {
        assert!(
            relative(row[1], (2.0 * row[0]).cos()).min((row[1] - (2.0 * row[0]).cos()).abs())
                < 1e-9
        );
    }
    let summary: Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["final"]["stop"], "end_time");
    let png = fs::read(out.join("plot.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let svg = fs::read_to_string(out.join("plot.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("falling_zero") && svg.contains("x [m]"));
    let leftovers: Vec<_> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n != "result")
        .collect();
    assert!(
        leftovers.is_empty(),
        "temporary folders left: {leftovers:?}"
    );
}

#[test]
fn an_existing_output_folder_is_replaced_whole() {
    let dir = scratch("replace");
    let out = dir.join("result");
    let first = example("ode-oscillator");
    let ran = varmass_in(&dir, &["run", first.to_str().unwrap(), "--out", "result"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(out.join("plot.svg").exists());
    let path = example("ode-tsiolkovsky-burn");
    let ran = varmass_in(&dir, &["run", path.to_str().unwrap(), "--out", "result"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let summary = fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("burnout"));
    assert!(!summary.contains("harmonic oscillator"));
    assert_eq!(
        fs::read_dir(&dir).unwrap().count(),
        1,
        "only the output folder remains"
    );
}

#[test]
fn a_failed_run_leaves_the_old_output_untouched() {
    let dir = scratch("failed");
    let out = dir.join("result");
    let first = example("ode-oscillator");
    let ran = varmass_in(&dir, &["run", first.to_str().unwrap(), "--out", "result"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let before = fs::read_to_string(out.join("summary.json")).unwrap();
    let scenario = dir.join("blowup.toml");
    fs::write(
        &scenario,
        "[scenario]\nkind = \"ode\"\n[ode]\nvariables = [\"x\"]\ninitial = [1.0]\nrhs = [\"x^2\"]\nspan = [0.0, 2.0]\n",
    )
    .unwrap();
    let ran = varmass_in(&dir, &["run", "blowup.toml", "--out", "result"]);
    assert_eq!(ran.code, 1, "{}", ran.stderr);
    assert_eq!(
        fs::read_to_string(out.join("summary.json")).unwrap(),
        before
    );
    assert_eq!(
        fs::read_dir(&dir).unwrap().count(),
        2,
        "no temporary folder is left"
    );
}

#[test]
fn an_unrelated_folder_is_not_replaced() {
    let dir = scratch("unrelated");
    let out = dir.join("photos");
    fs::create_dir_all(&out).unwrap();
    fs::write(out.join("holiday.jpg"), "precious").unwrap();
    let path = example("ode-oscillator");
    let ran = varmass_in(&dir, &["run", path.to_str().unwrap(), "--out", "photos"]);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert!(
        ran.stderr.contains("refusing to replace it"),
        "{}",
        ran.stderr
    );
    assert_eq!(
        fs::read_to_string(out.join("holiday.jpg")).unwrap(),
        "precious"
    );
}

#[test]
fn check_validates_without_running() {
    let path = example("ode-raindrop");
    let ran = varmass(&["check", path.to_str().unwrap()]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(
        ran.stdout
            .contains("ok: \"raindrop\" (ode), state (x, v, m)"),
        "{}",
        ran.stdout
    );
}

#[test]
fn examples_are_listed_and_printed_verbatim() {
    let ran = varmass(&["examples"]);
    assert_eq!(ran.code, 0);
    for entry in fs::read_dir(common::repository().join("examples")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let name = path.file_stem().unwrap().to_str().unwrap().to_string();
            assert!(ran.stdout.contains(&name), "{name} is not listed");
            let printed = varmass(&["examples", &name]);
            assert_eq!(printed.code, 0);
            assert_eq!(printed.stdout, fs::read_to_string(&path).unwrap());
        }
    }
    let missing = varmass(&["examples", "ode-oscilator"]);
    assert_eq!(missing.code, 2);
    assert!(
        missing.stderr.contains("did you mean `ode-oscillator`?"),
        "{}",
        missing.stderr
    );
}

#[test]
fn every_bundled_example_checks_and_runs() {
    for entry in fs::read_dir(common::repository().join("examples")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let file = path.to_str().unwrap();
            assert_eq!(varmass(&["check", file]).code, 0, "{file}");
            let ran = varmass(&["run", file, "--json"]);
            assert_eq!(ran.code, 0, "{file}: {}", ran.stderr);
        }
    }
}

#[test]
fn help_of_every_command_has_an_example() {
    for command in [
        vec!["--help"],
        vec!["run", "--help"],
        vec!["check", "--help"],
        vec!["examples", "--help"],
        vec!["bench", "--help"],
    ] {
        let ran = varmass(&command);
        assert_eq!(ran.code, 0, "{command:?}");
        assert!(
            ran.stdout.contains("Example"),
            "{command:?}: {}",
            ran.stdout
        );
        assert!(ran.stdout.contains("varmass "), "{command:?}");
    }
}

#[test]
fn bench_prints_times_per_solve_and_evaluations() {
    let path = example("ode-tsiolkovsky-burn");
    let ran = varmass(&[
        "bench",
        path.to_str().unwrap(),
        "--repeat",
        "40",
        "--batches",
        "4",
    ]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let v: Value = serde_json::from_str(&ran.stdout).unwrap();
    for clock in ["cpu_s", "wall_s"] {
        let (lo, mid, hi) = (
            number(&v, &format!("/{clock}/min")),
            number(&v, &format!("/{clock}/median")),
            number(&v, &format!("/{clock}/max")),
        );
        assert!(
            lo > 0.0 && lo <= mid && mid <= hi,
            "{clock}: {lo} {mid} {hi}"
        );
    }
    let run = run_json("ode-tsiolkovsky-burn");
    assert_eq!(
        v["rhs_evals"], run["stats"]["rhs_evals"],
        "the same solve as `run`"
    );
    assert_eq!(v["repeat"], 40);
    assert_eq!(v["batches"], 4);
}

#[test]
fn grid_samples_end_at_the_final_point() {
    let dir = scratch("grid");
    let text = fs::read_to_string(example("ode-tsiolkovsky-burn")).unwrap()
        + "\n[output]\ngrid_step = 0.5\nplot = [\"x\"]\nplot_formats = [\"png\"]\n";
    fs::write(dir.join("grid.toml"), text).unwrap();
    let ran = varmass_in(&dir, &["run", "grid.toml", "--out", "out"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let csv = fs::read_to_string(dir.join("out/trajectory.csv")).unwrap();
    let times: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(times.len(), 57);
    for (k, t) in times[..56].iter().enumerate() {
        assert!((t - 0.5 * k as f64).abs() <= 1e-12 * 28.0, "{t}");
    }
    assert!(relative(*times.last().unwrap(), 4f64.ln() / 0.05) < 1e-9);
    assert!(dir.join("out/plot.png").exists() && !dir.join("out/plot.svg").exists());
}
