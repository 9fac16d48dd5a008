//! Issue 10: a solid motor of BATES grains (theory §9.1, (V.32)–(V.39)):
//! RocketPy's Calisto motor (Cesaroni M1670, 5 grains) against RocketPy's
//! figures; the mass balance; dm_p/dt = −T/c; the closed-form regression
//! against RocketPy's regression ODE integrated with DOP853; the inertia of
//! one grain and of five against hollow cylinders summed here; the fixed
//! centre of mass; burn-out; a generic motor from tables; no allocation.

use std::f64::consts::PI;

use varmass::integrate::{OdeSystem, Options, Solver};
use varmass::model::Table;
use varmass::motor::{
    BatesGrains, DryParts, GenericMotor, Motor, Nozzle, PropellantTables, SolidMotor,
};

use crate::counting::allocations_during;
use crate::motor_thrust_curves::{curve, M1670};

/// |a − b| <= rel · |b|.
fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

/// Calisto's grains (RocketPy's docs, bench/rocketpy_calisto.py).
const CALISTO_GRAINS: BatesGrains = BatesGrains {
    count: 5,
    density_kg_m3: 1815.0,
    outer_radius_m: 33.0 / 1000.0,
    initial_inner_radius_m: 15.0 / 1000.0,
    initial_height_m: 120.0 / 1000.0,
    separation_m: 5.0 / 1000.0,
    position_m: 0.397,
};

const CALISTO_DRY: DryParts = DryParts {
    mass_kg: 1.815,
    inertia_kg_m2: [0.125, 0.125, 0.002],
    center_of_mass_m: 0.317,
};

const CALISTO_NOZZLE: Nozzle = Nozzle {
    position_m: 0.0,
    exit_radius_m: 33.0 / 1000.0,
    throat_radius_m: 11.0 / 1000.0,
};

fn calisto() -> SolidMotor {
    SolidMotor::new(curve(&M1670), CALISTO_GRAINS, CALISTO_DRY, CALISTO_NOZZLE).unwrap()
}

#[test]
fn calisto_propellant_mass_and_exhaust_speed_are_rocketpys() {
    let motor = calisto();
    let g = CALISTO_GRAINS;
    let formula = 5.0
        * g.density_kg_m3
        * PI
        * (g.outer_radius_m.powi(2) - g.initial_inner_radius_m.powi(2))
        * g.initial_height_m;
    assert!(close(motor.propellant_initial_mass_kg(), formula, 1e-15));
    assert!(close(motor.propellant_mass_kg(0.0), formula, 1e-15));
    // RocketPy prints 2.956 kg and 2038.745 m/s.
    assert!(close(motor.propellant_initial_mass_kg(), 2.956, 1e-3));
    assert!(close(motor.exhaust_speed_m_s(), 2038.745, 1e-6));
    assert!(close(motor.exhaust_speed_m_s(), 6026.35 / formula, 1e-12));
    let total = motor.mass_properties(0.0).mass_kg;
    assert!(close(total, 1.815 + formula, 1e-15));
}

#[test]
fn mass_balance_and_burnout() {
    let motor = calisto();
    let m0 = motor.propellant_initial_mass_kg();
    // ∫ q dt by 2-point Gauss–Legendre on each segment (exact for linear q).
    let times = motor.thrust_curve().times_s();
    let node = 0.5 / 3f64.sqrt();
    let mut expelled = 0.0;
    for w in times.windows(2) {
        let (mid, half) = (0.5 * (w[0] + w[1]), w[1] - w[0]);
        expelled += 0.5
            * half
            * (motor.mass_flow_kg_s(mid - node * half) + motor.mass_flow_kg_s(mid + node * half));
    }
    assert!(close(expelled, m0, 1e-13), "{expelled} vs {m0}");
    assert!(motor.propellant_mass_kg(3.9).abs() <= 1e-14 * m0);
    assert!(motor.propellant_mass_kg(5.0).abs() <= 1e-14 * m0);
    // Burn-out: the web (R_o − R_i)·h is gone, and so is the geometry's mass.
    let end = motor.grain_state(3.9);
    let web = (CALISTO_GRAINS.outer_radius_m - end.inner_radius_m) * end.height_m;
    assert!(web.abs() <= 1e-15, "web {web}");
    let geometric = CALISTO_GRAINS.count as f64
        * CALISTO_GRAINS.density_kg_m3
        * CALISTO_GRAINS.grain_volume_m3(end.burnt_depth_m);
    assert!(geometric.abs() <= 1e-12 * m0, "{geometric}");
    // Before ignition nothing has burnt; just before burn-out a little is left.
    assert_eq!(motor.burnt_depth_m(-1.0), 0.0);
    assert!(motor.grain_state(3.89).mass_kg > 0.0);
}

#[test]
fn propellant_mass_rate_is_minus_thrust_over_c() {
    let motor = calisto();
    let c = motor.exhaust_speed_m_s();
    // Away from the points, where the rate is smooth.
    for t in [0.03, 0.12, 0.7, 1.23, 2.2, 3.05, 3.6] {
        let h = 1e-6;
        let rate = (motor.propellant_mass_kg(t + h) - motor.propellant_mass_kg(t - h)) / (2.0 * h);
        assert!(close(-rate, motor.thrust_n(t) / c, 1e-7), "t = {t}");
        assert!(close(motor.mass_flow_kg_s(t), motor.thrust_n(t) / c, 1e-15));
        // The geometry's mass follows the balance.
        let s = motor.burnt_depth_m(t);
        let geometric = 5.0 * 1815.0 * CALISTO_GRAINS.grain_volume_m3(s);
        assert!(
            close(geometric, motor.propellant_mass_kg(t), 1e-12),
            "t = {t}"
        );
    }
}

/// RocketPy's regression ODE for (R_i, h), (V.33), driven by the motor's q.
struct Regression<'a> {
    motor: &'a SolidMotor,
}

impl OdeSystem for Regression<'_> {
    type State = [f64; 2];
    fn rhs(&mut self, t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        let g = self.motor.grains();
        let (inner, height) = (y[0], y[1]);
        let area = 2.0 * PI * (g.outer_radius_m.powi(2) - inner * inner + inner * height);
        let volume_rate = -self.motor.mass_flow_kg_s(t) / (g.count as f64 * g.density_kg_m3);
        dydt[0] = -volume_rate / area;
        dydt[1] = -2.0 * dydt[0];
    }
}

#[test]
fn closed_form_regression_matches_rocketpys_ode_under_dop853() {
    let motor = calisto();
    let g = CALISTO_GRAINS;
    let mut solver = Solver::new(Options::dop853().rtol(1e-12).atol(1e-14)).unwrap();
    let mut y = [g.initial_inner_radius_m, g.initial_height_m];
    let times = motor.thrust_curve().times_s().to_vec();
    let mut worst: f64 = 0.0;
    // Segment by segment (q has corners at the points); stop short of
    // burn-out, where A_b stays positive but the ODE ends.
    for w in times.windows(2) {
        let end = w[1].min(3.85);
        if end <= w[0] {
            break;
        }
        y = solver
            .solve(&mut Regression { motor: &motor }, w[0], y, end, &mut ())
            .unwrap()
            .y;
        let state = motor.grain_state(end);
        worst = worst
            .max(((state.inner_radius_m - y[0]) / y[0]).abs())
            .max(((state.height_m - y[1]) / y[1]).abs());
    }
    eprintln!("closed form against DOP853 (rtol 1e-12): worst relative difference {worst:e}");
    assert!(worst < 1e-12, "worst relative difference {worst}");
}

#[test]
fn regression_is_monotone() {
    let motor = calisto();
    let mut previous = motor.grain_state(0.0);
    for k in 1..=4000 {
        let state = motor.grain_state(4.0 * k as f64 / 4000.0);
        assert!(state.inner_radius_m >= previous.inner_radius_m);
        assert!(state.height_m <= previous.height_m);
        assert!(state.mass_kg <= previous.mass_kg);
        assert!(state.burnt_depth_m >= previous.burnt_depth_m);
        previous = state;
    }
    // Calisto's web (18 mm) burns through before the half-height (60 mm).
    assert!(close(
        previous.inner_radius_m,
        CALISTO_GRAINS.outer_radius_m,
        1e-15
    ));
    assert!(close(previous.height_m, 0.120 - 2.0 * 0.018, 1e-12));
    // The rate and Kn are positive while burning.
    assert!(motor.burn_rate_m_s(1.0) > 0.0 && motor.kn(1.0) > 0.0);
}

/// A hollow cylinder's (transverse, axial) inertia about its centre.
fn hollow_cylinder(mass: f64, outer: f64, inner: f64, height: f64) -> (f64, f64) {
    let radii = outer * outer + inner * inner;
    (
        mass * (3.0 * radii + height * height) / 12.0,
        mass * radii / 2.0,
    )
}

#[test]
fn grain_inertia_against_hollow_cylinders() {
    let one = BatesGrains {
        count: 1,
        separation_m: 0.0,
        ..CALISTO_GRAINS
    };
    let single = SolidMotor::new(
        curve(&M1670),
        one,
        DryParts {
            mass_kg: 0.0,
            inertia_kg_m2: [0.0; 3],
            center_of_mass_m: 0.0,
        },
        CALISTO_NOZZLE,
    )
    .unwrap();
    let five = calisto();
    for t in [0.0, 0.4, 1.9, 3.35] {
        let s = single.grain_state(t);
        let expected = hollow_cylinder(s.mass_kg, one.outer_radius_m, s.inner_radius_m, s.height_m);
        let (z, got) = single.propellant_geometry(t);
        assert_eq!(z, one.position_m);
        assert!(close(got.0, expected.0, 1e-14), "t = {t}");
        assert!(close(got.1, expected.1, 1e-14), "t = {t}");

        // Five grains, centres (h0 + gap) apart about 0.397 m, summed here.
        let g = CALISTO_GRAINS;
        let state = five.grain_state(t);
        let grain_mass = state.mass_kg / 5.0;
        let own = hollow_cylinder(
            grain_mass,
            g.outer_radius_m,
            state.inner_radius_m,
            state.height_m,
        );
        let pitch = g.initial_height_m + g.separation_m;
        let (mut transverse, mut axial) = (0.0, 0.0);
        for k in 0..5 {
            let d = (k as f64 - 2.0) * pitch;
            transverse += own.0 + grain_mass * d * d;
            axial += own.1;
        }
        let (z, got) = five.propellant_geometry(t);
        assert_eq!(z, 0.397, "the grains' centre does not move");
        assert!(close(got.0, transverse, 1e-13), "t = {t}");
        assert!(close(got.1, axial, 1e-13), "t = {t}");

        // The motor: dry + propellant about the common centre of mass.
        let p = five.mass_properties(t);
        let m = 1.815 + state.mass_kg;
        let zc = (1.815 * 0.317 + state.mass_kg * 0.397) / m;
        assert!(close(p.mass_kg, m, 1e-15));
        assert!(close(p.center_of_mass_m, zc, 1e-14));
        let i11 = 0.125
            + 1.815 * (0.317 - zc).powi(2)
            + transverse
            + state.mass_kg * (0.397 - zc).powi(2);
        assert!(close(p.inertia_kg_m2[(0, 0)], i11, 1e-13));
        assert!(close(p.inertia_kg_m2[(1, 1)], i11, 1e-13));
        assert!(close(p.inertia_kg_m2[(2, 2)], 0.002 + axial, 1e-13));
        assert_eq!(p.inertia_kg_m2[(0, 1)], 0.0);
        // About the nozzle exit (0 m): the parallel-axis theorem.
        let about = p.inertia_about_kg_m2(0.0);
        assert!(close(about[(0, 0)], i11 + m * zc * zc, 1e-13));
        assert_eq!(about[(2, 2)], p.inertia_kg_m2[(2, 2)]);
    }
    // After burn-out only the dry parts are left.
    let p = five.mass_properties(4.0);
    assert!(close(p.mass_kg, 1.815, 1e-14));
    assert!(close(p.center_of_mass_m, 0.317, 1e-13));
    assert!(close(p.inertia_kg_m2[(0, 0)], 0.125, 1e-12));
}

#[test]
fn grain_inertia_mass_derivative_matches_a_difference_quotient() {
    // (V.61): dI/dm_p in closed form along the regression against a central
    // difference of (V.35) in m_p, each side's depth found by (V.34).
    let g = CALISTO_GRAINS;
    let initial = g.initial_mass_kg();
    let inertia_at = |m: f64| {
        let s = g.burnt_depth_m(m / initial, 0.0, g.burnout_depth_m());
        g.inertia_kg_m2(&g.state_at_depth(s))
    };
    for fraction in [0.999, 0.9, 0.5, 0.2, 0.03] {
        let m = fraction * initial;
        let h = 1e-5 * initial;
        let (lo, hi) = (inertia_at(m - h), inertia_at(m + h));
        let quotient = ((hi.0 - lo.0) / (2.0 * h), (hi.1 - lo.1) / (2.0 * h));
        let s = g.burnt_depth_m(fraction, 0.0, g.burnout_depth_m());
        let exact = g.inertia_mass_derivative_m2(&g.state_at_depth(s));
        assert!(
            close(exact.0, quotient.0, 1e-7),
            "{fraction}: {exact:?} {quotient:?}"
        );
        assert!(
            close(exact.1, quotient.1, 1e-7),
            "{fraction}: {exact:?} {quotient:?}"
        );
    }
    // Burnt out by the web (R_i = R_o): I33 = ½ m_p (R_o² + R_i²) → 0 with
    // slope (R_o² + R_i²)/2 + m_p R_i / (dm_p/ds) = R_o².
    let end = g.state_at_depth(g.burnout_depth_m());
    let slope = g.inertia_mass_derivative_m2(&end);
    assert!(
        close(slope.1, g.outer_radius_m * g.outer_radius_m, 1e-12),
        "{slope:?}"
    );
}

#[test]
fn jet_damping_at_the_exit_plane() {
    let motor = calisto();
    let q = motor.mass_flow_kg_s(1.0);
    let jet = motor.jet_damping(1.0, 0.5);
    let r2 = 0.033f64.powi(2);
    assert!(close(jet.transverse_kg_m2_s, q * (0.25 + r2 / 4.0), 1e-15));
    assert!(close(jet.axial_kg_m2_s, q * r2 / 2.0, 1e-15));
    assert_eq!(motor.jet_damping(4.5, 0.5).transverse_kg_m2_s, 0.0);
}

#[test]
fn generic_motor_from_tables() {
    let table = |t: &[f64], v: &[f64]| Table::new(t.to_vec(), v.to_vec()).unwrap();
    let tables = PropellantTables {
        mass_flow_kg_s: table(&[0.0, 2.0, 4.0], &[1.0, 1.0, 0.0]),
        center_of_mass_m: table(&[0.0, 4.0], &[1.0, 0.5]),
        transverse_inertia_kg_m2: table(&[0.0, 4.0], &[2.0, 0.0]),
        axial_inertia_kg_m2: table(&[0.0, 4.0], &[0.5, 0.0]),
    };
    let motor = GenericMotor::new(
        curve(&[(0.0, 100.0), (4.0, 100.0)]),
        tables,
        DryParts {
            mass_kg: 2.0,
            inertia_kg_m2: [1.0, 1.0, 0.1],
            center_of_mass_m: 0.0,
        },
        CALISTO_NOZZLE,
    )
    .unwrap();
    assert_eq!(motor.propellant_initial_mass_kg(), 3.0);
    assert_eq!(motor.propellant_mass_kg(1.0), 2.0);
    assert_eq!(motor.propellant_mass_kg(3.0), 3.0 - 2.0 - 0.75);
    assert_eq!(motor.propellant_mass_kg(9.0), 0.0);
    assert_eq!(motor.mass_flow_kg_s(5.0), 0.0);
    let p = motor.mass_properties(2.0);
    // Propellant 1 kg at 0.75 m, dry 2 kg at 0.
    assert!(close(p.center_of_mass_m, 0.25, 1e-15));
    assert!(close(
        p.inertia_kg_m2[(0, 0)],
        1.0 + 1.0 + 2.0 * 0.0625 + 0.25,
        1e-15
    ));
    assert!(close(p.inertia_kg_m2[(2, 2)], 0.1 + 0.25, 1e-15));

    let bad = PropellantTables {
        mass_flow_kg_s: table(&[0.0, 1.0], &[1.0, -1.0]),
        center_of_mass_m: table(&[0.0, 1.0], &[0.0, 0.0]),
        transverse_inertia_kg_m2: table(&[0.0, 1.0], &[0.0, 0.0]),
        axial_inertia_kg_m2: table(&[0.0, 1.0], &[0.0, 0.0]),
    };
    let e = GenericMotor::new(curve(&M1670), bad, CALISTO_DRY, CALISTO_NOZZLE).unwrap_err();
    assert!(e.to_string().contains("tables.mass_flow_kg_s[1]"), "{e}");
}

#[test]
fn bad_motors_are_refused_with_the_parameter() {
    let refuse = |grains: BatesGrains, dry: DryParts, nozzle: Nozzle| {
        SolidMotor::new(curve(&M1670), grains, dry, nozzle)
            .unwrap_err()
            .to_string()
    };
    let (g, d, n) = (CALISTO_GRAINS, CALISTO_DRY, CALISTO_NOZZLE);
    assert!(refuse(BatesGrains { count: 0, ..g }, d, n).contains("grains.count"));
    assert!(refuse(
        BatesGrains {
            initial_inner_radius_m: 0.033,
            ..g
        },
        d,
        n
    )
    .contains("grains.initial_inner_radius_m"));
    assert!(refuse(
        BatesGrains {
            density_kg_m3: -1.0,
            ..g
        },
        d,
        n
    )
    .contains("grains.density_kg_m3"));
    assert!(refuse(
        BatesGrains {
            initial_height_m: f64::NAN,
            ..g
        },
        d,
        n
    )
    .contains("grains.initial_height_m"));
    assert!(refuse(g, DryParts { mass_kg: -1.0, ..d }, n).contains("dry.mass_kg"));
    assert!(refuse(
        g,
        d,
        Nozzle {
            throat_radius_m: 0.04,
            ..n
        }
    )
    .contains("nozzle.throat_radius_m"));
    assert!(refuse(
        g,
        d,
        Nozzle {
            exit_radius_m: 0.0,
            ..n
        }
    )
    .contains("nozzle.exit_radius_m"));
}

#[test]
fn motor_evaluations_allocate_nothing() {
    let motor = calisto();
    let (count, sum) = allocations_during(|| {
        let mut sum = 0.0;
        for k in 0..2000 {
            let t = 4.0 * k as f64 / 2000.0;
            let p = motor.mass_properties(t);
            sum += p.mass_kg + p.center_of_mass_m + p.inertia_about_kg_m2(0.1)[(0, 0)];
            sum += motor.mass_flow_kg_s(t) + motor.jet_damping(t, 0.5).transverse_kg_m2_s;
            sum += motor.grain_state(t).burn_area_m2 + motor.kn(t);
        }
        sum
    });
    assert!(sum.is_finite());
    assert_eq!(count, 0);
}
