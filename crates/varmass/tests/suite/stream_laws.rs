//! Issue 3: every rate law and stream velocity of the particle, each against
//! a closed form, and the conservative limit of the forces.

use std::sync::Arc;
use varmass::integrate::{DynState, Options, Recorder, Solver};
use varmass::math::Vec3;
use varmass::model::{
    simulate, Force, Kinematics, MassStream, Model, Particle, RateLaw, RunStop, StateQuantity,
    StreamVelocity, Table, Watch,
};

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn run_grid<M: Model>(system: &mut M, grid: Vec<f64>, t_end: f64) -> Vec<(f64, DynState)> {
    let mut solver = Solver::new(Options::new(Default::default(), 1e-12, 1e-12)).unwrap();
    let mut rec = Recorder::on_grid(grid);
    simulate(system, &mut solver, t_end, &mut rec).unwrap();
    rec.samples
}

/// A 1-D body of 100 kg (20 kg dry) in free space expelling at relative
/// speed c with the given law; v = c ln(m0/m) (8.28) whatever the law.
fn check_law(rate: RateLaw, mass_at: impl Fn(f64) -> f64, times: &[f64], t_end: f64) {
    let c = 500.0;
    let mut sys = Particle::one_dimensional(0.0, 0.0, 100.0)
        .dry_mass(20.0)
        .stream(MassStream::expel(
            "jet",
            rate,
            StreamVelocity::Relative(Vec3::new(0.0, 0.0, -c)),
            80.0,
        ))
        .build()
        .unwrap();
    for (t, y) in run_grid(&mut sys, times.to_vec(), t_end) {
        let m = mass_at(t);
        assert!(rel(y[2], m) < 1e-10, "m({t}) = {} vs {m}", y[2]);
        assert!(rel(y[3], 100.0 - m) < 1e-10, "transferred at {t}");
        assert!(rel(y[1], c * (100.0 / m).ln()) < 1e-10, "v at {t}");
    }
}

#[test]
fn rate_table_is_interpolated_linearly() {
    // q ramps 0 -> 4 kg/s over 10 s, then 4 -> 0 over 10 s: 40 kg in all.
    let table = Table::new(vec![0.0, 10.0, 20.0], vec![0.0, 4.0, 0.0]).unwrap();
    let moved = |t: f64| {
        if t <= 10.0 {
            0.2 * t * t
        } else if t <= 20.0 {
            40.0 - 0.2 * (20.0 - t) * (20.0 - t)
        } else {
            40.0
        }
    };
    check_law(
        RateLaw::RateTable(table),
        |t| 100.0 - moved(t),
        &[2.0, 10.0, 15.0, 19.0, 25.0],
        30.0,
    );
}

#[test]
fn mass_table_gives_piecewise_constant_rates() {
    let table = Table::new(vec![0.0, 5.0, 15.0], vec![0.0, 30.0, 50.0]).unwrap();
    let moved = |t: f64| {
        if t <= 5.0 {
            6.0 * t
        } else {
            (30.0 + 2.0 * (t - 5.0)).min(50.0)
        }
    };
    check_law(
        RateLaw::MassTable(table),
        |t| 100.0 - moved(t),
        &[1.0, 5.0, 9.0, 15.0, 18.0],
        20.0,
    );
}

#[test]
fn thrust_law_burns_thrust_over_exhaust_speed() {
    // 1000 N for 10 s at c = 500 m/s: 2 kg/s.
    let thrust = Table::new(vec![0.0, 10.0], vec![1000.0, 1000.0]).unwrap();
    let law = RateLaw::Thrust {
        thrust_n: thrust,
        exhaust_speed_m_s: 500.0,
    };
    check_law(
        law,
        |t| 100.0 - 2.0 * t.min(10.0),
        &[1.0, 5.0, 10.0, 12.0],
        12.0,
    );
}

#[test]
fn custom_rate_law_and_empty_reservoir_event() {
    // q = 0.1 m: exponential by closure; the 80 kg reservoir empties at
    // t = ln(5) / 0.1 and the stream stops ("burnout", its only stream).
    let law = RateLaw::Custom(Arc::new(|k: &Kinematics| 0.1 * k.mass_kg));
    let t_empty = 5f64.ln() / 0.1;
    check_law(
        law.clone(),
        |t| 100.0 * (-0.1 * t.min(t_empty)).exp(),
        &[1.0, 10.0, 20.0],
        20.0,
    );
    let mut sys = Particle::one_dimensional(0.0, 0.0, 100.0)
        .dry_mass(20.0)
        .stream(MassStream::expel(
            "jet",
            law,
            StreamVelocity::Relative(Vec3::new(0.0, 0.0, -500.0)),
            80.0,
        ))
        .stop_on("burnout")
        .build()
        .unwrap();
    let mut solver = Solver::new(Options::new(Default::default(), 1e-12, 1e-12)).unwrap();
    let run = simulate(&mut sys, &mut solver, 100.0, &mut ()).unwrap();
    assert_eq!(
        run.stop,
        RunStop::Event {
            name: "burnout".into()
        }
    );
    assert!(rel(run.t, t_empty) < 1e-11, "t = {} vs {t_empty}", run.t);
    assert_eq!(run.y[3], 80.0, "transferred clamped to the reservoir");
}

#[test]
fn absorbing_stream_empties_its_reservoir() {
    // A 1 kg body rising at 10 m/s through a 1 m chain of 0.5 kg/m, in free
    // space: the heap (0.5 kg) runs out at x = 1 m, momentum is conserved
    // (u2 = 0), so v = 10 / (1 + 0.5 x) and the event is "chain empty".
    let mut sys = Particle::one_dimensional(0.0, 10.0, 1.0)
        .stream(MassStream::absorb(
            "chain",
            RateLaw::Proportional {
                coefficient: 0.5,
                quantity: StateQuantity::UpwardVelocity,
            },
            StreamVelocity::Absolute(Vec3::zeros()),
            Some(0.5),
        ))
        .stop_on("chain empty")
        .build()
        .unwrap();
    let mut solver = Solver::new(Options::new(Default::default(), 1e-12, 1e-12)).unwrap();
    let run = simulate(&mut sys, &mut solver, 100.0, &mut ()).unwrap();
    assert_eq!(
        run.stop,
        RunStop::Event {
            name: "chain empty".into()
        }
    );
    assert!(rel(run.y[0], 1.0) < 1e-10, "x = {}", run.y[0]);
    assert!(rel(run.y[1], 10.0 / 1.5) < 1e-10);
    // x(t) solves (1 + x/4) x = 10 t: the time is 1.25 / 10.
    assert!(rel(run.t, 0.125) < 1e-10);
}

#[test]
fn along_velocity_stream_thrusts_along_the_path() {
    // Thrust along v in free space: the direction of v never changes and
    // |v| = v0 + c ln(m0/m).
    let v0 = Vec3::new(30.0, 40.0, 0.0);
    let mut sys = Particle::three_dimensional(Vec3::zeros(), v0, 10.0)
        .dry_mass(4.0)
        .stream(MassStream::expel(
            "engine",
            RateLaw::Constant {
                rate_kg_s: 1.0,
                duration_s: 6.0,
            },
            StreamVelocity::AlongVelocity {
                speed_m_s: -1000.0,
                fallback_direction: Vec3::x(),
            },
            6.0,
        ))
        .build()
        .unwrap();
    for (t, y) in run_grid(&mut sys, vec![1.0, 3.0, 6.0], 6.0) {
        let speed = 50.0 + 1000.0 * (10.0 / (10.0 - t)).ln();
        assert!(
            rel(y[3], 0.6 * speed) < 1e-11 && rel(y[4], 0.8 * speed) < 1e-11,
            "at {t}"
        );
        assert!(y[5].abs() < 1e-12);
    }
}

#[test]
fn constant_mass_orbit_in_inverse_square_gravity_conserves_energy() {
    let mut sys = Particle::three_dimensional(Vec3::zeros(), Vec3::new(300.0, 0.0, 800.0), 50.0)
        .force(Force::InverseSquareGravity {
            surface_gravity_m_s2: 9.80665,
            radius_m: 6_371_000.0,
        })
        .watch(Watch::impact(true))
        .build()
        .unwrap();
    let mut solver = Solver::new(Options::new(Default::default(), 1e-12, 1e-12)).unwrap();
    let mut rec = Recorder::every_step();
    let run = simulate(&mut sys, &mut solver, 1e4, &mut rec).unwrap();
    assert_eq!(
        run.stop,
        RunStop::Event {
            name: "impact".into()
        }
    );
    let energy = |t: f64, y: &DynState| {
        let k = sys.kinematics(t, y);
        sys.kinetic_energy_j(&k) + sys.potential_energy_j(&k).unwrap()
    };
    let e0 = energy(rec.samples[0].0, &rec.samples[0].1);
    for (t, y) in &rec.samples {
        assert!(rel(energy(*t, y), e0) < 1e-10, "energy at {t}");
    }
}

#[test]
fn table_rejects_bad_input() {
    assert!(Table::new(vec![0.0], vec![1.0]).is_none());
    assert!(Table::new(vec![0.0, 0.0], vec![1.0, 2.0]).is_none());
    assert!(Table::new(vec![0.0, 1.0], vec![1.0]).is_none());
    assert!(Table::new(vec![0.0, 1.0], vec![1.0, f64::NAN]).is_none());
    let t = Table::new(vec![0.0, 2.0], vec![1.0, 3.0]).unwrap();
    assert_eq!((t.value(-1.0), t.value(1.0), t.value(5.0)), (1.0, 2.0, 3.0));
    assert_eq!(t.integral(), 4.0);
}
