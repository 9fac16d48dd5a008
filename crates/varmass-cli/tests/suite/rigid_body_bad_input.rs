//! Issue 4: bad input of the `rigid_body` kind (and the `drum`'s truncated
//! and garbled files) gets one message with the file, line and column,
//! what was expected, a "did you mean" where one is likely, and exit code 2;
//! none makes the program panic.

use crate::common;

use std::fs;

use crate::common::{assert_truncated_and_garbled_survive, example, place, scratch, varmass_in};

/// A valid scenario to break in one place at a time: a disc on a fixed axis
/// with a tank that a jet empties.
const BASE: &str = r#"[scenario]
name = "base"
kind = "rigid_body"

[rigid_body]
support = { type = "fixed_axis", axis = [0, 0, 1] }
mass_model = "chapter"
t_end = 50.0
angular_velocity = 1.0
stop_on = ["tank empty"]

[rigid_body.dry]
mass = 1.0
principal_moments = [0.5, 0.5, 1.0]

[[rigid_body.elements]]
name = "tank"
centre = [0.5, 0, 0]
mass = 2.0
capacity = 4.0

[[rigid_body.streams]]
name = "jet"
kind = "expel"
element = "tank"
rate = { law = "constant", rate = 0.05 }
velocity = { relative = [0, -20, 0] }
point = [0.5, 0, 0]
"#;

/// `BASE` with `from` replaced by `to`.
fn edit(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "{from}");
    BASE.replacen(from, to, 1)
}

/// Expects `check` and `run` to refuse `text` with exit code 2, the place
/// being where `at` first appears, and the message holding every one of
/// `needles`.
fn refused(text: &str, at: &str, needles: &[&str]) {
    let (line, column) = place(text, at);
    common::refused_at("rigid-bad", text, line, column, needles);
}

#[test]
fn rigid_the_base_scenario_is_valid() {
    let dir = scratch("rigid-base");
    fs::write(dir.join("s.toml"), BASE).unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(ran.stdout.contains("final (tank empty)"), "{}", ran.stdout);
}

#[test]
fn rigid_negative_masses_are_refused() {
    let text = edit("mass = 1.0", "mass = -1.0");
    refused(
        &text,
        "-1.0",
        &[
            "`rigid_body.dry.mass` must not be negative, got -1",
            "a number >= 0",
        ],
    );
    let text = edit("mass = 2.0", "mass = -2.0");
    refused(
        &text,
        "-2.0",
        &["`rigid_body.elements[0].mass` must not be negative"],
    );
    // Free flight needs a dry mass (the library's refusal, at its place).
    let text = edit(
        "support = { type = \"fixed_axis\", axis = [0, 0, 1] }",
        "support = \"free\"",
    )
    .replace("angular_velocity = 1.0", "angular_velocity = [0, 0, 1.0]")
    .replace("mass = 1.0", "mass = 0.0");
    refused(
        &text,
        "0.0\nprincipal",
        &["`rigid_body.dry.mass` must be positive"],
    );
}

#[test]
fn rigid_element_mass_above_its_capacity_is_refused() {
    let text = edit("mass = 2.0", "mass = 5.0");
    refused(
        &text,
        "5.0",
        &[
            "above the element's capacity, 4 kg",
            "a mass of at most 4 kg",
        ],
    );
}

#[test]
fn rigid_unknown_keys_have_suggestions() {
    let text = edit("principal_moments", "principal_moment");
    refused(
        &text,
        "principal_moment",
        &[
            "unknown key `principal_moment` in [rigid_body.dry]",
            "did you mean `principal_moments`?",
        ],
    );
    let text = edit("capacity = 4.0", "capacty = 4.0");
    refused(&text, "capacty", &["did you mean `capacity`?"]);
    let text = edit("{ relative = [0, -20, 0] }", "{ relativ = [0, -20, 0] }");
    refused(&text, "relativ ", &["did you mean `relative`?"]);
    let text = edit("angular_velocity = 1.0", "angular_velocty = 1.0");
    refused(
        &text,
        "angular_velocty",
        &[
            "unknown key `angular_velocty` in [rigid_body]",
            "did you mean `angular_velocity`?",
        ],
    );
}

#[test]
fn rigid_wrong_types_and_choices_are_refused() {
    let text = edit("mass_model = \"chapter\"", "mass_model = 3");
    refused(
        &text,
        "3\n",
        &["wrong type for `rigid_body.mass_model`: found an integer"],
    );
    let text = edit("mass_model = \"chapter\"", "mass_model = \"exitpoint\"");
    refused(&text, "\"exitpoint\"", &["did you mean `exit_point`?"]);
    let text = edit(
        "principal_moments = [0.5, 0.5, 1.0]",
        "principal_moments = 0.5",
    );
    refused(
        &text,
        "0.5\n",
        &["wrong type for `rigid_body.dry.principal_moments`"],
    );
    let text = edit("kind = \"expel\"", "kind = \"expell\"");
    refused(&text, "\"expell\"", &["did you mean `expel`?"]);
    let text = edit("element = \"tank\"", "element = \"tnak\"");
    refused(&text, "\"tnak\"", &["did you mean `tank`?"]);
    let text = edit("law = \"constant\"", "law = \"spinn\"");
    refused(&text, "\"spinn\"", &["did you mean `spin`?"]);
    let text = edit("stop_on = [\"tank empty\"]", "stop_on = [\"tank emtpy\"]");
    refused(
        &text,
        "\"tank emtpy\"",
        &["names no event of this body", "did you mean `tank empty`?"],
    );
}

#[test]
fn rigid_zero_axes_are_refused() {
    let text = edit("axis = [0, 0, 1]", "axis = [0, 0, 0]");
    refused(
        &text,
        "[0, 0, 0]",
        &["is not a direction: its length is 0", "a non-zero vector"],
    );
    let text = edit(
        "rate = { law = \"constant\", rate = 0.05 }",
        "rate = { law = \"spin\", coefficient = 0.01, axis = [0, 0.0, 0] }",
    );
    refused(&text, "[0, 0.0, 0]", &["is not a direction"]);
}

#[test]
fn rigid_impossible_motion_and_inertia_are_refused() {
    // On a fixed axis the rate lies along the axis.
    let text = edit("angular_velocity = 1.0", "angular_velocity = [1, 0, 1]");
    refused(&text, "[1, 0, 1]", &["lies along the axis"]);
    // An attitude on a fixed axis, an angle elsewhere, a zero quaternion.
    let text = edit(
        "angular_velocity = 1.0",
        "angular_velocity = 1.0\nattitude = [1, 0, 0, 0]",
    );
    refused(&text, "[1, 0, 0, 0]", &["`angle = <rad>` instead"]);
    let free = edit(
        "support = { type = \"fixed_axis\", axis = [0, 0, 1] }",
        "support = \"fixed_point\"",
    )
    .replace(
        "angular_velocity = 1.0",
        "angular_velocity = [0, 0, 1.0]\nattitude = [0, 0, 0, 0]",
    );
    refused(&free, "[0, 0, 0, 0]", &["it is no rotation"]);
    // Principal moments that no body has (3 > 0.5 + 0.5): the library's check, at its place.
    let text = edit("[0.5, 0.5, 1.0]", "[0.5, 0.5, 3.0]");
    refused(
        &text,
        "[0.5, 0.5, 3.0]",
        &["each principal moment at most the sum of the other two"],
    );
    // A fixed axis needs its direction; a time limit before the start.
    let text = edit(
        "support = { type = \"fixed_axis\", axis = [0, 0, 1] }",
        "support = \"fixed_axis\"",
    );
    refused(
        &text,
        "\"fixed_axis\"",
        &["a fixed axis needs its direction"],
    );
    let text = edit("t_end = 50.0", "t_end = 0.0");
    refused(&text, "0.0\n", &["is not after the start time"]);
    let text = edit("t_end = 50.0\n", "");
    refused(
        &text,
        "[rigid_body]",
        &["missing key `t_end` in [rigid_body]"],
    );
}

#[test]
fn rigid_names_must_work_in_formulas() {
    let text = edit("name = \"tank\"", "name = \"fuel tank\"");
    refused(&text, "\"fuel tank\"", &["the state `m_fuel tank`"]);
    let text = edit("name = \"jet\"", "name = \"jet\"\n").replace(
        "point = [0.5, 0, 0]\n",
        "point = [0.5, 0, 0]\n\n[[rigid_body.streams]]\nname = \"jet\"\nkind = \"expel\"\nelement = \"tank\"\nrate = 0.1\nvelocity = { relative = [0, 0, 0] }\n",
    );
    refused(
        &text,
        "\"jet\"\nkind = \"expel\"\nelement = \"tank\"\nrate = 0.1",
        &["already a stream called \"jet\""],
    );
    // A formula of the body with an unknown name, at its column.
    let text = edit(
        "rate = { law = \"constant\", rate = 0.05 }",
        "rate = \"0.01 * m_tnk\"",
    );
    refused(
        &text,
        "m_tnk",
        &["unknown name `m_tnk`", "did you mean `m_tank`?"],
    );
}

#[test]
fn rigid_and_drum_truncated_and_garbled_files_never_panic() {
    let mut texts: Vec<String> = vec![BASE.to_string()];
    for name in ["rigid-body-spin", "drum-rope", "drum-rope-chapter"] {
        texts.push(fs::read_to_string(example(name)).unwrap());
    }
    let tried = assert_truncated_and_garbled_survive(&texts, 0x2545f4914f6cdd1d);
    assert!(tried > 3000, "{tried}");
}
