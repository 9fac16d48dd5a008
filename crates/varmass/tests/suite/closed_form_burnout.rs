//! Issue 5: what the general model does to be fast must not change its
//! physics. An exponential burn that runs alone ends at a time known in
//! closed form, t_f = ln(m / (m − r)) / alpha ((8.37), (8.43)): the model
//! lands on it as a time event instead of locating the zero of the
//! integrated mass. These tests hold the burnout time to the closed form,
//! far tighter than a located zero could (it carried the integration error,
//! 1.3e-10 s late on scenario A), and check that the state event is kept
//! where the closed form does not hold.

use varmass::analytic::{multistage_delta_v_m_s, second_problem_summary, BurnLaw};
use varmass::integrate::{DynState, Method, Options, Solver, State, StepControl};
use varmass::math::Vec3;
use varmass::model::{
    simulate, Burn, Exhaust, Force, MassStream, Model, Particle, ParticleSystem, RateLaw, Rocket,
    RunOutcome, Stage, StreamVelocity, Watch,
};

fn run(system: &mut varmass::model::ParticleSystem, t_end: f64) -> RunOutcome {
    let mut solver = Solver::new(Options::new(Default::default(), 1e-10, 1e-10)).unwrap();
    simulate(system, &mut solver, t_end, &mut ()).unwrap()
}

fn event_time(run: &RunOutcome, name: &str) -> f64 {
    run.events
        .iter()
        .find(|e| e.name == name)
        .unwrap_or_else(|| panic!("no {name} in {:?}", run.events))
        .t
}

fn relative(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn exponential_burnout_lands_on_the_closed_form_time() {
    // Scenario A: 1000 kg, 750 kg of propellant, alpha 0.05/s, w 2000 m/s, g 9.81.
    let mut system = Rocket::vertical(vec![exponential_stage(0.05)])
        .force(Force::UniformGravity { gravity_m_s2: 9.81 })
        .watch(Watch::apogee(true))
        .build()
        .unwrap();
    let outcome = run(&mut system, 1e4);
    let exact = second_problem_summary(
        &varmass::analytic::Rocket {
            dry_mass_kg: 250.0,
            propellant_mass_kg: 750.0,
            exhaust_speed_m_s: 2000.0,
            burn_law: BurnLaw::Exponential { alpha_per_s: 0.05 },
        },
        9.81,
    )
    .unwrap();
    let burnout = event_time(&outcome, "burnout");
    assert!(
        relative(burnout, exact.burnout_time_s) < 1e-14,
        "burnout at {burnout} s, closed form {} s",
        exact.burnout_time_s
    );
    let apogee = outcome.y[0];
    assert!(
        relative(apogee, exact.ceiling_m) < 1e-12,
        "apogee {apogee} m, closed form {} m",
        exact.ceiling_m
    );
    assert!(relative(outcome.t, exact.apogee_time_s) < 1e-12);
}

#[test]
fn second_exponential_stage_is_timed_from_its_ignition_mass() {
    // Two exponential stages in free space: stage 2 ignites at staging with
    // the mass left after the first stage's dry mass is dropped; its burnout
    // comes ln(m2 / (m2 − p2)) / alpha2 later, and the total delta-v is
    // Tsiolkovsky's sum.
    let stage = |name: &str, dry: f64, propellant: f64, alpha: f64, w: f64| Stage {
        name: name.into(),
        dry_mass_kg: dry,
        propellant_mass_kg: propellant,
        exhaust: Exhaust::Speed {
            exhaust_speed_m_s: w,
        },
        burn: Burn::Exponential { alpha_per_s: alpha },
    };
    let mut rocket = Rocket::vertical(vec![
        stage("first", 300.0, 2000.0, 0.08, 2600.0),
        stage("second", 80.0, 500.0, 0.2, 3100.0),
    ]);
    rocket.payload_mass_kg = 120.0;
    let mut system = rocket.build().unwrap();
    let outcome = run(&mut system, 500.0);
    let m0: f64 = 300.0 + 2000.0 + 80.0 + 500.0 + 120.0;
    let staging_exact = (m0 / (m0 - 2000.0)).ln() / 0.08;
    let m2: f64 = 80.0 + 500.0 + 120.0;
    let burnout_exact = staging_exact + (m2 / (m2 - 500.0)).ln() / 0.2;
    let staging = event_time(&outcome, "staging");
    let burnout = event_time(&outcome, "burnout");
    assert!(
        relative(staging, staging_exact) < 1e-14,
        "staging {staging}"
    );
    assert!(
        relative(burnout, burnout_exact) < 1e-13,
        "burnout {burnout}"
    );
    let dv = multistage_delta_v_m_s(
        &[
            varmass::analytic::Stage {
                dry_mass_kg: 300.0,
                propellant_mass_kg: 2000.0,
                exhaust_speed_m_s: 2600.0,
            },
            varmass::analytic::Stage {
                dry_mass_kg: 80.0,
                propellant_mass_kg: 500.0,
                exhaust_speed_m_s: 3100.0,
            },
        ],
        120.0,
    )
    .unwrap();
    let v_burnout = outcome
        .events
        .iter()
        .find(|e| e.name == "burnout")
        .unwrap()
        .y[1];
    assert!(relative(v_burnout, dv) < 1e-10, "v {v_burnout}, dv {dv}");
}

#[test]
fn exponential_burn_beside_another_stream_stays_a_located_event() {
    // An exponential tank drains while a constant stream also expels mass:
    // m no longer follows exp(−alpha t), so the closed-form time would be
    // wrong; the emptying must be located from the integrated mass. The
    // time of emptying solves r(t) = reservoir with dm/dt = −alpha m − q,
    // m(t) = (m0 + q/alpha) e^(−alpha t) − q/alpha, r(t) = ∫ alpha m dt.
    let (m0, alpha, q, reservoir) = (1000.0_f64, 0.05, 2.0, 300.0);
    let jet = |name: &str, rate: RateLaw, tank: f64| {
        MassStream::expel(
            name,
            rate,
            StreamVelocity::Relative(Vec3::new(0.0, 0.0, -1500.0)),
            tank,
        )
    };
    let mut system = Particle::one_dimensional(0.0, 0.0, m0)
        .dry_mass(m0 - reservoir - 200.0)
        .stream(jet(
            "tank",
            RateLaw::Exponential { alpha_per_s: alpha },
            reservoir,
        ))
        .stream(jet(
            "vernier",
            RateLaw::Constant {
                rate_kg_s: q,
                duration_s: 100.0,
            },
            200.0,
        ))
        .build()
        .unwrap();
    let outcome = run(&mut system, 90.0);
    // r(t) = alpha ∫ m = (m0 + q/alpha)(1 − e^(−alpha t)) − q t; solve r = reservoir.
    let r = |t: f64| (m0 + q / alpha) * (1.0 - (-alpha * t).exp()) - q * t;
    let (mut lo, mut hi) = (0.0, 90.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if r(mid) < reservoir {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let exact = 0.5 * (lo + hi);
    let alone = (m0 / (m0 - reservoir)).ln() / alpha;
    assert!(relative(exact, alone) > 1e-3, "the two times must differ");
    let emptied = event_time(&outcome, "tank empty");
    assert!(
        relative(emptied, exact) < 1e-9,
        "tank empty at {emptied} s, exact {exact} s"
    );
}

/// Scenario A's stage (250 kg dry, 750 kg of propellant, w 2000 m/s) with
/// burn constant `alpha`.
fn exponential_stage(alpha: f64) -> Stage {
    Stage {
        name: "engine".into(),
        dry_mass_kg: 250.0,
        propellant_mass_kg: 750.0,
        exhaust: Exhaust::Speed {
            exhaust_speed_m_s: 2000.0,
        },
        burn: Burn::Exponential { alpha_per_s: alpha },
    }
}

/// Scenario A's rocket with burn constant `alpha`, stopping at burnout.
fn exponential_rocket(alpha: f64) -> ParticleSystem {
    Rocket::vertical(vec![exponential_stage(alpha)])
        .force(Force::UniformGravity { gravity_m_s2: 9.81 })
        .stop_on("burnout")
        .build()
        .unwrap()
}

#[test]
fn predicted_burnout_leaves_exactly_the_dry_mass() {
    // Coarse integrations put an error into the integrated burnt mass; at
    // the closed-form burnout time the reservoir is empty all the same, so
    // the mass must be the dry mass and m + burnt the lift-off mass (found
    // in review: fixed DOPRI5 steps of 5.25 s with alpha 0.2 left the mass
    // 1.41 kg below the dry mass).
    let cases = [
        (Method::Dopri5, StepControl::Fixed { step_s: 5.25 }, 0.2),
        (Method::Rk4, StepControl::Fixed { step_s: 5.0 }, 0.05),
        (Method::Dop853, StepControl::Adaptive, 0.05),
    ];
    for (method, step_control, alpha) in cases {
        let mut system = exponential_rocket(alpha);
        let mut options = Options::new(method, 1e-6, 1e-6);
        options.step_control = step_control;
        let mut solver = Solver::new(options).unwrap();
        let outcome = simulate(&mut system, &mut solver, 1e4, &mut ()).unwrap();
        let burnout = event_time(&outcome, "burnout");
        let exact = (1000.0_f64 / 250.0).ln() / alpha;
        assert!(
            relative(burnout, exact) < 1e-14,
            "{method:?}: burnout {burnout}"
        );
        let (m, burnt) = (outcome.y[2], outcome.y[3]);
        assert!(relative(m, 250.0) < 1e-13, "{method:?}: m = {m}");
        assert!(
            relative(burnt, 750.0) < 1e-15,
            "{method:?}: burnt = {burnt}"
        );
        assert!(relative(m + burnt, 1000.0) < 1e-13, "{method:?}: m + burnt");
    }
}

#[test]
fn a_direct_solve_from_mid_burn_is_prepared_from_its_start() {
    // Solver::solve straight on the system, from a state part-way through
    // the burn: after Model::prepare at that state, the burnout comes at
    // t0 + ln(m0 / (m0 − remaining)) / alpha (found in review: without the
    // hook the time predicted at reset, from lift-off, was used).
    let alpha = 0.05;
    let mut system = exponential_rocket(alpha);
    let (t0, m0, burnt0) = (10.0, 700.0, 300.0);
    let mut y0 = DynState::zeros(4).unwrap();
    y0.as_mut_slice()
        .copy_from_slice(&[1000.0, 300.0, m0, burnt0]);
    system.prepare(t0, &y0);
    let mut solver = Solver::new(Options::new(Method::Dop853, 1e-10, 1e-10)).unwrap();
    let outcome = solver.solve(&mut system, t0, y0, 200.0, &mut ()).unwrap();
    let exact = t0 + (m0 / (m0 - (750.0 - burnt0))).ln() / alpha;
    assert!(
        relative(outcome.t, exact) < 1e-14,
        "stopped at {} s, burnout at {exact} s",
        outcome.t
    );
    assert!(
        relative(outcome.y[3], 750.0) < 1e-9,
        "burnt {}",
        outcome.y[3]
    );
}
