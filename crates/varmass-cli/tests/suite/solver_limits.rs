//! Exit 0 means a right answer or a refused input: settings and inputs
//! beyond what f64 and the integrator can honour are refused at their key
//! (exit 2, file:line:column), and problems at the far ends of f64's range
//! (a start at t = 1e12, a span to 1e148) solve to the tolerance.

use std::fs;

use crate::common::{self, example, number, place, relative, run_json_text, scratch, varmass_in};

/// `text` is refused by `check` and `run` at the first `needle`, with a
/// message containing every one of `words`.
fn refused_at_needle(tag: &str, text: &str, needle: &str, words: &[&str]) {
    let (line, column) = place(text, needle);
    common::refused_at(tag, text, line, column, words);
}

/// The example `name` with `from` replaced by `to` (once).
fn edited_example(name: &str, from: &str, to: &str) -> String {
    let text = fs::read_to_string(example(name)).unwrap();
    assert!(text.contains(from), "{from} not in {name}");
    text.replacen(from, to, 1)
}

/// A plain ODE x' = `rhs`, x(t0) = `x0`, over `span`, with `integrator`
/// lines in its [integrator] table.
fn ode(rhs: &str, x0: f64, span: (f64, f64), integrator: &str) -> String {
    format!(
        "[scenario]\nname = \"limits\"\nkind = \"ode\"\n\n[ode]\nvariables = [\"x\"]\ninitial = [{x0:e}]\nrhs = [\"{rhs}\"]\nspan = [{:e}, {:e}]\n\n[integrator]\n{integrator}\n",
        span.0, span.1
    )
}

#[test]
fn a_fixed_step_longer_than_the_span_is_refused_at_the_step() {
    // RK4 and DOP853 with one step of 1e300 s across the 2.04 s climb exited
    // 0 with an apogee at 0.179 s (RK4) and a negative lifted chain (DOP853).
    for method in ["rk4", "dop853"] {
        let text = edited_example(
            "chain-heap-chapter",
            "rtol = 1e-12\natol = 1e-12",
            &format!("method = \"{method}\"\nstep = 1e300"),
        );
        refused_at_needle(
            "fixed-step-long",
            &text,
            "1e300",
            &["longer than the run's span", "expected a step of at most"],
        );
    }
    let text = edited_example(
        "drum-rope-chapter",
        "initial_rate = 0.0",
        "initial_rate = 1e16",
    )
    .replacen("atol = 1e-12", "atol = 1e-12\nstep = 1e300", 1);
    refused_at_needle(
        "fixed-step-drum",
        &text,
        "1e300",
        &["longer than the run's span"],
    );
}

#[test]
fn a_fixed_step_that_is_not_a_positive_finite_number_is_refused_at_the_step() {
    for step in ["inf", "nan", "0.0", "-0.01"] {
        let text = ode(
            "-x",
            1.0,
            (0.0, 1.0),
            &format!("method = \"rk4\"\nstep = {step}"),
        );
        let (line, column) = place(&text, step);
        common::refused_at("fixed-step-bad", &text, line, column, &["step"]);
    }
}

#[test]
fn a_fixed_step_within_the_span_still_runs() {
    let text = ode("-x", 1.0, (0.0, 1.0), "method = \"rk4\"\nstep = 1.0");
    let summary = run_json_text("fixed-step-span", &text);
    // One RK4 step of h = 1 on x' = -x: 1 - h + h²/2 - h³/6 + h⁴/24.
    let x = number(&summary, "/final/state/x");
    assert!(relative(x, 0.375) < 1e-15, "{x}");
}

#[test]
fn tolerances_below_what_f64_can_honour_are_refused_at_their_key() {
    let text = ode("-x", 1.0, (0.0, 1.0), "rtol = 1e-300\natol = 1e-300");
    refused_at_needle(
        "rtol-floor",
        &text,
        "1e-300",
        &[
            "`integrator.rtol` = 1e-300 is out of range",
            "expected rtol >= 2.2e-15",
        ],
    );
    let text = ode("-x", 1.0, (0.0, 1.0), "rtol = 1e-9\natol = inf");
    refused_at_needle("atol-inf", &text, "inf", &["`integrator.atol`", "finite"]);
    // 10 ε itself is honoured, and solves x' = -x to it.
    let text = ode("-x", 1.0, (0.0, 1.0), "rtol = 2.3e-15\natol = 1e-300");
    let summary = run_json_text("rtol-floor-ok", &text);
    let x = number(&summary, "/final/state/x");
    assert!(relative(x, (-1.0f64).exp()) < 1e-13, "{x}");
}

#[test]
fn a_subnormal_gravity_whose_default_end_is_infinite_is_refused_at_the_gravity() {
    // `check` said "t from 0 s to inf s" and exited 0; `run` exited 1.
    let text = edited_example("chain-heap-chapter", "gravity = 9.81 ", "gravity = 5e-324 ");
    refused_at_needle(
        "gravity-subnormal",
        &text,
        "5e-324",
        &["2 launch_speed / gravity", "is inf s", "or `t_end = <s>`"],
    );
    // With an end of its own, the same body climbs at the rate the chain
    // allows: d(M v)/dt = -m g ≈ 0, so the momentum stays m v0 = 10 kg m/s.
    let text = edited_example(
        "chain-heap-chapter",
        "gravity = 9.81 ",
        "gravity = 5e-324\nt_end = 1.0\n",
    )
    .replace("[output]\ngrid_step = 0.01\n", "");
    let summary = run_json_text("gravity-subnormal-end", &text);
    let t = number(&summary, "/final/t");
    let (m, v) = (
        number(&summary, "/final/state/m"),
        number(&summary, "/final/state/v"),
    );
    assert_eq!(t, 1.0);
    assert!(relative(m * v, 10.0) < 1e-9, "{}", m * v);
}

#[test]
fn a_body_mass_whose_transient_is_below_the_time_resolution_is_refused_at_the_mass() {
    // It failed with "the step size fell to 0e0 s" at t = 0, exit 1.
    let text = edited_example(
        "chain-heap-chapter",
        "body_mass = 1.0 ",
        "body_mass = 1e-300 ",
    );
    refused_at_needle(
        "body-mass-tiny",
        &text,
        "1e-300",
        &[
            "absorbs its own mass of chain",
            "expected a body_mass of at least",
        ],
    );
}

#[test]
fn a_rocket_stage_refusal_names_the_stage_key_not_the_library_stream() {
    // The burn rate propellant / duration = 1e300 / 1e-10 kg/s overflows:
    // the library refuses its stream's rate; the message names the burn's
    // `duration`, at its place, never `rocket.streams[0].rate`.
    let text = edited_example("two-stage", "propellant = 9000.0", "propellant = 1e300").replacen(
        "duration = 100.0",
        "duration = 1e-10",
        1,
    );
    refused_at_needle(
        "rocket-rate-overflow",
        &text,
        "1e-10",
        &["`rocket.stages[0].burn.duration`", "rate"],
    );
    // The subnormal duration: named as the user wrote it, or accepted.
    let text = edited_example("two-stage", "duration = 100.0", "duration = 5e-324");
    let dir = scratch("rocket-subnormal-burn");
    fs::write(dir.join("s.toml"), &text).unwrap();
    let ran = varmass_in(&dir, &["check", "s.toml"]);
    assert!(ran.code == 0 || ran.code == 2, "{}", ran.stderr);
    assert!(!ran.stderr.contains("streams"), "{}", ran.stderr);
    if ran.code == 2 {
        let (line, column) = place(&text, "5e-324");
        assert!(
            ran.stderr.contains(&format!("s.toml:{line}:{column}: ")),
            "{}",
            ran.stderr
        );
        assert!(
            ran.stderr.contains("rocket.stages[0].burn.duration"),
            "{}",
            ran.stderr
        );
    }
}

#[test]
fn a_late_start_is_stepped_relative_to_its_time() {
    // x' = 1 over [1e12, 1.000000001e12]: it failed with "the step size
    // fell to 1e-4 s", a first step below the round-off of t = 1e12.
    let text = ode("1", 0.0, (1e12, 1.000000001e12), "rtol = 1e-9\natol = 1e-9");
    let summary = run_json_text("late-start", &text);
    assert_eq!(number(&summary, "/final/t"), 1.000000001e12);
    let x = number(&summary, "/final/state/x");
    // x = t - t0 = 1000 s, to the tolerance.
    assert!(relative(x, 1000.0) < 1e-9, "{x}");
}

#[test]
fn a_span_to_1e148_keeps_the_error_norm_finite() {
    // x' = 1 to 1e148 failed with "not finite" at 2.1e147: the DOP853 error
    // norm's 1 / (sums of squares) overflowed where x = t is exact.
    let text = ode("1", 0.0, (0.0, 1e148), "rtol = 1e-9\natol = 1e-9");
    let summary = run_json_text("huge-span", &text);
    assert_eq!(number(&summary, "/final/t"), 1e148);
    let x = number(&summary, "/final/state/x");
    assert!(relative(x, 1e148) < 1e-9, "{x}");
}
