//! Issue 4: every class of bad input gets one message with the file, line
//! and column and what was expected, and exit code 2; a solver failure gets
//! exit code 1 with the time and state; no input makes the program panic.

use crate::common;

use std::fs;

use crate::common::{assert_truncated_and_garbled_survive, example, scratch, survives, varmass_in};

/// A valid scenario to break in one place at a time.
const BASE: &str = r#"[scenario]
name = "base"
kind = "ode"

[parameters]
k = 4.0

[ode]
variables = ["x", "v"]
initial = [1.0, 0.0]
rhs = ["v", "-k * x"]
span = [0.0, 1.0]

[integrator]
rtol = 1e-9
atol = 1e-9
"#;

/// Writes `text` as `s.toml`, checks it, and expects exit code 2 with the
/// message at `line`:`column` containing every one of `needles`.
fn refused(text: &str, line: usize, column: usize, needles: &[&str]) {
    common::refused_at("bad", text, line, column, needles);
}

fn edit(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "{from}");
    BASE.replacen(from, to, 1)
}

#[test]
fn the_base_scenario_is_valid() {
    let dir = scratch("base");
    fs::write(dir.join("s.toml"), BASE).unwrap();
    let ran = varmass_in(&dir, &["check", "s.toml"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
}

#[test]
fn malformed_toml() {
    refused(
        &edit("span = [0.0, 1.0]", "span = [0.0, 1.0"),
        14,
        1,
        &["malformed TOML"],
    );
    refused(&edit("k = 4.0", "k = "), 6, 5, &["malformed TOML"]);
    refused(
        &edit("rtol = 1e-9", "rtol = 1e-9\nrtol = 1e-8"),
        16,
        1,
        &["duplicate key"],
    );
}

#[test]
fn unknown_key_with_a_suggestion() {
    refused(
        &edit("rtol = 1e-9", "rtoll = 1e-9"),
        15,
        1,
        &[
            "unknown key `rtoll` in [integrator]",
            "did you mean `rtol`?",
            "expected one of `method`, `rtol`",
        ],
    );
    refused(
        &edit("[integrator]", "[integrater]"),
        14,
        2,
        &["unknown key `integrater`", "did you mean `integrator`?"],
    );
    refused(
        &edit("variables =", "variable ="),
        9,
        1,
        &[
            "unknown key `variable` in [ode]",
            "did you mean `variables`?",
        ],
    );
}

#[test]
fn missing_key() {
    refused(
        &edit("rhs = [\"v\", \"-k * x\"]\n", ""),
        8,
        1,
        &["missing key `rhs` in [ode]", "expected `rhs = "],
    );
    refused(
        &edit("kind = \"ode\"\n", ""),
        1,
        1,
        &["missing key `kind` in [scenario]"],
    );
}

#[test]
fn wrong_type() {
    refused(
        &edit("rtol = 1e-9", "rtol = \"tight\""),
        15,
        8,
        &[
            "wrong type for `integrator.rtol`: found a string",
            "expected a number",
        ],
    );
    refused(
        &edit("initial = [1.0, 0.0]", "initial = 1.0"),
        10,
        11,
        &["wrong type for `ode.initial`", "expected an array"],
    );
    refused(
        &edit("rhs = [\"v\", \"-k * x\"]", "rhs = [\"v\", true]"),
        11,
        13,
        &["wrong type for `ode.rhs[1]`: found a boolean", "a formula"],
    );
}

#[test]
fn physically_impossible_values() {
    refused(
        &edit("rtol = 1e-9", "rtol = -1e-9"),
        15,
        8,
        &[
            "`integrator.rtol` must be positive, got -1e-9",
            "expected a number > 0",
        ],
    );
    refused(
        &edit("atol = 1e-9", "atol = 0"),
        16,
        8,
        &["`integrator.atol` must be positive"],
    );
    refused(
        &edit("rtol = 1e-9", "step = 0.0"),
        15,
        8,
        &["`integrator.step` must be positive"],
    );
    refused(
        &edit("rtol = 1e-9", "max_steps = 0"),
        15,
        13,
        &["whole number >= 1"],
    );
    refused(
        &edit("span = [0.0, 1.0]", "span = [1.0, 1.0]"),
        12,
        8,
        &["the time span is empty"],
    );
    refused(
        &edit("rtol = 1e-9", "method = \"rk4\""),
        15,
        10,
        &["\"rk4\" has no error estimate", "`step = <seconds>`"],
    );
    refused(
        &format!("{BASE}[output]\ngrid_step = -0.1\n"),
        18,
        13,
        &["`output.grid_step` must be positive"],
    );
    refused(
        &edit("k = 4.0", "k = \"ln(0 * 1)\""),
        6,
        5,
        &["evaluates to -inf", "a finite value"],
    );
}

#[test]
fn formula_problems_point_into_the_string() {
    refused(
        &edit("\"-k * x\"", "\"-kk * x\""),
        11,
        15,
        &[
            "in `ode.rhs[1]`: unknown name `kk`",
            "did you mean `k`?",
            "state variables `x`, `v`; parameters `k`",
        ],
    );
    refused(
        &edit("\"-k * x\"", "\"-k * (x\""),
        11,
        19,
        &["this `(` is never closed"],
    );
    refused(
        &edit("\"-k * x\"", "\"-x^2\""),
        11,
        14,
        &["a unary minus before a power is ambiguous", "-(x^2)"],
    );
    refused(
        &edit("\"-k * x\"", "\"-k x\""),
        11,
        17,
        &["missing operator between `k` and `x`"],
    );
    refused(
        &edit("\"-k * x\"", "\"sin x\""),
        11,
        14,
        &["needs its argument in parentheses"],
    );
    refused(
        &edit("\"-k * x\"", "\"\""),
        11,
        14,
        &["the formula is empty"],
    );
}

/// A formula of `bytes` bytes equal to `-k * x`: the term padded with `+0`.
fn padded_restoring_force(bytes: usize) -> String {
    let mut formula = String::from("-k * x");
    while formula.len() + 2 <= bytes {
        formula.push_str("+0");
    }
    if formula.len() < bytes {
        formula.insert(0, ' ');
    }
    assert_eq!(formula.len(), bytes);
    formula
}

#[test]
fn a_formula_past_the_length_cap_is_refused_and_one_at_it_runs() {
    // The cap keeps the parse's time (quadratic in `exmex`) bounded, so a
    // file is read in time linear in its length; a formula at the cap is
    // still an ordinary formula.
    let longest = padded_restoring_force(8192);
    let s = common::run_json_text(
        "formula-at-cap",
        &edit("\"-k * x\"", &format!("\"{longest}\"")),
    );
    assert!(common::relative(common::number(&s, "/final/state/x"), 2f64.cos()) < 1e-7);
    let over = padded_restoring_force(8193);
    refused(
        &edit("\"-k * x\"", &format!("\"{over}\"")),
        11,
        14,
        &[
            "in `ode.rhs[1]`: the formula is 8193 bytes long; at most 8192 are allowed",
            "`[parameters]`",
        ],
    );
}

#[test]
fn names_kinds_and_shapes() {
    refused(
        &edit("kind = \"ode\"", "kind = \"oed\""),
        3,
        8,
        &["`scenario.kind` cannot be \"oed\"", "did you mean `ode`?"],
    );
    refused(
        &edit("variables = [\"x\", \"v\"]", "variables = [\"x\", \"k\"]"),
        9,
        19,
        &["the name `k` is already a parameter"],
    );
    refused(
        &edit("variables = [\"x\", \"v\"]", "variables = [\"x\", \"sin\"]"),
        9,
        19,
        &["`sin` is the name of a function"],
    );
    refused(
        &edit("initial = [1.0, 0.0]", "initial = [1.0]"),
        10,
        11,
        &["`initial` has 1 entries, but there are 2 variables"],
    );
    refused(
        &edit("k = 4.0", "k = \"2 * j\"\nj = \"k / 2\""),
        6,
        1,
        &["parameters depend on each other: k -> j -> k"],
    );
    refused(
        &format!("{BASE}[[events]]\nname = \"hit\"\n"),
        17,
        1,
        &["neither `when` nor `at`"],
    );
    refused(
        &format!("{BASE}[[events]]\nname = \"a\"\nwhen = \"x\"\ndirection = \"down\"\n"),
        20,
        13,
        &[
            "cannot be \"down\"",
            "\"falling\", \"rising\" or \"either\"",
        ],
    );
    refused(
        &format!("{BASE}[output]\nplot = [\"xx\"]\n"),
        18,
        9,
        &["cannot plot `xx`", "did you mean `x`?"],
    );
}

#[test]
fn unreadable_files_are_bad_input() {
    let dir = scratch("unreadable");
    let ran = varmass_in(&dir, &["check", "nowhere.toml"]);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert!(
        ran.stderr
            .contains("nowhere.toml: cannot read the scenario file"),
        "{}",
        ran.stderr
    );
    fs::write(dir.join("latin1.toml"), b"[scenario]\nname = \"caf\xe9\"\n").unwrap();
    let ran = varmass_in(&dir, &["check", "latin1.toml"]);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert!(
        ran.stderr
            .contains("latin1.toml:2:12: the file is not valid UTF-8"),
        "{}",
        ran.stderr
    );
}

#[test]
fn a_solver_failure_exits_1_with_time_and_state() {
    let dir = scratch("failure");
    fs::write(
        dir.join("s.toml"),
        edit(
            "rhs = [\"v\", \"-k * x\"]",
            "rhs = [\"v\", \"1 / (0.5 - t)\"]",
        ),
    )
    .unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml"]);
    assert_eq!(ran.code, 1, "{}", ran.stderr);
    assert!(
        ran.stderr.contains("the solve failed at t = 0.49"),
        "{}",
        ran.stderr
    );
    assert!(
        ran.stderr.contains("  x = ") && ran.stderr.contains("  v = "),
        "{}",
        ran.stderr
    );
    fs::write(
        dir.join("steps.toml"),
        edit("rtol = 1e-9", "rtol = 1e-9\nmax_steps = 3"),
    )
    .unwrap();
    let ran = varmass_in(&dir, &["run", "steps.toml"]);
    assert_eq!(ran.code, 1, "{}", ran.stderr);
    assert!(ran.stderr.contains("more than 3 steps"), "{}", ran.stderr);
}

#[test]
fn truncated_and_garbled_files_never_panic() {
    let mut texts: Vec<String> = Vec::new();
    for name in ["ode-oscillator", "ode-raindrop", "ode-tsiolkovsky-burn"] {
        texts.push(fs::read_to_string(example(name)).unwrap());
    }
    texts.push(BASE.to_string());
    // Deterministic garbling: one byte at a time replaced by characters
    // that matter to TOML and to formulas.
    let tried = assert_truncated_and_garbled_survive(&texts, 0x9e3779b97f4a7c15);
    for garbage in ["", "\0\0\0", "[[[[[[[[[[", "a = [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]", "[scenario]\nkind = \"ode\"\n[ode]\nvariables = []\n", "\u{feff}[scenario]"] {
        assert!(survives(garbage), "{garbage:?}");
    }
    assert!(tried > 1000);
}

#[test]
fn garbage_through_the_binary_is_bad_input() {
    let dir = scratch("garbage");
    let cases: [&[u8]; 4] = [b"\xff\xfe\x00garbage", b"[scenario", b"x = 1\n", b"[scenario]\nkind = \"ode\"\n[ode]\nvariables = [\"x\"]\ninitial = [1]\nrhs = [\"((((\"]\nspan = [0, 1]\n"];
    for (i, bytes) in cases.iter().enumerate() {
        let name = format!("g{i}.toml");
        fs::write(dir.join(&name), bytes).unwrap();
        let ran = varmass_in(&dir, &["run", &name]);
        assert_eq!(ran.code, 2, "{name}: {}", ran.stderr);
        assert!(!ran.stderr.contains("panicked"), "{}", ran.stderr);
    }
}
