//! A two-stage rocket in free space, written with the library's API, and
//! its burnout speed against the Tsiolkovsky multistage closed form (8.29)
//! of `varmass::analytic`.
//!
//! ```sh
//! cargo run --release -p varmass --example two_stage
//! ```
//!
//! Each stage burns all its propellant at a constant rate; at `staging` the
//! first stage's dry mass is dropped with the rocket's velocity and the
//! second stage starts; `burnout` is the end of the second stage's burn.

use varmass::analytic;
use varmass::integrate::{NoObserver, Options, Solver};
use varmass::model::{simulate, Burn, Rocket, Stage};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // dry mass (kg), propellant (kg), exhaust speed (m/s), burn time (s)
    let first = (1000.0, 9000.0, 3000.0, 100.0);
    let second = (100.0, 900.0, 3500.0, 50.0);
    let payload_kg = 50.0;

    let rocket = Rocket::vertical(vec![
        Stage::new(
            "first",
            first.0,
            first.1,
            first.2,
            Burn::constant_rate(first.3),
        ),
        Stage::new(
            "second",
            second.0,
            second.1,
            second.2,
            Burn::constant_rate(second.3),
        ),
    ])
    .payload(payload_kg);
    let mut system = rocket.build()?;
    let mut solver = Solver::new(Options::dop853().rtol(1e-11).atol(1e-9))?;
    let run = simulate(&mut system, &mut solver, 1000.0, &mut NoObserver)?;

    for event in &run.events {
        println!(
            "{:8} t = {:7.3} s: v = {:.6} m/s, m = {:.3} kg",
            event.name, event.t, event.y[1], event.y[2]
        );
    }
    let stages = [first, second].map(|(dry, propellant, c, _)| analytic::Stage {
        dry_mass_kg: dry,
        propellant_mass_kg: propellant,
        exhaust_speed_m_s: c,
    });
    let closed_form = analytic::multistage_delta_v_m_s(&stages, payload_kg)?;
    println!(
        "final v = {:.6} m/s; Tsiolkovsky multistage delta-v = {closed_form:.6} m/s (relative difference {:.1e})",
        run.y[1],
        ((run.y[1] - closed_form) / closed_form).abs()
    );
    Ok(())
}
