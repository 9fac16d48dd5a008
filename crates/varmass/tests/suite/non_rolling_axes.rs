//! The attitude integrated in non-rolling axes about a body axis (theory
//! (V.84)) is an exact change of variables: for any body (here an
//! asymmetric one with off-axis tanks, jets and a body-fixed couple) its
//! right-hand side is the body-axes one transformed, its trajectory is the
//! same, and its quantities (the body's own attitude and ω among them) are
//! the same; the held particle's shortcut turns an off-axis centre of mass
//! with the roll; a spinning Calisto flies the same flight with fewer steps.

use std::sync::Arc;

use varmass::integrate::{DynState, OdeSystem, Options, Recorder, Solver, State};
use varmass::math::{Mat3, Quat, UnitQuat, Vec3};
use varmass::model::rigid::{
    BodyKinematics, BodyLoad, BodyRate, BodyStream, DryPart, InertiaLaw, JetVelocity, LoadFunction,
    MassElement, MassModel, Moment, RigidBody, RigidBodySystem, Support,
};
use varmass::model::{simulate, Force, Model, ModelError, RateLaw};

use crate::calisto;

fn solver(tol: f64) -> Solver<DynState> {
    Solver::new(Options::new(Default::default(), tol, tol)).unwrap()
}

fn axis() -> Vec3 {
    Vec3::new(0.2, -0.3, 0.9).normalize()
}

/// An asymmetric tumbling body: two off-axis tanks drained through jets
/// at off-axis exits (the exit-point model, with jet damping), a couple in
/// body axes, a load of the kinematics, gravity.
fn tumbler(support: Support) -> RigidBody {
    let dry = DryPart {
        mass_kg: 6.0,
        centre_of_mass_m: Vec3::new(0.05, -0.02, -0.1),
        inertia_kg_m2: Mat3::new(1.2, 0.05, -0.02, 0.05, 1.6, 0.03, -0.02, 0.03, 0.6),
    };
    let drain = |rate_kg_s| {
        BodyRate::Law(RateLaw::Constant {
            rate_kg_s,
            duration_s: 6.0,
        })
    };
    let load: LoadFunction = Arc::new(|k: &BodyKinematics<'_>| {
        let w = k.angular_velocity_rad_s;
        (Vec3::new(0.3, -0.1, 0.2) * w.x, -w * 0.02)
    });
    RigidBody::new(support, dry)
        .mass_model(MassModel::ExitPoint)
        .attitude(UnitQuat::from_euler_angles(0.3, -0.5, 0.9))
        .angular_velocity(Vec3::new(0.7, -0.4, 9.0))
        .element(
            MassElement::new("a", Vec3::new(0.3, 0.1, 0.2), 1.2, InertiaLaw::Point).capacity(2.0),
        )
        .element(
            MassElement::new(
                "b",
                Vec3::new(-0.1, 0.2, -0.3),
                0.8,
                InertiaLaw::SolidCylinder {
                    radius_m: 0.1,
                    length_m: 0.2,
                    axis: Vec3::new(0.0, 1.0, 0.0),
                },
            )
            .capacity(1.0),
        )
        .stream(BodyStream::expel(
            "jet a",
            "a",
            drain(0.15),
            JetVelocity::Relative(Vec3::new(5.0, -20.0, -300.0)),
            Vec3::new(0.1, 0.0, -0.6),
        ))
        .stream(BodyStream::expel(
            "jet b",
            "b",
            drain(0.1),
            JetVelocity::Relative(Vec3::new(-40.0, 0.0, -150.0)),
            Vec3::new(0.0, -0.2, -0.5),
        ))
        .moment(Moment::Body(Vec3::new(0.05, -0.2, 0.1)))
        .force(Force::UniformGravity { gravity_m_s2: 9.81 })
        .named_load("stirring", BodyLoad::Custom(load))
}

fn free() -> Support {
    Support::Free {
        position_m: Vec3::new(1.0, -2.0, 50.0),
        velocity_m_s: Vec3::new(30.0, 5.0, 80.0),
    }
}

fn quaternion(y: &[f64], at: usize) -> Quat {
    Quat::new(y[at], y[at + 1], y[at + 2], y[at + 3])
}

fn vec3(y: &[f64], at: usize) -> Vec3 {
    Vec3::new(y[at], y[at + 1], y[at + 2])
}

/// R_a(φ) v.
fn turned(a: Vec3, phi: f64, v: Vec3) -> Vec3 {
    UnitQuat::from_axis_angle(&nalgebra::Unit::new_normalize(a), phi) * v
}

fn close(a: f64, b: f64, relative: f64) -> bool {
    (a - b).abs() <= relative * a.abs().max(b.abs()).max(1.0)
}

#[test]
fn the_non_rolling_right_hand_side_is_the_body_axes_one_transformed() {
    for (label, support, translation) in [
        ("free flight", free(), true),
        ("fixed point", Support::FixedPoint, false),
    ] {
        let mut body = tumbler(support.clone()).build().unwrap();
        let mut rolling = tumbler(support).non_rolling(axis() * 3.0).build().unwrap();
        let (t, y_body) = body.start();
        let _ = rolling.start();
        let a = axis();
        let phi: f64 = 2.7;
        // The same motion: q = q_N ⊗ (cos φ/2, a sin φ/2), ω_N = R_a(φ) ω.
        let (attitude, omega, rest) = if translation { (6, 10, 13) } else { (0, 4, 7) };
        let yb = y_body.as_slice();
        let roll_q = Quat::from_parts((0.5 * phi).cos(), a * (0.5 * phi).sin());
        let q_n = quaternion(yb, attitude) * roll_q.conjugate();
        let omega_n = turned(a, phi, vec3(yb, omega));
        let mut y_roll = DynState::zeros(rolling.state_len()).unwrap();
        {
            let yr = y_roll.as_mut_slice();
            yr[..attitude].copy_from_slice(&yb[..attitude]);
            for j in 0..4 {
                yr[attitude + j] = q_n.coords[[3, 0, 1, 2][j]];
            }
            for j in 0..3 {
                yr[omega + j] = omega_n[j];
            }
            yr[rest] = phi;
            yr[rest + 1..].copy_from_slice(&yb[rest..]);
        }
        assert_eq!(rolling.state_names()[rest], "roll", "{label}");
        // Their attitudes and ω agree.
        let (qb, qr) = (body.attitude(yb), rolling.attitude(y_roll.as_slice()));
        assert!(
            (qb.quaternion() - qr.quaternion()).norm() < 1e-15,
            "{label}"
        );
        let wr = rolling.angular_velocity_rad_s(y_roll.as_slice());
        assert!((wr - vec3(yb, omega)).norm() < 1e-14 * wr.norm(), "{label}");

        let mut db = y_body;
        body.rhs(t, &y_body, &mut db);
        let mut dr = y_roll;
        rolling.rhs(t, &y_roll, &mut dr);
        let (db, dr) = (db.as_slice(), dr.as_slice());
        // Translation and masses: the same numbers.
        for j in 0..attitude {
            assert!(
                close(dr[j], db[j], 1e-14),
                "{label}: {j}: {} {}",
                dr[j],
                db[j]
            );
        }
        for (j, (r, b)) in dr[rest + 1..].iter().zip(&db[rest..]).enumerate() {
            assert!(close(*r, *b, 1e-14), "{label}: mass {j}: {r} {b}");
        }
        // ω̇_N = R_a(φ) ω′ + p a × ω_N, φ̇ = p.
        let p = a.dot(&omega_n);
        assert!(close(dr[rest], p, 1e-15), "{label}");
        let expected = turned(a, phi, vec3(db, omega)) + a.cross(&omega_n) * p;
        assert!(
            (vec3(dr, omega) - expected).norm() < 1e-13 * expected.norm(),
            "{label}"
        );
        // d/dt (q_N ⊗ q_a(φ)) = q̇_N ⊗ q_a + q_N ⊗ ½ q_a ⊗ (0, a φ̇) is q̇.
        let q_dot = quaternion(dr, attitude) * roll_q
            + q_n * (roll_q * Quat::from_imag(a * dr[rest]) * 0.5);
        assert!(
            (q_dot - quaternion(db, attitude)).norm() < 1e-14 * q_dot.norm(),
            "{label}"
        );

        // Every quantity of the body's is the same; the body's attitude and ω
        // are published besides.
        let specs = rolling.quantities();
        let mut qb = vec![0.0; body.quantities().len()];
        body.evaluate_quantities(t, &y_body, &mut qb);
        let mut qr = vec![0.0; specs.len()];
        rolling.evaluate_quantities(t, &y_roll, &mut qr);
        for (k, spec) in body.quantities().iter().enumerate() {
            assert!(
                close(qr[k], qb[k], 1e-12),
                "{label}: {}: {} {}",
                spec.name,
                qr[k],
                qb[k]
            );
        }
        let at = |name: &str| specs.iter().position(|s| s.name == name).unwrap();
        let q = qb_attitude(&body, yb);
        for (name, value) in [("qw", q.w), ("qx", q.i), ("qy", q.j), ("qz", q.k)] {
            assert!(close(qr[at(name)], value, 1e-15), "{label}: {name}");
        }
        for (name, j) in [("omega_x", 0), ("omega_y", 1), ("omega_z", 2)] {
            assert!(close(qr[at(name)], yb[omega + j], 1e-14), "{label}: {name}");
        }
    }
}

fn qb_attitude(body: &RigidBodySystem, y: &[f64]) -> Quat {
    *body.attitude(y).quaternion()
}

#[test]
fn a_tumbling_body_flies_the_same_motion_in_non_rolling_axes() {
    let grid: Vec<f64> = (0..=40).map(|i| 0.2 * i as f64).collect();
    let fly = |body: RigidBody| {
        let mut system = body.build().unwrap();
        let mut recorder = Recorder::on_grid(grid.clone());
        simulate(&mut system, &mut solver(1e-12), 8.0, &mut recorder).unwrap();
        (system, recorder.samples)
    };
    let (body, a) = fly(tumbler(free()));
    let (rolling, b) = fly(tumbler(free()).non_rolling(axis()));
    assert_eq!(a.len(), grid.len());
    assert_eq!(b.len(), grid.len());
    let mut worst = [0.0_f64; 4];
    for ((_, ya), (_, yb)) in a.iter().zip(&b) {
        let (ya, yb) = (ya.as_slice(), yb.as_slice());
        let differences = [
            (vec3(ya, 0) - vec3(yb, 0)).norm() / vec3(ya, 0).norm(),
            (body.attitude(ya).quaternion() - rolling.attitude(yb).quaternion()).norm(),
            (body.angular_velocity_rad_s(ya) - rolling.angular_velocity_rad_s(yb)).norm()
                / body.angular_velocity_rad_s(ya).norm(),
            (ya[13] - yb[14]).abs() + (ya[14] - yb[15]).abs(),
        ];
        for (w, d) in worst.iter_mut().zip(differences) {
            *w = w.max(d);
        }
    }
    println!("body axes against non-rolling axes over 8 s: {worst:?}");
    // rtol = atol = 1e-12 on a body turning through ~70 rad: ~1e-10.
    assert!(worst.iter().all(|&w| w < 1e-9), "{worst:?}");
    // The streams ended at 6 s, leaving 0.3 kg in a and 0.2 kg in b.
    let end = a.last().unwrap().1.as_slice();
    assert!(
        (end[13] - 0.3).abs() < 1e-12 && (end[14] - 0.2).abs() < 1e-12,
        "{end:?}"
    );
}

#[test]
fn non_rolling_axes_are_refused_on_a_fixed_axis_and_without_a_direction() {
    let on_axis = tumbler(Support::FixedAxis {
        axis: Vec3::new(0.0, 0.0, 1.0),
    })
    .angular_velocity(Vec3::new(0.0, 0.0, 3.0))
    .non_rolling(Vec3::new(0.0, 0.0, 1.0))
    .build();
    assert!(
        matches!(&on_axis, Err(ModelError::Inconsistent { parameter, .. }) if parameter == "non_rolling_axis"),
        "{on_axis:?}"
    );
    let zero = tumbler(free()).non_rolling(Vec3::zeros()).build();
    assert!(zero.is_err(), "{zero:?}");
    let nan = tumbler(free())
        .non_rolling(Vec3::new(f64::NAN, 0.0, 1.0))
        .build();
    assert!(nan.is_err(), "{nan:?}");
}

#[test]
fn spinning_calisto_flies_the_same_flight_in_non_rolling_axes_with_fewer_steps() {
    let fly = |non_rolling: bool, tolerance: f64| {
        let mut built = calisto::calisto_with_parachutes()
            .non_rolling(non_rolling)
            .build()
            .unwrap();
        assert_eq!(
            built.model.model().config().non_rolling_axis,
            non_rolling.then_some(Vec3::new(0.0, 0.0, 1.0))
        );
        let run = simulate(&mut built.model, &mut solver(tolerance), 600.0, &mut ()).unwrap();
        let apogee = run
            .events
            .iter()
            .find(|e| e.name == varmass::flight::APOGEE)
            .unwrap();
        let top = built.dry_centre_position_m(apogee.y.as_slice()).z;
        (top, apogee.t, run.t, run.stats.rhs_evals)
    };
    let body = fly(false, 1e-10);
    let rolling = fly(true, 1e-10);
    println!("body axes {body:?}, non-rolling {rolling:?}");
    // At 1e-10 the two flights' integration errors: 0.1 mm in the apogee,
    // 1 µs at the apogee, 10 µs at the landing (5 m/s: 50 µm).
    assert!(
        (body.0 - rolling.0).abs() < 1e-4,
        "apogee {body:?} {rolling:?}"
    );
    assert!(
        (body.1 - rolling.1).abs() < 1e-6,
        "apogee time {body:?} {rolling:?}"
    );
    assert!(
        (body.2 - rolling.2).abs() < 1e-5,
        "landing {body:?} {rolling:?}"
    );
    // The spin (20 rad/s from the fins' cant) no longer sets the coast's steps.
    let (body, rolling) = (
        fly(false, calisto::BENCH_TOLERANCE),
        fly(true, calisto::BENCH_TOLERANCE),
    );
    assert!(
        rolling.3 * 10 < body.3 * 9,
        "{} RHS against {}",
        rolling.3,
        body.3
    );
}

#[test]
fn a_held_body_off_its_axis_takes_the_roll_in_the_particles_shortcut() {
    // Nothing flows and the attitude is held (V.29): the integrator's
    // right-hand side is the particle's shortcut, whose centre of mass must
    // turn with the roll when it is off the non-rolling axis.
    let low = Support::Free {
        position_m: Vec3::new(1.0, -2.0, 0.2),
        velocity_m_s: Vec3::new(30.0, 5.0, 80.0),
    };
    let mut body = RigidBody::new(low, tumbler(free()).dry)
        .attitude(UnitQuat::from_euler_angles(0.3, -0.5, 0.9))
        .force(Force::UniformGravity { gravity_m_s2: 9.81 })
        .force(Force::Drag {
            drag_coefficient: 0.8,
            reference_area_m2: 2.0,
            // A thin atmosphere (H = 1 m), so that where the centre of
            // mass is shows in the drag.
            density: varmass::model::Density::Exponential {
                sea_level_kg_m3: 1.2,
                scale_height_m: 1.0,
            },
            wind_m_s: Vec3::zeros(),
        })
        .non_rolling(axis())
        .build()
        .unwrap();
    let (t, mut y) = body.start();
    body.act(&varmass::model::ModelAction::HoldAttitude, t, &mut y)
        .unwrap();
    for phi in [0.0, 1.3, -40.0] {
        y.as_mut_slice()[13] = phi;
        let mut fast = y;
        body.rhs(t, &y, &mut fast);
        let mut general = vec![f64::NAN; body.state_len()];
        body.general_rhs(t, y.as_slice(), &mut general);
        for (j, (a, b)) in fast.as_slice().iter().zip(&general).enumerate() {
            assert!(
                (a - b).abs() <= 1e-14 * b.abs().max(1.0),
                "φ = {phi}, {j}: {a} {b}"
            );
        }
    }
    // The drag at the centre of mass's height, which the roll moves: a
    // different acceleration at another roll.
    let accel = |phi: f64, body: &mut RigidBodySystem, y: &mut DynState| {
        y.as_mut_slice()[13] = phi;
        let mut d = *y;
        body.rhs(t, y, &mut d);
        vec3(d.as_slice(), 3)
    };
    let (a0, a1) = (accel(0.0, &mut body, &mut y), accel(1.3, &mut body, &mut y));
    assert!((a0 - a1).norm() > 1e-6 * a0.norm(), "{a0:?} {a1:?}");
}
