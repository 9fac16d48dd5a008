//! A rigid body on a launch rail (theory (V.28)): along the rail it obeys
//! the first Tsiolkovsky problem with the weight's component along the
//! rail, s(t) = c (t + (m/q) ln(m/m0)) − ½ g sin(θ) t² for a constant rate
//! q from rest; it does not turn; it waits at rest (neither moving nor
//! sinking) while its thrust is below that weight component; and it is
//! freed at the event `rail_exit` after its travel. Bad rails are refused.
//! Under a canopy (V.29) the attitude is held and the body falls at the
//! drag's terminal speed.

use varmass::integrate::{DynState, NoObserver, Options, Solver, State};
use varmass::math::{UnitQuat, Vec3};
use varmass::model::rigid::{
    BodyRate, BodyStream, DryPart, InertiaLaw, JetVelocity, MassElement, Rail, RigidBody, Support,
    LIFT_OFF,
};
use varmass::model::{
    simulate, Action, Augmented, Density, EventTrigger, Force, ModelAction, ModelError, RateLaw,
    RunOutcome, ScenarioEvent,
};

const G: f64 = 9.81;
const ELEVATION_DEG: f64 = 80.0;

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

fn direction() -> Vec3 {
    let e = ELEVATION_DEG.to_radians();
    Vec3::new(e.cos(), 0.0, e.sin())
}

/// A body whose axis z points up the rail, with `propellant_kg` burnt at
/// `rate_kg_s` with exhaust speed `exhaust_m_s` along −z from its origin.
fn rocket(
    dry_kg: f64,
    propellant_kg: f64,
    rate_kg_s: f64,
    exhaust_m_s: f64,
    travel_m: f64,
) -> RigidBody {
    let attitude = UnitQuat::rotation_between(&Vec3::z(), &direction()).unwrap();
    RigidBody::new(
        Support::Free {
            position_m: Vec3::new(100.0, 50.0, 10.0),
            velocity_m_s: Vec3::zeros(),
        },
        DryPart::principal(dry_kg, Vec3::new(1.0, 1.0, 0.1)),
    )
    .attitude(attitude)
    .element(MassElement::new(
        "grain",
        Vec3::zeros(),
        propellant_kg,
        InertiaLaw::Point,
    ))
    .stream(BodyStream::expel(
        "nozzle",
        "grain",
        BodyRate::Law(RateLaw::Constant {
            rate_kg_s,
            duration_s: propellant_kg / rate_kg_s,
        }),
        JetVelocity::Relative(Vec3::new(0.0, 0.0, -exhaust_m_s)),
        Vec3::zeros(),
    ))
    .force(Force::UniformGravity { gravity_m_s2: G })
    .rail(Rail {
        direction: direction() * 3.0,
        travel_m,
    })
    .stop_on("rail_exit")
}

fn fly(body: RigidBody, t_end: f64) -> RunOutcome {
    let mut system = body.build().unwrap();
    let mut solver: Solver<DynState> =
        Solver::new(Options::new(Default::default(), 1e-12, 1e-12)).unwrap();
    simulate(&mut system, &mut solver, t_end, &mut NoObserver).unwrap()
}

/// Distance along the rail after moving for τ from mass m_start at rest.
fn travel(c: f64, q: f64, m_start: f64, tau: f64) -> f64 {
    let m = m_start - q * tau;
    let sin = ELEVATION_DEG.to_radians().sin();
    c * (tau + (m / q) * (m / m_start).ln()) - 0.5 * G * sin * tau * tau
}

/// τ at which `travel` reaches `length` (bisection; travel grows with τ here).
fn time_to(c: f64, q: f64, m_start: f64, length: f64, tau_max: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, tau_max);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if travel(c, q, m_start, mid) < length {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn on_the_rail_the_body_follows_tsiolkovsky_with_the_weight_along_the_rail() {
    let (c, q, m0, length) = (800.0, 0.5, 15.0, 5.0);
    let out = fly(rocket(10.0, 5.0, q, c, length), 20.0);
    let exit = out.events.iter().find(|e| e.name == "rail_exit").unwrap();
    let t = time_to(c, q, m0, length, 10.0);
    assert!(relative(exit.t, t) < 1e-9, "{} vs {t}", exit.t);
    let y = exit.y.as_slice();
    let moved = Vec3::new(y[0] - 100.0, y[1] - 50.0, y[2] - 10.0);
    assert!(relative(moved.dot(&direction()), length) < 1e-9);
    assert!(
        (moved - direction() * length).norm() < 1e-9 * length,
        "off the rail: {moved:?}"
    );
    let v = Vec3::new(y[3], y[4], y[5]);
    let sin = ELEVATION_DEG.to_radians().sin();
    let speed = c * (m0 / (m0 - q * t)).ln() - G * sin * t;
    assert!(relative(v.dot(&direction()), speed) < 1e-9);
    assert!((v - direction() * speed).norm() < 1e-9 * speed);
    // No turning on the rail: ω is zero and the attitude as it started.
    for &w in &y[10..13] {
        assert_eq!(w, 0.0);
    }
    let q0 = UnitQuat::rotation_between(&Vec3::z(), &direction()).unwrap();
    assert!((y[6] - q0.w).abs() < 1e-15 && (y[8] - q0.j).abs() < 1e-15);
}

#[test]
fn a_body_whose_thrust_is_below_its_weight_along_the_rail_waits_without_sinking() {
    // Thrust 100 N; weight along the rail 15 g sin 80° = 144.9 N at first:
    // held until m = 100 / (g sin 80°) = 10.35 kg, at τ* = 4.65 s.
    let (c, q, m0, length) = (100.0, 1.0, 15.0, 1.0);
    let sin = ELEVATION_DEG.to_radians().sin();
    let m_lift = q * c / (G * sin);
    let t_lift = (m0 - m_lift) / q;
    // Stopped before the lift-off: nothing has moved.
    let out = fly(rocket(2.0, 13.0, q, c, length), 0.9 * t_lift);
    let y = out.y.as_slice();
    assert_eq!(
        (y[0], y[1], y[2], y[3], y[4], y[5]),
        (100.0, 50.0, 10.0, 0.0, 0.0, 0.0)
    );
    assert!(relative(out.t, 0.9 * t_lift) < 1e-15);
    // Then it climbs from m_lift at rest, and leaves after its travel.
    let out = fly(rocket(2.0, 13.0, q, c, length), 13.0);
    // The lift-off is located where the free acceleration along the rail
    // rises through zero, and there nothing has moved yet.
    let lift = out.events.iter().find(|e| e.name == LIFT_OFF).unwrap();
    assert!(relative(lift.t, t_lift) < 1e-12, "{} vs {t_lift}", lift.t);
    let y = lift.y.as_slice();
    assert_eq!(&y[..6], &[100.0, 50.0, 10.0, 0.0, 0.0, 0.0]);
    let exit = out.events.iter().find(|e| e.name == "rail_exit").unwrap();
    let t = t_lift + time_to(c, q, m_lift, length, 13.0 - t_lift - 1e-9);
    assert!(relative(exit.t, t) < 1e-9, "{} vs {t}", exit.t);
}

#[test]
fn a_rail_is_refused_off_free_flight_with_a_spin_or_a_velocity_across_it() {
    let refused = |body: RigidBody, parameter: &str| match body.build() {
        Err(ModelError::Inconsistent { parameter: p, .. }) => assert_eq!(p, parameter),
        other => panic!(
            "expected a refusal of {parameter}, got {:?}",
            other.map(|_| ())
        ),
    };
    let base = || rocket(10.0, 5.0, 0.5, 800.0, 5.0);
    refused(
        base().angular_velocity(Vec3::new(0.0, 0.0, 1.0)),
        "angular_velocity_rad_s",
    );
    let mut across = base();
    across.support = Support::Free {
        position_m: Vec3::zeros(),
        velocity_m_s: Vec3::new(0.0, 1.0, 0.0),
    };
    refused(across, "support.velocity_m_s");
    let mut fixed = base();
    fixed.support = Support::FixedPoint;
    refused(fixed, "rail");
    let mut short = base();
    short.rail = Some(Rail {
        direction: direction(),
        travel_m: -1.0,
    });
    assert!(matches!(short.build(), Err(ModelError::OutOfRange { .. })));
}

/// A tumbling body falling with a drag force ("chute", off at first) that
/// an event at t = 1 s turns on, holding the attitude (V.29).
fn descent() -> Augmented<varmass::model::RigidBodySystem> {
    let body = RigidBody::new(
        Support::Free {
            position_m: Vec3::new(0.0, 0.0, 3000.0),
            velocity_m_s: Vec3::new(5.0, 0.0, 0.0),
        },
        DryPart::principal(20.0, Vec3::new(2.0, 2.0, 0.2)),
    )
    .angular_velocity(Vec3::new(0.3, -0.2, 4.0))
    .force(Force::UniformGravity { gravity_m_s2: G })
    .named_force(
        "chute",
        Force::Drag {
            drag_coefficient: 1.5,
            reference_area_m2: 2.0,
            density: Density::Constant { density_kg_m3: 1.2 },
            wind_m_s: Vec3::zeros(),
        },
    )
    .force_off("chute");
    let deploy = ScenarioEvent {
        name: "deploy".into(),
        trigger: EventTrigger::Time { time_s: 1.0 },
        actions: vec![
            Action::Model(ModelAction::HoldAttitude),
            Action::Model(ModelAction::SetForceFactor {
                name: "chute".into(),
                factor: 1.0,
            }),
        ],
        limit: None,
    };
    Augmented::new(body.build().unwrap(), vec![], vec![deploy]).unwrap()
}

#[test]
fn under_a_canopy_the_attitude_is_held_and_the_body_falls_at_its_terminal_speed() {
    let mut model = descent();
    let mut solver: Solver<DynState> =
        Solver::new(Options::new(Default::default(), 1e-12, 1e-12)).unwrap();
    let at = |t_end: f64, model: &mut Augmented<varmass::model::RigidBodySystem>| {
        let mut solver: Solver<DynState> =
            Solver::new(Options::new(Default::default(), 1e-12, 1e-12)).unwrap();
        simulate(model, &mut solver, t_end, &mut NoObserver).unwrap()
    };
    let early = at(2.0, &mut model);
    let late = simulate(&mut model, &mut solver, 60.0, &mut NoObserver).unwrap();
    let (a, b) = (early.y.as_slice(), late.y.as_slice());
    // ω is zero from the deployment on, and the attitude does not change.
    for i in 10..13 {
        assert_eq!(a[i], 0.0);
        assert_eq!(b[i], 0.0);
    }
    for i in 6..10 {
        assert_eq!(a[i], b[i], "attitude component {i}");
    }
    // The terminal speed of the drag: v = sqrt(2 m g / (ρ Cd A)), falling.
    let terminal = (2.0 * 20.0 * G / (1.2 * 1.5 * 2.0)).sqrt();
    let v = Vec3::new(b[3], b[4], b[5]);
    assert!(relative(-v.z, terminal) < 1e-9, "{v:?} vs {terminal}");
    assert!(
        v.x.abs() < 1e-9 * terminal && v.y.abs() < 1e-9 * terminal,
        "{v:?}"
    );
}

#[test]
fn only_a_body_in_free_flight_can_hold_its_attitude() {
    let fixed = RigidBody::new(
        Support::FixedPoint,
        DryPart::principal(1.0, Vec3::new(1.0, 1.0, 1.0)),
    )
    .build()
    .unwrap();
    let hold = ScenarioEvent {
        name: "hold".into(),
        trigger: EventTrigger::Time { time_s: 1.0 },
        actions: vec![Action::Model(ModelAction::HoldAttitude)],
        limit: None,
    };
    assert!(matches!(
        Augmented::new(fixed, vec![], vec![hold]),
        Err(ModelError::Inconsistent { .. })
    ));
}
