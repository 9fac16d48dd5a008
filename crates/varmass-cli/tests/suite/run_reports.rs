//! Issue 4 (review): what a run reports. `--json` and `--out`'s
//! summary.json describe the same solve (a `grid_step`'s dense-output
//! evaluations counted in both); an `[[events]]` entry `at` the start time
//! fires, once, and one outside the time span never does; a burn law that
//! ends with propellant left still gives `burnout`, with a note saying how
//! much was left.

use std::fs;

use crate::common::{example, relative, scratch, varmass_in};
use serde_json::Value;

fn json(text: &str) -> Value {
    serde_json::from_str(text).expect("JSON")
}

#[test]
fn json_and_out_report_the_same_run() {
    for name in [
        "tsiolkovsky-vertical",
        "two-stage",
        "ode-oscillator",
        "drum-rope",
    ] {
        let dir = scratch("same-run");
        let path = example(name);
        let path = path.to_str().unwrap();
        let alone = varmass_in(&dir, &["run", path, "--json"]);
        assert_eq!(alone.code, 0, "{}", alone.stderr);
        let with_out = varmass_in(&dir, &["run", path, "--json", "--out", "out"]);
        assert_eq!(with_out.code, 0, "{}", with_out.stderr);
        let written = fs::read_to_string(dir.join("out/summary.json")).unwrap();
        assert_eq!(json(&alone.stdout), json(&with_out.stdout), "{name}");
        assert_eq!(json(&alone.stdout), json(&written), "{name}");
        let text = varmass_in(&dir, &["run", path]);
        let evals = json(&alone.stdout)["stats"]["rhs_evals"].as_u64().unwrap();
        assert!(
            text.stdout
                .contains(&format!("solver: {evals} right-hand-side evaluations")),
            "{name}: {}",
            text.stdout
        );
    }
}

/// The events of `text` run with `--json`: (name, t).
fn events(tag: &str, text: &str) -> (Vec<(String, f64)>, Value) {
    let dir = scratch(tag);
    fs::write(dir.join("s.toml"), text).unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml", "--json"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let summary = json(&ran.stdout);
    let list = summary["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e["name"].as_str().unwrap().to_string(),
                e["t"].as_f64().unwrap(),
            )
        })
        .collect();
    (list, summary)
}

const AT_EVENTS: &str = "[[events]]\nname = \"start\"\nat = 0.0\n[[events]]\nname = \"before\"\nat = -1.0\n[[events]]\nname = \"after\"\nat = 3.0\n[[events]]\nname = \"end\"\nat = 2.0\n";

#[test]
fn an_event_at_the_start_fires_once_and_one_outside_never() {
    let ode = format!("[scenario]\nkind = \"ode\"\n[ode]\nvariables = [\"x\"]\ninitial = [1.0]\nrhs = [\"-x\"]\nspan = [0.0, 2.0]\n{AT_EVENTS}");
    let particle = format!("[scenario]\nkind = \"particle\"\n[particle]\nmass = 1.0\nvelocity = 1.0\nt_end = 2.0\n{AT_EVENTS}");
    let rocket = format!("[scenario]\nkind = \"rocket\"\n[rocket]\nt_end = 2.0\n[[rocket.stages]]\ndry_mass = 1.0\npropellant = 1.0\nexhaust_speed = 100.0\nburn = {{ law = \"constant\", duration = 1.0 }}\n{AT_EVENTS}");
    for (kind, text) in [("ode", &ode), ("particle", &particle), ("rocket", &rocket)] {
        let (list, _) = events(kind, text);
        let names: Vec<&str> = list.iter().map(|(n, _)| n.as_str()).collect();
        let expected: &[&str] = if kind == "rocket" {
            &["start", "burnout", "end"]
        } else {
            &["start", "end"]
        };
        assert_eq!(names, expected, "{kind}");
        assert_eq!(list[0].1, 0.0, "{kind}");
        assert_eq!(list.last().unwrap().1, 2.0, "{kind}");
    }
    // A terminal event at the start ends the run there, before any step.
    let stop = ode.replace("at = 0.0\n", "at = 0.0\nterminal = true\n");
    let (list, summary) = events("stop", &stop);
    assert_eq!(list, vec![("start".to_string(), 0.0)]);
    assert_eq!(summary["final"]["stop"], "start");
    assert_eq!(summary["final"]["t"], 0.0);
    assert_eq!(summary["final"]["state"]["x"], 1.0);
    let stop = particle.replace("at = 0.0\n", "at = 0.0\nterminal = true\n");
    let (list, summary) = events("stop-particle", &stop);
    assert_eq!(list, vec![("start".to_string(), 0.0)]);
    assert_eq!(summary["final"]["t"], 0.0);
}

#[test]
fn an_exponential_burn_gets_no_propellant_left_note() {
    // Coarse fixed RK4 steps leave the integrated burnt mass 12.6 g short
    // of the 750 kg at the closed-form burnout time; that is integration
    // error, not propellant left by a law that ended first (an exponential
    // law has no end of its own), so no note (found in review).
    let text = "[scenario]\nkind = \"rocket\"\n[rocket]\nt_end = 100.0\nstop_on = [\"burnout\"]\n[[rocket.stages]]\ndry_mass = 250.0\npropellant = 750.0\nexhaust_speed = 2000.0\nburn = { law = \"exponential\", alpha = 0.05 }\n[integrator]\nmethod = \"rk4\"\nstep = 5.0\n";
    let (list, summary) = events("exponential-left", text);
    assert_eq!(list.len(), 1);
    assert_eq!(list[0].0, "burnout");
    assert!(
        relative(list[0].1, 4f64.ln() / 0.05) < 1e-14,
        "{}",
        list[0].1
    );
    let burnt = summary["events"][0]["state"]["transferred_stage1"]
        .as_f64()
        .unwrap();
    assert!(
        750.0 - burnt > 1e-9 * 750.0,
        "the case needs a shortfall: {burnt}"
    );
    let notes = summary["notes"].as_array().map(Vec::len).unwrap_or(0);
    assert_eq!(notes, 0, "{}", summary["notes"]);
}

#[test]
fn propellant_left_at_burnout_is_noted() {
    // A thrust curve of 5 kN for 10 s at c = 1000 m/s burns 50 of 100 kg.
    let text = "[scenario]\nkind = \"rocket\"\n[rocket]\nt_end = 100.0\nstop_on = [\"burnout\"]\n[[rocket.stages]]\ndry_mass = 100.0\npropellant = 100.0\nexhaust_speed = 1000.0\nburn = { law = \"thrust\", times = [0.0, 10.0], thrust = [5000.0, 5000.0] }\n";
    let (list, summary) = events("left", text);
    assert_eq!(list, vec![("burnout".to_string(), 10.0)]);
    let moved = summary["final"]["state"]["transferred_stage1"]
        .as_f64()
        .unwrap();
    assert!(relative(moved, 50.0) < 1e-9, "{moved}");
    let notes = summary["notes"].as_array().expect("notes");
    assert_eq!(notes.len(), 1);
    let note = notes[0].as_str().unwrap();
    assert!(
        note.contains("`stage1` still held 50 kg of its 100 kg"),
        "{note}"
    );
    let dir = scratch("left-text");
    fs::write(dir.join("s.toml"), text).unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml"]);
    assert!(
        ran.stdout.contains("note: at burnout (t = 10 s)"),
        "{}",
        ran.stdout
    );
    // A burn that empties the stage has no note.
    let (_, summary) = events(
        "no-left",
        &text.replace("5000.0, 5000.0", "10000.0, 10000.0"),
    );
    assert!(summary.get("notes").is_none(), "{summary}");
}

#[test]
fn non_finite_diagnostics_are_written_as_they_are_in_text_and_csv_and_null_in_json() {
    let text = r#"[scenario]
name = "non-finite"
kind = "ode"

[ode]
variables = ["x"]
initial = [1.0]
rhs = ["-x"]
span = [0.0, 1.0]

[diagnostics]
up = { formula = "1 / 0", unit = "1" }
down = { formula = "-1 / 0", unit = "1" }
neither = { formula = "0 / 0", unit = "1" }
"#;
    let dir = scratch("non-finite");
    fs::write(dir.join("s.toml"), text).unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml", "--out", "out"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(
        ran.stdout
            .contains("up = inf 1, down = -inf 1, neither = NaN 1"),
        "{}",
        ran.stdout
    );
    let summary = json(&fs::read_to_string(dir.join("out/summary.json")).unwrap());
    for name in ["up", "down", "neither"] {
        assert!(summary["final"]["diagnostics"][name].is_null(), "{name}");
    }
    let csv = fs::read_to_string(dir.join("out/trajectory.csv")).unwrap();
    let first = csv.lines().nth(1).unwrap();
    assert!(first.ends_with(",inf,-inf,NaN"), "{first}");
}
