//! Burns within round-off of their start, applied in closed form (theory
//! (V.83)), and the invariants the phase driver checks at every event and at
//! the end (`Model::check`, `SolveError::Invariant`).

use varmass::integrate::{Options, SolveError, Solver};
use varmass::math::Vec3;
use varmass::model::{
    simulate, DrumRope, DrumVariant, MassStream, Particle, RateLaw, RunOutcome, StreamVelocity,
};

/// |a − b| / |b|.
fn relative(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn solver() -> Solver<varmass::integrate::DynState> {
    Solver::new(Options::new(Default::default(), 1e-10, 1e-10)).unwrap()
}

fn run(
    p: Particle,
    t_end: f64,
) -> Result<RunOutcome, Box<SolveError<varmass::integrate::DynState>>> {
    simulate(&mut p.build().unwrap(), &mut solver(), t_end, &mut ())
}

/// A constant rate moving `mass_kg` in 1e-20 s.
fn instant(mass_kg: f64) -> RateLaw {
    RateLaw::Constant {
        rate_kg_s: mass_kg * 1e20,
        duration_s: 1e-20,
    }
}

#[test]
fn an_instant_absorption_from_an_absolute_velocity_conserves_momentum() {
    // 2 kg at 3 m/s takes 1 kg arriving at −6 m/s: m1 v1 = m0 v0 + Δm u.
    let p = Particle::one_dimensional(0.0, 3.0, 2.0).stream(MassStream::absorb(
        "catch",
        instant(1.0),
        StreamVelocity::absolute_1d(-6.0),
        Some(1.0),
    ));
    let r = run(p, 1.0).unwrap();
    assert!(relative(r.y[2], 3.0) < 1e-15, "m = {}", r.y[2]);
    assert!((r.y[1] - 0.0).abs() < 1e-15, "v = {}", r.y[1]);
    assert!(relative(r.y[3], 1.0) < 1e-15);
}

#[test]
fn an_instant_burn_in_3d_follows_the_rocket_equation_and_its_impulse_is_tracked() {
    let w = Vec3::new(-300.0, 0.0, -400.0);
    let p = Particle::three_dimensional(Vec3::zeros(), Vec3::new(10.0, 0.0, 0.0), 10.0)
        .dry_mass(4.0)
        .stream(MassStream::expel(
            "kick",
            instant(6.0),
            StreamVelocity::Relative(w),
            6.0,
        ))
        .with_impulse();
    let r = run(p, 1.0).unwrap();
    let ln = (10.0f64 / 4.0).ln();
    // v1 = v0 − w ln(m0 / m1); no time passes, so the position is kept.
    let v1 = Vec3::new(10.0, 0.0, 0.0) - w * ln;
    for i in 0..3 {
        assert!(
            (r.y[3 + i] - v1[i]).abs() < 1e-12 * v1.norm(),
            "{i}: {}",
            r.y[3 + i]
        );
        assert!(
            (r.y[i] - r.t * v1[i]).abs() < 1e-9 * v1.norm(),
            "{i}: {}",
            r.y[i]
        );
    }
    assert!(relative(r.y[6], 4.0) < 1e-15);
    // The tracked impulse is the change of momentum m1 v1 − m0 v0.
    let change = v1 * 4.0 - Vec3::new(100.0, 0.0, 0.0);
    for i in 0..3 {
        assert!(
            (r.y[8 + i] - change[i]).abs() < 1e-12 * change.norm(),
            "{i}"
        );
    }
}

#[test]
fn an_instant_burn_at_a_later_start_time_is_applied_there() {
    // Starting at t = 1e5 s, a burn of 1e-12 s lies below 4 ε t = 9e-11 s.
    let mut p = Particle::one_dimensional(0.0, 0.0, 4.0)
        .dry_mass(1.0)
        .stream(MassStream::expel(
            "engine",
            RateLaw::Constant {
                rate_kg_s: 3e12,
                duration_s: 1e-12,
            },
            StreamVelocity::exhaust_1d(1000.0),
            3.0,
        ))
        .stop_on("burnout");
    p.start_time_s = 1e5;
    let r = run(p, 2e5).unwrap();
    assert_eq!(r.events.len(), 1);
    assert!(
        relative(r.y[1], 1000.0 * 4f64.ln()) < 1e-14,
        "v = {}",
        r.y[1]
    );
}

#[test]
fn a_velocity_given_as_a_function_has_no_closed_form_and_fails_the_run() {
    let f: varmass::model::VelocityFunction = std::sync::Arc::new(|_| Vec3::new(0.0, 0.0, -1.0));
    let p = Particle::one_dimensional(0.0, 0.0, 4.0)
        .dry_mass(1.0)
        .stream(MassStream::expel(
            "engine",
            instant(3.0),
            StreamVelocity::RelativeFunction(f),
            3.0,
        ));
    let error = run(p, 1.0).unwrap_err();
    let SolveError::Invariant { t, invariant, .. } = *error else {
        panic!("{error}");
    };
    assert_eq!(t, 0.0);
    assert!(invariant.contains("no closed form"), "{invariant}");
}

#[test]
fn a_drum_whose_rope_rounds_to_all_unwound_stops_at_the_start() {
    let mut drum = DrumRope::example(DrumVariant::Exact);
    drum.initial_angle_rad = 99.99999999999999;
    let mut system = drum.build().unwrap();
    let r = simulate(&mut system, &mut solver(), 100.0, &mut ()).unwrap();
    assert_eq!(r.events.len(), 1);
    assert_eq!(r.events[0].name, "unwound");
    assert_eq!(r.t, 0.0);
    assert_eq!(r.stats.rhs_evals, 0);
}

#[test]
fn an_exponential_burn_with_alpha_1e20_beside_another_stream_is_applied_at_once() {
    // Alone, q = α m has a predicted end; beside the vent it is a state
    // event, whose overshoot at α = 1e20 lost 0.125 kg (m below dry).
    let p = Particle::one_dimensional(0.0, 0.0, 4.0)
        .dry_mass(0.5)
        .stream(MassStream::expel(
            "engine",
            RateLaw::Exponential { alpha_per_s: 1e20 },
            StreamVelocity::exhaust_1d(1000.0),
            3.0,
        ))
        .stream(MassStream::expel(
            "vent",
            RateLaw::constant(0.1),
            StreamVelocity::relative_1d(0.0),
            0.5,
        ));
    let r = run(p, 10.0).unwrap();
    let names: Vec<&str> = r.events.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(names, ["engine empty", "vent empty"]);
    assert_eq!(r.events[0].t, 0.0);
    assert!(
        relative(r.y[1], 1000.0 * 4f64.ln()) < 1e-14,
        "v = {}",
        r.y[1]
    );
    assert!(relative(r.y[2], 0.5) < 1e-12, "m = {}", r.y[2]);
}
