//! Issue 3, item 4: the two models of where mass leaves a rigid body (theory
//! §5) — they coincide when the exit is where the mass is lost, the exit-point
//! model's jet damping against its closed form — plus free flight under
//! thrust (Meshcherskiy), Galilean invariance, events, and refused parameters.

use varmass::integrate::{DynState, Options, Recorder, Solver, State};
use varmass::math::{Mat3, UnitQuat, Vec3};
use varmass::model::rigid::{
    BodyRate, BodyStream, DryPart, InertiaLaw, JetVelocity, MassElement, MassModel, RigidBody,
    RigidBodySystem, Support,
};
use varmass::model::{simulate, Model, ModelError, RateLaw, RunStop};

fn solver(tol: f64) -> Solver<DynState> {
    Solver::new(Options::new(Default::default(), tol, tol)).unwrap()
}

fn run(system: &mut RigidBodySystem, t_end: f64, n: usize, tol: f64) -> Vec<(f64, DynState)> {
    let grid: Vec<f64> = (0..=n).map(|i| t_end * i as f64 / n as f64).collect();
    let mut recorder = Recorder::on_grid(grid);
    simulate(system, &mut solver(tol), t_end, &mut recorder).unwrap();
    recorder.samples
}

fn constant(rate_kg_s: f64, duration_s: f64) -> BodyRate {
    BodyRate::Law(RateLaw::Constant {
        rate_kg_s,
        duration_s,
    })
}

/// An asymmetric body with three point tanks and jets in several
/// directions; each stream passes the body at `exit(tank centre)`.
fn jets(support: Support, model: MassModel, exit: impl Fn(Vec3) -> Vec3) -> RigidBody {
    let dry = DryPart {
        mass_kg: 5.0,
        centre_of_mass_m: Vec3::new(0.05, 0.0, -0.1),
        inertia_kg_m2: Mat3::from_diagonal(&Vec3::new(1.0, 1.5, 2.0)),
    };
    let tanks = [
        ("a", Vec3::new(0.4, 0.1, 0.0), Vec3::new(0.0, -30.0, 5.0)),
        ("b", Vec3::new(-0.2, 0.3, -0.5), Vec3::new(10.0, 0.0, -40.0)),
        ("c", Vec3::new(0.0, -0.3, 0.4), Vec3::new(-5.0, 8.0, 3.0)),
    ];
    let mut body = RigidBody::new(support, dry)
        .mass_model(model)
        .attitude(UnitQuat::from_euler_angles(0.2, 0.4, -0.3))
        .angular_velocity(Vec3::new(0.5, -0.3, 0.8));
    for (k, (name, centre, w)) in tanks.into_iter().enumerate() {
        let element = MassElement::new(name, centre, 1.0, InertiaLaw::Point).capacity(2.0);
        let stream = if k == 2 {
            BodyStream::absorb(
                "scoop",
                name,
                constant(0.05, 10.0),
                JetVelocity::Relative(w),
                exit(centre),
            )
        } else {
            BodyStream::expel(
                &format!("jet {name}"),
                name,
                constant(0.06, 10.0),
                JetVelocity::Relative(w),
                exit(centre),
            )
        };
        body = body.element(element).stream(stream);
    }
    body
}

fn max_difference(a: &[(f64, DynState)], b: &[(f64, DynState)]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|((ta, ya), (tb, yb))| {
            assert_eq!(ta, tb);
            ya.as_slice()
                .iter()
                .zip(yb.as_slice())
                .map(|(x, y)| (x - y).abs() / x.abs().max(1.0))
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

#[test]
fn rigid_chapter_and_exit_point_coincide_when_mass_leaves_where_it_is_lost() {
    let free = || Support::Free {
        position_m: Vec3::new(0.0, 0.0, 100.0),
        velocity_m_s: Vec3::new(1.0, 2.0, 0.0),
    };
    for (label, support) in [
        ("fixed point", Support::FixedPoint),
        ("free flight", free()),
    ] {
        let at_tank = |c: Vec3| c;
        let mut chapter = jets(support.clone(), MassModel::Chapter, at_tank)
            .build()
            .unwrap();
        let mut exit = jets(support.clone(), MassModel::ExitPoint, at_tank)
            .build()
            .unwrap();
        let a = run(&mut chapter, 10.0, 50, 1e-12);
        let b = run(&mut exit, 10.0, 50, 1e-12);
        let same = max_difference(&a, &b);
        // Moving the exits 0.3 m out along body z makes the models differ.
        let moved = |c: Vec3| c + Vec3::new(0.0, 0.0, 0.3);
        let mut chapter_moved = jets(support.clone(), MassModel::Chapter, moved)
            .build()
            .unwrap();
        let mut exit_moved = jets(support, MassModel::ExitPoint, moved).build().unwrap();
        let c = run(&mut chapter_moved, 10.0, 50, 1e-12);
        let d = run(&mut exit_moved, 10.0, 50, 1e-12);
        let apart = max_difference(&c, &d);
        eprintln!(
            "{label}: exit at the tanks, max rel difference {same:.2e}; exits moved 0.3 m, {apart:.2e}"
        );
        assert!(same < 1e-10, "{label}: {same:e}");
        assert!(apart > 1e-3, "{label}: {apart:e}");
    }
}

/// Mass lost at the centre of mass and leaving on the axis at z = −z_e:
/// A ω1' + (C − A) ω2 ω3 = −q z_e² ω1 (and alike for ω2), C ω3' = 0, so the
/// transverse rate turns at n = (C − A) ω3 / A and decays as exp(−q z_e² t / A).
#[test]
fn rigid_exit_point_jet_damping_matches_its_closed_form() {
    let (a, c, q, z_e) = (2.0, 1.0, 0.1, 1.5);
    let omega0 = Vec3::new(0.3, 0.1, 1.5);
    let body = |support, model| {
        RigidBody::new(support, DryPart::principal(10.0, Vec3::new(a, a, c)))
            .mass_model(model)
            .angular_velocity(omega0)
            .element(MassElement::new(
                "propellant",
                Vec3::zeros(),
                4.0,
                InertiaLaw::Point,
            ))
            .stream(BodyStream::expel(
                "nozzle",
                "propellant",
                constant(q, 20.0),
                JetVelocity::Relative(Vec3::new(0.0, 0.0, -100.0)),
                Vec3::new(0.0, 0.0, -z_e),
            ))
    };
    let free = Support::Free {
        position_m: Vec3::zeros(),
        velocity_m_s: Vec3::zeros(),
    };
    for (label, support, at) in [
        ("fixed point", Support::FixedPoint, 4),
        ("free flight", free, 10),
    ] {
        let mut exit = body(support.clone(), MassModel::ExitPoint).build().unwrap();
        let mut chapter = body(support, MassModel::Chapter).build().unwrap();
        let samples = run(&mut exit, 20.0, 40, 1e-12);
        let undamped = run(&mut chapter, 20.0, 40, 1e-12);
        let mut worst = 0.0_f64;
        for ((t, y), (_, u)) in samples.iter().zip(&undamped) {
            let s = y.as_slice();
            let omega = Vec3::new(s[at], s[at + 1], s[at + 2]);
            let (sin, cos) = ((c - a) * omega0.z / a * t).sin_cos();
            let decay = (-q * z_e * z_e * t / a).exp();
            let expected = Vec3::new(
                decay * (omega0.x * cos - omega0.y * sin),
                decay * (omega0.x * sin + omega0.y * cos),
                omega0.z,
            );
            worst = worst.max((omega - expected).norm() / expected.norm());
            // The chapter's model keeps the transverse rate.
            let kept = Vec3::new(u[at], u[at + 1], 0.0).norm();
            assert!(
                (kept - omega0.xy().norm()).abs() < 1e-10 * kept,
                "{label} t {t}: kept {kept} vs {}",
                omega0.xy().norm()
            );
        }
        eprintln!("{label}: jet damping, worst rel err {worst:.2e} (decay e^-2.25 over 20 s)");
        assert!(worst < 1e-10, "{label}: {worst:e}");
    }
}

/// A body pushed through its centre of mass: the centre of mass follows the
/// Meshcherskiy equation (8.18), v = c ln(m0 / m) along the thrust (8.28).
#[test]
fn rigid_free_flight_thrust_through_the_centre_of_mass_follows_tsiolkovsky() {
    let attitude = UnitQuat::from_euler_angles(0.7, -0.2, 0.4);
    let offset = Vec3::new(0.0, 0.0, 0.4);
    for model in [MassModel::Chapter, MassModel::ExitPoint] {
        // Body origin B 0.4 m below the centre of mass, where the propellant sits.
        let dry = DryPart {
            mass_kg: 3.0,
            centre_of_mass_m: offset,
            inertia_kg_m2: Mat3::from_diagonal(&Vec3::new(1.0, 1.0, 0.5)),
        };
        let mut system = RigidBody::new(
            Support::Free {
                position_m: Vec3::zeros(),
                velocity_m_s: Vec3::zeros(),
            },
            dry,
        )
        .mass_model(model)
        .attitude(attitude)
        .element(MassElement::new(
            "propellant",
            offset,
            2.0,
            InertiaLaw::Point,
        ))
        .stream(BodyStream::expel(
            "engine",
            "propellant",
            constant(0.1, 15.0),
            JetVelocity::Relative(Vec3::new(0.0, 0.0, -250.0)),
            // The nozzle, 1 m behind the propellant.
            offset - Vec3::z(),
        ))
        .build()
        .unwrap();
        let samples = run(&mut system, 15.0, 30, 1e-12);
        let mut worst = 0.0_f64;
        for (t, y) in samples.iter().skip(1) {
            let s = y.as_slice();
            let mass = 5.0 - 0.1 * t;
            let expected = attitude * Vec3::new(0.0, 0.0, 250.0 * (5.0 / mass).ln());
            let v = Vec3::new(s[3], s[4], s[5]);
            worst = worst.max((v - expected).norm() / expected.norm());
            assert!(system.angular_velocity_rad_s(s).norm() < 1e-13);
        }
        eprintln!("{model:?}: thrust through the centre of mass, worst rel err v {worst:.2e}");
        assert!(worst < 1e-10, "{worst:e}");
    }
}

/// Relative jet velocities: a body launched at V0 + U moves as one launched at
/// V0, displaced by U t (theory §3), in both models, with the centre of mass
/// off the body origin and exits away from the tanks.
#[test]
fn rigid_free_flight_is_galilean_invariant() {
    let boost = Vec3::new(300.0, -120.0, 45.0);
    for model in [MassModel::Chapter, MassModel::ExitPoint] {
        let support = |v: Vec3| Support::Free {
            position_m: Vec3::new(5.0, 0.0, 0.0),
            velocity_m_s: v,
        };
        let v0 = Vec3::new(1.0, 2.0, -0.5);
        let away = |c: Vec3| c + Vec3::new(0.1, -0.2, 0.3);
        let mut rest = jets(support(v0), model, away).build().unwrap();
        let mut moving = jets(support(v0 + boost), model, away).build().unwrap();
        let a = run(&mut rest, 10.0, 50, 1e-12);
        let b = run(&mut moving, 10.0, 50, 1e-12);
        let mut worst = 0.0_f64;
        for ((t, ya), (_, yb)) in a.iter().zip(&b) {
            let (sa, sb) = (ya.as_slice(), yb.as_slice());
            for i in 0..sa.len() {
                let shift = match i {
                    0..=2 => boost[i] * t,
                    3..=5 => boost[i - 3],
                    _ => 0.0,
                };
                let scale = if i < 6 { sb[i].abs().max(1.0) } else { 1.0 };
                worst = worst.max((sb[i] - shift - sa[i]).abs() / scale);
            }
        }
        eprintln!("{model:?}: Galilean boost {boost:?}, worst rel difference {worst:.2e}");
        assert!(worst < 1e-10, "{model:?}: {worst:e}");
    }
}

#[test]
fn rigid_element_runs_dry_and_fills_at_named_events() {
    let body = RigidBody::new(
        Support::FixedPoint,
        DryPart::principal(1.0, Vec3::new(1.0, 1.0, 1.0)),
    )
    .angular_velocity(Vec3::new(0.0, 0.0, 1.0))
    .element(MassElement::new(
        "tank",
        Vec3::new(0.2, 0.0, 0.0),
        0.5,
        InertiaLaw::Point,
    ))
    .element(
        MassElement::new("bin", Vec3::new(-0.2, 0.0, 0.0), 0.0, InertiaLaw::Point).capacity(0.3),
    )
    .stream(BodyStream::expel(
        "leak",
        "tank",
        BodyRate::Custom(std::sync::Arc::new(|_| 0.1)),
        JetVelocity::Relative(Vec3::zeros()),
        Vec3::new(0.2, 0.0, 0.0),
    ))
    .stream(BodyStream::absorb(
        "catch",
        "bin",
        BodyRate::Custom(std::sync::Arc::new(|_| 0.2)),
        JetVelocity::Relative(Vec3::zeros()),
        Vec3::new(-0.2, 0.0, 0.0),
    ))
    .stop_on("tank empty");
    let mut system = body.build().unwrap();
    assert_eq!(
        system.state_names(),
        ["qw", "qx", "qy", "qz", "omega_x", "omega_y", "omega_z", "m_tank", "m_bin"]
    );
    let out = simulate(&mut system, &mut solver(1e-12), 100.0, &mut ()).unwrap();
    let names: Vec<&str> = out.events.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(names, ["bin full", "tank empty"]);
    assert_eq!(
        out.stop,
        RunStop::Event {
            name: "tank empty".into()
        }
    );
    assert!((out.events[0].t - 1.5).abs() < 1e-11, "{}", out.events[0].t);
    assert!((out.t - 5.0).abs() < 1e-11, "{}", out.t);
    assert!(out.y[7] >= 0.0);
    assert!(out.y[7].abs() < 1e-12 && (out.y[8] - 0.3).abs() < 1e-15);
}

fn expect_error(body: RigidBody, parameter: &str) {
    let err = body.build().map(|_| ()).unwrap_err();
    let got = match &err {
        ModelError::OutOfRange { parameter, .. }
        | ModelError::Inconsistent { parameter, .. }
        | ModelError::UnknownReference { parameter, .. } => parameter.clone(),
        other => panic!("{parameter}: unexpected {other:?}"),
    };
    assert_eq!(got, parameter, "{err}");
}

#[test]
fn rigid_refuses_bad_parameters_by_name() {
    let dry = || DryPart::principal(1.0, Vec3::new(1.0, 2.0, 2.5));
    let base = || RigidBody::new(Support::FixedPoint, dry());
    let tank = |mass| MassElement::new("tank", Vec3::x(), mass, InertiaLaw::Point);
    let leak = |rate, duration| {
        BodyStream::expel(
            "leak",
            "tank",
            constant(rate, duration),
            JetVelocity::Relative(Vec3::zeros()),
            Vec3::x(),
        )
    };
    expect_error(base().element(tank(-1.0)), "elements[0].mass_kg");
    expect_error(
        base().element(tank(2.0).capacity(1.0)),
        "elements[0].mass_kg",
    );
    let mut negative = dry();
    negative.mass_kg = -1.0;
    expect_error(RigidBody::new(Support::FixedPoint, negative), "dry.mass_kg");
    expect_error(
        RigidBody::new(
            Support::FixedPoint,
            DryPart::principal(1.0, Vec3::new(1.0, 1.0, 3.0)),
        ),
        "dry.inertia_kg_m2",
    );
    expect_error(
        RigidBody::new(
            Support::FixedPoint,
            DryPart::principal(1.0, Vec3::new(0.0, 1.0, 1.0)),
        ),
        "dry.inertia_kg_m2",
    );
    expect_error(
        RigidBody::new(
            Support::Free {
                position_m: Vec3::zeros(),
                velocity_m_s: Vec3::zeros(),
            },
            DryPart::principal(0.0, Vec3::new(1.0, 1.0, 1.0)),
        ),
        "dry.mass_kg",
    );
    expect_error(
        base().element(tank(1.0)).stream(leak(-0.1, 1.0)),
        "streams[0].rate_kg_s",
    );
    // A law that would take more than the tank holds (mass below zero).
    expect_error(
        base().element(tank(1.0)).stream(leak(0.1, 20.0)),
        "streams[0].rate",
    );
    expect_error(base().stream(leak(0.1, 1.0)), "streams[0].element");
    expect_error(
        RigidBody::new(
            Support::FixedAxis {
                axis: Vec3::zeros(),
            },
            dry(),
        ),
        "support.axis (length)",
    );
    expect_error(
        RigidBody::new(Support::FixedAxis { axis: Vec3::z() }, dry())
            .angular_velocity(Vec3::new(1.0, 0.0, 1.0)),
        "angular_velocity_rad_s",
    );
    expect_error(
        base().angular_velocity(Vec3::new(f64::NAN, 0.0, 0.0)),
        "angular_velocity_rad_s[0]",
    );
    expect_error(
        base().element(MassElement::new(
            "tank",
            Vec3::x(),
            1.0,
            InertiaLaw::Scaled {
                full_mass_kg: 0.0,
                full_inertia_kg_m2: Mat3::identity(),
            },
        )),
        "elements[0].inertia.full_mass_kg",
    );
    // A body at its limit is accepted.
    assert!(base()
        .element(tank(1.0))
        .stream(leak(0.1, 10.0))
        .build()
        .is_ok());
}
