//! Issue 4: every option of the `particle` and `rocket` kinds is reachable
//! and does what the library and the theory say: each rate law (built in or
//! a formula) reaches the rocket equation, proportional absorption from rest
//! conserves momentum, stream velocities along the velocity or as formulas,
//! forces (constant, formula, drag with a wind and tabulated density),
//! separations at a time or when a stream runs dry, recorded watches with a
//! ground level, the scenario's own events on the model's variables, the
//! tracked impulse, payloads and specific impulses.

use crate::common::{example, relative, scratch, varmass};
use serde_json::Value;
use varmass::analytic;

/// Runs a scenario text and returns its summary.
fn run(tag: &str, text: &str) -> Value {
    let dir = scratch(tag);
    let path = dir.join("s.toml");
    std::fs::write(&path, text).unwrap();
    let ran = varmass(&["run", path.to_str().unwrap(), "--json"]);
    assert_eq!(ran.code, 0, "{tag}: {}\n{text}", ran.stderr);
    serde_json::from_str(&ran.stdout).expect("--json prints JSON")
}

fn number(v: &Value, pointer: &str) -> f64 {
    v.pointer(pointer)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("{pointer} missing in {v}"))
}

fn close(what: &str, got: f64, want: f64, tolerance: f64) {
    let r = relative(got, want);
    assert!(
        r <= tolerance,
        "{what}: {got} vs {want} (relative {r:e} > {tolerance:e})"
    );
}

fn names(s: &Value) -> Vec<String> {
    s["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["name"].as_str().unwrap().to_string())
        .collect()
}

const TIGHT: &str = "[integrator]\nrtol = 1e-12\natol = 1e-12\n";

/// A 1000 kg particle (250 kg dry) expelling 750 kg at 2000 m/s by `rate`.
fn burner(rate: &str, extra: &str) -> String {
    format!(
        "[scenario]\nkind = \"particle\"\n[particle]\nmass = 1000.0\ndry_mass = 250.0\nt_end = 100.0\nstop_on = [\"burnout\"]\n\
         [[particle.streams]]\nname = \"engine\"\nkind = \"expel\"\nrate = {rate}\nvelocity = {{ relative = -2000.0 }}\nreservoir = 750.0\n{extra}\n{TIGHT}"
    )
}

#[test]
fn every_rate_law_reaches_the_rocket_equation() {
    let delta_v = analytic::rocket_equation_delta_v_m_s(2000.0, 250.0, 750.0).unwrap();
    let exponential_end = 4f64.ln() / 0.05;
    let laws = [
        ("{ law = \"constant\", rate = 75.0, duration = 10.0 }", 10.0),
        ("{ law = \"constant\", rate = 75.0 }", 10.0),
        ("{ law = \"exponential\", alpha = 0.05 }", exponential_end),
        (
            "{ law = \"rate_table\", times = [0.0, 5.0, 10.0], rates = [50.0, 100.0, 50.0] }",
            10.0,
        ),
        (
            "{ law = \"mass_table\", times = [0.0, 4.0, 10.0], masses = [0.0, 200.0, 750.0] }",
            10.0,
        ),
        (
            "{ law = \"thrust\", times = [0.0, 10.0], thrust = [150000.0, 150000.0], exhaust_speed = 2000.0 }",
            10.0,
        ),
        (
            "{ law = \"thrust\", times = [0.0, 10.0], thrust = [150000.0, 150000.0], isp = \"2000 / 9.80665\" }",
            10.0,
        ),
        ("\"75\"", 10.0),
        ("{ law = \"formula\", formula = \"0.05 * m\" }", exponential_end),
    ];
    for (law, end) in laws {
        let s = run("rate-law", &burner(law, ""));
        assert_eq!(names(&s), ["burnout"], "{law}");
        close(law, number(&s, "/final/t"), end, 1e-9);
        close(law, number(&s, "/final/state/v"), delta_v, 1e-9);
        close(law, number(&s, "/final/state/m"), 250.0, 1e-9);
        close(
            law,
            number(&s, "/final/state/transferred_engine"),
            750.0,
            1e-9,
        );
    }
}

#[test]
fn absorbing_from_rest_conserves_momentum() {
    // No force; links at rest join at lambda |v|: d(m v)/dt = q u2 = 0.
    let text = format!(
        "[scenario]\nkind = \"particle\"\n[particle]\ndimension = 3\nvelocity = [3.0, -4.0, 12.0]\nmass = 2.0\nt_end = 2.0\n\
         [[particle.streams]]\nname = \"links\"\nkind = \"absorb\"\nrate = {{ law = \"proportional\", coefficient = 0.5, quantity = \"speed\" }}\nvelocity = {{ absolute = [0.0, 0.0, 0.0] }}\n{TIGHT}"
    );
    let s = run("proportional", &text);
    assert_eq!(s["final"]["stop"], "end_time");
    let m = number(&s, "/final/state/m");
    assert!(m > 2.5, "it absorbed: m = {m}");
    for (key, v0) in [("vx", 3.0), ("vy", -4.0), ("vz", 12.0)] {
        close(
            key,
            m * number(&s, &format!("/final/state/{key}")),
            2.0 * v0,
            1e-9,
        );
    }
    // m dm/dt = lambda m |v| = lambda |p| is constant: m^2 = m0^2 + 2 lambda |p| t.
    close("mass", m, (4.0f64 + 2.0 * 0.5 * 26.0 * 2.0).sqrt(), 1e-9);
    close(
        "speed",
        number(&s, "/final/diagnostics/speed"),
        26.0 / m,
        1e-9,
    );
}

#[test]
fn stream_velocities_along_the_velocity_and_as_formulas() {
    // 3-D, moving along (3, 4, 0)/5 at 10 m/s, expelling backwards along
    // the velocity: the velocity keeps its direction and gains w ln 4.
    let along = format!(
        "[scenario]\nkind = \"particle\"\n[particle]\ndimension = 3\nvelocity = [6.0, 8.0, 0.0]\nmass = 1000.0\ndry_mass = 250.0\nt_end = 100.0\nstop_on = [\"burnout\"]\n\
         [[particle.streams]]\nname = \"engine\"\nkind = \"expel\"\nrate = {{ law = \"constant\", rate = 75.0 }}\nvelocity = {{ along_velocity = -2000.0 }}\nreservoir = 750.0\n{TIGHT}"
    );
    let s = run("along", &along);
    let gain = 2000.0 * 4f64.ln();
    close(
        "vx",
        number(&s, "/final/state/vx"),
        (10.0 + gain) * 0.6,
        1e-9,
    );
    close(
        "vy",
        number(&s, "/final/state/vy"),
        (10.0 + gain) * 0.8,
        1e-9,
    );
    assert_eq!(number(&s, "/final/state/vz"), 0.0);
    // The same as a rocket thrusting along its velocity.
    let rocket = format!(
        "[scenario]\nkind = \"rocket\"\n[rocket]\ndimension = 3\nvelocity = [6.0, 8.0, 0.0]\nthrust_direction = \"along_velocity\"\nt_end = 100.0\nstop_on = [\"burnout\"]\n\
         [[rocket.stages]]\ndry_mass = 250.0\npropellant = 750.0\nexhaust_speed = 2000.0\nburn = {{ law = \"constant\", duration = 10.0 }}\n{TIGHT}"
    );
    let r = run("along-rocket", &rocket);
    for key in ["x", "y", "vx", "vy", "m"] {
        let pointer = format!("/final/state/{key}");
        close(key, number(&r, &pointer), number(&s, &pointer), 1e-12);
    }
    // An absolute velocity given as a formula, u = v - 2000, is the
    // built-in relative velocity w = -2000.
    let built_in = run(
        "relative",
        &burner("{ law = \"exponential\", alpha = 0.05 }", ""),
    );
    let formula = run(
        "absolute-formula",
        &burner("{ law = \"exponential\", alpha = 0.05 }", "")
            .replace("{ relative = -2000.0 }", "{ absolute = \"v - 2000\" }"),
    );
    for key in ["x", "v", "m"] {
        let pointer = format!("/final/state/{key}");
        close(
            key,
            number(&formula, &pointer),
            number(&built_in, &pointer),
            1e-12,
        );
    }
}

/// A 2 kg body on the vertical line with `forces`, from `velocity`, to t = 5 s.
fn body(forces: &str, velocity: f64) -> String {
    format!(
        "[scenario]\nkind = \"particle\"\n[parameters]\ng = 9.81\n[particle]\nmass = 2.0\nvelocity = {velocity}\nt_end = 5.0\n{forces}\n{TIGHT}"
    )
}

#[test]
fn forces_constant_formula_and_drag_with_wind() {
    let fall = |s: &Value| {
        close(
            "x",
            number(s, "/final/state/x"),
            10.0 * 5.0 - 0.5 * 9.81 * 25.0,
            1e-12,
        );
        close("v", number(s, "/final/state/v"), 10.0 - 9.81 * 5.0, 1e-12);
    };
    fall(&run(
        "gravity",
        &body("[[particle.forces]]\ntype = \"gravity\"\ng = \"g\"\n", 10.0),
    ));
    fall(&run(
        "constant",
        &body(
            "[[particle.forces]]\ntype = \"constant\"\nforce = \"-2 * g\"\n",
            10.0,
        ),
    ));
    fall(&run(
        "formula",
        &body(
            "[[particle.forces]]\ntype = \"formula\"\nforce = \"-m * g\"\n",
            10.0,
        ),
    ));
    // Quadratic drag in a vertical wind of 3 m/s, from the wind's speed:
    // v = 3 - vt tanh(g t / vt), vt = sqrt(2 m g / (rho Cd A)).
    let drag = |density: &str| {
        body(
            &format!(
                "[[particle.forces]]\ntype = \"gravity\"\ng = \"g\"\n\
                 [[particle.forces]]\ntype = \"drag\"\ndrag_coefficient = 0.5\narea = 0.1\ndensity = {density}\nwind = 3.0\n"
            ),
            3.0,
        )
    };
    let terminal = (2.0f64 * 2.0 * 9.81 / (1.2 * 0.5 * 0.1)).sqrt();
    let want = 3.0 - terminal * (9.81 * 5.0 / terminal).tanh();
    for density in [
        "1.2",
        "{ law = \"table\", altitudes = [-1000.0, 1000.0], densities = [1.2, 1.2] }",
        "{ law = \"exponential\", sea_level = 1.2, scale_height = 1e300 }",
    ] {
        let s = run("drag", &drag(density));
        close(density, number(&s, "/final/state/v"), want, 1e-9);
        assert!(
            s["final"]["diagnostics"].get("potential_energy").is_none(),
            "drag has no potential"
        );
    }
}

#[test]
fn scenario_b_with_formula_forces_is_scenario_b() {
    let text = std::fs::read_to_string(example("ascent-3dof")).unwrap();
    let start = text.find("[[rocket.forces]]").unwrap();
    let end = text.find("[integrator]").unwrap();
    let formulas = "[[rocket.forces]]\ntype = \"formula\"\n\
        force = [\"-0.5 * 1.225 * exp(-z / 8500) * 0.3 * sqrt(vx^2 + vy^2 + vz^2) * vx\", \"0\", \
        \"-0.5 * 1.225 * exp(-z / 8500) * 0.3 * sqrt(vx^2 + vy^2 + vz^2) * vz - m * g0 * (radius / (radius + z))^2\"]\n\n";
    let changed = format!("{}{formulas}{}", &text[..start], &text[end..]);
    let by_formula = run("b-formula", &changed);
    let built_in = run("b-built-in", &text);
    for pointer in [
        "/final/t",
        "/final/state/x",
        "/events/1/t",
        "/events/1/state/z",
    ] {
        close(
            pointer,
            number(&by_formula, pointer),
            number(&built_in, pointer),
            1e-9,
        );
    }
}

#[test]
fn separations_at_a_time_and_when_a_stream_runs_dry() {
    // Two engines as two streams: the second started by the separation that
    // drops 1000 kg when the first runs dry (the two-stage example).
    let text = format!(
        "[scenario]\nkind = \"particle\"\n[particle]\nmass = 11000.0\ndry_mass = 100.0\nt_end = 1000.0\nstop_on = [\"second empty\"]\n\
         [[particle.streams]]\nname = \"first\"\nkind = \"expel\"\nrate = {{ law = \"constant\", rate = 90.0 }}\nvelocity = {{ relative = -3000.0 }}\nreservoir = 9000.0\n\
         [[particle.streams]]\nname = \"second\"\nkind = \"expel\"\nrate = {{ law = \"constant\", rate = 18.0 }}\nvelocity = {{ relative = -3500.0 }}\nreservoir = 900.0\n\
         [[particle.separations]]\nname = \"staging\"\nwhen_empty = \"first\"\ndrop_mass = 1000.0\nstart_streams = [\"second\"]\n\
         [[particle.separations]]\nname = \"fairing\"\nat = 120.0\ndrop_mass = 0.0\n{TIGHT}"
    );
    let s = run("separations", &text);
    assert_eq!(names(&s), ["staging", "fairing", "second empty"]);
    let two_stage = varmass(&["run", example("two-stage").to_str().unwrap(), "--json"]);
    let two_stage: Value = serde_json::from_str(&two_stage.stdout).unwrap();
    close(
        "v",
        number(&s, "/final/state/v"),
        number(&two_stage, "/final/state/v"),
        1e-12,
    );
    close("t", number(&s, "/final/t"), 150.0, 1e-12);
    close("fairing", number(&s, "/events/1/t"), 120.0, 0.0);
    // A drop at a time leaves the velocity as it is.
    let drop = body(
        "[[particle.separations]]\nname = \"ballast\"\nat = 2.0\ndrop_mass = 0.5\n\
         [[particle.forces]]\ntype = \"gravity\"\ng = \"g\"\n",
        10.0,
    )
    .replace("mass = 2.0", "mass = 2.0\ndry_mass = 1.5");
    let s = run("drop", &drop);
    assert_eq!(names(&s), ["ballast"]);
    close("m", number(&s, "/final/state/m"), 1.5, 1e-15);
    close("v", number(&s, "/final/state/v"), 10.0 - 9.81 * 5.0, 1e-12);
}

#[test]
fn watches_are_recorded_with_a_ground_level_and_user_events_see_the_state() {
    let text = body(
        "watch = [\"apogee\", \"impact\"]\nground = -5.0\n[[particle.forces]]\ntype = \"gravity\"\ng = \"g\"\n",
        10.0,
    ) + "[[events]]\nname = \"halfway_down\"\nwhen = \"x + 2.5\"\ndirection = \"falling\"\n";
    let s = run("watches", &text);
    assert_eq!(names(&s), ["apogee", "halfway_down", "impact"]);
    assert_eq!(s["final"]["stop"], "end_time");
    close("apogee", number(&s, "/events/0/t"), 10.0 / 9.81, 1e-12);
    let impact = (10.0 + (100.0f64 + 2.0 * 9.81 * 5.0).sqrt()) / 9.81;
    close("impact", number(&s, "/events/2/t"), impact, 1e-12);
    close("impact x", number(&s, "/events/2/state/x"), -5.0, 1e-9);
    // A user event on a stream's transferred mass, terminal.
    let half = burner(
        "{ law = \"exponential\", alpha = 0.05 }",
        "[[events]]\nname = \"half_burnt\"\nwhen = \"transferred_engine - 375\"\nterminal = true\n",
    );
    let s = run("user-event", &half);
    assert_eq!(names(&s), ["half_burnt"]);
    assert_eq!(s["final"]["stop"], "half_burnt");
    close(
        "t",
        number(&s, "/final/t"),
        (1000.0f64 / 625.0).ln() / 0.05,
        1e-9,
    );
}

#[test]
fn the_tracked_impulse_is_the_momentum_gained() {
    // Free space from rest: m v = J (8.15), the impulse of the momentum flux.
    let s = run(
        "impulse",
        &burner("{ law = \"exponential\", alpha = 0.05 }", "").replace(
            "stop_on = [\"burnout\"]",
            "stop_on = [\"burnout\"]\nimpulse = true",
        ),
    );
    assert_eq!(s["units"]["impulse"], "N s");
    close(
        "impulse",
        number(&s, "/final/state/impulse"),
        number(&s, "/final/diagnostics/momentum"),
        1e-9,
    );
}

#[test]
fn rockets_with_a_payload_isp_and_exponential_stages() {
    let text = format!(
        "[scenario]\nkind = \"rocket\"\n[rocket]\npayload = 50.0\nt_end = 1000.0\nstop_on = [\"burnout\"]\n\
         [[rocket.stages]]\nname = \"booster\"\ndry_mass = 1000.0\npropellant = 9000.0\nisp = 300.0\nburn = {{ law = \"exponential\", alpha = 0.02 }}\n\
         [[rocket.stages]]\nname = \"upper\"\ndry_mass = 100.0\npropellant = 900.0\nexhaust_speed = 3500.0\nburn = {{ law = \"constant\", duration = 50.0 }}\n{TIGHT}"
    );
    let s = run("payload", &text);
    assert_eq!(names(&s), ["staging", "burnout"]);
    let stages = [
        analytic::Stage {
            dry_mass_kg: 1000.0,
            propellant_mass_kg: 9000.0,
            exhaust_speed_m_s: 300.0 * 9.80665,
        },
        analytic::Stage {
            dry_mass_kg: 100.0,
            propellant_mass_kg: 900.0,
            exhaust_speed_m_s: 3500.0,
        },
    ];
    let want = analytic::multistage_delta_v_m_s(&stages, 50.0).unwrap();
    close("delta-v", number(&s, "/final/state/v"), want, 1e-9);
    close("m", number(&s, "/final/state/m"), 150.0, 1e-9);
    // The booster burns exponentially: m = 11050 e^(-alpha t) until 2050 kg.
    close(
        "staging t",
        number(&s, "/events/0/t"),
        (11050.0f64 / 2050.0).ln() / 0.02,
        1e-9,
    );
}
