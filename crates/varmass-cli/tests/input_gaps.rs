//! Smaller gaps of the scenario input and the run's outputs: inputs the
//! documentation promises that were refused, refusals that read as wrong,
//! and outputs that were missing or unhelpful.

mod common;

use serde_json::Value;

use common::{place, relative, scratch, varmass_in, Ran};

/// Writes `text` as `s.toml` in a scratch folder and runs `varmass` with
/// `args` followed by the file's name.
fn run_text(tag: &str, text: &str, args: &[&str]) -> Ran {
    let dir = scratch(tag);
    std::fs::write(dir.join("s.toml"), text).unwrap();
    let mut all: Vec<&str> = args.to_vec();
    all.push("s.toml");
    varmass_in(&dir, &all)
}

/// Checks then runs `text` with `--json`, expecting success both times;
/// returns the summary.
fn summary(tag: &str, text: &str) -> Value {
    let checked = run_text(tag, text, &["check"]);
    assert_eq!(checked.code, 0, "check: {}", checked.stderr);
    let ran = run_text(tag, text, &["run", "--json"]);
    assert_eq!(ran.code, 0, "run: {}", ran.stderr);
    serde_json::from_str(&ran.stdout).expect("--json prints JSON")
}

/// The state value `name` of a summary record (an event, `final`).
fn state(record: &Value, name: &str) -> f64 {
    record["state"][name]
        .as_f64()
        .unwrap_or_else(|| panic!("no state {name} in {record}"))
}

/// The event called `name` of a summary.
fn event<'a>(summary: &'a Value, name: &str) -> &'a Value {
    summary["events"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["name"] == name)
        .unwrap_or_else(|| panic!("no event {name} in {summary}"))
}

/// Expects `check` to refuse `text` with exit code 2 at the first `at`,
/// with every one of `needles` in the message.
fn refused(text: &str, at: &str, needles: &[&str]) {
    let (line, column) = place(text, at);
    common::refused_at("gaps-refused", text, line, column, needles);
}

/// A disc on a fixed axis whose tank of 2 kg two constant jets without a
/// duration empty together, at 0.05 + 0.15 = 0.2 kg/s: in 10 s.
const TWO_JETS: &str = r#"[scenario]
kind = "rigid_body"

[rigid_body]
support = { type = "fixed_axis", axis = [0, 0, 1] }
t_end = 50.0
angular_velocity = 1.0

[rigid_body.dry]
mass = 1.0
principal_moments = [0.5, 0.5, 1.0]

[[rigid_body.elements]]
name = "tank"
centre = [0.5, 0, 0]
mass = 2.0

[[rigid_body.streams]]
name = "jet_a"
kind = "expel"
element = "tank"
rate = { law = "constant", rate = 0.05 }
velocity = { relative = [0, -20, 0] }
point = [0.5, 0, 0]

[[rigid_body.streams]]
name = "jet_b"
kind = "expel"
element = "tank"
rate = { law = "constant", rate = 0.15 }
velocity = { relative = [0, 0, 0] }
point = [0.5, 0, 0]
"#;

#[test]
fn two_constant_streams_without_duration_run_until_their_element_is_empty() {
    let s = summary("two-jets", TWO_JETS);
    let empty = event(&s, "tank empty");
    let t = empty["t"].as_f64().unwrap();
    assert!(relative(t, 10.0) < 1e-9, "tank empty at {t} s");
    assert!(state(&s["final"], "m_tank").abs() < 1e-9 * 2.0);
    assert_eq!(s["final"]["t"].as_f64(), Some(50.0));
}

/// A 1-D particle of 1 kg at 10 m/s sweeping up mass at rest at a constant
/// 0.5 kg/s with no reservoir and no duration: unlimited, so at t = 10 s
/// m = 6 kg and (momentum conserved) v = 10 / 6 m/s.
const SWEEP: &str = r#"[scenario]
kind = "particle"

[particle]
mass = 1.0
velocity = 10.0
t_end = 10.0

[[particle.streams]]
name = "sweep"
kind = "absorb"
rate = { law = "constant", rate = 0.5 }
velocity = { absolute = 0.0 }
"#;

#[test]
fn an_absorbed_constant_stream_without_reservoir_or_duration_is_unlimited() {
    let s = summary("sweep", SWEEP);
    let last = &s["final"];
    assert_eq!(last["t"].as_f64(), Some(10.0));
    assert!(relative(state(last, "m"), 6.0) < 1e-12);
    assert!(relative(state(last, "transferred_sweep"), 5.0) < 1e-12);
    assert!(relative(state(last, "v"), 10.0 / 6.0) < 1e-9);
    assert!(s["events"].as_array().unwrap().is_empty(), "{s}");
}
