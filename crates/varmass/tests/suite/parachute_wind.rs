//! A parachute drifts with the wind at its own height (theory (V.66) with
//! (V.47)), as RocketPy's `u_dot_parachute` has it: Calisto under its
//! drogue, in calm air near the ground and a 10 m/s east wind above 200 m,
//! moves east at 10 m/s when its main opens at 800 m. (Before, the canopies
//! took the wind at the ground: it drifted at 0 m/s.)

use std::sync::Arc;

use varmass::environment::{
    Atmosphere, Environment, EnvironmentSpec, GravityModel, Wind, WindNode, WindProfile,
};
use varmass::flight::Flight;
use varmass::integrate::{DynState, NoObserver, Options, Solver, State};
use varmass::model::simulate;

use crate::calisto::calisto_with_parachutes;

#[test]
fn a_canopy_drifts_with_the_wind_at_its_height_not_at_the_ground() {
    let mut flight = calisto_with_parachutes();
    let node = |height_m: f64, east_m_s: f64| WindNode {
        height_m,
        east_m_s,
        north_m_s: 0.0,
    };
    // Heights above sea level: the pad is at 1400 m.
    let wind = WindProfile::new(vec![
        node(1400.0, 0.0),
        node(1500.0, 0.0),
        node(1600.0, 10.0),
    ])
    .unwrap();
    flight.environment = Environment::new(EnvironmentSpec {
        atmosphere: Atmosphere::Isa,
        gravity: GravityModel::Somigliana,
        wind: Wind::Profile(Arc::new(wind)),
        elevation_m: 1400.0,
        latitude_deg: 32.990254,
    })
    .unwrap();
    let mut built: Flight = flight.build().unwrap();
    let mut solver = Solver::<DynState>::new(Options::new(Default::default(), 1e-9, 1e-9)).unwrap();
    let run = simulate(&mut built.model, &mut solver, 600.0, &mut NoObserver).unwrap();
    let trigger = run
        .events
        .iter()
        .find(|e| e.name == "main trigger")
        .expect("the main's trigger");
    let v = built.dry_centre_velocity_m_s(trigger.y.as_slice());
    println!("under the drogue at 800 m: v = {v}");
    assert!((v.x - 10.0).abs() < 0.05, "east {} m/s", v.x);
    assert!(v.y.abs() < 0.05, "north {} m/s", v.y);
}
