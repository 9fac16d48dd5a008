//! The library as a user writing a two-stage rocket in Rust meets it: stages
//! and payload built by name, options named by their method, a run without
//! an observer, a 1-D exhaust given by its speed, `stop_on("impact")` that
//! watches the impact, and the answer checked against the Tsiolkovsky
//! multistage closed form of `varmass::analytic` ((8.29), theory §4).

use varmass::analytic;
use varmass::integrate::{Method, NoObserver, Options, Solver};
use varmass::model::{
    simulate, Burn, Force, MassStream, Particle, RateLaw, Rocket, RunStop, Stage, StreamVelocity,
};

/// |a − b| / |b|.
fn relative(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// A first stage of 1000 kg dry and 9000 kg of propellant at 3000 m/s for
/// 100 s, a second of 100 kg and 900 kg at 3500 m/s for 50 s, 50 kg of
/// payload, in free space.
fn two_stage() -> Rocket {
    Rocket::vertical(vec![
        Stage::new("first", 1000.0, 9000.0, 3000.0, Burn::constant_rate(100.0)),
        Stage::new("second", 100.0, 900.0, 3500.0, Burn::constant_rate(50.0)),
    ])
    .payload(50.0)
}

#[test]
fn a_two_stage_rocket_built_with_the_builders_reaches_the_multistage_delta_v() {
    let mut system = two_stage().build().unwrap();
    let mut solver = Solver::new(Options::dop853().rtol(1e-11).atol(1e-9)).unwrap();
    let run = simulate(&mut system, &mut solver, 1000.0, &mut NoObserver).unwrap();
    let names: Vec<&str> = run.events.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(names, ["staging", "burnout"]);
    assert!(relative(run.events[0].t, 100.0) < 1e-12);
    assert!(relative(run.events[1].t, 150.0) < 1e-12);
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
    let per_stage = analytic::multistage_delta_v_per_stage_m_s(&stages, 50.0).unwrap();
    let total = analytic::multistage_delta_v_m_s(&stages, 50.0).unwrap();
    // The velocity at staging is the first stage's delta-v; at burnout, the sum.
    assert!(relative(run.events[0].y[1], per_stage[0]) < 1e-9);
    assert!(relative(run.events[1].y[1], total) < 1e-9);
    assert!(relative(run.y[1], total) < 1e-9);
    // After burnout, the second stage's dry mass and the payload are left.
    assert!(relative(run.y[2], 150.0) < 1e-12);
    assert!(relative(two_stage().delta_v_m_s(), total) < 1e-12);
}

#[test]
fn options_named_by_their_method_are_the_options_of_the_general_constructor() {
    assert_eq!(
        Options::dop853().rtol(1e-10).atol(1e-8),
        Options::new(Method::Dop853, 1e-10, 1e-8)
    );
    assert_eq!(
        Options::dopri5().rtol(1e-7),
        Options::new(Method::Dopri5, 1e-7, 1e-6)
    );
    assert_eq!(Options::rk4(0.5), Options::fixed(Method::Rk4, 0.5));
    let options = Options::dop853()
        .max_step(2.0)
        .initial_step(0.1)
        .max_steps(50);
    assert_eq!(options.max_step_s, 2.0);
    assert_eq!(options.initial_step_s, Some(0.1));
    assert_eq!(options.max_steps, 50);
}

#[test]
fn stop_on_impact_watches_the_impact_as_the_command_line_does() {
    // Dropped from 100 m in g = 9.81 m/s²: the ground at t = sqrt(2 h / g).
    let mut body = Particle::one_dimensional(100.0, 0.0, 1.0)
        .force(Force::UniformGravity { gravity_m_s2: 9.81 })
        .stop_on("impact")
        .build()
        .unwrap();
    let mut solver = Solver::new(Options::dop853().rtol(1e-12).atol(1e-12)).unwrap();
    let run = simulate(&mut body, &mut solver, 100.0, &mut NoObserver).unwrap();
    assert_eq!(
        run.stop,
        RunStop::Event {
            name: "impact".into()
        }
    );
    assert!(relative(run.t, (2.0 * 100.0 / 9.81_f64).sqrt()) < 1e-10);
    assert!(run.y[0].abs() < 1e-9);
}

#[test]
fn a_one_dimensional_exhaust_is_given_by_its_speed() {
    // The first problem of Tsiolkovsky: v = w ln(m0 / m) with w = 2000 m/s.
    let mut rocket = Particle::one_dimensional(0.0, 0.0, 1000.0)
        .dry_mass(250.0)
        .stream(MassStream::expel(
            "engine",
            RateLaw::Exponential { alpha_per_s: 0.05 },
            StreamVelocity::exhaust_1d(2000.0),
            750.0,
        ))
        .stop_on("burnout")
        .build()
        .unwrap();
    let mut solver = Solver::new(Options::dop853().rtol(1e-12).atol(1e-10)).unwrap();
    let run = simulate(&mut rocket, &mut solver, 100.0, &mut NoObserver).unwrap();
    assert!(relative(run.y[1], 2000.0 * 4.0_f64.ln()) < 1e-10);
    let w = StreamVelocity::exhaust_1d(2000.0);
    let k = varmass::model::Kinematics {
        t_s: 0.0,
        position_m: Default::default(),
        velocity_m_s: Default::default(),
        mass_kg: 1.0,
    };
    assert_eq!(w.relative_m_s(&k).z, -2000.0);
    assert_eq!(
        StreamVelocity::relative_1d(-2000.0).relative_m_s(&k).z,
        -2000.0
    );
}

#[test]
fn a_drag_coefficient_may_be_a_function_of_the_kinematics() {
    use std::sync::Arc;
    use varmass::math::Vec3;
    use varmass::model::{Density, Kinematics};
    let k = Kinematics {
        t_s: 0.0,
        position_m: Vec3::new(0.0, 0.0, 1000.0),
        velocity_m_s: Vec3::new(30.0, 0.0, 40.0),
        mass_kg: 10.0,
    };
    let density = Density::Exponential {
        sea_level_kg_m3: 1.225,
        scale_height_m: 8500.0,
    };
    // Cd = 0.3 + 0.1 |v| / 340: at |v| = 50 m/s, 0.3 + 5 / 340.
    let variable = Force::VariableDrag {
        drag_coefficient: Arc::new(|k: &Kinematics| 0.3 + 0.1 * k.speed_m_s() / 340.0),
        reference_area_m2: 0.5,
        density: density.clone(),
        wind_m_s: Vec3::zeros(),
    };
    let constant = Force::Drag {
        drag_coefficient: 0.3 + 5.0 / 340.0,
        reference_area_m2: 0.5,
        density,
        wind_m_s: Vec3::zeros(),
    };
    let (a, b) = (variable.force_n(&k), constant.force_n(&k));
    assert!((a - b).norm() <= 1e-14 * b.norm(), "{a:?} {b:?}");
    let rho = 1.225 * (-1000.0_f64 / 8500.0).exp();
    let expected = 0.5 * rho * (0.3 + 5.0 / 340.0) * 0.5 * 50.0 * 50.0;
    assert!(relative(a.norm(), expected) < 1e-14);
}
