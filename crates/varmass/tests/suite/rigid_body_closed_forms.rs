//! Issue 3, item 4: the rigid body of variable mass against closed forms —
//! the principal-axes form (8.58) for a torque-free axisymmetric body losing
//! mass, the fixed-axis form (8.59) with a tangential jet, and a free body
//! tumbling with no mass change. (8.58) and (8.59) are not separate code: the
//! same general equations run on a fixed point, a fixed axis and in free flight.

use varmass::analytic::{self, AxisymmetricSpin, FixedAxisJet};
use varmass::integrate::{DynState, Options, Recorder, Solver, State};
use varmass::math::{Mat3, UnitQuat, Vec3};
use varmass::model::rigid::{
    BodyRate, BodyStream, DryPart, InertiaLaw, JetVelocity, MassElement, MassModel, Moment,
    RigidBody, RigidBodySystem, Support,
};
use varmass::model::{simulate, RateLaw, RunStop};

fn solver(tol: f64) -> Solver<DynState> {
    Solver::new(Options::new(Default::default(), tol, tol)).unwrap()
}

/// Runs to `t_end`, sampling on a grid of `n` + 1 times.
fn run(system: &mut RigidBodySystem, t_end: f64, n: usize, tol: f64) -> Vec<(f64, DynState)> {
    let grid: Vec<f64> = (0..=n).map(|i| t_end * i as f64 / n as f64).collect();
    let mut recorder = Recorder::on_grid(grid);
    let out = simulate(system, &mut solver(tol), t_end, &mut recorder).unwrap();
    assert_eq!(out.t, t_end);
    assert!(matches!(
        out.stop,
        RunStop::TimeLimit | RunStop::Event { .. }
    ));
    recorder.samples
}

fn constant(rate_kg_s: f64, duration_s: f64) -> BodyRate {
    BodyRate::Law(RateLaw::Constant {
        rate_kg_s,
        duration_s,
    })
}

/// An axisymmetric body (axis z) losing mass with M^W = 0: a core at the
/// centre whose inertia scales with its mass, exhausting along the axis, and
/// two point masses on the axis at ±h, each exhausting along the axis.
fn axisymmetric(support: Support) -> RigidBody {
    let h = 0.5;
    let z = Vec3::z();
    let core = MassElement::new(
        "core",
        Vec3::zeros(),
        5.0,
        InertiaLaw::Scaled {
            full_mass_kg: 5.0,
            full_inertia_kg_m2: Mat3::from_diagonal(&Vec3::new(1.0, 1.0, 0.5)),
        },
    );
    let mut body = RigidBody::new(support, DryPart::principal(10.0, Vec3::new(2.0, 2.0, 3.0)))
        .angular_velocity(Vec3::new(0.3, -0.2, 2.0))
        .element(core)
        .stream(BodyStream::expel(
            "core jet",
            "core",
            constant(0.2, 20.0),
            JetVelocity::Relative(-z * 300.0),
            Vec3::zeros(),
        ));
    for (name, sign) in [("top", 1.0), ("bottom", -1.0)] {
        body = body
            .element(MassElement::new(
                name,
                z * (sign * h),
                1.0,
                InertiaLaw::Point,
            ))
            .stream(BodyStream::expel(
                &format!("{name} jet"),
                name,
                constant(0.04, 20.0),
                JetVelocity::Relative(z * (sign * 50.0)),
                z * (sign * h),
            ));
    }
    body
}

#[test]
fn rigid_torque_free_axisymmetric_body_losing_mass_follows_8_58() {
    // A(t) = 2 + m_core/5 + 2 h^2 m_point, C(t) = 3 + 0.5 m_core/5.
    let reference = AxisymmetricSpin {
        transverse_inertia_kg_m2: 2.0 + 1.0 + 2.0 * 0.25 * 1.0,
        transverse_inertia_rate_kg_m2_s: -0.2 / 5.0 - 2.0 * 0.25 * 0.04,
        axial_inertia_kg_m2: 3.0 + 0.5,
        axial_inertia_rate_kg_m2_s: -0.5 * 0.2 / 5.0,
        initial_body_rate_rad_s: Vec3::new(0.3, -0.2, 2.0),
    };
    let free = Support::Free {
        position_m: Vec3::new(1.0, 2.0, 3.0),
        velocity_m_s: Vec3::new(10.0, 0.0, 0.0),
    };
    for (label, support, omega_at) in [
        ("fixed point", Support::FixedPoint, 4),
        ("free flight", free, 10),
    ] {
        let mut system = axisymmetric(support).build().unwrap();
        let samples = run(&mut system, 20.0, 40, 1e-12);
        let (mut worst, mut worst_inertia) = (0.0_f64, 0.0_f64);
        for (t, y) in &samples {
            let s = y.as_slice();
            let omega = Vec3::new(s[omega_at], s[omega_at + 1], s[omega_at + 2]);
            let expected = analytic::axisymmetric_torque_free(&reference, *t).unwrap();
            worst = worst
                .max((omega - expected.body_rate_rad_s).norm() / expected.body_rate_rad_s.norm());
            let inertia = system
                .mass_properties(*t, s)
                .inertia_about_centre_of_mass_kg_m2();
            let want = Mat3::from_diagonal(&Vec3::new(
                expected.transverse_inertia_kg_m2,
                expected.transverse_inertia_kg_m2,
                expected.axial_inertia_kg_m2,
            ));
            worst_inertia = worst_inertia.max((inertia - want).amax() / want.amax());
            // Spin constant; transverse rate constant in size.
            assert!((omega.z - 2.0).abs() < 1e-12, "{label}: omega3 {}", omega.z);
            let transverse = omega.xy().norm();
            assert!(((transverse - 0.13f64.sqrt()) / 0.13f64.sqrt()).abs() < 1e-11);
        }
        let last = analytic::axisymmetric_torque_free(&reference, 20.0).unwrap();
        eprintln!(
            "{label}: worst |omega - closed form| / |omega| = {worst:.2e}, inertia {worst_inertia:.2e}; \
             phase at 20 s {:.6} rad",
            last.phase_rad
        );
        assert!(worst < 1e-10, "{label}: {worst:e}");
        assert!(worst_inertia < 1e-14, "{label}: inertia {worst_inertia:e}");
        // The phase differs from the constant-mass one: the test can tell.
        let frozen =
            (reference.axial_inertia_kg_m2 - reference.transverse_inertia_kg_m2) * 2.0 * 20.0
                / reference.transverse_inertia_kg_m2;
        assert!((last.phase_rad - frozen).abs() > 0.1);
    }
}

/// A disc on z with a point tank at (rho, 0, 0) whose jet leaves there
/// tangentially: I3(t) = I_dry + m(t) rho^2 falls linearly.
fn jet_disc(support: Support, model: MassModel, kind_absorb: bool) -> RigidBody {
    let rho = 0.5;
    let point = Vec3::new(rho, 0.0, 0.0);
    let tank = MassElement::new("tank", point, 2.0, InertiaLaw::Point).capacity(4.0);
    let stream = if kind_absorb {
        // Mass arriving along +y (the positive sense) at 20 m/s relative.
        BodyStream::absorb(
            "scoop",
            "tank",
            constant(0.05, 30.0),
            JetVelocity::Relative(Vec3::new(0.0, 20.0, 0.0)),
            point,
        )
    } else {
        // Exhaust along -y, against the positive sense: spins the disc up.
        BodyStream::expel(
            "jet",
            "tank",
            constant(0.05, 30.0),
            JetVelocity::Relative(Vec3::new(0.0, -20.0, 0.0)),
            point,
        )
    };
    RigidBody::new(support, DryPart::principal(1.0, Vec3::new(0.5, 0.5, 1.0)))
        .mass_model(model)
        .angular_velocity(Vec3::new(0.0, 0.0, 1.0))
        .element(tank)
        .stream(stream)
        .moment(Moment::Body(Vec3::new(0.0, 0.0, 0.1)))
}

#[test]
fn rigid_fixed_axis_jet_with_falling_inertia_follows_8_59() {
    for absorb in [false, true] {
        let mu = 0.05;
        let reference = FixedAxisJet {
            initial_inertia_kg_m2: 1.0 + 2.0 * 0.25,
            // Expelling: I falls by mu rho^2; absorbing: it rises.
            inertia_decrease_rate_kg_m2_s: if absorb { -mu * 0.25 } else { mu * 0.25 },
            jet_radius_m: 0.5,
            // (8.56) with the erratum: +q p x w for absorption, -q p x w for
            // expulsion; both give +rho * 20 * mu here.
            jet_relative_speed_m_s: 20.0,
            jet_mass_rate_kg_s: mu,
            external_torque_n_m: 0.1,
            initial_rate_rad_s: 1.0,
        };
        let cases = [
            (
                "fixed axis, chapter",
                Support::FixedAxis { axis: Vec3::z() },
                MassModel::Chapter,
            ),
            (
                "fixed axis, exit point",
                Support::FixedAxis { axis: Vec3::z() },
                MassModel::ExitPoint,
            ),
            (
                "fixed point, chapter",
                Support::FixedPoint,
                MassModel::Chapter,
            ),
            (
                "fixed point, exit point",
                Support::FixedPoint,
                MassModel::ExitPoint,
            ),
        ];
        for (label, support, model) in cases {
            let on_axis = matches!(support, Support::FixedAxis { .. });
            let mut system = jet_disc(support, model, absorb).build().unwrap();
            let samples = run(&mut system, 30.0, 30, 1e-12);
            let (mut worst_rate, mut worst_angle) = (0.0_f64, 0.0_f64);
            for (t, y) in &samples {
                let s = y.as_slice();
                let expected = analytic::fixed_axis_jet(&reference, *t).unwrap();
                let omega = system.angular_velocity_rad_s(s);
                worst_rate =
                    worst_rate.max((omega.z - expected.rate_rad_s).abs() / expected.rate_rad_s);
                let attitude = system.attitude(s);
                let want = UnitQuat::from_axis_angle(&Vec3::z_axis(), expected.angle_rad);
                let angle_error = if on_axis {
                    (s[0] - expected.angle_rad).abs()
                } else {
                    attitude.angle_to(&want)
                };
                worst_angle = worst_angle.max(angle_error / expected.angle_rad.max(1.0));
                // The rate stays on the axis.
                assert!(
                    omega.xy().norm() <= 1e-14 * omega.z.abs(),
                    "{label}: {omega:?}"
                );
                let inertia = system.mass_properties(*t, s).inertia_kg_m2[(2, 2)];
                assert!((inertia - expected.inertia_kg_m2).abs() < 1e-14 * expected.inertia_kg_m2);
            }
            let end = analytic::fixed_axis_jet(&reference, 30.0).unwrap();
            eprintln!(
                "{} {label}: worst rel err rate {worst_rate:.2e}, angle {worst_angle:.2e}; \
                 omega(30 s) = {:.9} rad/s",
                if absorb { "absorbing" } else { "expelling" },
                end.rate_rad_s
            );
            assert!(worst_rate < 1e-10, "{label}: rate {worst_rate:e}");
            assert!(worst_angle < 1e-10, "{label}: angle {worst_angle:e}");
        }
    }
}

/// An asymmetric body, I = diag(1, 2, 3) about its centre of mass, which is
/// off the reference point, turning near its unstable middle axis.
fn tumbler(support: Support) -> RigidBody {
    let dry = DryPart {
        mass_kg: 2.0,
        centre_of_mass_m: Vec3::new(0.1, -0.2, 0.3),
        inertia_kg_m2: Mat3::from_diagonal(&Vec3::new(1.0, 2.0, 3.0)),
    };
    RigidBody::new(support, dry)
        .attitude(UnitQuat::from_euler_angles(0.3, -0.5, 1.1))
        .angular_velocity(Vec3::new(0.05, 2.0, -0.05))
}

#[test]
fn rigid_free_tumbling_body_conserves_momentum_and_energy() {
    let free = Support::Free {
        position_m: Vec3::new(1.0, -2.0, 0.5),
        velocity_m_s: Vec3::new(0.3, 0.1, -0.2),
    };
    for (label, support) in [("free flight", free), ("fixed point", Support::FixedPoint)] {
        let mut system = tumbler(support).build().unwrap();
        let samples = run(&mut system, 50.0, 500, 1e-13);
        let y0 = samples[0].1;
        let k0 = system.angular_momentum_kg_m2_s(y0.as_slice());
        let e0 = system.kinetic_energy_j(y0.as_slice());
        let p0 = system.momentum_kg_m_s(y0.as_slice());
        let (mut dk, mut de, mut dp, mut dq) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
        let mut turned = 0.0_f64;
        for (_, y) in &samples {
            let s = y.as_slice();
            dk = dk.max((system.angular_momentum_kg_m2_s(s) - k0).norm() / k0.norm());
            de = de.max(((system.kinetic_energy_j(s) - e0) / e0).abs());
            if label == "free flight" {
                dp = dp.max((system.momentum_kg_m_s(s) - p0).norm() / p0.norm());
                let q = s[6..10].iter().map(|v| v * v).sum::<f64>().sqrt();
                dq = dq.max((q - 1.0).abs());
            }
            let omega = system.angular_velocity_rad_s(s);
            turned = turned.max((omega.y - 2.0).abs());
        }
        eprintln!(
            "{label}: over 50 s, max rel drift |K| {dk:.2e}, energy {de:.2e}, momentum {dp:.2e}, \
             |q| - 1 {dq:.2e}; omega_y strays by up to {turned:.3} rad/s (tumbling)"
        );
        assert!(dk < 1e-10, "{label}: K {dk:e}");
        assert!(de < 1e-10, "{label}: E {de:e}");
        assert!(dp < 1e-10, "{label}: p {dp:e}");
        assert!(turned > 1.0, "{label}: the body should tumble");
    }
}

#[test]
fn rigid_free_body_centre_of_mass_moves_uniformly() {
    let support = Support::Free {
        position_m: Vec3::new(1.0, -2.0, 0.5),
        velocity_m_s: Vec3::new(0.3, 0.1, -0.2),
    };
    let mut system = tumbler(support).build().unwrap();
    let samples = run(&mut system, 20.0, 200, 1e-13);
    let centre = |y: &DynState| {
        let s = y.as_slice();
        let c = Vec3::new(0.1, -0.2, 0.3);
        Vec3::new(s[0], s[1], s[2]) + system.attitude(s) * c
    };
    let x0 = centre(&samples[0].1);
    let v0 = system.momentum_kg_m_s(samples[0].1.as_slice()) / 2.0;
    let mut worst = 0.0_f64;
    for (t, y) in &samples {
        let expected = x0 + v0 * *t;
        worst = worst.max((centre(y) - expected).norm() / expected.norm());
    }
    eprintln!("centre of mass: worst rel deviation from x0 + v t {worst:.2e}");
    assert!(worst < 1e-10, "{worst:e}");
}
