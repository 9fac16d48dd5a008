//! The `rocket_flight` kind: the bundled example `calisto` (RocketPy's
//! "First Simulation") reaches RocketPy's apogee within 0.5 % and is the
//! library's own `varmass::flight` of the same inputs to 1e-9 relative;
//! an unknown surface type and a missing drag file are refused at their
//! place in the scenario file.

use serde_json::Value;
use varmass::environment::GravityModel;
use varmass::flight::{RocketFlight, APOGEE, LANDING};
use varmass::integrate::{DynState, NoObserver, Options, Solver, State};
use varmass::model::simulate;

use crate::calisto;
use crate::common::{
    event, example, number, place, refused_at, relative, repository, run_example_out, varmass,
};

/// RocketPy 1.13.0's apogee of Calisto, m above the ground.
const ROCKETPY_APOGEE_AGL_M: f64 = 3305.571;

/// The library's Calisto (the shared builders of the library's bench and
/// tests), its thrust curve read from the example's motor file by the
/// command line's reader.
fn library_calisto() -> RocketFlight {
    let curve =
        varmass_cli::motor_files::read(&repository().join("data/motors/Cesaroni_M1670.eng"))
            .unwrap()
            .curve;
    calisto::with_parachutes(calisto::calisto_with_motor(
        calisto::motor_of(curve),
        GravityModel::Somigliana,
        calisto::calisto_rail(),
    ))
}

/// The state of a summary's event, in the flight's state order (its
/// attitude in non-rolling axes and the roll, theory (V.84)).
fn state(summary: &Value, name: &str) -> Vec<f64> {
    let names = [
        "x",
        "y",
        "z",
        "vx",
        "vy",
        "vz",
        "qw_n",
        "qx_n",
        "qy_n",
        "qz_n",
        "omega_n_x",
        "omega_n_y",
        "omega_n_z",
        "roll",
        "m_propellant",
    ];
    let values = &event(summary, name)["state"];
    names
        .iter()
        .map(|n| {
            values[n]
                .as_f64()
                .unwrap_or_else(|| panic!("{n} in {values}"))
        })
        .collect()
}

#[test]
fn calisto_example_reaches_rocketpys_apogee_and_is_the_librarys_flight() {
    let ran = varmass(&["run", example("calisto").to_str().unwrap(), "--json"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let summary: Value = serde_json::from_str(&ran.stdout).unwrap();

    let flight = library_calisto();
    let mut built = flight.build().unwrap();
    let mut solver = Solver::<DynState>::new(Options::new(Default::default(), 1e-9, 1e-9)).unwrap();
    let run = simulate(&mut built.model, &mut solver, 600.0, &mut NoObserver).unwrap();

    let at_apogee = state(&summary, APOGEE);
    let top = built.dry_centre_position_m(&at_apogee);
    let difference = relative(top.z, ROCKETPY_APOGEE_AGL_M);
    println!(
        "apogee {:.3} m AGL, RocketPy 3305.571 m: {:.4} %",
        top.z,
        100.0 * difference
    );
    assert!(difference < 0.005, "apogee {} m", top.z);
    // The summary's `flight` object: the centre of dry mass's apogee, as
    // RocketPy reports it, and the landing, from the same run.
    let flight = &summary["flight"];
    let reported = flight["apogee"]["height_m"].as_f64().unwrap();
    assert!(
        relative(reported, top.z) < 1e-12,
        "{reported} against {}",
        top.z
    );
    let altitude = flight["apogee"]["altitude_m"].as_f64().unwrap();
    assert!(relative(altitude, top.z + 1400.0) < 1e-12);
    let library_landing = run.events.iter().find(|e| e.name == LANDING).unwrap();
    let landed = built.dry_centre_position_m(library_landing.y.as_slice());
    let east = flight["landing"]["east_m"].as_f64().unwrap();
    assert!(
        (east - landed.x).abs() < 1e-6,
        "{east} against {}",
        landed.x
    );
    assert_eq!(flight["parachutes"][0]["name"], "drogue");
    assert!(flight["max_mach"]["value"].as_f64().unwrap() > 0.85);
    assert!(summary.get("warnings").is_none(), "{}", summary["warnings"]);

    for name in [APOGEE, LANDING] {
        let library = run.events.iter().find(|e| e.name == name).unwrap();
        let cli = event(&summary, name);
        let t = cli["t"].as_f64().unwrap();
        assert!(
            relative(t, library.t) < 1e-9,
            "{name}: {t} against {}",
            library.t
        );
        let p = built.dry_centre_position_m(&state(&summary, name));
        let q = built.dry_centre_position_m(library.y.as_slice());
        assert!(
            (p - q).norm() <= 1e-9 * q.norm().max(1.0),
            "{name}: {p} against {q}"
        );
    }
    assert_eq!(summary["final"]["stop"], "landing", "{}", summary["final"]);
}

/// The example with its data files named by absolute paths (the scenario
/// is written in a scratch folder), after `edit`.
fn calisto_text(edit: impl Fn(String) -> String) -> String {
    let text = std::fs::read_to_string(example("calisto")).unwrap();
    let data = repository().join("data");
    edit(text.replace("\"../data", &format!("\"{}", data.display())))
}

#[test]
fn unknown_surface_type_is_refused_at_its_value_with_a_suggestion() {
    let text = calisto_text(|t| t.replace("type = \"tail\"", "type = \"tale\""));
    let (line, column) = place(&text, "\"tale\"");
    refused_at(
        "rocket-flight-surface",
        &text,
        line,
        column,
        &["tale", "did you mean", "tail"],
    );
}

#[test]
fn missing_drag_file_is_refused_at_its_name_with_its_path() {
    let text = calisto_text(|t| {
        let off = t.find("power_off_drag = ").unwrap();
        let end = off + t[off..].find('\n').unwrap();
        format!(
            "{}power_off_drag = \"no-such-drag.csv\"{}",
            &t[..off],
            &t[end..]
        )
    });
    let (line, column) = place(&text, "\"no-such-drag.csv\"");
    refused_at(
        "rocket-flight-drag",
        &text,
        line,
        column,
        &["drag curve", "no-such-drag.csv"],
    );
}

#[test]
fn calisto_run_prints_the_flight_summary_and_draws_its_path() {
    let (_dir, out, ran) = run_example_out("calisto", "rocket-flight-out");
    for line in [
        "flight:",
        "rail exit",
        "apogee",
        "m above the ground",
        "max Mach",
        "max angle of attack",
        "static margin",
        "drogue",
        "landing",
    ] {
        assert!(ran.stdout.contains(line), "{line} in {}", ran.stdout);
    }
    assert!(!ran.stdout.contains("warning:"), "{}", ran.stdout);
    for file in [
        "trajectory.csv",
        "summary.json",
        "plot.svg",
        "path.svg",
        "path.png",
    ] {
        let path = out.join(file);
        let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        assert!(size > 1000, "{} has {size} bytes", path.display());
    }
    // The trajectory has the flight's columns, and its `height` at the
    // apogee row is the summary's.
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for column in [
        "height [m]",
        "mach,",
        "angle_of_attack [deg]",
        "static_margin [cal]",
        "dynamic_pressure [Pa]",
        "precession [deg]",
    ] {
        assert!(header.contains(column), "{column} in {header}");
    }
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let names: Vec<&str> = header.split(',').collect();
    let height = names.iter().position(|n| *n == "height [m]").unwrap();
    let highest = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(height).unwrap().parse::<f64>().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    let apogee = number(&summary, "/flight/apogee/height_m");
    assert!(
        relative(highest, apogee) < 1e-12,
        "{highest} against {apogee}"
    );
}

#[test]
fn a_rocket_without_fins_flies_to_the_ground_with_a_warning() {
    let text = calisto_text(|t| {
        let start = t
            .find("[[rocket_flight.surfaces]]\ntype = \"fins\"")
            .unwrap();
        let end = start + 1 + t[start + 1..].find("[[rocket_flight.surfaces]]").unwrap();
        format!("{}{}", &t[..start], &t[end..])
    });
    assert!(!text.contains("\"fins\""));
    let dir = crate::common::scratch("rocket-flight-unstable");
    std::fs::write(dir.join("s.toml"), &text).unwrap();
    let ran = crate::common::varmass_in(&dir, &["run", "s.toml"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(
        ran.stdout
            .contains("warning: the stability margin at rail exit is negative"),
        "{}",
        ran.stdout
    );
    let summary = crate::common::run_json_text("rocket-flight-unstable-json", &text);
    assert_eq!(summary["final"]["stop"], "landing");
    assert!(number(&summary, "/flight/rail_exit/stability_margin_calibres") < 0.0);
    assert!(summary["warnings"][0]
        .as_str()
        .unwrap()
        .contains("negative"));
}

#[test]
fn a_motor_longer_than_the_rocket_is_refused() {
    let text = calisto_text(|t| t.replace("grains = { count = 5,", "grains = { count = 25,"));
    let (line, column) = place(&text, "[rocket_flight]\n");
    refused_at(
        "rocket-flight-long-motor",
        &text,
        line,
        column,
        &[
            "motor is 3.1200 m long",
            "longer than the rocket",
            "2.5327 m",
        ],
    );
}

#[test]
fn parachutes_open_after_any_event_or_at_a_formulas_zero() {
    let text = calisto_text(|t| {
        t.replace(
            "trigger = \"apogee\"",
            "trigger = { after = \"apogee\", delay = 2.0 }",
        )
        .replace(
            "trigger = 800.0 ",
            "trigger = { when = \"height - 800\", direction = \"falling\" } ",
        )
    });
    let formula = crate::common::run_json_text("rocket-flight-triggers", &text);
    let height = crate::common::run_json_text("rocket-flight-height", &calisto_text(|t| t));
    let apogee = number(&formula, "/flight/apogee/t_s");
    let drogue = number(&formula, "/flight/parachutes/0/trigger_s");
    assert!((drogue - apogee - 2.0).abs() < 1e-9, "{drogue} {apogee}");
    // The formula `height - 800` falling is the height trigger at 800 m:
    // the same height at the main's opening (the flight before differs by
    // the drogue's later opening).
    let open = |s: &Value| number(s, "/flight/parachutes/1/open/height_m");
    assert!((open(&formula) - open(&height)).abs() < 1e-6);
}

#[test]
fn parachute_triggers_are_refused_at_their_place() {
    let cases = [
        (
            "{ after = \"apogeee\" }",
            "\"apogeee\"",
            &["no event `apogeee`", "apogee", "rail_exit"][..],
        ),
        ("{ when = \"hieght - 800\" }", "hieght", &["hieght"][..]),
        (
            "{ after = \"apogee\", when = \"height\" }",
            "\"height\"",
            &["both `after` and `when`"][..],
        ),
        (
            "{ delay = 2 }",
            "{ delay = 2 }",
            &["without `after` or `when`"][..],
        ),
    ];
    for (k, (trigger, at, needles)) in cases.iter().enumerate() {
        let text =
            calisto_text(|t| t.replace("trigger = \"apogee\"", &format!("trigger = {trigger}")));
        let (line, column) = place(&text, at);
        refused_at(
            &format!("rocket-flight-trigger-{k}"),
            &text,
            line,
            column,
            needles,
        );
    }
}

/// Calisto's margin at t = 0 from a `varmass run --json` of `text`.
fn initial_margin(tag: &str, text: &str) -> f64 {
    let summary = crate::common::run_json_text(tag, text);
    number(&summary, "/flight/initial_static_margin_calibres")
}

#[test]
fn elliptical_fins_and_airfoils_are_the_librarys() {
    use varmass::aero::{AirfoilLift, AngleUnit, EllipticalFins, Surface, TrapezoidalFins};
    let flat = initial_margin("rocket-flight-flat", &calisto_text(|t| t));
    // An airfoil of slope 2π is the flat plate the fins are without one.
    let two_pi = calisto_text(|t| {
        t.replace(
            "cant_angle = 0.5 ",
            "airfoil = { lift_slope = 6.283185307179586 }\ncant_angle = 0.5 ",
        )
    });
    assert!((initial_margin("rocket-flight-2pi", &two_pi) - flat).abs() < 1e-12);
    // A lift table in degrees, and the library's margin with that slope.
    let dir = crate::common::scratch("rocket-flight-airfoil");
    std::fs::write(
        dir.join("lift.csv"),
        "alpha_deg,cl\n-10,-1.0\n0,0\n10,1.0\n20,1.6\n",
    )
    .unwrap();
    let table = calisto_text(|t| {
        t.replace(
            "cant_angle = 0.5 ",
            &format!(
                "airfoil = {{ file = \"{}\", unit = \"degrees\" }}\ncant_angle = 0.5 ",
                dir.join("lift.csv").display()
            ),
        )
    });
    let with_table = initial_margin("rocket-flight-table", &table);
    let library = library_calisto();
    let lift = AirfoilLift::from_table(
        &[(-10.0, -1.0), (0.0, 0.0), (10.0, 1.0), (20.0, 1.6)],
        AngleUnit::Degrees,
    )
    .unwrap();
    let margin_with = |surfaces: Vec<Surface>| {
        let mut aero = varmass::aero::Aerodynamics::builder(0.0635);
        for s in surfaces {
            aero = aero.surface(s);
        }
        let aero = aero
            .drag(
                library
                    .rocket
                    .aerodynamics
                    .drag_curve(varmass::aero::Propulsion::PowerOn)
                    .clone(),
                library
                    .rocket
                    .aerodynamics
                    .drag_curve(varmass::aero::Propulsion::PowerOff)
                    .clone(),
            )
            .build()
            .unwrap();
        let mut flight = library.clone();
        flight.rocket.aerodynamics = aero;
        flight.build().unwrap()
    };
    let surfaces = library.rocket.aerodynamics.surfaces().to_vec();
    let with_lift: Vec<Surface> = surfaces
        .iter()
        .map(|s| match s {
            Surface::TrapezoidalFins(f) => Surface::TrapezoidalFins(TrapezoidalFins {
                airfoil: Some(lift),
                ..*f
            }),
            other => *other,
        })
        .collect();
    let expected = start_margin(margin_with(with_lift));
    assert!(
        relative(with_table, expected) < 1e-12,
        "{with_table} against {expected}"
    );
    assert!((with_table - flat).abs() > 1e-3);
    // Elliptical fins of the same root chord and span.
    let elliptical = calisto_text(|t| {
        t.replace("type = \"fins\"", "type = \"elliptical_fins\"")
            .replace("tip_chord = 0.060                          # m\n", "")
    });
    let with_ellipses = initial_margin("rocket-flight-elliptical", &elliptical);
    let ellipses: Vec<Surface> = surfaces
        .iter()
        .map(|s| match s {
            Surface::TrapezoidalFins(f) => Surface::EllipticalFins(EllipticalFins {
                count: f.count,
                root_chord_m: f.root_chord_m,
                span_m: f.span_m,
                cant_angle_rad: f.cant_angle_rad,
                body_radius_m: f.body_radius_m,
                position_m: f.position_m,
                airfoil: None,
            }),
            other => *other,
        })
        .collect();
    let expected = start_margin(margin_with(ellipses));
    assert!(
        relative(with_ellipses, expected) < 1e-12,
        "{with_ellipses} against {expected}"
    );
}

/// The static margin at the start of a built flight.
fn start_margin(mut built: varmass::flight::Flight) -> f64 {
    use varmass::model::Model;
    let specs = built.model.quantities();
    let (t, y) = built.model.start();
    let mut values = vec![0.0; specs.len()];
    built.model.evaluate_quantities(t, &y, &mut values);
    let k = specs
        .iter()
        .position(|s| s.name == "static_margin")
        .unwrap();
    values[k]
}

/// A RocketPy 1.13 result of bench/results/rocketpy/.
fn rocketpy(variant: &str) -> Value {
    let path = repository().join(format!(
        "bench/results/rocketpy/{variant}_rocketpy_1.13.0.json"
    ));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn canopy_added_mass_moves_ndrts_landing_as_it_moves_rocketpys() {
    let text = std::fs::read_to_string(example("ndrt-2020"))
        .unwrap()
        .replace(
            "\"../data",
            &format!("\"{}", repository().join("data").display()),
        );
    let with = text.replace("lag = 1.0 ", "added_mass = true\nlag = 1.0 ");
    assert_eq!(with.matches("added_mass = true").count(), 2);
    let plain = crate::common::run_json_text("ndrt-plain", &text);
    let added = crate::common::run_json_text("ndrt-added", &with);
    let landing = |s: &Value| {
        (
            number(s, "/flight/landing/t_s"),
            number(s, "/flight/landing/east_m"),
            number(s, "/flight/landing/north_m"),
        )
    };
    let (v0, v1) = (landing(&plain), landing(&added));
    // RocketPy with varmass's lever arms and jet damping, without and with
    // its canopies' added mass.
    let figures = |variant: &str| {
        let f = &rocketpy(variant)["flight_figures"];
        (
            number(f, "/t_final_s"),
            number(f, "/x_impact_m"),
            number(f, "/y_impact_m"),
        )
    };
    let r0 = figures("ndrt_2020_no_added_mass_full_jet_damping_cdm_to_cm");
    let r1 = figures("ndrt_2020_full_jet_damping_cdm_to_cm");
    let (dt, dr) = (v1.0 - v0.0, r1.0 - r0.0);
    println!(
        "added mass: landing {dt:+.3} s, ({:+.2}, {:+.2}) m; RocketPy {dr:+.3} s, ({:+.2}, {:+.2}) m",
        v1.1 - v0.1,
        v1.2 - v0.2,
        r1.1 - r0.1,
        r1.2 - r0.2
    );
    assert!(dt < -0.3 && relative(dt, dr) < 0.1, "{dt} against {dr}");
    let shift = ((v1.1 - v0.1) - (r1.1 - r0.1)).hypot((v1.2 - v0.2) - (r1.2 - r0.2));
    assert!(shift < 0.5, "{shift} m");
}

#[test]
fn thrust_and_drag_factors_scale_the_curves() {
    let apogee = |tag: &str, edit: &dyn Fn(String) -> String| {
        let summary = crate::common::run_json_text(tag, &calisto_text(edit));
        number(&summary, "/flight/apogee/height_m")
    };
    let plain = apogee("factors-plain", &|t| t);
    let ones = apogee("factors-ones", &|t| {
        t.replace(
            "position = -1.255 ",
            "thrust_factor = 1.0\nposition = -1.255 ",
        )
        .replace(
            "atmosphere = \"isa\"",
            "power_off_drag_factor = 1.0\npower_on_drag_factor = 1.0\natmosphere = \"isa\"",
        )
    });
    assert_eq!(ones, plain);
    let stronger = apogee("factors-thrust", &|t| {
        t.replace(
            "position = -1.255 ",
            "thrust_factor = 1.02\nposition = -1.255 ",
        )
    });
    let draggier = apogee("factors-drag", &|t| {
        t.replace(
            "atmosphere = \"isa\"",
            "power_off_drag_factor = 1.1\natmosphere = \"isa\"",
        )
    });
    println!("apogee {plain} m; thrust x1.02: {stronger} m; power-off drag x1.1: {draggier} m");
    assert!(stronger > plain + 10.0 && draggier < plain - 10.0);
    let text = calisto_text(|t| {
        t.replace(
            "position = -1.255 ",
            "thrust_factor = 0.0\nposition = -1.255 ",
        )
    });
    let (line, column) = place(&text, "0.0\nposition = -1.255");
    refused_at("factors-zero", &text, line, column, &["thrust_factor"]);
}
