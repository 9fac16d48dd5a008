//! The `rocket_flight` keys the measured flights brought (docs/scenarios.md):
//! `orientation` (rocket and motor), `wind`, motor `burn_time`, constant
//! drag coefficients, RocketPy's nose-shape spellings, the fins' `radius`,
//! the rail's `lower_button`. Good values are accepted (RocketPy's
//! spellings of one shape fly the same flight); bad ones are refused at
//! their value with exit code 2, file:line:column and what was expected.

use serde_json::Value;

use crate::common::{event, example, place, refused_at, repository, run_json_text};

/// The Calisto example with its data files named by absolute paths, after
/// `edit` (which must change something).
fn calisto(edit: impl Fn(&str) -> String) -> String {
    let text = std::fs::read_to_string(example("calisto")).unwrap();
    let data = repository().join("data");
    let text = text.replace("\"../data", &format!("\"{}", data.display()));
    let edited = edit(&text);
    assert_ne!(edited, text, "the edit changed nothing");
    edited
}

/// Replaces the first `from` of `text` by `to`.
fn with(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from}");
    text.replacen(from, to, 1)
}

/// The line and column of the value in the first `key = value` of `text`.
fn value_at(text: &str, key: &str, value: &str) -> (usize, usize) {
    let (line, column) = place(text, &format!("{key} = {value}"));
    (line, column + key.len() + 3)
}

/// The apogee event's time of a run.
fn apogee_time(summary: &Value) -> f64 {
    event(summary, "apogee")["t"].as_f64().unwrap()
}

#[test]
fn rocketpy_spellings_of_a_nose_shape_fly_the_same_flight() {
    let reference = apogee_time(&run_json_text(
        "nose-von_karman",
        &calisto(|t| t.replace("shape = \"von_karman\"", "shape = \"von_karman\" ")),
    ));
    for spelling in ["von karman", "vonKarman", "Von-Karman"] {
        let text = calisto(|t| t.replace("\"von_karman\"", &format!("\"{spelling}\"")));
        let t = apogee_time(&run_json_text("nose-spelling", &text));
        assert_eq!(t, reference, "{spelling}");
    }
    let tangent = calisto(|t| t.replace("\"von_karman\"", "\"tangent\""));
    let ogive = calisto(|t| t.replace("\"von_karman\"", "\"tangent_ogive\""));
    assert_eq!(
        apogee_time(&run_json_text("nose-tangent", &tangent)),
        apogee_time(&run_json_text("nose-tangent-ogive", &ogive))
    );
}

#[test]
fn unknown_nose_shape_is_refused_with_the_nearest_spelling() {
    let text = calisto(|t| with(t, "\"von_karman\"", "\"von karmen\""));
    let (line, column) = value_at(&text, "shape", "\"von karmen\"");
    refused_at(
        "nose-unknown",
        &text,
        line,
        column,
        &[
            "not a nose shape",
            "did you mean `von_karman`?",
            "\"tangent\"",
        ],
    );
}

#[test]
fn unknown_orientations_are_refused_with_a_suggestion() {
    let text = calisto(|t| {
        with(
            t,
            "radius = 0.0635 ",
            "orientation = \"nose_to_tale\"\nradius = 0.0635 ",
        )
    });
    let (line, column) = value_at(&text, "orientation", "\"nose_to_tale\"");
    refused_at(
        "orientation-rocket",
        &text,
        line,
        column,
        &["did you mean `nose_to_tail`?"],
    );

    let text = calisto(|t| {
        with(
            t,
            "grains_position = 0.397",
            "orientation = \"nozzle_first\"\ngrains_position = 0.397",
        )
    });
    let (line, column) = value_at(&text, "orientation", "\"nozzle_first\"");
    refused_at(
        "orientation-motor",
        &text,
        line,
        column,
        &[
            "\"nozzle_to_combustion_chamber\"",
            "\"combustion_chamber_to_nozzle\"",
        ],
    );
}

#[test]
fn wind_a_constant_vector_is_accepted_and_bad_winds_are_refused() {
    let windy = calisto(|t| {
        with(
            t,
            "gravity = \"somigliana\"",
            "gravity = \"somigliana\"\nwind = [2.0, -1.0]",
        )
    });
    let calm = run_json_text(
        "wind-calm",
        &calisto(|t| {
            with(
                t,
                "gravity = \"somigliana\"",
                "gravity = \"somigliana\"\nwind = [0.0, 0.0]",
            )
        }),
    );
    let blown = run_json_text("wind-constant", &windy);
    let drift = |s: &Value| event(s, "landing")["state"]["x"].as_f64().unwrap();
    assert!(
        drift(&blown) > drift(&calm) + 10.0,
        "a 2 m/s east wind carries the descent east"
    );

    let text = calisto(|t| {
        with(
            t,
            "gravity = \"somigliana\"",
            "gravity = \"somigliana\"\nwind = \"profile\"",
        )
    });
    let (line, column) = value_at(&text, "wind", "\"profile\"");
    refused_at(
        "wind-profile-isa",
        &text,
        line,
        column,
        &["not one", "atmosphere = { profile"],
    );

    let text = calisto(|t| {
        with(
            t,
            "gravity = \"somigliana\"",
            "gravity = \"somigliana\"\nwind = [1.0, 2.0, 0.0]",
        )
    });
    let (line, column) = value_at(&text, "wind", "[1.0, 2.0, 0.0]");
    refused_at(
        "wind-three",
        &text,
        line,
        column,
        &["3 components", "[east, north]"],
    );

    let text = calisto(|t| {
        with(
            t,
            "gravity = \"somigliana\"",
            "gravity = \"somigliana\"\nwind = \"profil\"",
        )
    });
    let (line, column) = value_at(&text, "wind", "\"profil\"");
    refused_at(
        "wind-typo",
        &text,
        line,
        column,
        &["did you mean `profile`?"],
    );
}

#[test]
fn burn_time_cuts_the_curve_and_is_refused_outside_it() {
    let text = calisto(|t| {
        with(
            t,
            "grains_position = 0.397",
            "burn_time = 3.0\ngrains_position = 0.397",
        )
    });
    let cut = run_json_text("burn-time-cut", &text);
    let full = run_json_text(
        "burn-time-full",
        &calisto(|t| {
            with(
                t,
                "grains_position = 0.397",
                "burn_time = 3.9\ngrains_position = 0.397",
            )
        }),
    );
    // Burn-out: the propellant empty or the thrust law's end, one instant
    // up to the integration's round-off of the propellant's mass.
    let empty = |s: &Value| s["flight"]["burnout"]["t_s"].as_f64().unwrap();
    assert!((empty(&cut) - 3.0).abs() < 1e-6, "{}", empty(&cut));
    assert!((empty(&full) - 3.9).abs() < 1e-2, "{}", empty(&full));

    let text = calisto(|t| {
        with(
            t,
            "grains_position = 0.397",
            "burn_time = 5.0\ngrains_position = 0.397",
        )
    });
    let (line, column) = value_at(&text, "burn_time", "5.0");
    refused_at(
        "burn-time-late",
        &text,
        line,
        column,
        &["after the thrust file's last time, 3.9 s"],
    );

    let text = calisto(|t| {
        with(
            t,
            "grains_position = 0.397",
            "burn_time = [2.0, 1.0]\ngrains_position = 0.397",
        )
    });
    let (line, column) = value_at(&text, "burn_time", "[2.0, 1.0]");
    refused_at(
        "burn-time-backwards",
        &text,
        line,
        column,
        &["a burn from 2 s to 1 s"],
    );

    let text = calisto(|t| {
        with(
            t,
            "grains_position = 0.397",
            "burn_time = -1.0\ngrains_position = 0.397",
        )
    });
    let (line, column) = value_at(&text, "burn_time", "-1.0");
    refused_at(
        "burn-time-negative",
        &text,
        line,
        column,
        &["must be positive"],
    );
}

#[test]
fn a_constant_drag_coefficient_is_accepted_and_a_negative_one_refused() {
    let text = calisto(|t| {
        let off = t.find("power_off_drag = ").unwrap();
        let end = off + t[off..].find('\n').unwrap();
        format!("{}power_off_drag = 0.44{}", &t[..off], &t[end..])
    });
    run_json_text("drag-constant", &text);
    let text = calisto(|t| {
        let off = t.find("power_on_drag = ").unwrap();
        let end = off + t[off..].find('\n').unwrap();
        format!("{}power_on_drag = -0.1{}", &t[..off], &t[end..])
    });
    let (line, column) = value_at(&text, "power_on_drag", "-0.1");
    refused_at(
        "drag-negative",
        &text,
        line,
        column,
        &["must not be negative"],
    );
}

#[test]
fn fin_radius_must_be_positive() {
    let text = calisto(|t| with(t, "cant_angle = 0.5", "cant_angle = 0.5\nradius = 0.0"));
    let (line, column) = value_at(&text, "radius", "0.0 ");
    refused_at("fin-radius", &text, line, column, &["must be positive"]);
    let own = calisto(|t| with(t, "cant_angle = 0.5", "cant_angle = 0.5\nradius = 0.05"));
    run_json_text("fin-radius-own", &own);
}

#[test]
fn lower_rail_button_is_checked_against_the_upper_one() {
    let good = calisto(|t| {
        with(
            t,
            "upper_button = 0.0818,",
            "upper_button = 0.0818, lower_button = -0.6182,",
        )
    });
    let with_lower = apogee_time(&run_json_text("rail-lower", &good));
    let without = apogee_time(&run_json_text(
        "rail-no-lower",
        &calisto(|t| t.replace("heading = 0.0,", "heading = 0.0 ,")),
    ));
    assert_eq!(
        with_lower, without,
        "the lower button changes nothing in the flight"
    );

    let text = calisto(|t| {
        with(
            t,
            "upper_button = 0.0818,",
            "upper_button = 0.0818, lower_button = 0.5,",
        )
    });
    let (line, column) = value_at(&text, "lower_button", "0.5");
    refused_at(
        "rail-lower-above",
        &text,
        line,
        column,
        &["not aft of the upper one"],
    );

    let text = calisto(|t| with(t, "upper_button = 0.0818,", "lower_button = -0.6,"));
    let (line, column) = value_at(&text, "lower_button", "-0.6");
    refused_at(
        "rail-lower-alone",
        &text,
        line,
        column,
        &["without an upper one"],
    );
}
