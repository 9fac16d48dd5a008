//! Issue 4 (review), polish: `check` counts in words ("1 event", the
//! model's own events too, by name); names with control characters or of
//! more than 100 characters are refused; a user's text repeated in a
//! message is escaped and cut; very large or small numbers in messages are
//! in scientific notation.

use std::fs;

use crate::common::{example, scratch, varmass, varmass_in};

/// `varmass check` of `text`: (exit code, stdout, stderr).
fn check(tag: &str, text: &str) -> (i32, String, String) {
    let dir = scratch(tag);
    fs::write(dir.join("s.toml"), text).unwrap();
    let ran = varmass_in(&dir, &["check", "s.toml"]);
    (ran.code, ran.stdout, ran.stderr)
}

const ODE: &str = "[scenario]\nkind = \"ode\"\n[ode]\nvariables = [\"x\"]\ninitial = [1.0]\nrhs = [\"-x\"]\nspan = [0.0, 2.0]\n";

#[test]
fn check_counts_in_words_with_the_model_events() {
    let path = example("ode-raindrop");
    let ran = varmass(&["check", path.to_str().unwrap()]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(
        ran.stdout
            .contains("4 parameters, 1 event (doubled), 1 diagnostic\n"),
        "{}",
        ran.stdout
    );
    let path = example("two-stage");
    let ran = varmass(&["check", path.to_str().unwrap()]);
    assert!(
        ran.stdout
            .contains("0 parameters, 2 events (staging, burnout), 8 diagnostics\n"),
        "{}",
        ran.stdout
    );
    let (code, stdout, _) = check("none", ODE);
    assert_eq!(code, 0);
    assert!(
        stdout.contains("0 parameters, 0 events, 0 diagnostics\n"),
        "{stdout}"
    );
}

#[test]
fn names_with_control_characters_or_too_long_are_refused() {
    for (what, name) in [("newline", "burn\\nout"), ("bell", "a\\u0007b")] {
        let text = format!("{ODE}[[events]]\nname = \"{name}\"\nat = 1.0\n");
        let (code, _, stderr) = check(what, &text);
        assert_eq!(code, 2, "{stderr}");
        assert!(stderr.starts_with("error: s.toml:9:8: "), "{stderr}");
        assert!(stderr.contains("control character"), "{stderr}");
    }
    let text = format!(
        "{ODE}[[events]]\nname = \"{}\"\nat = 1.0\n",
        "e".repeat(101)
    );
    let (code, _, stderr) = check("long", &text);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("101 characters long"), "{stderr}");
    let text = format!(
        "{ODE}[[events]]\nname = \"{}\"\nat = 1.0\n",
        "e".repeat(100)
    );
    assert_eq!(check("long-ok", &text).0, 0);
    // The scenario's name and a unit too.
    let text = ODE.replace("kind = \"ode\"", "kind = \"ode\"\nname = \"a\\tb\"");
    assert_eq!(check("scenario-name", &text).0, 2);
    let text = ODE.replace("initial", "units = [\"m\\n\"]\ninitial");
    assert_eq!(check("unit", &text).0, 2);
}

#[test]
fn echoed_names_are_escaped_and_cut() {
    let key = "k".repeat(500);
    let text = ODE.replace("span", &format!("{key} = 1\nspan"));
    let (code, _, stderr) = check("long-key", &text);
    assert_eq!(code, 2, "{stderr}");
    let first = stderr.lines().next().unwrap();
    assert!(
        first.contains(&format!("unknown key `{}…`", "k".repeat(60))),
        "{first}"
    );
    assert!(first.chars().count() < 200, "{first}");
    let text = ODE.replace("kind = \"ode\"", "kind = \"o\\nde\"");
    let (code, _, stderr) = check("escaped", &text);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.lines().next().unwrap().contains("\"o\\nde\""),
        "{stderr}"
    );
}

#[test]
fn numbers_in_messages_use_scientific_notation() {
    let text = format!("{ODE}[output]\ngrid_step = 1e-300\n");
    let (code, _, stderr) = check("grid", &text);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("a grid step of 1e-300 s"), "{stderr}");
    let overflow = "[scenario]\nkind = \"particle\"\n[particle]\nt_end = 100.0\nmass = 10.0\ndry_mass = 5.0\n[[particle.streams]]\nname = \"s\"\nkind = \"expel\"\nrate = { law = \"constant\", rate = 1e308, duration = 1e308 }\nvelocity = { relative = -1.0 }\nreservoir = 1.0\n";
    let (code, _, stderr) = check("overflow", overflow);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("too large to represent"), "{stderr}");
    assert!(!stderr.contains("inf"), "{stderr}");
    let huge = ODE.replace("span = [0.0, 2.0]", "span = [0.0, 1e300]");
    let (code, stdout, stderr) = check("span", &huge);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("t from 0 s to 1e300 s"), "{stdout}");
}
