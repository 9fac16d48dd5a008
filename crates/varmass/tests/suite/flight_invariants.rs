//! A rocket flight's checks that cannot drift: each compares the 6-DOF
//! flight of `varmass::flight` (the rigid body of variable mass of theory §5
//! with the Barrowman aerodynamics of §9.3) with something that does not
//! come from the same code path — a linearised eigenvalue, a closed form,
//! a balance law of (8.6)/(V.20), or a symmetry of the equations.
//!
//! - the weathercock oscillation of a stable rocket at constant speed has
//!   the frequency and decay of the short-period eigenvalue derived from
//!   (V.56)–(V.58), to O(α₀²);
//! - a spinning burn without torque keeps C ω_z constant in the exit-point
//!   model ((V.15) about the axis) and ω_z constant in the chapter's
//!   ((8.58), (V.14));
//! - along a vacuum flight the mass, the momentum (8.6) and the kinetic
//!   energy (V.20) balance, and the coast keeps T + U;
//! - a flight in a uniform wind is the calm flight seen from a frame moving
//!   with the wind (Galilean invariance), for a flight off the rail.

use std::f64::consts::PI;
use std::sync::Arc;

use varmass::aero::{Aerodynamics, Air, BodyMotion, Propulsion, Surface};
use varmass::environment::{Environment, EnvironmentSpec, GravityModel, HorizontalWind, Wind};
use varmass::flight::{LaunchRail, RocketFlight};
use varmass::integrate::{Crossing, DynState, Options, OutputMode, Solver, State};
use varmass::math::{Mat3, UnitQuat, Vec3};
use varmass::model::rigid::{
    BodyCondition, BodyKinematics, BodyLoad, BodyWatch, MassModel, RigidBody, RigidBodySystem,
    Support,
};
use varmass::model::{simulate, simulate_observed, Model, ModelObserver, RunOutcome};
use varmass::motor::Motor;

use crate::calisto::{aerodynamics, calisto, calisto_rail, environment};

fn solver(tolerance: f64) -> Solver<DynState> {
    Solver::new(Options::new(Default::default(), tolerance, tolerance)).unwrap()
}

/// Samples on a grid of times, with the model's quantities.
struct Sampler {
    grid: Vec<f64>,
    samples: Vec<(f64, Vec<f64>, Vec<f64>)>,
}

impl Sampler {
    fn new(grid: Vec<f64>) -> Self {
        Self {
            grid,
            samples: Vec::new(),
        }
    }
}

impl ModelObserver for Sampler {
    fn mode(&self) -> OutputMode {
        OutputMode::Grid
    }
    fn grid(&self) -> &[f64] {
        &self.grid
    }
    fn wants_quantities(&self) -> bool {
        true
    }
    fn sample(&mut self, t: f64, y: &DynState, quantities: &[f64]) {
        self.samples
            .push((t, y.as_slice().to_vec(), quantities.to_vec()));
    }
}

/// The index of the quantity `name` of `model`.
fn quantity<M: Model>(model: &M, name: &str) -> usize {
    model
        .quantities()
        .iter()
        .position(|q| q.name == name)
        .unwrap_or_else(|| panic!("no quantity {name}"))
}

/// The attitude matrix (body to inertial) of a state of `system`: of body
/// axes, or of a flight's non-rolling axes turned by its roll (theory (V.84)).
fn rotation(system: &RigidBodySystem, y: &[f64]) -> Mat3 {
    *system.attitude(y).to_rotation_matrix().matrix()
}

/// Where a flight's state holds the propellant's mass (after the roll).
const PROPELLANT_AT: usize = 14;

fn vec3(y: &[f64], at: usize) -> Vec3 {
    Vec3::new(y[at], y[at + 1], y[at + 2])
}

// ---------------------------------------------------------------------
// 1. Weathercock oscillation at constant speed
// ---------------------------------------------------------------------

/// Calisto's surfaces without the fins' cant (so no roll is driven and the
/// pitch plane stays a plane) and without drag (a zero curve on both
/// sides, so the speed stays constant to O(α²)).
fn uncanted_calisto_aerodynamics() -> Aerodynamics {
    let calisto = aerodynamics();
    let mut builder = Aerodynamics::builder(calisto.reference_radius_m());
    for surface in calisto.surfaces() {
        let mut surface = *surface;
        if let Surface::TrapezoidalFins(fins) = &mut surface {
            fins.cant_angle_rad = 0.0;
        }
        builder = builder.surface(surface);
    }
    builder.build().unwrap()
}

/// The short-period system of the body at speed V, linearised from
/// (V.56)–(V.58) as the code models them, and its eigenvalue
/// λ = −σ ± i ω_d.
///
/// In the plane of the motion let θ be the axis's angle, γ the path's
/// (the centre of mass's velocity), β = θ − γ and ω = θ' (= ω_y). Surface
/// i, at the lever l_i = z_cp,i − z_cm, meets the stream s = −(v + ω × r)
/// at the angle β − ω l_i / V to first order; its normal force
/// q A CNα_i(V/a) (β − ω l_i/V) pushes across the axis (|s|² and the Mach
/// number change only to second order), and its moment about the centre
/// of mass is l_i times that. Summing, with I the transverse inertia about
/// the centre of mass and m the mass:
///
/// ```text
///   I ω'   = −M_α β − M_q ω,           M_α = −q A Σ CNα_i l_i = q A CNα (z_cm − z_cp)
///                                       M_q = (q A / V) Σ CNα_i l_i²
///   m V γ' =  N_α β + (M_α / V) ω,      N_α = q A Σ CNα_i
///   β'     =  ω − γ'
/// ```
///
/// (the drag is zero, and the speed changes at O(β²)).
struct ShortPeriod {
    /// Restoring moment slope M_α = q A Σ CNα_i (z_cm − z_cp,i), N m/rad.
    m_alpha: f64,
    /// Damping moment slope M_q = (q A / V) Σ CNα_i (z_cp,i − z_cm)², N m s.
    m_q: f64,
    /// Normal force slope N_α = q A Σ CNα_i, N/rad.
    n_alpha: f64,
    /// Without the flight path's turn (γ fixed, the pitch equation
    /// alone): (σ, ω_d), to show that the coupling is seen.
    pitch_only: (f64, f64),
    sigma: f64,
    omega_d: f64,
}

fn short_period(
    aero: &Aerodynamics,
    air: &Air,
    speed: f64,
    mass: f64,
    inertia: f64,
    z_cm: f64,
) -> ShortPeriod {
    let mach = speed / air.speed_of_sound_m_s;
    let qa = 0.5 * air.density_kg_m3 * speed * speed * aero.reference_area_m2();
    let (mut n_alpha, mut m_alpha, mut m_q) = (0.0, 0.0, 0.0);
    for surface in aero.surfaces() {
        let slope = surface.normal_force_slope(mach, aero.reference_radius_m());
        let lever = surface.center_of_pressure_m() - z_cm;
        n_alpha += qa * slope;
        m_alpha -= qa * slope * lever;
        m_q += qa * slope * lever * lever / speed;
    }
    // β = θ − γ (axis angle less path angle), ω = θ':
    //   I ω' = −M_α β − M_q ω
    //   m V γ' = N_α β + (M_α / V) ω   (the lift of the surfaces' ω × r)
    //   β' = ω − γ'
    let a11 = -n_alpha / (mass * speed);
    let a12 = 1.0 - m_alpha / (mass * speed * speed);
    let a21 = -m_alpha / inertia;
    let a22 = -m_q / inertia;
    let trace = a11 + a22;
    let determinant = a11 * a22 - a12 * a21;
    let discriminant = determinant - 0.25 * trace * trace;
    assert!(discriminant > 0.0, "not oscillatory");
    let pitch_sigma = 0.5 * m_q / inertia;
    ShortPeriod {
        m_alpha,
        m_q,
        n_alpha,
        pitch_only: (
            pitch_sigma,
            (m_alpha / inertia - pitch_sigma * pitch_sigma).sqrt(),
        ),
        sigma: -0.5 * trace,
        omega_d: discriminant.sqrt(),
    }
}

/// The simulated weathercock oscillation from a tilt of `alpha0` (rad):
/// (σ, ω_d) from `half_periods` successive zero crossings of ω_y.
fn weathercock(alpha0: f64, half_periods: usize) -> (f64, f64, ShortPeriod) {
    let flight = calisto(GravityModel::Somigliana, calisto_rail());
    let dry = flight.dry_part();
    let z_cm = dry.centre_of_mass_m.z;
    let (mass, inertia) = (dry.mass_kg, dry.inertia_kg_m2[(1, 1)]);
    let aero = Arc::new(uncanted_calisto_aerodynamics());
    let state = environment(GravityModel::Somigliana).air_state(1000.0);
    let air = Air {
        density_kg_m3: state.density_kg_m3,
        speed_of_sound_m_s: state.speed_of_sound_m_s,
    };
    let speed = 100.0;
    let linear = short_period(&aero, &air, speed, mass, inertia, z_cm);
    // Flying along inertial +x, the axis tilted by α₀ in the x–z plane:
    // body z = R_y(π/2 + α₀) ẑ = (cos α₀, 0, −sin α₀).
    let attitude = UnitQuat::from_axis_angle(&Vec3::y_axis(), 0.5 * PI + alpha0);
    let load_aero = aero.clone();
    let load = BodyLoad::Custom(Arc::new(move |k: &BodyKinematics<'_>| {
        let c = k.centre_of_mass_m;
        let velocity = k.rotation.transpose() * k.velocity_m_s + k.angular_velocity_rad_s.cross(&c);
        let load = load_aero.load(
            &BodyMotion {
                air_velocity_m_s: velocity,
                angular_velocity_rad_s: k.angular_velocity_rad_s,
                center_of_mass_m: c.z,
            },
            &air,
            Propulsion::PowerOff,
        );
        (load.force_n, load.moment_n_m)
    }));
    let mut system = RigidBody::new(
        Support::Free {
            position_m: Vec3::zeros(),
            velocity_m_s: Vec3::new(speed, 0.0, 0.0),
        },
        dry,
    )
    .attitude(attitude)
    .named_load("aerodynamics", load)
    .watch(BodyWatch {
        name: "omega_y zero".into(),
        condition: BodyCondition::Function {
            function: Arc::new(|k| k.angular_velocity_rad_s.y),
            crossing: Crossing::Either,
        },
        stop: false,
    })
    .build()
    .unwrap();
    let period = 2.0 * PI / linear.omega_d;
    let run = simulate(
        &mut system,
        &mut solver(1e-12),
        0.5 * period * (half_periods as f64 + 0.5),
        &mut varmass::integrate::NoObserver,
    )
    .unwrap();
    let crossings: Vec<(f64, f64)> = run
        .events
        .iter()
        .filter(|e| e.name == "omega_y zero")
        .map(|e| {
            let y = e.y.as_slice();
            // ω = 0 here, so B's velocity is the centre of mass's.
            let v = rotation(&system, y).transpose() * vec3(y, 3);
            (e.t, v.x.atan2(v.z))
        })
        .collect();
    assert_eq!(crossings.len(), half_periods, "{crossings:?}");
    let (first, last) = (crossings[0], crossings[half_periods - 1]);
    let span = last.0 - first.0;
    let omega_d = PI * (half_periods - 1) as f64 / span;
    let sigma = (first.1.abs() / last.1.abs()).ln() / span;
    // Successive crossings alternate in the sign of α.
    for pair in crossings.windows(2) {
        assert!(pair[0].1 * pair[1].1 < 0.0);
    }
    // No roll and no motion out of the plane.
    let y = run.y.as_slice();
    assert!(
        y[10].abs() < 1e-12 && y[12].abs() < 1e-12,
        "{:?}",
        &y[10..13]
    );
    (sigma, omega_d, linear)
}

#[test]
fn weathercock_oscillation_at_constant_speed_has_the_linearised_frequency_and_decay() {
    let half_periods = 7;
    let mut errors = Vec::new();
    for alpha0_deg in [1.0_f64, 0.5] {
        let alpha0 = alpha0_deg.to_radians();
        let (sigma, omega_d, linear) = weathercock(alpha0, half_periods);
        let (e_omega, e_sigma) = (
            (omega_d - linear.omega_d) / linear.omega_d,
            (sigma - linear.sigma) / linear.sigma,
        );
        println!(
            "α₀ = {alpha0_deg}°: M_α = {:.4} N m/rad, M_q = {:.5} N m s, N_α = {:.3} N/rad; \
             ω_d simulated {omega_d:.9} rad/s, linearised {:.9} ({e_omega:+.3e}); \
             σ simulated {sigma:.9} 1/s, linearised {:.9} ({e_sigma:+.3e}); α₀² = {:.3e}",
            linear.m_alpha,
            linear.m_q,
            linear.n_alpha,
            linear.omega_d,
            linear.sigma,
            alpha0 * alpha0,
        );
        errors.push((alpha0, e_omega, e_sigma));
        // The pitch equation alone (the path held straight) is off by 7e-4
        // in ω_d, 60 times the small-angle error at 0.5°, and by 48 % in σ:
        // the test sees the path's turn under N_α and its coupling through
        // the surfaces' lift from ω × r.
        let (pitch_sigma, pitch_omega) = linear.pitch_only;
        println!(
            "  pitch alone: ω_d {pitch_omega:.6} ({:+.3e}), σ {pitch_sigma:.6} ({:+.3e})",
            (omega_d - pitch_omega) / pitch_omega,
            (sigma - pitch_sigma) / pitch_sigma
        );
        assert!(((sigma - pitch_sigma) / pitch_sigma).abs() > 0.1);
    }
    // Both differences are the small-angle error, O(α₀²): from the
    // arctangent in α_t, the cosines of the attitude's projection, the
    // second-order change of |s|² and of the speed. The integration
    // (rtol = atol = 1e-12, events located to round-off) adds < 1e-9.
    for &(alpha0, e_omega, e_sigma) in &errors {
        assert!(e_omega.abs() < alpha0 * alpha0, "ω_d: {e_omega:e}");
        assert!(e_sigma.abs() < alpha0 * alpha0, "σ: {e_sigma:e}");
    }
    // Halving α₀ divides them by 4 (O(α₀²)), so the Richardson
    // extrapolation to α₀ → 0 leaves O(α₀⁴) ≈ 1e-7 and the integration's
    // error.
    let (big, small) = (errors[0], errors[1]);
    let zero_omega = (4.0 * small.1 - big.1) / 3.0;
    let zero_sigma = (4.0 * small.2 - big.2) / 3.0;
    println!(
        "ratios of the errors at 1° and 0.5°: ω_d {:.4}, σ {:.4}; extrapolated to α₀ = 0: \
         ω_d {zero_omega:+.2e}, σ {zero_sigma:+.2e}",
        big.1 / small.1,
        big.2 / small.2
    );
    assert!(zero_omega.abs() < 1e-6, "ω_d at α₀ → 0: {zero_omega:e}");
    assert!(zero_sigma.abs() < 1e-6, "σ at α₀ → 0: {zero_sigma:e}");
}

// ---------------------------------------------------------------------
// 2. A spinning burn without torque
// ---------------------------------------------------------------------

/// Calisto's motor burning on a body with the aerodynamics, the Earth's
/// rotation and the rail off, the axis vertical (constant gravity along
/// it, at the centre of mass: no moment), spinning at `spin` rad/s about
/// its axis: the built flight's rigid body with the rail and the watches
/// removed and the spin set, under `model`. Samples every 0.05 s to 6 s.
fn spinning_burn(model: MassModel, spin: f64) -> (RocketFlight, Sampler, [usize; 2]) {
    let flight = calisto(
        GravityModel::Constant {
            gravity_m_s2: 9.80665,
        },
        LaunchRail {
            inclination_deg: 90.0,
            ..calisto_rail()
        },
    )
    .aerodynamics(false)
    .earth_rotation(false);
    let built = flight.build().unwrap();
    let mut config = built.model.model().config().clone();
    config.rail = None;
    config.watches.clear();
    config.angular_velocity_rad_s = Vec3::new(0.0, 0.0, spin);
    config.mass_model = model;
    let mut system = config.build().unwrap();
    let indices = [
        quantity(&system, "inertia_zz"),
        quantity(&system, "angular_momentum_z"),
    ];
    let mut sampler = Sampler::new((0..=120).map(|i| 0.05 * i as f64).collect());
    simulate_observed(&mut system, &mut solver(1e-12), 6.0, &mut sampler).unwrap();
    assert_eq!(sampler.samples.len(), 121);
    (flight, sampler, indices)
}

#[test]
fn spinning_burn_without_torque_keeps_the_axial_angular_momentum_in_the_exit_point_model() {
    // About the axis, (V.15) with the propellant's centre c_e and the exit
    // p both on the axis, ω = ω_z ẑ and v along the axis: M^W = p × w = 0,
    // the jet damping q p × (ω × p) = 0, L = q p × c_e = 0, and the S, v
    // terms vanish, leaving C ω_z' = −Ċ ω_z: d(C ω_z)/dt = 0. The exhaust
    // leaves at the axis without angular momentum, so the spin rises as
    // the grains' inertia falls (C the axial inertia, (V.13), (V.61)).
    let spin = 10.0;
    let (flight, sampler, [c_at, h_at]) = spinning_burn(MassModel::ExitPoint, spin);
    let (_, _, q0) = &sampler.samples[0];
    let c0 = q0[c_at];
    // C at the start from the grains alone: ½ m (r_o² + r_i²) for the
    // hollow cylinders, plus the dry part's axial inertia (rocket and
    // motor casing on the axis: no parallel-axis term).
    let grains = flight.motor.grains();
    let (r_o, r_i) = (grains.outer_radius_m, grains.initial_inner_radius_m);
    let dry_c = flight.rocket.inertia_kg_m2[2] + flight.motor.dry().inertia_kg_m2[2];
    let propellant = flight.motor.propellant_initial_mass_kg();
    let c0_closed = dry_c + 0.5 * propellant * (r_o * r_o + r_i * r_i);
    println!("C(0) published {c0:.12}, from the grains {c0_closed:.12}");
    assert!(((c0 - c0_closed) / c0_closed).abs() < 1e-12);
    let mut worst = 0.0_f64;
    for (t, y, q) in &sampler.samples {
        let omega = vec3(y, 10);
        let closed = spin * c0 / q[c_at];
        worst = worst.max((omega.z - closed).abs() / closed);
        assert_eq!((omega.x, omega.y), (0.0, 0.0), "t = {t}");
        // The published angular momentum about the centre of mass agrees.
        assert!((q[h_at] - c0 * spin).abs() < 1e-10 * c0 * spin, "t = {t}");
    }
    let (_, y_end, q_end) = sampler.samples.last().unwrap();
    println!(
        "spin at 6 s: {:.10} rad/s, closed form ω₀ C(0)/C(t) = {:.10} (C(6 s) = {:.6} kg m², \
         dry {:.6}); worst relative difference {worst:.2e}; the chapter's model keeps {spin}",
        y_end[12],
        spin * c0 / q_end[c_at],
        q_end[c_at],
        dry_c
    );
    // Burnt out: the inertia is the dry part's.
    assert!((q_end[c_at] - dry_c).abs() < 1e-12);
    // rtol = atol = 1e-12 on a 6 s run: a few 1e-12 relative.
    assert!(worst < 1e-10, "{worst:e}");
    // The spin-up is 5.4 %: far above the check's tolerance.
    assert!(y_end[12] / spin - 1.0 > 0.05);
}

#[test]
fn spinning_burn_without_torque_keeps_the_spin_in_the_chapters_model() {
    // The chapter's model (V.14), (8.58) third line: C ω_z' = M_z + M_z^W =
    // 0, so ω_z is constant whatever C(t) does (theory §5.6).
    let spin = 10.0;
    let (_, sampler, [c_at, _]) = spinning_burn(MassModel::Chapter, spin);
    for (t, y, _) in &sampler.samples {
        assert!((y[12] - spin).abs() < 1e-12 * spin, "t = {t}: {}", y[12]);
    }
    let (first, last) = (&sampler.samples[0].2, &sampler.samples[120].2);
    assert!(first[c_at] / last[c_at] > 1.05);
}

// ---------------------------------------------------------------------
// 3. Mass, momentum and energy balances along a vacuum flight
// ---------------------------------------------------------------------

const G: f64 = 9.80665;

/// The central-difference step, s.
const STEP_S: f64 = 1e-3;

#[test]
fn vacuum_flight_balances_mass_momentum_and_energy() {
    let flight = calisto(GravityModel::Constant { gravity_m_s2: G }, calisto_rail())
        .aerodynamics(false)
        .earth_rotation(false);
    let mut built = flight.build().unwrap();
    let model = &built.model;
    let [m_at, p_at, ke_at, thrust_at, rate_at, com_at] = [
        "m",
        "momentum_x",
        "kinetic_energy",
        "thrust",
        "rate_exhaust",
        "com_x",
    ]
    .map(|name| quantity(model, name));
    // Centres in the middle of the thrust curve's linear pieces (the
    // central difference must not straddle a kink of T(t)), clear of the
    // rail exit (0.37 s, where the rail's reaction stops), then the coast.
    let centres = [
        0.45, 0.75, 1.25, 1.75, 2.25, 2.7, 2.95, 3.15, 3.35, 3.65, 5.0, 10.0, 20.0, 30.0,
    ];
    let grid: Vec<f64> = centres
        .iter()
        .flat_map(|&t| [t - STEP_S, t, t + STEP_S])
        .collect();
    let mut sampler = Sampler::new(grid);
    let run = simulate_observed(&mut built.model, &mut solver(1e-12), 32.0, &mut sampler).unwrap();
    let body = built.model.model().clone();
    let rail_exit = event_time(&run, "rail_exit");
    assert!(centres
        .iter()
        .all(|t| (t - rail_exit).abs() > 10.0 * STEP_S));
    assert_eq!(sampler.samples.len(), 3 * centres.len());
    let curve = flight.motor.thrust_curve();
    let c = flight.motor.exhaust_speed_m_s();
    let m0 = flight.dry_part().mass_kg + flight.motor.propellant_initial_mass_kg();
    let g = Vec3::new(0.0, 0.0, -G);
    let (mut worst_mass, mut worst_momentum, mut worst_velocity, mut worst_power) =
        (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let mut coast_energy = Vec::new();
    println!("t (s)   |dP/dt − (m g + T Rẑ − q v)| (N)   |m dv/dt − (m g + T Rẑ)| (N)   q|v| (N)   |dKE/dt − (V.20)| (W)");
    for triple in sampler.samples.chunks(3) {
        let [(t0, y0, q0), (t, y, q), (t1, y1, q1)] = triple else {
            unreachable!()
        };
        assert!((t1 - t0 - 2.0 * STEP_S).abs() < 1e-12);
        // Mass: m(t) + ∫ q dt = m0, with ∫ q dt = I(t)/c the thrust law's
        // impulse over the exhaust speed (exact for the piecewise-linear
        // curve), so the integrated mass is checked against a closed form.
        let expelled = curve.impulse_until_n_s(*t) / c;
        worst_mass = worst_mass.max((q[m_at] + expelled - m0).abs() / m0);
        // No rotation ever: on the rail ω = 0, and off it neither gravity
        // at the centre of mass nor the thrust on the axis has a moment
        // (and the jet damping is ∝ ω).
        assert_eq!(vec3(y, 10), Vec3::zeros(), "t = {t}");
        let axis = rotation(&body, y) * Vec3::z();
        let (m, thrust, rate) = (q[m_at], q[thrust_at], q[rate_at]);
        let v = vec3(y, 3);
        // Momentum (8.6): dP/dt = F + Σ s q u, u = v + ω × p − c ẑ the
        // exhaust's absolute velocity: m g + T R ẑ − q v. The last term is
        // the momentum the exhaust takes with the body's own motion.
        let momentum = |q: &[f64]| vec3(q, p_at);
        let rate_of_momentum = (momentum(q1) - momentum(q0)) / (2.0 * STEP_S);
        let expected = g * m + axis * thrust - v * rate;
        let momentum_residual = (rate_of_momentum - expected).norm();
        // Without −q v (the rate of momentum taken as m g + T R ẑ) the
        // balance would miss by q |v|, 26 to 230 N during the burn.
        if *t < curve.burn_end_s() {
            let naive = (rate_of_momentum - (g * m + axis * thrust)).norm();
            assert!(
                (naive - rate * v.norm()).abs() < 1e-3 && naive > 20.0,
                "t = {t}"
            );
        }
        worst_momentum = worst_momentum.max(momentum_residual);
        // Meshcherskiy (8.18): m dv/dt = m g + T R ẑ, the reactive force
        // alone (ω = 0, so B's acceleration is every point's).
        let acceleration = (vec3(y1, 3) - vec3(y0, 3)) / (2.0 * STEP_S);
        let velocity_residual = (acceleration * m - (g * m + axis * thrust)).norm();
        worst_velocity = worst_velocity.max(velocity_residual);
        // Kinetic energy (V.20): d(½ m |v|²)/dt = F·v + Σ s q (½|u|² − ½|w|²)
        // = (m g + T R ẑ)·v − ½ q |v|² (ω = 0: the kinetic energy is ½ m |v|²).
        let power = (q1[ke_at] - q0[ke_at]) / (2.0 * STEP_S);
        let expected_power = (g * m + axis * thrust).dot(&v) - 0.5 * rate * v.norm_squared();
        let power_residual = (power - expected_power).abs();
        worst_power = worst_power.max(power_residual);
        println!(
            "{t:5.2}  {momentum_residual:.3e}  {velocity_residual:.3e}  {:.3e}  {power_residual:.3e}",
            rate * v.norm()
        );
        if *t > curve.burn_end_s() {
            // The coast: constant mass, conservative gravity, E = T + U
            // with U = m g z of the centre of mass.
            let z_centre = y[2] + (rotation(&body, y) * vec3(q, com_at)).z;
            coast_energy.push(q[ke_at] + m * G * z_centre);
        }
    }
    let (lowest, highest) = coast_energy
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &e| {
            (a.min(e), b.max(e))
        });
    println!(
        "worst: mass {worst_mass:.2e} (relative), momentum {worst_momentum:.2e} N, \
         m dv/dt {worst_velocity:.2e} N, power {worst_power:.2e} W; coast energy \
         {lowest:.6} J to {highest:.6} J ({:.2e} relative)",
        (highest - lowest) / highest
    );
    // The mass state is integrated to rtol = 1e-12 of ~19 kg.
    assert!(worst_mass < 1e-10, "mass {worst_mass:e}");
    // Central differences of step h: truncation h²/6 |P'''| with
    // |P'''| ≲ 2|q̇||a| + q|ȧ| ≲ 10³ N/s² on a linear piece of T(t)
    // (q̇ = Ṫ/c ≈ 1.8 kg/s², |a| ≲ 100 m/s², |ȧ| ≲ 250 m/s³): 2e-4 N;
    // the dense output's error, ~1e-12 |P| ≈ 6e-9 kg m/s over 2h: 3e-6 N.
    // 1e-3 N is 5e-7 of the thrust; q |v| is ~300 N.
    assert!(worst_momentum < 1e-3, "momentum {worst_momentum:e} N");
    assert!(worst_velocity < 1e-3, "m dv/dt {worst_velocity:e} N");
    // d³KE/dt³ ≲ 2 |Ṫ| |a| + ... ≈ 10⁶ W/s²: h²/6 of it is 0.2 W, of a
    // power of up to 6e5 W; the dense output adds ~1e-3 W.
    assert!(worst_power < 1.0, "power {worst_power:e} W");
    // The coast's energy, ~1e6 J, integrated to 1e-12 over 30 s.
    assert!((highest - lowest) / highest < 1e-10);
}

fn event_time(run: &RunOutcome, name: &str) -> f64 {
    run.events
        .iter()
        .find(|e| e.name == name)
        .unwrap_or_else(|| panic!("no event {name}"))
        .t
}

// ---------------------------------------------------------------------
// 4. Galilean invariance in a uniform wind
// ---------------------------------------------------------------------

/// Calisto off its rail (a free flight from 100 m up, moving at 30 m/s
/// along its axis, which is the 85° rail's), with the aerodynamics,
/// Somigliana gravity (a function of the height alone), the Earth's
/// rotation off (its Coriolis force depends on the velocity), in a uniform
/// horizontal `wind`, with B's initial velocity `velocity`.
fn free_flight(wind: Vec3, velocity: Vec3) -> varmass::model::RigidBodySystem {
    let mut flight = calisto(GravityModel::Somigliana, calisto_rail()).earth_rotation(false);
    let site = environment(GravityModel::Somigliana);
    flight.environment = Environment::new(EnvironmentSpec {
        atmosphere: site.atmosphere().clone(),
        gravity: GravityModel::Somigliana,
        wind: Wind::Constant(HorizontalWind {
            east_m_s: wind.x,
            north_m_s: wind.y,
        }),
        elevation_m: site.elevation_m(),
        latitude_deg: site.latitude_deg(),
    })
    .unwrap();
    let built = flight.build().unwrap();
    let mut config = built.model.model().config().clone();
    config.rail = None;
    config.watches.clear();
    let Support::Free { position_m, .. } = config.support else {
        unreachable!()
    };
    config.support = Support::Free {
        position_m: position_m + Vec3::new(0.0, 0.0, 100.0),
        velocity_m_s: velocity,
    };
    config.build().unwrap()
}

/// The flight in the wind and the calm flight started at the velocity
/// less the wind, sampled every 0.25 s to 20 s (through the burn, the
/// weathercocking into the wind and the coast), at rtol = atol = `tolerance`:
/// the largest differences of (position − W t, velocity − W), attitude
/// matrix, ω and mass, each relative to the calm flight's largest |x|,
/// |v|, the angle it has turned through (∫|ω| dt: the fins' cant rolls it
/// by some 10² rad, and the attitude's error is mostly that roll's phase),
/// |ω| and m; and the axis's largest angle (degrees) between the
/// calm flight and the flight in the wind from the same ground velocity
/// (the wind's own effect, for scale).
fn galilean_differences(tolerance: f64) -> ([f64; 5], f64) {
    let wind = Vec3::new(7.0, -4.0, 0.0);
    let axis_velocity = calisto_rail_direction() * 30.0;
    let grid: Vec<f64> = (0..=80).map(|i| 0.25 * i as f64).collect();
    let mut runs = Vec::new();
    for (w, v) in [
        (wind, axis_velocity + wind),
        (Vec3::zeros(), axis_velocity),
        (wind, axis_velocity),
    ] {
        let mut system = free_flight(w, v);
        let mut recorder = varmass::integrate::Recorder::on_grid(grid.clone());
        simulate(&mut system, &mut solver(tolerance), 20.0, &mut recorder).unwrap();
        assert_eq!(recorder.samples.len(), grid.len());
        runs.push(recorder.samples);
    }
    let system = free_flight(wind, axis_velocity);
    let mut worst = [0.0_f64; 5];
    let mut scale = [0.0_f64; 5];
    let mut turned = 0.0;
    let mut wind_effect = 0.0_f64;
    for (((t, a), (_, b)), (_, c)) in runs[0].iter().zip(&runs[1]).zip(&runs[2]) {
        let (a, b, c) = (a.as_slice(), b.as_slice(), c.as_slice());
        let differences = [
            (vec3(a, 0) - wind * *t - vec3(b, 0)).norm(),
            (vec3(a, 3) - wind - vec3(b, 3)).norm(),
            (rotation(&system, a) - rotation(&system, b)).amax(),
            (vec3(a, 10) - vec3(b, 10)).norm(),
            (a[PROPELLANT_AT] - b[PROPELLANT_AT]).abs(),
        ];
        for (w, d) in worst.iter_mut().zip(differences) {
            *w = w.max(d);
        }
        scale[0] = scale[0].max(vec3(b, 0).norm());
        scale[1] = scale[1].max(vec3(b, 3).norm());
        scale[3] = scale[3].max(vec3(b, 10).norm());
        turned += 0.25 * vec3(b, 10).norm();
        scale[4] = scale[4].max(b[PROPELLANT_AT] + flight_dry_mass_kg());
        wind_effect = wind_effect.max(
            (rotation(&system, c) * Vec3::z())
                .angle(&(rotation(&system, b) * Vec3::z()))
                .to_degrees(),
        );
    }
    println!("the calm flight turns through {turned:.1} rad");
    scale[2] = turned;
    for (w, s) in worst.iter_mut().zip(scale) {
        *w /= s;
    }
    (worst, wind_effect)
}

fn flight_dry_mass_kg() -> f64 {
    calisto(GravityModel::Somigliana, calisto_rail())
        .dry_part()
        .mass_kg
}

fn calisto_rail_direction() -> Vec3 {
    calisto(GravityModel::Somigliana, calisto_rail()).rail_direction()
}

#[test]
fn flight_in_a_uniform_wind_is_the_calm_flight_seen_from_a_frame_moving_with_the_wind() {
    // The equations of a free flight see the wind only through the air
    // velocity v − W ((V.56), (V.59), (V.64)); the exit-point balance
    // (V.15) is that of an inertial frame in which v enters only through
    // the rotating-axes terms, gravity and the air depend on the height
    // alone, and a horizontal W leaves the heights alone. So the flight in
    // W from v₀ + W is the calm flight from v₀ displaced by W t, exactly.
    let names = ["position", "velocity", "attitude", "ω", "mass"];
    let mut table = Vec::new();
    for tolerance in [1e-10, 1e-13] {
        let (differences, wind_effect) = galilean_differences(tolerance);
        println!(
            "rtol = atol = {tolerance:e}: relative differences {}; the wind turns the axis by \
             up to {wind_effect:.3}°",
            names
                .iter()
                .zip(differences)
                .map(|(n, d)| format!("{n} {d:.2e}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        // The wind turns the rocket by degrees: the check can tell.
        assert!(wind_effect > 1.0);
        table.push(differences);
    }
    for (i, name) in names.iter().enumerate() {
        let (loose, tight) = (table[0][i], table[1][i]);
        // What is left is the two runs' integration errors (their step
        // sizes differ, the positions being 140 m apart at the end): it
        // falls with the tolerance, by more than 30 over three decades
        // (not in proportion: the drag table's and the thrust curve's kinks
        // make the error irregular), and at 1e-13 it is below 1e-9 of the
        // flight's scale. A defect of the invariance would stay. The mass,
        // integrated exactly between the thrust curve's nodes (the step
        // lands on them), differs by round-off only at either tolerance.
        let at_round_off = loose < 1e-14 && tight < 1e-14;
        assert!(
            loose / tight > 30.0 || at_round_off,
            "{name}: {loose:e} -> {tight:e}"
        );
        assert!(tight < 1e-9, "{name}: {tight:e}");
    }
}
