//! Issue 4 (review): errors at the right place, in the file's words. A
//! parameter that cannot be (`t`, or a state variable's name) is reported
//! at its own key, not at 1:1 or at the section header; masses whose sum
//! overflows are reported at the key that makes it overflow, with the
//! file's key name, not the library's field name.

use std::fs;

use crate::common::{place, position, scratch, varmass};

/// Runs `check` and `run` on `text` (both must refuse it with exit code 2
/// and the same message); returns the message.
fn refused(tag: &str, text: &str) -> String {
    let dir = scratch(tag);
    let path = dir.join("case.toml");
    fs::write(&path, text).unwrap();
    let path = path.to_str().unwrap();
    let checked = varmass(&["check", path]);
    let ran = varmass(&["run", path]);
    assert_eq!(checked.code, 2, "{}", checked.stderr);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert_eq!(checked.stderr, ran.stderr);
    checked.stderr
}

fn rocket(parameters: &str, stage: &str) -> String {
    format!(
        "[scenario]\nkind = \"rocket\"\n\n[parameters]\nk = 1.0\n{parameters}\n\n[rocket]\nt_end = 100.0\n\n[[rocket.stages]]\n{stage}\nexhaust_speed = 1000.0\nburn = {{ law = \"constant\", duration = 10.0 }}\n"
    )
}

#[test]
fn a_parameter_named_t_is_refused_at_its_key() {
    let text = rocket("t = 2", "dry_mass = 100.0\npropellant = 100.0");
    let stderr = refused("t", &text);
    assert_eq!(position(&stderr), place(&text, "t = 2"), "{stderr}");
    assert!(
        stderr.contains("a parameter cannot be named `t`"),
        "{stderr}"
    );
    // In an ODE too.
    let ode = "[scenario]\nkind = \"ode\"\n[parameters]\n  t = 1.0\n[ode]\nvariables = [\"x\"]\ninitial = [1.0]\nrhs = [\"-x\"]\nspan = [0.0, 1.0]\n";
    let stderr = refused("t-ode", ode);
    assert_eq!(position(&stderr), (4, 3), "{stderr}");
}

#[test]
fn a_parameter_with_a_model_variable_name_is_refused_at_its_key() {
    for name in ["x", "m", "transferred_stage1"] {
        let text = rocket(
            &format!("{name} = 3.0"),
            "dry_mass = 100.0\npropellant = 100.0",
        );
        let stderr = refused(name, &text);
        assert_eq!(
            position(&stderr),
            place(&text, &format!("{name} = 3.0")),
            "{stderr}"
        );
        assert!(
            stderr.contains(&format!(
                "the parameter `{name}` has the name of a state variable"
            )),
            "{stderr}"
        );
    }
}

#[test]
fn masses_that_overflow_are_refused_at_their_key_in_the_file_s_words() {
    let text = rocket("", "dry_mass = 1e308\npropellant = 1e308");
    let stderr = refused("overflow", &text);
    assert_eq!(
        position(&stderr),
        place(&text, "1e308\nexhaust"),
        "{stderr}"
    );
    assert!(stderr.contains("`rocket.stages[0].propellant`"), "{stderr}");
    assert!(!stderr.contains("mass_kg"), "{stderr}");
    assert!(!stderr.contains("inf"), "{stderr}");
    // Over two stages, at the second stage's dry mass.
    let text = format!(
        "{}[[rocket.stages]]\ndry_mass = 1.5e308\npropellant = 1.0\nexhaust_speed = 1000.0\nburn = {{ law = \"constant\", duration = 10.0 }}\n",
        rocket("", "dry_mass = 1e308\npropellant = 1.0")
    );
    let stderr = refused("overflow-2", &text);
    assert_eq!(position(&stderr), place(&text, "1.5e308"), "{stderr}");
    assert!(stderr.contains("`rocket.stages[1].dry_mass`"), "{stderr}");
}
