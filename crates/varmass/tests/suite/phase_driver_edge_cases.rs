//! Issue 3: regressions from the review of the phase driver and the
//! particle's events — simultaneous events, events due at the start, dry
//! streams, table edges, staging leftovers, and refused parameters.

use varmass::integrate::{Options, Solver};
use varmass::math::Vec3;
use varmass::model::{
    simulate, Burn, Condition, Density, Exhaust, Force, MassStream, ModelError, Particle, RateLaw,
    Rocket, RunOutcome, RunStop, Separation, Stage, StreamVelocity, Table, Trigger, Watch,
};

fn run(p: Particle, t_end: f64) -> RunOutcome {
    let mut solver = Solver::new(Options::new(Default::default(), 1e-10, 1e-10)).unwrap();
    simulate(&mut p.build().unwrap(), &mut solver, t_end, &mut ()).unwrap()
}

fn jet(name: &str, rate: RateLaw, reservoir: f64) -> MassStream {
    MassStream::expel(
        name,
        rate,
        StreamVelocity::Relative(Vec3::new(0.0, 0.0, -100.0)),
        reservoir,
    )
}

fn names(run: &RunOutcome) -> Vec<(&str, f64)> {
    run.events.iter().map(|e| (e.name.as_str(), e.t)).collect()
}

#[test]
fn two_reservoirs_running_dry_together_both_stop() {
    let p = Particle::one_dimensional(0.0, 0.0, 80.0)
        .dry_mass(60.0)
        .stream(jet("a", RateLaw::Exponential { alpha_per_s: 0.01 }, 10.0))
        .stream(jet("b", RateLaw::Exponential { alpha_per_s: 0.01 }, 10.0));
    let r = run(p, 1000.0);
    let fired: Vec<&str> = r.events.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(fired, ["a empty", "b empty"]);
    assert!((r.events[0].t - r.events[1].t).abs() < 1e-9);
    assert!(
        (r.y[2] - 60.0).abs() < 1e-9,
        "mass {} never below the dry mass",
        r.y[2]
    );
}

#[test]
fn separation_at_the_instant_of_burnout_happens() {
    let p = Particle::one_dimensional(0.0, 0.0, 100.0)
        .dry_mass(50.0)
        .stream(jet(
            "engine",
            RateLaw::Constant {
                rate_kg_s: 2.0,
                duration_s: 10.0,
            },
            20.0,
        ))
        .separation(Separation {
            name: "fairing".into(),
            trigger: Trigger::Time(10.0),
            drop_mass_kg: 30.0,
            start_streams: vec![],
        })
        .separation(Separation {
            name: "adapter".into(),
            trigger: Trigger::Time(10.0),
            drop_mass_kg: 0.0,
            start_streams: vec![],
        })
        .watch(Watch {
            name: "mark".into(),
            condition: Condition::Time { time_s: 10.0 },
            stop: false,
        });
    let r = run(p, 20.0);
    assert_eq!(
        names(&r),
        [
            ("burnout", 10.0),
            ("fairing", 10.0),
            ("adapter", 10.0),
            ("mark", 10.0)
        ]
    );
    assert!((r.y[2] - 50.0).abs() < 1e-12, "mass {}", r.y[2]);
}

#[test]
fn events_due_at_the_start_fire() {
    let p = Particle::one_dimensional(0.0, 0.0, 100.0)
        .dry_mass(70.0)
        .stream(jet(
            "empty tank",
            RateLaw::Exponential { alpha_per_s: 1.0 },
            0.0,
        ))
        .stream(jet(
            "dud",
            RateLaw::Constant {
                rate_kg_s: 1.0,
                duration_s: 0.0,
            },
            0.0,
        ))
        .separation(Separation {
            name: "drop".into(),
            trigger: Trigger::Time(0.0),
            drop_mass_kg: 30.0,
            start_streams: vec![],
        })
        .watch(Watch {
            name: "start".into(),
            condition: Condition::Time { time_s: 0.0 },
            stop: false,
        });
    let r = run(p, 10.0);
    let fired: Vec<&str> = r.events.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(fired, ["empty tank empty", "dud empty", "drop", "start"]);
    assert!(r.events.iter().all(|e| e.t == 0.0));
    assert_eq!(r.y[2], 70.0, "nothing expelled, 30 kg dropped");
}

#[test]
fn a_stream_runs_once() {
    let mut late = jet("late", RateLaw::Exponential { alpha_per_s: 1.0 }, 10.0);
    late.starts_active = true;
    let sep = |name: &str| Separation {
        name: name.into(),
        trigger: Trigger::Time(5.0),
        drop_mass_kg: 0.0,
        start_streams: vec!["late".into()],
    };
    let p = Particle::one_dimensional(0.0, 0.0, 100.0)
        .dry_mass(90.0)
        .stream(late.clone());
    let err = p.clone().separation(sep("restart")).build().unwrap_err();
    assert!(
        err.to_string().contains("already started at the beginning"),
        "{err}"
    );
    late.starts_active = false;
    let p = Particle::one_dimensional(0.0, 0.0, 100.0)
        .dry_mass(90.0)
        .stream(late)
        .separation(sep("one"))
        .separation(sep("two"));
    let err = p.build().unwrap_err();
    assert!(err.to_string().contains("by another separation"), "{err}");
}

#[test]
fn rate_and_thrust_tables_are_zero_before_their_first_time() {
    let table = Table::new(vec![1.0, 2.0], vec![5.0, 5.0]).unwrap();
    let p = Particle::one_dimensional(0.0, 0.0, 100.0)
        .dry_mass(95.0)
        .stream(jet("late start", RateLaw::RateTable(table), 5.0));
    // The rate jumps inside a step at t = 1: the mass is right to the
    // tolerance (1e-10 of 100 kg), where before 10 kg instead of 5 left.
    let r = run(p, 3.0);
    assert!((r.y[2] - 95.0).abs() < 1e-8, "mass {}", r.y[2]);
    let thrust = Table::new(vec![1.0, 2.0], vec![500.0, 500.0]).unwrap();
    let law = RateLaw::Thrust {
        thrust_n: thrust,
        exhaust_speed_m_s: 100.0,
    };
    let p = Particle::one_dimensional(0.0, 0.0, 100.0)
        .dry_mass(95.0)
        .stream(jet("ignition delay", law, 5.0));
    let r = run(p, 3.0);
    assert!((r.y[2] - 95.0).abs() < 1e-8, "mass {}", r.y[2]);
}

#[test]
fn mass_table_end_uses_the_left_limit() {
    // At a loose tolerance the last step lands on the table's end; with the
    // right limit there its last stages saw q = 0 (4.7e-5 kg off at 1e-6).
    let table = Table::new(vec![0.0, 7.3], vec![0.0, 14.6]).unwrap();
    let p = Particle::one_dimensional(0.0, 0.0, 100.0)
        .dry_mass(80.0)
        .stream(jet("table", RateLaw::MassTable(table), 14.6));
    let mut solver = Solver::new(Options::new(Default::default(), 1e-6, 1e-6)).unwrap();
    let r = simulate(&mut p.build().unwrap(), &mut solver, 10.0, &mut ()).unwrap();
    assert!((r.y[2] - 85.4).abs() < 1e-10, "mass {}", r.y[2]);
    let v = 100.0 * (100.0f64 / 85.4).ln();
    assert!(((r.y[1] - v) / v).abs() < 1e-9, "v {} vs {v}", r.y[1]);
}

#[test]
fn staging_drops_unburnt_propellant_with_the_stage() {
    // Stage 1 burns 10 of its 20 kg (1000 N for 10 s at c = 1000 m/s).
    let curve = Table::new(vec![0.0, 10.0], vec![1000.0, 1000.0]).unwrap();
    let stage = |name: &str, dry, prop, burn| Stage {
        name: name.into(),
        dry_mass_kg: dry,
        propellant_mass_kg: prop,
        exhaust: Exhaust::Speed {
            exhaust_speed_m_s: 1000.0,
        },
        burn,
    };
    let rocket = Rocket::vertical(vec![
        stage("one", 10.0, 20.0, Burn::Thrust(curve)),
        stage("two", 5.0, 10.0, Burn::ConstantRate { duration_s: 5.0 }),
    ])
    .stop_on("burnout");
    let expected = 1000.0 * (45.0f64 / 35.0).ln() + 1000.0 * (15.0f64 / 5.0).ln();
    assert!((rocket.delta_v_m_s() - expected).abs() < 1e-9);
    let mut solver = Solver::new(Options::new(Default::default(), 1e-12, 1e-12)).unwrap();
    let r = simulate(&mut rocket.build().unwrap(), &mut solver, 100.0, &mut ()).unwrap();
    assert!((r.y[2] - 5.0).abs() < 1e-9, "final mass {}", r.y[2]);
    assert!(
        ((r.y[1] - expected) / expected).abs() < 1e-10,
        "v {} vs {expected}",
        r.y[1]
    );
}

#[test]
fn forces_references_and_directions_are_checked() {
    let base = || Particle::one_dimensional(0.0, 0.0, 10.0);
    let drag = Force::Drag {
        drag_coefficient: -1.0,
        reference_area_m2: 1.0,
        density: Density::Constant { density_kg_m3: 1.2 },
        wind_m_s: Vec3::zeros(),
    };
    let err = base().force(drag).build().unwrap_err();
    assert!(
        err.to_string().contains("forces[0].drag_coefficient"),
        "{err}"
    );
    let err = base()
        .force(Force::UniformGravity {
            gravity_m_s2: f64::NAN,
        })
        .build()
        .unwrap_err();
    assert!(err.to_string().contains("forces[0].gravity_m_s2"), "{err}");
    let scale = Force::Drag {
        drag_coefficient: 0.5,
        reference_area_m2: 1.0,
        density: Density::Exponential {
            sea_level_kg_m3: 1.2,
            scale_height_m: 0.0,
        },
        wind_m_s: Vec3::zeros(),
    };
    let err = base().force(scale).build().unwrap_err();
    assert!(
        err.to_string().contains("forces[0].density.scale_height_m"),
        "{err}"
    );
    let early = Separation {
        name: "early".into(),
        trigger: Trigger::Time(-1.0),
        drop_mass_kg: 0.0,
        start_streams: vec![],
    };
    let err = base().separation(early).build().unwrap_err();
    assert!(err.to_string().contains("separations[0].trigger"), "{err}");
    let err = base().stop_on("burnuot").build().unwrap_err();
    assert!(matches!(err, ModelError::UnknownReference { .. }), "{err}");
    let along = MassStream::expel(
        "engine",
        RateLaw::Exponential { alpha_per_s: 0.1 },
        StreamVelocity::AlongVelocity {
            speed_m_s: -100.0,
            fallback_direction: Vec3::new(0.0, 0.0, 5.0),
        },
        1.0,
    );
    let err = base().dry_mass(9.0).stream(along).build().unwrap_err();
    assert!(err.to_string().contains("fallback_direction"), "{err}");
    let mut rocket = Rocket::vertical(vec![Stage {
        name: "one".into(),
        dry_mass_kg: 1.0,
        propellant_mass_kg: 1.0,
        exhaust: Exhaust::Speed {
            exhaust_speed_m_s: 100.0,
        },
        burn: Burn::ConstantRate { duration_s: 1.0 },
    }]);
    rocket.payload_mass_kg = -5.0;
    let err = rocket.build().unwrap_err();
    assert!(err.to_string().contains("payload_mass_kg"), "{err}");
}

#[test]
fn run_ends_with_stop_named_or_time_limit() {
    let p = Particle::one_dimensional(0.0, 0.0, 10.0);
    assert_eq!(run(p, 1.0).stop, RunStop::TimeLimit);
}

#[test]
fn rigid_elements_emptying_together_both_stop() {
    use std::sync::Arc;
    use varmass::model::rigid::{
        BodyRate, BodyStream, DryPart, InertiaLaw, JetVelocity, MassElement, RigidBody, Support,
    };
    let leak = |name: &str, element: &str, at: Vec3| {
        BodyStream::expel(
            name,
            element,
            BodyRate::Custom(Arc::new(|_| 0.1)),
            JetVelocity::Relative(Vec3::zeros()),
            at,
        )
    };
    let body = RigidBody::new(
        Support::FixedPoint,
        DryPart::principal(1.0, Vec3::new(1.0, 2.0, 2.5)),
    )
    .element(MassElement::new("a", Vec3::x(), 1.0, InertiaLaw::Point))
    .element(MassElement::new("b", -Vec3::x(), 1.0, InertiaLaw::Point))
    .stream(leak("leak a", "a", Vec3::x()))
    .stream(leak("leak b", "b", -Vec3::x()));
    let mut solver = Solver::new(Options::new(Default::default(), 1e-12, 1e-12)).unwrap();
    let r = simulate(&mut body.build().unwrap(), &mut solver, 20.0, &mut ()).unwrap();
    let fired: Vec<&str> = r.events.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(fired, ["a empty", "b empty"]);
    let (ma, mb) = (r.y[7], r.y[8]);
    assert!(
        ma >= 0.0 && mb >= 0.0 && ma < 1e-12 && mb < 1e-12,
        "masses {ma} {mb}"
    );
}

#[test]
fn a_nan_rate_fails_the_solve_instead_of_counting_as_zero() {
    use std::sync::Arc;
    use varmass::integrate::SolveError;
    use varmass::model::Kinematics;
    // sqrt(1 - t) is NaN after t = 1: the solve must stop there, not go on
    // with the stream silently off.
    let law = RateLaw::Custom(Arc::new(|k: &Kinematics| (1.0 - k.t_s).sqrt()));
    let p = Particle::one_dimensional(0.0, 0.0, 10.0)
        .dry_mass(5.0)
        .stream(jet("sweep", law, 5.0));
    let mut solver = Solver::new(Options::new(Default::default(), 1e-10, 1e-10)).unwrap();
    let err = simulate(&mut p.build().unwrap(), &mut solver, 3.0, &mut ()).unwrap_err();
    match *err {
        SolveError::NonFiniteDerivative { t, .. } | SolveError::StepSizeTooSmall { t, .. } => {
            assert!(t <= 1.0 + 1e-6, "failed at t = {t}")
        }
        other => panic!("unexpected {other}"),
    }
}

#[test]
fn events_at_the_instant_of_a_terminal_one_are_applied() {
    // A watch on m - 90 (stop) fires exactly when the tank runs dry (a
    // stream-empty transition, located separately): both happen.
    use std::sync::Arc;
    use varmass::integrate::Crossing;
    let p = Particle::one_dimensional(0.0, 0.0, 100.0)
        .dry_mass(90.0)
        .stream(jet("tank", RateLaw::Exponential { alpha_per_s: 0.1 }, 10.0))
        .watch(Watch {
            name: "light".into(),
            condition: Condition::Function {
                function: Arc::new(|k| k.mass_kg - 90.0),
                crossing: Crossing::Falling,
            },
            stop: true,
        });
    let r = run(p, 100.0);
    let fired: Vec<&str> = r.events.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(fired, ["burnout", "light"]);
    assert_eq!(
        r.stop,
        RunStop::Event {
            name: "light".into()
        }
    );
    assert!((r.t - (100.0f64 / 90.0).ln() / 0.1).abs() < 1e-9);
}
