//! Issue 3: scenarios A and B of `shared/bench/SCENARIOS.md` as
//! configurations of the general particle model (not hand-written ODEs).

use varmass::integrate::{Options, Solver};
use varmass::math::Vec3;
use varmass::model::{
    simulate, Burn, Density, Exhaust, Force, MassStream, Particle, RateLaw, Rocket, RunStop, Stage,
    StreamVelocity, ThrustDirection, Watch,
};

#[test]
fn scenario_a_through_the_general_model() {
    let w = 2000.0;
    let rocket = Particle::one_dimensional(0.0, 0.0, 1000.0)
        .dry_mass(250.0)
        .stream(MassStream::expel(
            "engine",
            RateLaw::Exponential { alpha_per_s: 0.05 },
            StreamVelocity::Relative(Vec3::new(0.0, 0.0, -w)),
            750.0,
        ))
        .force(Force::UniformGravity { gravity_m_s2: 9.81 })
        .watch(Watch::apogee(true));
    let mut system = rocket.build().unwrap();
    let mut solver = Solver::new(Options::new(Default::default(), 1e-10, 1e-10)).unwrap();
    let run = simulate(&mut system, &mut solver, 1e4, &mut ()).unwrap();
    eprintln!("A through the model: {:?}", run.stats);
    assert_eq!(
        run.stop,
        RunStop::Event {
            name: "apogee".into()
        }
    );
    assert_eq!(run.events[0].name, "burnout");
    let apogee = 353370.498066;
    assert!(
        ((run.y[0] - apogee) / apogee).abs() < 1e-9,
        "apogee {}",
        run.y[0]
    );
    assert!(((run.t - 282.6288198) / 282.6288198).abs() < 1e-9);
}

#[test]
fn scenario_b_through_the_general_model() {
    let (g0, isp, thrust) = (9.80665, 250.0, 25_000.0);
    let mdot = thrust / (isp * g0);
    let elevation = 85f64.to_radians();
    let direction = Vec3::new(elevation.cos(), 0.0, elevation.sin());
    let stage = Stage {
        name: "engine".into(),
        dry_mass_kg: 1500.0 - 60.0 * mdot,
        propellant_mass_kg: 60.0 * mdot,
        exhaust: Exhaust::SpecificImpulse {
            specific_impulse_s: isp,
        },
        burn: Burn::ConstantRate { duration_s: 60.0 },
    };
    let rocket = Rocket::three_dimensional(vec![stage], ThrustDirection::Fixed(direction))
        .force(Force::InverseSquareGravity {
            surface_gravity_m_s2: g0,
            radius_m: 6_371_000.0,
        })
        .force(Force::Drag {
            drag_coefficient: 0.3,
            reference_area_m2: 1.0,
            density: Density::Exponential {
                sea_level_kg_m3: 1.225,
                scale_height_m: 8500.0,
            },
            wind_m_s: Vec3::zeros(),
        })
        .watch(Watch::apogee(false))
        .watch(Watch::impact(true));
    let mut system = rocket.build().unwrap();
    let mut solver = Solver::new(Options::new(Default::default(), 1e-9, 1e-9)).unwrap();
    let run = simulate(&mut system, &mut solver, 5000.0, &mut ()).unwrap();
    eprintln!("B through the model: {:?}", run.stats);
    let names: Vec<&str> = run.events.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(names, ["burnout", "apogee", "impact"]);
    let (burnout, apogee) = (&run.events[0], &run.events[1]);
    assert_eq!(burnout.t, 60.0);
    assert!((burnout.y[6] - 888.170272213).abs() < 1e-6);
    assert!((burnout.y[2] - 12494.9349909).abs() < 1e-5);
    assert!((apogee.t - 96.7128696851).abs() < 1e-7);
    assert!((apogee.y[2] - 19559.4001132).abs() < 1e-6);
    assert!((run.t - 174.257789130).abs() < 1e-7);
    assert!((run.y[0] - 7102.37699918).abs() < 1e-6);
    assert!(
        run.stats.rhs_evals <= 502,
        "{} evaluations",
        run.stats.rhs_evals
    );
}
