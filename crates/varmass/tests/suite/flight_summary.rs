//! A flight's published quantities and summary (theory §9.5,
//! (V.71)–(V.74)): Calisto's summary against RocketPy 1.13's figures
//! (bench/results/rocketpy/calisto_rocketpy_1.13.json) and against the
//! state at its events; the attitude angles' geometry; the warnings of an
//! unstable rocket and of a parachute that never opens.

use std::sync::Arc;

use varmass::aero::Aerodynamics;
use varmass::environment::GravityModel;
use varmass::flight::{
    euler_angles_deg, Flight, FlightSummary, Parachute, ParachuteTrigger, FLIGHT_QUANTITIES,
};
use varmass::integrate::{Crossing, DynState, Options, Solver, State};
use varmass::model::Model;

use crate::calisto::{
    calisto, calisto_rail, calisto_with_parachutes, drag_curve, environment, T_END_S,
};

fn solver(tolerance: f64) -> Solver<DynState> {
    Solver::new(Options::new(Default::default(), tolerance, tolerance)).unwrap()
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The flight's own quantities at the start, by name.
fn start_quantities(flight: &mut Flight) -> Vec<(String, f64)> {
    let specs = flight.model.quantities();
    let (t, y) = flight.model.start();
    let mut values = vec![0.0; specs.len()];
    flight.model.evaluate_quantities(t, &y, &mut values);
    specs.into_iter().map(|s| s.name).zip(values).collect()
}

fn value(values: &[(String, f64)], name: &str) -> f64 {
    values
        .iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no quantity {name}"))
        .1
}

fn fly(flight: &mut Flight) -> FlightSummary {
    flight.fly(&mut solver(1e-9), T_END_S).unwrap().1
}

#[test]
fn calisto_summary_agrees_with_rocketpy_and_with_its_events() {
    let mut flight = calisto_with_parachutes().build().unwrap();
    let (run, summary) = flight.fly(&mut solver(1e-9), T_END_S).unwrap();
    println!("{summary:#?}");
    assert!(summary.warnings.is_empty(), "{:?}", summary.warnings);
    // RocketPy 1.13.0, the same flight.
    let rail = summary.rail_exit.unwrap();
    assert!(relative(rail.t_s, 0.3678004623994831) < 1e-3);
    assert!(relative(rail.speed_m_s, 26.207270098401477) < 1e-3);
    let apogee = summary.apogee.unwrap();
    assert!(relative(apogee.height_m, 3305.570820900928) < 1e-4);
    assert!(relative(apogee.t_s, 25.886731817827144) < 1e-4);
    let max_speed = summary.max_speed.unwrap();
    assert!(relative(max_speed.value, 285.9656434116832) < 5e-4);
    assert!(relative(max_speed.t_s, 3.3841042735316793) < 5e-3);
    // RocketPy's speed of sound is √(γRT) at the ISA's layer boundaries
    // interpolated linearly between them (its `Function` arithmetic), 0.1 %
    // below √(γRT) at 1.9 km: its Mach numbers are that much higher (theory
    // §9.5). Seen through its speed of sound, varmass's largest Mach number
    // is RocketPy's.
    let max_mach = summary.max_mach.unwrap();
    let air = environment(GravityModel::Somigliana);
    let top_speed = run.events.iter().find(|e| e.name == "max_speed").unwrap();
    let height = flight.dry_centre_position_m(top_speed.y.as_slice()).z;
    let altitude = height + 1400.0;
    let (a0, a11) = (
        air.air_state(-1400.0).speed_of_sound_m_s,
        air.air_state(11_000.0 - 1400.0).speed_of_sound_m_s,
    );
    let rocketpy_sound = a0 + (a11 - a0) * altitude / 11_000.0;
    let exact_sound = air.air_state(height).speed_of_sound_m_s;
    assert!(relative(exact_sound / rocketpy_sound, 1.0) > 5e-4);
    assert!(
        relative(
            max_mach.value * exact_sound / rocketpy_sound,
            0.8601837525048784
        ) < 5e-4
    );
    assert!(
        (summary.initial_static_margin_calibres - 2.19392359405544).abs() < 1e-9,
        "{}",
        summary.initial_static_margin_calibres
    );
    let landing = summary.landing.unwrap();
    assert!(relative(landing.t_s, 298.4541116523231) < 2e-3);
    assert!(relative(landing.vertical_speed_m_s, -5.456263123858894) < 2e-3);
    // The summary's instants are the events' states.
    let at = |name: &str| run.events.iter().find(|e| e.name == name).unwrap();
    let top = flight.dry_centre_position_m(at("apogee").y.as_slice());
    assert!(relative(apogee.height_m, top.z) < 1e-12);
    assert!((apogee.east_m - top.x).abs() < 1e-9 && (apogee.north_m - top.y).abs() < 1e-9);
    assert!((summary.elevation_m - 1400.0).abs() < 1e-12);
    let exit = flight.dry_centre_velocity_m_s(at("rail_exit").y.as_slice());
    assert!(relative(rail.speed_m_s, exit.norm()) < 1e-12);
    // Calm air along the rail: no angle of attack.
    assert!(
        rail.angle_of_attack_deg.abs() < 1e-6,
        "{}",
        rail.angle_of_attack_deg
    );
    let burnout = summary.burnout.unwrap();
    assert!((burnout.t_s - 3.9).abs() < 1e-3, "{}", burnout.t_s);
    // The static margin grows as the propellant burns (the centre of mass
    // moves forward), as RocketPy's does.
    assert!(burnout.static_margin_calibres > summary.initial_static_margin_calibres);
    // The largest speed is at least every located maximum.
    for e in run.events.iter().filter(|e| e.name == "max_speed") {
        let v = flight.dry_centre_velocity_m_s(e.y.as_slice()).norm();
        assert!(max_speed.value >= v - 1e-9);
    }
    // The largest dynamic pressure and Mach number come near the largest
    // speed, and the largest acceleration while the motor burns.
    let q = summary.max_dynamic_pressure.unwrap();
    assert!((q.t_s - max_speed.t_s).abs() < 0.5, "{q:?}");
    let a = summary.max_acceleration.unwrap();
    assert!(a.t_s < burnout.t_s && a.value > 50.0, "{a:?}");
    // The parachutes open lag_s after their triggers.
    let drogue = &summary.parachutes[0];
    assert_eq!(drogue.name, "drogue");
    assert!((drogue.trigger_s.unwrap() - apogee.t_s).abs() < 1e-12);
    assert!((drogue.open.unwrap().t_s - apogee.t_s - 1.5).abs() < 1e-9);
    let main = &summary.parachutes[1];
    let open = main.open.unwrap();
    assert!((open.t_s - main.trigger_s.unwrap() - 1.5).abs() < 1e-9);
    assert!(open.height_m < 800.0 && open.height_m > 700.0, "{open:?}");
    // The angle of attack stays small in calm air for a stable rocket
    // while it is fast; the largest comes near apogee, where the speed is
    // smallest, before the drogue opens.
    assert!(burnout.angle_of_attack_deg < 1.0, "{burnout:?}");
    let aoa = summary.max_angle_of_attack.unwrap();
    assert!(aoa.value >= burnout.angle_of_attack_deg);
    assert!(
        aoa.t_s > burnout.t_s && aoa.t_s < drogue.open.unwrap().t_s,
        "{aoa:?}"
    );
    let min_margin = summary.min_stability_margin.unwrap();
    assert!(min_margin.value > 1.5, "{min_margin:?}");
}

#[test]
fn attitude_angles_at_the_start_are_the_rails() {
    for (heading, inclination) in [(0.0, 85.0), (45.0, 89.0), (181.0, 80.0)] {
        let mut rail = calisto_rail();
        rail.heading_deg = heading;
        rail.inclination_deg = inclination;
        let mut flight = calisto(GravityModel::Somigliana, rail).build().unwrap();
        let values = start_quantities(&mut flight);
        let attitude = value(&values, "attitude_angle");
        assert!((attitude - inclination).abs() < 1e-9, "{attitude}");
        // The nutation is the axis's angle from the vertical (RocketPy's
        // sign: θ ≤ 0).
        let nutation = value(&values, "nutation");
        assert!((nutation + (90.0 - inclination)).abs() < 1e-9, "{nutation}");
        // At rest: no speed, no Mach number, no angle of attack.
        assert_eq!(value(&values, "speed"), 0.0);
        assert_eq!(value(&values, "mach"), 0.0);
        assert_eq!(value(&values, "angle_of_attack"), 0.0);
        assert!(value(&values, "height").abs() < 1e-12);
        assert!((value(&values, "altitude") - 1400.0).abs() < 1e-9);
    }
    // Every flight quantity is published, in order, after the body's own.
    let mut flight = calisto_with_parachutes().build().unwrap();
    let names: Vec<String> = flight
        .model
        .quantities()
        .into_iter()
        .map(|s| s.name)
        .collect();
    let first = names.iter().position(|n| n == "height").unwrap();
    for (k, (name, _)) in FLIGHT_QUANTITIES.iter().enumerate() {
        assert_eq!(&names[first + k], name);
    }
    let values = start_quantities(&mut flight);
    let margin = value(&values, "static_margin");
    assert!((margin - 2.19392359405544).abs() < 1e-9, "{margin}");
}

#[test]
fn euler_angles_of_a_turn_about_the_vertical_and_a_tilt() {
    // A turn by α about the vertical: e = (cos α/2, 0, 0, sin α/2); the
    // nutation is 0 and precession + spin = 2·atan2(e3, e0) = α.
    let alpha = 0.7f64;
    let [psi, theta, phi] = euler_angles_deg([(alpha / 2.0).cos(), 0.0, 0.0, (alpha / 2.0).sin()]);
    assert!(theta.abs() < 1e-12);
    assert!((psi + phi - alpha.to_degrees()).abs() < 1e-9, "{psi} {phi}");
    // A tilt by β about body x: e = (cos β/2, sin β/2, 0, 0); |θ| = β.
    let beta = 0.3f64;
    let [_, theta, _] = euler_angles_deg([(beta / 2.0).cos(), (beta / 2.0).sin(), 0.0, 0.0]);
    assert!((theta.abs() - beta.to_degrees()).abs() < 1e-9, "{theta}");
}

#[test]
fn an_unstable_rocket_and_a_parachute_that_never_opens_are_warned_of() {
    // Calisto without its fins: the nose's lift ahead of the centre of
    // mass makes the margin negative.
    let mut unstable = calisto(GravityModel::Somigliana, calisto_rail());
    let r = unstable.rocket.aerodynamics.reference_radius_m();
    let nose = unstable.rocket.aerodynamics.surfaces()[0];
    unstable.rocket.aerodynamics = Aerodynamics::builder(r)
        .surface(nose)
        .drag(
            drag_curve("powerOnDragCurve.csv"),
            drag_curve("powerOffDragCurve.csv"),
        )
        .build()
        .unwrap();
    let unstable = unstable.parachute(Parachute {
        name: "late".into(),
        drag_area_m2: 1.0,
        // Above any height it reaches: never triggered on the way down.
        trigger: ParachuteTrigger::HeightOnDescent { height_m: 10_000.0 },
        lag_s: 1.0,
        added_mass: None,
    });
    let mut flight = unstable.build().unwrap();
    let summary = fly(&mut flight);
    println!("{:?}", summary.warnings);
    let rail = summary.rail_exit.unwrap();
    assert!(rail.stability_margin_calibres < 0.0);
    assert!(summary
        .warnings
        .iter()
        .any(|w| w.contains("stability margin at rail exit is negative")));
    assert!(summary
        .warnings
        .iter()
        .any(|w| w.contains("`late` was never triggered")));
}

/// Calisto with one parachute `chute` triggered by `trigger`.
fn calisto_with_chute(trigger: ParachuteTrigger) -> Flight {
    calisto(GravityModel::Somigliana, calisto_rail())
        .parachute(Parachute {
            name: "chute".into(),
            drag_area_m2: 1.0,
            trigger,
            lag_s: 1.0,
            added_mass: None,
        })
        .build()
        .unwrap()
}

#[test]
fn parachute_triggers_after_an_event_and_at_a_formulas_zero() {
    let height = |trigger| {
        let mut flight = calisto_with_chute(trigger);
        let summary = fly(&mut flight);
        let chute = summary.parachutes[0].clone();
        (summary, chute)
    };
    // A delay after the apogee.
    let (summary, chute) = height(ParachuteTrigger::After {
        event: "apogee".into(),
        delay_s: 2.0,
    });
    let apogee = summary.apogee.unwrap().t_s;
    assert!(
        (chute.trigger_s.unwrap() - apogee - 2.0).abs() < 1e-9,
        "{chute:?}"
    );
    assert!((chute.open.unwrap().t_s - apogee - 3.0).abs() < 1e-9);
    // A function of the values [t, state, quantities]: the height through
    // 3000 m on the way down, as the height trigger finds it.
    let flight = calisto_with_chute(ParachuteTrigger::Apogee);
    let names: Vec<String> = flight
        .model
        .quantities()
        .into_iter()
        .map(|s| s.name)
        .collect();
    let state = flight.model.state_names().len();
    let slot = 1 + state + names.iter().position(|n| n == "height").unwrap();
    let (by_formula, chute_formula) = height(ParachuteTrigger::When {
        function: Arc::new(move |values: &[f64]| values[slot] - 3000.0),
        crossing: Crossing::Falling,
    });
    let (_, chute_height) = height(ParachuteTrigger::HeightOnDescent { height_m: 3000.0 });
    let (a, b) = (
        chute_formula.trigger_s.unwrap(),
        chute_height.trigger_s.unwrap(),
    );
    assert!(a > by_formula.apogee.unwrap().t_s);
    assert!((a - b).abs() < 1e-9 * b, "{a} against {b}");
    assert!(
        (chute_formula.open.unwrap().height_m - chute_height.open.unwrap().height_m).abs() < 1e-6
    );
    // An event the flight does not have is refused at build.
    let unknown = calisto(GravityModel::Somigliana, calisto_rail())
        .parachute(Parachute {
            name: "chute".into(),
            drag_area_m2: 1.0,
            trigger: ParachuteTrigger::After {
                event: "no such event".into(),
                delay_s: 0.0,
            },
            lag_s: 1.0,
            added_mass: None,
        })
        .build();
    assert!(unknown.is_err());
}

#[test]
fn a_canopys_added_mass_slows_its_opening_but_not_its_terminal_speed() {
    use varmass::flight::CanopyAddedMass;
    let with = |added: bool| {
        let mut flight = calisto_with_parachutes();
        for chute in &mut flight.parachutes {
            chute.added_mass = added.then(|| CanopyAddedMass::rocketpy_default(chute.drag_area_m2));
        }
        let mut built = flight.build().unwrap();
        fly(&mut built)
    };
    let (plain, added) = (with(false), with(true));
    // RocketPy's default canopy: R = √(C_d S / 1.4π), h = R, k_a(0.0432).
    let main = CanopyAddedMass::rocketpy_default(10.0);
    assert!((main.radius_m - (10.0 / (1.4 * std::f64::consts::PI)).sqrt()).abs() < 1e-15);
    assert!(
        (main.coefficient() - 1.0).abs() < 2e-3,
        "{}",
        main.coefficient()
    );
    // The same terminal speed at the ground (m_a changes the inertia, not
    // the balance of drag and weight), to the relaxation's lag.
    let (v0, v1) = (
        plain.landing.unwrap().vertical_speed_m_s,
        added.landing.unwrap().vertical_speed_m_s,
    );
    assert!(relative(v1, v0) < 1e-4, "{v1} against {v0}");
    // The canopy decelerates the rocket more slowly: it reaches the ground
    // sooner.
    let (t0, t1) = (plain.landing.unwrap().t_s, added.landing.unwrap().t_s);
    println!("landing {t0} s without, {t1} s with the added mass; {v0} and {v1} m/s");
    assert!(t1 < t0 - 1e-3, "{t1} against {t0}");
    // Up to the first canopy the flights are one.
    assert_eq!(plain.apogee, added.apogee);
}
