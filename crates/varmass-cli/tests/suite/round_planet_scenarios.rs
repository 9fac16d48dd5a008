//! Issue 9 item 5 on the command line: `planet` and `launch_site` in the
//! 3-D `particle` and `rocket` kinds, the round planet's quantities, the
//! bundled `orbit-round-earth` example against its header, and bad input
//! refused at its place with exit code 2.

use crate::common::{
    assert_truncated_and_garbled_survive, example, place, refused_at, relative, scratch, varmass,
    varmass_in,
};
use serde_json::Value;

/// Runs the file `text` with `--json` and returns the summary.
fn run_text(tag: &str, text: &str) -> Value {
    let dir = scratch(tag);
    std::fs::write(dir.join("s.toml"), text).unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml", "--json"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    serde_json::from_str(&ran.stdout).unwrap()
}

fn number(v: &Value, pointer: &str) -> f64 {
    v.pointer(pointer)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("no number at {pointer} in {v}"))
}

const MU: f64 = 3.986004418e14;
const R: f64 = 6378137.0;

#[test]
fn round_planet_example_matches_its_header() {
    let text = std::fs::read_to_string(example("orbit-round-earth")).unwrap();
    assert!(text.starts_with("# ") && text.contains("The answer"));
    let listed = varmass(&["examples"]);
    assert!(
        listed.stdout.contains("orbit-round-earth"),
        "{}",
        listed.stdout
    );
    let printed = varmass(&["examples", "orbit-round-earth"]);
    assert_eq!(printed.stdout, text);
    let s = run_text("example", &text);
    assert_eq!(s["kind"], "particle");
    assert_eq!(s["units"]["altitude"], "m");
    assert_eq!(s["units"]["flight_path_angle"], "deg");
    let apogees = s["events"].as_array().unwrap();
    assert_eq!(apogees.len(), 2);
    for (event, (t, h)) in apogees
        .iter()
        .zip([(2911.178648, 928902.7593), (8733.535929, 928902.9818)])
    {
        assert_eq!(event["name"], "apogee");
        assert!(relative(number(event, "/t"), t) < 1e-9, "{event}");
        assert!(relative(number(event, "/diagnostics/altitude"), h) < 1e-9);
        assert!(number(event, "/diagnostics/flight_path_angle").abs() < 1e-9);
    }
    let end = &s["final"]["diagnostics"];
    for (key, value) in [
        ("altitude", 325085.8553),
        ("perigee_altitude", 300341.8500),
        ("apogee_altitude", 939776.1635),
        ("mechanical_energy", -28491712540.0),
    ] {
        assert!(
            relative(number(end, &format!("/{key}")), value) < 1e-9,
            "{key}: {end}"
        );
    }

    // Without J2 and rotation: Kepler's ellipse of the header, in closed form.
    let kepler = text.replace(
        "planet = \"earth\"",
        "planet = { mu = 3.986004418e14, radius = 6378137.0 }",
    );
    let s = run_text("kepler", &kepler);
    let r_p = R + 300e3;
    let a = 1.0 / (2.0 / r_p - 7900.0 * 7900.0 / MU);
    let period = std::f64::consts::TAU * (a.powi(3) / MU).sqrt();
    let apogees = s["events"].as_array().unwrap();
    assert_eq!(apogees.len(), 2);
    for (k, event) in apogees.iter().enumerate() {
        let t = (k as f64 + 0.5) * period;
        assert!(relative(number(event, "/t"), t) < 1e-10, "{event}");
        let d = &event["diagnostics"];
        assert!(relative(number(d, "/altitude"), 2.0 * a - r_p - R) < 1e-10);
        assert!(relative(number(d, "/apogee_altitude"), 2.0 * a - r_p - R) < 1e-10);
        assert!(relative(number(d, "/perigee_altitude"), 300e3) < 1e-8);
        assert!(relative(number(d, "/downrange"), std::f64::consts::PI * R) < 1e-9);
    }
}

#[test]
fn round_planet_example_writes_its_quantities() {
    let dir = scratch("example-out");
    let path = example("orbit-round-earth");
    let ran = varmass_in(&dir, &["run", path.to_str().unwrap(), "--out", "out"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let csv = std::fs::read_to_string(dir.join("out/trajectory.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.ends_with(",altitude [m],downrange [m],flight_path_angle [deg],perigee_altitude [m],apogee_altitude [m]"),
        "{header}"
    );
    assert!(dir.join("out/plot.png").is_file());
}

/// A 3-D rocket over a round planet at the pole, going straight up.
fn pole_rocket(extra: &str) -> String {
    format!(
        "[scenario]\nkind = \"rocket\"\n\n[rocket]\ndimension = 3\nplanet = {{ mu = 3.986004418e14, radius = 6378137.0 }}\nlaunch_site = {{ latitude = 90.0, longitude = 0.0 }}\nthrust_direction = [0, 0, 1]\nt_end = 3000.0\nwatch = [\"apogee\"]\nstop_on = [\"impact\"]\n{extra}\n[[rocket.stages]]\ndry_mass = 250.0\npropellant = 750.0\nexhaust_speed = 2000.0\nburn = {{ law = \"exponential\", alpha = 0.05 }}\n\n[integrator]\nrtol = 1e-12\natol = 1e-9\n"
    )
}

#[test]
fn round_planet_pole_rocket_matches_the_1d_inverse_square_rocket() {
    let round = run_text("pole", &pole_rocket(""));
    let g0 = MU / (R * R);
    let flat = format!(
        "[scenario]\nkind = \"rocket\"\n\n[rocket]\nt_end = 3000.0\nwatch = [\"apogee\"]\nstop_on = [\"impact\"]\n\n[[rocket.stages]]\ndry_mass = 250.0\npropellant = 750.0\nexhaust_speed = 2000.0\nburn = {{ law = \"exponential\", alpha = 0.05 }}\n\n[[rocket.forces]]\ntype = \"inverse_square_gravity\"\ng0 = {g0:e}\nradius = 6378137.0\n\n[integrator]\nrtol = 1e-12\natol = 1e-9\n"
    );
    let flat = run_text("flat", &flat);
    let names = |s: &Value| -> Vec<String> {
        s["events"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["name"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(names(&flat), ["burnout", "apogee", "impact"]);
    assert_eq!(names(&round), names(&flat));
    for (a, b) in flat["events"]
        .as_array()
        .unwrap()
        .iter()
        .zip(round["events"].as_array().unwrap())
    {
        assert!(
            relative(number(b, "/t"), number(a, "/t")) < 1e-9,
            "{a} / {b}"
        );
        let h = number(b, "/diagnostics/altitude");
        let x = number(a, "/state/x");
        assert!((h - x).abs() <= 1e-9 * x.abs().max(1.0), "{h} against {x}");
        let e_round = number(b, "/diagnostics/mechanical_energy");
        let e_flat = number(a, "/diagnostics/mechanical_energy");
        // The flat potential is zero at the ground, the central one at infinity.
        let m = number(a, "/state/m");
        assert!(relative(e_round + m * MU / R, e_flat) < 1e-9);
    }
}

#[test]
fn round_planet_refuses_bad_input_at_its_place() {
    let orbit = std::fs::read_to_string(example("orbit-round-earth")).unwrap();
    let bad = |tag: &str, from: &str, to: &str, at: &str, says: &[&str]| {
        assert!(orbit.contains(from), "{from}");
        let text = orbit.replacen(from, to, 1);
        let (line, column) = place(&text, at);
        refused_at(tag, &text, line, column, says);
    };
    bad(
        "latitude",
        "latitude = 28.5",
        "latitude = 95.0",
        "95.0",
        &["[-90, 90]"],
    );
    bad(
        "fpa",
        "flight_path_angle = 0.0",
        "flight_path_angle = 120.0",
        "120.0",
        &["outside [-90, 90]"],
    );
    bad(
        "planet-name",
        "\nplanet = \"earth\"",
        "\nplanet = \"eart\"",
        "\"eart\"",
        &["did you mean `earth`"],
    );
    bad(
        "planet-key",
        "\nplanet = \"earth\"",
        "\nplanet = { mu = 3.9e14, radius = 6.4e6, j3 = 1e-6 }",
        "j3",
        &["unknown key `j3`"],
    );
    bad(
        "planet-radius",
        "\nplanet = \"earth\"",
        "\nplanet = { mu = 3.9e14, radius = -6.4e6 }",
        "-6.4e6",
        &["positive"],
    );
    bad(
        "site-key",
        "speed = 7900.0",
        "sped = 7900.0",
        "sped",
        &["did you mean `speed`"],
    );
    bad(
        "one-dimension",
        "dimension = 3\n",
        "dimension = 1\n",
        "\"earth\"\nlaunch_site",
        &["dimension = 3"],
    );
    bad(
        "both",
        "mass = 1000.0",
        "mass = 1000.0\nposition = [7e6, 0, 0]",
        "[7e6, 0, 0]",
        &["beside `launch_site`"],
    );
    bad(
        "no-start",
        "launch_site = { latitude = 28.5, longitude = -80.6, altitude = 300e3, azimuth = 90.0, flight_path_angle = 0.0, speed = 7900.0, from_turning_ground = false }\n",
        "",
        "[particle]",
        &["neither `launch_site` nor `position`"],
    );
    bad(
        "no-planet",
        "\nplanet = \"earth\"\n",
        "\n",
        "{ latitude",
        &["needs a round planet"],
    );
    bad(
        "below-centre",
        "altitude = 300e3",
        "altitude = -7e6",
        "-7e6",
        &["below the planet's centre"],
    );
    bad(
        "flat-gravity",
        "[integrator]",
        "[[particle.forces]]\ntype = \"gravity\"\ng = 9.81\n\n[integrator]",
        "\"gravity\"\ng = 9.81",
        &["flat-Earth gravity"],
    );
}

#[test]
fn round_planet_truncated_and_garbled_example_never_panics() {
    let text = std::fs::read_to_string(example("orbit-round-earth")).unwrap();
    let checked = assert_truncated_and_garbled_survive(&[text], 0x5eed_0905);
    assert!(checked > 100, "{checked}");
}

#[test]
fn round_planet_launch_from_the_turning_ground_keeps_its_speed_relative_to_it() {
    // 400 m/s straight up from the equator off a turning Earth: the inertial
    // start adds omega R eastward; the flight-path angle of the inertial
    // velocity is below 90 degrees by atan(omega R / 400).
    let text = "[scenario]\nkind = \"particle\"\n\n[particle]\ndimension = 3\nplanet = \"earth\"\nlaunch_site = { latitude = 0.0, longitude = 0.0, speed = 400.0 }\nmass = 1.0\nt_end = 0.001\n";
    let s = run_text("turning", text);
    let omega_r = 7.2921159e-5 * R;
    // The state at the start is not in the summary; at t = 1 ms the body has
    // barely moved.
    let d = &s["final"]["diagnostics"];
    let gamma = number(d, "/flight_path_angle");
    let expected = (400.0_f64).atan2(omega_r).to_degrees();
    assert!(
        (gamma - expected).abs() < 1e-3,
        "{gamma} against {expected}"
    );
    let speed = number(d, "/speed");
    assert!((speed - 400.0_f64.hypot(omega_r)).abs() < 0.01, "{speed}");
}
