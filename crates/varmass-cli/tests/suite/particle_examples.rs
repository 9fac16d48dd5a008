//! Issue 4: the `particle`, `rocket` and `chain` kinds through the binary.
//! Each bundled example of these kinds runs, and its summary matches the
//! closed form of `varmass::analytic` to 1e-9 relative (Tsiolkovsky's first
//! and second problems, the two-stage rocket equation, the chain's heights
//! of rest, the particle absorbing and expelling at once), or, for scenario
//! B (no closed form), the reference values of `shared/bench/SCENARIOS.md`
//! to 1e-6 m and 1e-7 s.

use crate::common::{example, relative, run_example_out, varmass};
use serde_json::Value;
use varmass::analytic::{self, BurnLaw, ExampleVariant};

fn run_json(name: &str, extra: &[&str]) -> Value {
    let path = example(name);
    let mut args = vec!["run", path.to_str().unwrap(), "--json"];
    args.extend_from_slice(extra);
    let ran = varmass(&args);
    assert_eq!(ran.code, 0, "{name}: {}", ran.stderr);
    serde_json::from_str(&ran.stdout).expect("--json prints JSON")
}

fn number(v: &Value, pointer: &str) -> f64 {
    v.pointer(pointer)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("{pointer} missing in {v}"))
}

fn event_names(s: &Value) -> Vec<&str> {
    s["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["name"].as_str().unwrap())
        .collect()
}

fn state_keys<'a>(s: &'a Value, pointer: &str) -> Vec<&'a str> {
    s.pointer(pointer)
        .and_then(Value::as_object)
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect()
}

fn close(what: &str, got: f64, want: f64, tolerance: f64) {
    let r = relative(got, want);
    assert!(
        r <= tolerance,
        "{what}: {got} vs {want} (relative {r:e} > {tolerance:e})"
    );
}

/// The rocket of the Tsiolkovsky examples (and of scenario A).
fn tsiolkovsky_rocket() -> analytic::Rocket {
    analytic::Rocket {
        dry_mass_kg: 250.0,
        propellant_mass_kg: 750.0,
        exhaust_speed_m_s: 2000.0,
        burn_law: BurnLaw::Exponential { alpha_per_s: 0.05 },
    }
}

#[test]
fn tsiolkovsky_free_matches_the_first_problem() {
    let s = run_json("tsiolkovsky-free", &[]);
    assert_eq!(s["kind"], "particle");
    assert_eq!(event_names(&s), ["burnout"]);
    assert_eq!(s["final"]["stop"], "burnout");
    assert_eq!(
        state_keys(&s, "/final/state"),
        ["x", "v", "m", "transferred_engine"]
    );
    assert_eq!(s["units"]["x"], "m");
    assert_eq!(s["units"]["v"], "m/s");
    assert_eq!(s["units"]["m"], "kg");
    assert_eq!(s["units"]["transferred_engine"], "kg");
    let rocket = tsiolkovsky_rocket();
    let t_f = analytic::burnout_time_s(&rocket).unwrap();
    let t = number(&s, "/final/t");
    close("burnout time", t, t_f, 1e-9);
    let want = analytic::first_problem_state(&rocket, 0.0, t_f).unwrap();
    close("v", number(&s, "/final/state/v"), want.velocity_m_s, 1e-9);
    close("x", number(&s, "/final/state/x"), want.position_m, 1e-9);
    close("m", number(&s, "/final/state/m"), want.mass_kg, 1e-9);
    close(
        "transferred",
        number(&s, "/final/state/transferred_engine"),
        750.0,
        1e-9,
    );
    // The rocket equation (8.29) and the diagnostics.
    close(
        "delta-v",
        want.velocity_m_s,
        analytic::rocket_equation_delta_v_m_s(2000.0, 250.0, 750.0).unwrap(),
        1e-14,
    );
    close(
        "momentum",
        number(&s, "/final/diagnostics/momentum"),
        250.0 * want.velocity_m_s,
        1e-9,
    );
    close(
        "kinetic energy",
        number(&s, "/final/diagnostics/kinetic_energy"),
        0.5 * 250.0 * want.velocity_m_s.powi(2),
        1e-9,
    );
}

#[test]
fn tsiolkovsky_vertical_is_scenario_a_to_its_apogee() {
    let s = run_json("tsiolkovsky-vertical", &[]);
    assert_eq!(s["kind"], "rocket");
    assert_eq!(event_names(&s), ["burnout", "apogee"]);
    assert_eq!(s["final"]["stop"], "apogee");
    let want = analytic::second_problem_summary(&tsiolkovsky_rocket(), 9.81).unwrap();
    // SCENARIOS.md's figures, as a check of the closed form used here.
    close("t_f", want.burnout_time_s, 27.725887222397812, 1e-15);
    close("H", want.ceiling_m, 353370.498066, 1e-11);
    close(
        "burnout t",
        number(&s, "/events/0/t"),
        want.burnout_time_s,
        1e-9,
    );
    close(
        "burnout v",
        number(&s, "/events/0/state/v"),
        want.burnout_speed_m_s,
        1e-9,
    );
    close(
        "burnout x",
        number(&s, "/events/0/state/x"),
        want.burnout_height_m,
        1e-9,
    );
    close("burnout m", number(&s, "/events/0/state/m"), 250.0, 1e-9);
    close("apogee t", number(&s, "/final/t"), want.apogee_time_s, 1e-9);
    close(
        "apogee x",
        number(&s, "/final/state/x"),
        want.ceiling_m,
        1e-9,
    );
    let v = number(&s, "/final/state/v");
    assert!(v.abs() < 1e-9 * want.burnout_speed_m_s, "v at apogee {v}");
    // Uniform gravity has a potential: the coast conserves the mechanical energy.
    let at_burnout = number(&s, "/events/0/diagnostics/mechanical_energy");
    let at_apogee = number(&s, "/final/diagnostics/mechanical_energy");
    close("mechanical energy", at_apogee, at_burnout, 1e-9);
    close(
        "potential energy",
        number(&s, "/final/diagnostics/potential_energy"),
        250.0 * 9.81 * want.ceiling_m,
        1e-9,
    );
}

/// Scenario B's reference values (SCENARIOS.md: DOP853 at rtol 1e-13).
struct ReferenceB;

impl ReferenceB {
    const BURNOUT: [(&'static str, f64); 5] = [
        ("x", 2176.52559917),
        ("z", 12494.9349909),
        ("vx", 65.9735422254),
        ("vz", 425.651354435),
        ("m", 888.170272213),
    ];
    const APOGEE_T: f64 = 96.7128696851;
    const APOGEE_Z: f64 = 19559.4001132;
    const IMPACT_T: f64 = 174.257789130;
    const IMPACT_X: f64 = 7102.37699918;
}

/// Scenario B's events against the reference: positions to `metres`, times
/// to `seconds` (velocities to `metres` per second, the mass to `metres` kg).
fn check_ascent(s: &Value, metres: f64, seconds: f64) {
    assert_eq!(event_names(s), ["burnout", "apogee", "impact"]);
    assert_eq!(s["final"]["stop"], "impact");
    assert_eq!(
        state_keys(s, "/final/state"),
        ["x", "y", "z", "vx", "vy", "vz", "m", "transferred_motor"]
    );
    let at = |pointer: &str, want: f64, tolerance: f64| {
        let got = number(s, pointer);
        assert!(
            (got - want).abs() <= tolerance,
            "{pointer}: {got} vs {want} (difference {:e} > {tolerance:e})",
            (got - want).abs()
        );
    };
    at("/events/0/t", 60.0, seconds);
    for (key, want) in ReferenceB::BURNOUT {
        at(&format!("/events/0/state/{key}"), want, metres);
    }
    at("/events/0/state/y", 0.0, 0.0);
    at("/events/1/t", ReferenceB::APOGEE_T, seconds);
    at("/events/1/state/z", ReferenceB::APOGEE_Z, metres);
    at("/events/2/t", ReferenceB::IMPACT_T, seconds);
    at("/events/2/state/x", ReferenceB::IMPACT_X, metres);
    at("/final/t", ReferenceB::IMPACT_T, seconds);
}

#[test]
fn ascent_3dof_is_scenario_b_to_impact() {
    // As the example stands (rtol = atol = 1e-9, the scenario's settings).
    check_ascent(&run_json("ascent-3dof", &[]), 1e-6, 1e-7);
    // At the reference's own tolerances, to the digits SCENARIOS.md prints.
    check_ascent(
        &run_json("ascent-3dof", &["--rtol", "1e-13", "--atol", "1e-12"]),
        1e-7,
        1e-9,
    );
}

/// Issue 4's chain: a 1 kg body thrown up at 10 m/s, 0.5 kg/m of chain.
fn chain() -> analytic::ChainHeap {
    analytic::ChainHeap {
        body_mass_kg: 1.0,
        chain_density_kg_m: 0.5,
        launch_speed_m_s: 10.0,
        gravity_m_s2: 9.81,
        initial_height_m: 0.0,
    }
}

#[test]
fn chain_heap_stops_at_the_heights_of_rest() {
    for (name, variant) in [
        ("chain-heap", ExampleVariant::Exact),
        ("chain-heap-chapter", ExampleVariant::Chapter),
    ] {
        let s = run_json(name, &[]);
        assert_eq!(s["kind"], "chain");
        assert_eq!(event_names(&s), ["apogee"], "{name}");
        assert_eq!(s["final"]["stop"], "apogee");
        assert_eq!(
            state_keys(&s, "/final/state"),
            ["x", "v", "m", "transferred_chain"]
        );
        let heap = chain();
        let height = analytic::chain_rest_height_m(&heap, variant).unwrap();
        let time = analytic::chain_rest_time_s(&heap, variant).unwrap();
        close(name, number(&s, "/final/state/x"), height, 1e-9);
        close(name, number(&s, "/final/t"), time, 1e-9);
        close(name, number(&s, "/final/state/m"), 1.0 + 0.5 * height, 1e-9);
        close(
            name,
            number(&s, "/final/state/transferred_chain"),
            0.5 * height,
            1e-9,
        );
    }
    // The closed forms the examples quote.
    let exact = analytic::chain_rest_height_m(&chain(), ExampleVariant::Exact).unwrap();
    let by_hand = 2.0 * ((1.0 + 3.0 * 0.5 * 100.0 / (2.0 * 9.81f64)).cbrt() - 1.0);
    close("exact x*", exact, by_hand, 1e-14);
    let chapter = analytic::chain_rest_height_m(&chain(), ExampleVariant::Chapter).unwrap();
    let by_hand = -2.0 + (4.0 + 100.0 / (0.5 * 9.81f64)).sqrt();
    close("chapter x*", chapter, by_hand, 1e-14);
}

#[test]
fn two_stage_gains_the_multistage_delta_v() {
    let s = run_json("two-stage", &[]);
    assert_eq!(event_names(&s), ["staging", "burnout"]);
    assert_eq!(s["final"]["stop"], "burnout");
    assert_eq!(
        state_keys(&s, "/final/state"),
        ["x", "v", "m", "transferred_first", "transferred_second"]
    );
    let stages = [
        analytic::Stage {
            dry_mass_kg: 1000.0,
            propellant_mass_kg: 9000.0,
            exhaust_speed_m_s: 3000.0,
        },
        analytic::Stage {
            dry_mass_kg: 100.0,
            propellant_mass_kg: 900.0,
            exhaust_speed_m_s: 3500.0,
        },
    ];
    let per_stage = analytic::multistage_delta_v_per_stage_m_s(&stages, 0.0).unwrap();
    let total = analytic::multistage_delta_v_m_s(&stages, 0.0).unwrap();
    close("staging t", number(&s, "/events/0/t"), 100.0, 1e-9);
    close(
        "staging v",
        number(&s, "/events/0/state/v"),
        per_stage[0],
        1e-9,
    );
    // The event's state is before the stage is dropped.
    close("staging m", number(&s, "/events/0/state/m"), 2000.0, 1e-9);
    close("burnout t", number(&s, "/final/t"), 150.0, 1e-9);
    close("burnout v", number(&s, "/final/state/v"), total, 1e-9);
    close("burnout m", number(&s, "/final/state/m"), 100.0, 1e-9);
    close("delta-v by hand", total, 13173.29210219, 1e-11);
}

#[test]
fn absorb_and_expel_matches_the_closed_form() {
    let s = run_json("absorb-and-expel", &[]);
    assert_eq!(event_names(&s), ["burnout"]);
    assert_eq!(
        state_keys(&s, "/final/state"),
        ["x", "v", "m", "transferred_jet", "transferred_sweep"]
    );
    let particle = analytic::AbsorbingExpellingParticle {
        initial_mass_kg: 100.0,
        initial_velocity_m_s: 0.0,
        expelled_rate_kg_s: 2.0,
        expelled_relative_speed_m_s: 800.0,
        absorbed_rate_kg_s: 0.5,
        absorbed_velocity_m_s: 0.0,
        gravity_m_s2: 9.81,
    };
    let t = number(&s, "/final/t");
    close("burnout t", t, 30.0, 1e-9);
    let want = analytic::absorbing_expelling_particle(&particle, 30.0).unwrap();
    close("v", number(&s, "/final/state/v"), want.velocity_m_s, 1e-9);
    close("x", number(&s, "/final/state/x"), want.position_m, 1e-9);
    close("m", number(&s, "/final/state/m"), want.mass_kg, 1e-9);
    close(
        "absorbed",
        number(&s, "/final/state/transferred_sweep"),
        15.0,
        1e-9,
    );
    close(
        "expelled",
        number(&s, "/final/state/transferred_jet"),
        60.0,
        1e-9,
    );
}

const MINE: [&str; 7] = [
    "tsiolkovsky-free",
    "tsiolkovsky-vertical",
    "ascent-3dof",
    "two-stage",
    "absorb-and-expel",
    "chain-heap",
    "chain-heap-chapter",
];

#[test]
fn examples_check_print_and_write_their_folders() {
    let listed = varmass(&["examples"]);
    for name in MINE {
        assert!(listed.stdout.contains(name), "{name} is not listed");
        let path = example(name);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("# "), "{name} has no comment block");
        assert!(
            text.contains("The answer"),
            "{name} does not say its answer"
        );
        let printed = varmass(&["examples", name]);
        assert_eq!(printed.stdout, text);
        let checked = varmass(&["check", path.to_str().unwrap()]);
        assert_eq!(checked.code, 0, "{name}: {}", checked.stderr);
        assert!(checked.stdout.contains(": ok: "), "{}", checked.stdout);
    }
    let (_dir, out, _) = run_example_out("ascent-3dof", "particle-out");
    for file in ["trajectory.csv", "summary.json", "plot.svg", "plot.png"] {
        assert!(out.join(file).is_file(), "{file} missing");
    }
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(
        header,
        "t [s],x [m],y [m],z [m],vx [m/s],vy [m/s],vz [m/s],m [kg],transferred_motor [kg],ax [m/s2],ay [m/s2],az [m/s2],speed [m/s],momentum [kg m/s],kinetic_energy [J],thrust [N],rate_motor [kg/s],thrust_motor [N],force_gravity [N],force_drag [N],dynamic_pressure [Pa]"
    );
    // A grid of 0.5 s from 0 to the impact, then the impact itself.
    let times: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|row| row.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(times.windows(2).all(|w| w[1] >= w[0]), "times go back");
    for k in 0..=348 {
        let t = 0.5 * k as f64;
        assert!(times.contains(&t), "no sample at {t} s");
    }
    close("last sample", *times.last().unwrap(), 174.257789130, 1e-9);
    let svg = std::fs::read_to_string(out.join("plot.svg")).unwrap();
    for label in [
        "z [m]",
        "speed [m/s]",
        "m [kg]",
        "burnout",
        "apogee",
        "impact",
    ] {
        assert!(svg.contains(label), "the plot has no {label}");
    }
}
