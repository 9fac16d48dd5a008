//! Burns too short for the integrator and answers that break a model's
//! invariant: a burn within round-off of its start moves its mass in closed
//! form (theory (V.83)), an event due at the start fires there, and a state
//! that breaks an invariant at an event or at the end is a failure (exit 1,
//! with the time and the state) rather than an answer.

use crate::common::{
    event, number, place, refused_at, relative, run_json_text, scratch, varmass_in,
};

/// A two-stage rocket whose first stage burns its 9 kg in 1e-20 s.
const ROCKET_WITH_AN_INSTANT_FIRST_STAGE: &str = r#"
[scenario]
name = "instant first stage"
kind = "rocket"
[rocket]
dimension = 1
t_end = 10
[[rocket.stages]]
name = "a"
dry_mass = 1
propellant = 9
exhaust_speed = 1000
burn = { law = "constant", duration = 1e-20 }
[[rocket.stages]]
name = "b"
dry_mass = 1
propellant = 1
exhaust_speed = 1000
burn = { law = "constant", duration = 1.0 }
"#;

/// A particle of 4 kg (1 kg dry) expelling 3 kg at 1000 m/s relative, by
/// the rate law `RATE`.
const PARTICLE: &str = r#"
[scenario]
name = "instant burn"
kind = "particle"
[particle]
dimension = 1
mass = 4
dry_mass = 1
t_end = 10
stop_on = ["burnout"]
[[particle.streams]]
name = "engine"
kind = "expel"
rate = RATE
velocity = { relative = -1000 }
reservoir = 3
"#;

/// Tsiolkovsky from 4 kg to 1 kg at 1000 m/s: 1000 ln 4, m/s.
fn four_to_one_m_s() -> f64 {
    1000.0 * 4f64.ln()
}

#[test]
fn a_first_stage_burning_in_1e_minus_20_s_gives_the_two_stage_rocket_equation() {
    let summary = run_json_text("instant-stage", ROCKET_WITH_AN_INSTANT_FIRST_STAGE);
    // Stage 1: 12 kg to 3 kg; 1 kg dropped; stage 2: 2 kg to 1 kg. Stage 1
    // is applied in closed form, stage 2 integrated at the default
    // tolerances (rtol = 1e-9; measured 2.2e-10 off).
    let expected = 1000.0 * (12.0f64 / 3.0).ln() + 1000.0 * 2f64.ln();
    let v = number(&summary, "/final/state/v");
    assert!(relative(v, expected) < 1e-9, "v = {v}, expected {expected}");
    // Tight tolerances bring stage 2 to the closed form too.
    let tight =
        format!("{ROCKET_WITH_AN_INSTANT_FIRST_STAGE}[integrator]\nrtol = 1e-13\natol = 1e-13\n");
    let v_tight = number(
        &run_json_text("instant-stage-tight", &tight),
        "/final/state/v",
    );
    assert!(
        relative(v_tight, expected) < 1e-12,
        "v = {v_tight}, expected {expected}"
    );
    assert!(relative(expected, 2079.441542) < 1e-9);
    let m = number(&summary, "/final/state/m");
    assert!(relative(m, 1.0) < 1e-12, "m = {m}");
    let names: Vec<&str> = summary["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["staging", "burnout"], "{summary}");
    assert_eq!(number(event(&summary, "staging"), "/t"), 0.0);
    assert!(relative(number(event(&summary, "burnout"), "/t"), 1.0) < 1e-12);
}

#[test]
fn a_constant_rate_burn_of_1e_minus_20_s_applies_the_rocket_equation() {
    let text = PARTICLE.replace(
        "RATE",
        r#"{ law = "constant", rate = 3e20, duration = 1e-20 }"#,
    );
    let dir = scratch("instant-constant");
    std::fs::write(dir.join("s.toml"), &text).unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    // The propellant burnt: no note that the law left it in the reservoir.
    assert!(!ran.stdout.contains("still held"), "{}", ran.stdout);
    let summary = run_json_text("instant-constant-json", &text);
    let v = number(&summary, "/final/state/v");
    assert!(relative(v, four_to_one_m_s()) < 1e-12, "v = {v}");
    assert!(relative(number(&summary, "/final/state/m"), 1.0) < 1e-12);
    assert_eq!(number(&summary, "/final/state/x"), 0.0);
    assert_eq!(summary["events"].as_array().unwrap().len(), 1, "{summary}");
}

#[test]
fn an_exponential_burn_with_alpha_1e20_applies_the_rocket_equation() {
    let text = PARTICLE.replace("RATE", r#"{ law = "exponential", alpha = 1e20 }"#);
    let summary = run_json_text("instant-exponential", &text);
    let v = number(&summary, "/final/state/v");
    assert!(relative(v, four_to_one_m_s()) < 1e-12, "v = {v}");
    assert!(relative(number(&summary, "/final/state/m"), 1.0) < 1e-12);
    assert!(relative(number(&summary, "/final/state/transferred_engine"), 3.0) < 1e-12);
}

#[test]
fn a_burn_long_enough_to_integrate_is_integrated_as_before() {
    // 1e-12 s is far above round-off of t = 0: the integrator steps
    // through it, and lands on the same closed form.
    let text = PARTICLE.replace(
        "RATE",
        r#"{ law = "constant", rate = 3e12, duration = 1e-12 }"#,
    );
    let summary = run_json_text("short-constant", &text);
    let v = number(&summary, "/final/state/v");
    assert!(relative(v, four_to_one_m_s()) < 1e-9, "v = {v}");
    assert!(number(&summary, "/stats/rhs_evals") > 0.0, "{summary}");
}

#[test]
fn a_drum_unwound_by_round_off_of_its_initial_angle_stops_at_once() {
    // S / r = 100 rad; 99.99999999999999 leaves m (1 − r phi / S) = 0 kg
    // wound in floating point: the rope is all unwound at the start.
    let text = std::fs::read_to_string(crate::common::example("drum-rope"))
        .unwrap()
        .replace("initial_angle = 1.0", "initial_angle = 99.99999999999999");
    assert!(
        text.contains("99.99999999999999"),
        "the example's angle moved"
    );
    let summary = run_json_text("drum-unwound-at-start", &text);
    let unwound = event(&summary, "unwound");
    assert_eq!(number(unwound, "/t"), 0.0);
    assert_eq!(summary["final"]["stop"], "unwound");
    // The energy at the start, −½ m g S with all the rope hanging, kept.
    let energy = -0.5 * 2.0 * 9.81 * 10.0;
    let final_energy = number(&summary, "/final/diagnostics/energy");
    assert!(relative(final_energy, energy) < 1e-12, "{final_energy}");
    assert!(number(&summary, "/final/diagnostics/hanging_length") <= 10.0);
}

#[test]
fn a_fixed_step_too_long_for_the_chain_fails_with_the_lifted_chain_invariant() {
    // RK4 with steps of 0.5 s stops at an apogee of 1.03 m (2.94 m in
    // closed form) with 0.845 kg lifted where λ x = 0.514 kg.
    let text = std::fs::read_to_string(crate::common::example("chain-heap-chapter"))
        .unwrap()
        .replace("rtol = 1e-12\natol = 1e-12", "method = \"rk4\"\nstep = 0.5");
    assert!(
        text.contains("step = 0.5"),
        "the example's [integrator] moved"
    );
    let dir = scratch("chain-invariant");
    std::fs::write(dir.join("s.toml"), &text).unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml"]);
    assert_eq!(ran.code, 1, "{}\n{}", ran.stdout, ran.stderr);
    assert!(ran.stdout.is_empty(), "no answer printed: {}", ran.stdout);
    for needle in [
        "the solve failed at t = 0.229",
        "transferred_chain = chain_density (x - x0)",
        "state there:",
        "transferred_chain = 0.84",
    ] {
        assert!(ran.stderr.contains(needle), "{needle}: {}", ran.stderr);
    }
    // The same file with the adaptive default passes the check.
    let good = std::fs::read_to_string(crate::common::example("chain-heap-chapter")).unwrap();
    let summary = run_json_text("chain-invariant-good", &good);
    let x = number(event(&summary, "apogee"), "/state/x");
    let lifted = number(event(&summary, "apogee"), "/state/transferred_chain");
    assert!(relative(lifted, 0.5 * x) < 1e-9, "{lifted} against {x}");
}

#[test]
fn two_streams_burning_within_round_off_at_once_fail_rather_than_guess_their_order() {
    let text = PARTICLE.replace("stop_on = [\"burnout\"]\n", "").replace(
        "RATE",
        r#"{ law = "constant", rate = 3e20, duration = 1e-20 }"#,
    ) + r#"
[[particle.streams]]
name = "vernier"
kind = "expel"
rate = { law = "constant", rate = 1e20, duration = 1e-20 }
velocity = { relative = -500 }
reservoir = 1
"#;
    let text = text.replace("mass = 4\n", "mass = 5\n");
    let dir = scratch("two-instant-burns");
    std::fs::write(dir.join("s.toml"), &text).unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml"]);
    assert_eq!(ran.code, 1, "{}\n{}", ran.stdout, ran.stderr);
    for needle in ["the solve failed at t = 0 s", "`engine` and `vernier`"] {
        assert!(ran.stderr.contains(needle), "{needle}: {}", ran.stderr);
    }
}

#[test]
fn a_rigid_body_stream_that_would_burn_within_round_off_is_refused_at_its_rate() {
    // A rigid body has no closed form across an instant burn: before, the
    // core's 5 kg were never burnt and the run ended with exit 0.
    let example = std::fs::read_to_string(crate::common::example("rigid-body-spin")).unwrap();
    let old = r#"rate = { law = "constant", rate = 0.2 }"#;
    assert!(example.contains(old), "the example's core jet moved");
    for law in [
        r#"rate = { law = "constant", rate = 5e20, duration = 1e-20 }"#,
        r#"rate = { law = "exponential", alpha = 1e20 }"#,
    ] {
        let text = example.replace(old, law);
        let (line, column) = place(&text, law);
        refused_at(
            "rigid-instant-burn",
            &text,
            line,
            column + "rate = ".len(),
            &[
                "rigid_body.streams[0].rate",
                "within round-off of the start",
            ],
        );
    }
}

#[test]
fn an_element_emptied_within_a_tiny_step_is_located_before_its_mass_runs_negative() {
    // A jet draining its element at 9.2e18 kg/s (its 1 kg in 1e-19 s): the
    // solver's steps near t = 0 shrink to ~1e-19 s, far below the events'
    // time tolerance (1e-14 max(1, |t|) s), so the root must be located to
    // a fraction of the step, not anywhere in it (m_bottom = -0.73 kg of
    // 1 kg, exit 0, before).
    let text = std::fs::read_to_string(crate::common::example("rigid-body-spin"))
        .unwrap()
        .replacen(
            "element = \"bottom\"\nrate = { law = \"constant\", rate = 0.04 }",
            "element = \"bottom\"\nrate = { law = \"constant\", rate = 9223372036854775807 }",
            1,
        );
    assert!(text.contains("rate = 9223372036854775807"));
    let summary = run_json_text("fast-empty", &text);
    let empty = event(&summary, "bottom empty");
    let left = number(empty, "/state/m_bottom");
    assert!(left.abs() <= 1e-9, "m_bottom at its emptying: {left} kg");
}

#[test]
fn a_state_that_is_not_finite_at_an_event_fails_the_run() {
    // An exhaust of 1e308 m/s: the thrust overflows, and the rail's exit is
    // found with v = NaN (exit 0 with `vx = NaN` before).
    let text = std::fs::read_to_string(crate::common::example("rigid-body-rail"))
        .unwrap()
        .replacen("relative = [0, 0, -800]", "relative = [0, 0, -1e308]", 1);
    assert!(text.contains("-1e308"));
    let dir = scratch("non-finite-state");
    std::fs::write(dir.join("s.toml"), text).unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml"]);
    assert_eq!(ran.code, 1, "{}", ran.stderr);
    assert!(
        ran.stderr.contains("`the state is finite` (`vx` is NaN)"),
        "{}",
        ran.stderr
    );
    assert!(ran.stderr.contains("state there:"), "{}", ran.stderr);
}
