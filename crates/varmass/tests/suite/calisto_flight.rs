//! Issue 10: Calisto (RocketPy's "First Simulation") flown in 6-DOF by
//! `varmass::flight` — a rigid body of variable mass in free flight with
//! the motor as its mass element and stream, the aerodynamics as a load,
//! the rail and the parachutes as phases (theory §9.4) — in the ISA without
//! wind, against RocketPy 1.13's figures (bench/results/rocketpy/README.md);
//! and, with the aerodynamics off on a vertical rail, against the 1-D
//! particle with the same thrust curve and masses.

use std::sync::Arc;

use varmass::environment::GravityModel;
use varmass::flight::{LaunchRail, APOGEE, LANDING, MAX_SPEED};
use varmass::integrate::{DynState, NoObserver, Options, Solver, State};
use varmass::math::Vec3;
use varmass::model::{
    simulate, Force, Kinematics, MassStream, Particle, RateLaw, RunOutcome, StreamVelocity, Table,
};
use varmass::motor::{Motor, SolidMotor};

use crate::calisto::{calisto, calisto_rail, calisto_with_parachutes, BENCH_TOLERANCE, T_END_S};

/// RocketPy 1.13.0 on this machine (bench/results/rocketpy/README.md).
const ROCKETPY_APOGEE_AGL_M: f64 = 3305.571;

fn solver(tolerance: f64) -> Solver<DynState> {
    Solver::new(Options::new(Default::default(), tolerance, tolerance)).unwrap()
}

fn event<'a>(run: &'a RunOutcome, name: &str) -> &'a varmass::model::EventHit {
    run.events
        .iter()
        .find(|e| e.name == name)
        .unwrap_or_else(|| panic!("no event {name}: {:?}", names(run)))
}

fn names(run: &RunOutcome) -> Vec<&str> {
    run.events.iter().map(|e| e.name.as_str()).collect()
}

#[test]
fn calisto_apogee_within_half_a_percent_of_rocketpys() {
    let flight = calisto_with_parachutes();
    assert!((flight.rail_travel_m() - (5.2 - 1.3368)).abs() < 1e-12);
    let mut built = flight.build().unwrap();
    let run = simulate(&mut built.model, &mut solver(1e-9), 600.0, &mut NoObserver).unwrap();
    let apogee = event(&run, APOGEE);
    let top = built.dry_centre_position_m(apogee.y.as_slice());
    let rail = event(&run, "rail_exit");
    let rail_speed = built.dry_centre_velocity_m_s(rail.y.as_slice()).norm();
    let max = run
        .events
        .iter()
        .filter(|e| e.name == MAX_SPEED)
        .map(|e| (e.t, built.dry_centre_velocity_m_s(e.y.as_slice()).norm()))
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    let landing = event(&run, LANDING);
    let ground = built.dry_centre_position_m(landing.y.as_slice());
    let difference = (top.z - ROCKETPY_APOGEE_AGL_M) / ROCKETPY_APOGEE_AGL_M;
    println!("events: {:?}", names(&run));
    println!(
        "apogee {:.3} m AGL at {:.3} s (RocketPy 3305.571 m at 25.887 s): {:+.4} %",
        top.z,
        apogee.t,
        100.0 * difference
    );
    println!(
        "rail exit {rail_speed:.3} m/s at {:.4} s (RocketPy 26.207 m/s at 0.3678 s)",
        rail.t
    );
    println!(
        "max speed {:.3} m/s at {:.3} s (RocketPy 285.966 m/s at 3.384 s)",
        max.1, max.0
    );
    println!(
        "landing at {:.3} s, x = {:.2} m, y = {:.2} m (RocketPy 298.454 s, x = -5.96, y = 675.85)",
        landing.t, ground.x, ground.y
    );
    println!(
        "steps {}, rhs {}",
        run.stats.steps_accepted, run.stats.rhs_evals
    );
    assert!(difference.abs() < 0.005, "apogee {} m", top.z);
}

/// The 1-D particle with the same thrust curve and masses, held on the pad
/// (the rail's hold of (V.28), as a force) until the thrust lifts it.
fn particle(motor: &SolidMotor, total_kg: f64, g: f64) -> Particle {
    let curve = motor.thrust_curve().clone();
    let thrust = Table::new(curve.times_s().to_vec(), curve.thrusts_n().to_vec()).unwrap();
    let c = motor.exhaust_speed_m_s();
    let propellant = motor.propellant_initial_mass_kg();
    Particle::one_dimensional(0.0, 0.0, total_kg)
        .dry_mass(total_kg - propellant)
        .stream(MassStream::expel(
            "exhaust",
            RateLaw::Thrust {
                thrust_n: thrust,
                exhaust_speed_m_s: c,
            },
            StreamVelocity::Relative(Vec3::new(0.0, 0.0, -c)),
            propellant,
        ))
        .force(Force::UniformGravity { gravity_m_s2: g })
        .force(Force::Custom(Arc::new(move |k: &Kinematics| {
            let weight = k.mass_kg * g;
            let held = k.position_m.z <= 0.0 && k.velocity_m_s.z <= 0.0;
            let lift = if held {
                (weight - curve.thrust_n(k.t_s)).max(0.0)
            } else {
                0.0
            };
            Vec3::new(0.0, 0.0, lift)
        })))
}

#[test]
fn without_aerodynamics_on_a_vertical_rail_the_flight_is_the_1d_rockets() {
    let g = 9.80665;
    let flight = calisto(
        GravityModel::Constant { gravity_m_s2: g },
        LaunchRail {
            inclination_deg: 90.0,
            ..calisto_rail()
        },
    )
    .aerodynamics(false)
    .earth_rotation(false);
    let mut built = flight.build().unwrap();
    let start = built.model.model().config().clone();
    let z0 = match start.support {
        varmass::model::rigid::Support::Free { position_m, .. } => position_m.z,
        _ => unreachable!(),
    };
    let run = simulate(&mut built.model, &mut solver(1e-14), 60.0, &mut NoObserver).unwrap();
    let total = flight.dry_part().mass_kg + flight.motor.propellant_initial_mass_kg();
    let mut one_d = particle(&flight.motor, total, g)
        .watch(varmass::model::Watch::apogee(true))
        .build()
        .unwrap();
    let reference = simulate(&mut one_d, &mut solver(1e-14), 60.0, &mut NoObserver).unwrap();
    println!(
        "6-DOF events {:?}; 1-D events {:?}",
        names(&run),
        names(&reference)
    );
    // The burn ends with the thrust curve ("exhaust end") or with the
    // propellant ("propellant empty"), whichever the integrator meets first:
    // at the same instant up to round-off.
    let ends = |e: &&varmass::model::EventHit| {
        e.name.ends_with(" end") || e.name.ends_with(" empty") || e.name == "burnout"
    };
    let burnout = run.events.iter().find(ends).unwrap();
    let burnout_1d = reference.events.iter().find(ends).unwrap();
    let close = |a: f64, b: f64, what: &str| {
        let relative = (a - b).abs() / b.abs();
        println!("{what}: 6-DOF {a:.12}, 1-D {b:.12}, relative {relative:.2e}");
        assert!(relative < 1e-9, "{what}");
    };
    close(burnout.t, burnout_1d.t, "burn-out time");
    close(burnout.y[2] - z0, burnout_1d.y[0], "burn-out height");
    close(burnout.y[5], burnout_1d.y[1], "burn-out speed");
    let apogee = event(&run, APOGEE);
    let apogee_1d = reference
        .events
        .iter()
        .find(|e| e.name.contains("apogee"))
        .unwrap();
    close(apogee.t, apogee_1d.t, "apogee time");
    close(apogee.y[2] - z0, apogee_1d.y[0], "apogee height");
    // No rotation at all: ω stays zero.
    for i in 10..13 {
        assert_eq!(apogee.y[i], 0.0);
    }
}

/// The apogee (m AGL), RHS evaluations and accepted steps of the whole
/// flight with both parachutes at rtol = atol = `tolerance`.
fn apogee_at(tolerance: f64) -> (f64, usize, usize) {
    let mut built = calisto_with_parachutes().build().unwrap();
    let run = simulate(
        &mut built.model,
        &mut solver(tolerance),
        T_END_S,
        &mut NoObserver,
    )
    .unwrap();
    assert_eq!(names(&run).last(), Some(&LANDING));
    let top = built.dry_centre_position_m(event(&run, APOGEE).y.as_slice());
    (
        top.z,
        run.stats.rhs_evals as usize,
        run.stats.steps_accepted as usize,
    )
}

#[test]
fn calisto_apogee_at_the_bench_tolerance_within_a_centimetre_of_the_1e12_runs() {
    let (reference, _, _) = apogee_at(1e-12);
    println!("tolerance  apogee (m AGL)  difference (m)  rhs  steps");
    for tolerance in [
        1e-4, 1e-5, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12,
    ] {
        let (apogee, rhs, steps) = apogee_at(tolerance);
        println!(
            "{tolerance:<6e}  {apogee:.5}  {:+.2e}  {rhs}  {steps}",
            apogee - reference
        );
    }
    // The bench's tolerance and every tighter one on a grid of ratio 1.1
    // down to 1e-8: the apogee within 1 cm of 3306 m (a relative 3e-6).
    let mut tolerance = BENCH_TOLERANCE;
    while tolerance >= 1e-8 {
        let (apogee, _, _) = apogee_at(tolerance);
        let relative = (apogee - reference).abs() / reference;
        assert!(
            relative < 0.01 / 3305.0,
            "at {tolerance:e}: apogee {apogee} m, 1e-12: {reference} m"
        );
        tolerance /= 1.1;
    }
}
