//! Issue 4 (and 5): a run of a particle or rocket scenario allocates only
//! for what it reports. Its model, solver and events' scope are kept from
//! run to run (`ModelRunner`), so a repeated solve (`varmass bench`) builds
//! none of them again, and nothing is allocated per step. Counted with a
//! global allocator that counts; the figures are printed for the record.

use varmass::model::{Burn, Exhaust, Force, Rocket, Stage, Watch};
use varmass_cli::kinds::model::{run_model, ModelRunner, WithUserEvents};
use varmass_cli::simulation::{NoObserver, Quantity, RunSettings, Scope, UserEvents};

use crate::counting;

use crate::counting::allocations;

/// Allocations of one more run of the scenario `text` (after a warm-up),
/// and its accepted steps.
fn allocations_of_a_run(text: &str) -> (u64, u64) {
    let (count, warm, end) = counting::allocations_of_a_run(text);
    assert_eq!(end, warm, "a run repeats the one before");
    (count, end.stats.steps_accepted)
}

/// A body falling through drag for `end_time` s, with a recorded event.
fn falling(end_time: f64) -> String {
    format!(
        "[scenario]\nkind = \"particle\"\n[particle]\nmass = 2.0\nposition = 1e6\nt_end = {end_time}\nwatch = [\"apogee\"]\n\
         [[particle.forces]]\ntype = \"gravity\"\ng = 9.81\n\
         [[particle.forces]]\ntype = \"drag\"\ndrag_coefficient = 0.5\narea = 0.1\ndensity = {{ law = \"exponential\", sea_level = 1.2, scale_height = 8500.0 }}\n\
         [[events]]\nname = \"t1\"\nat = 0.5\n\
         [integrator]\nrtol = 1e-10\natol = 1e-10\nmax_step = 0.05\n"
    )
}

/// Scenario A as the library builds it (the example tsiolkovsky-vertical).
fn scenario_a() -> Rocket {
    Rocket::vertical(vec![Stage {
        name: "engine".into(),
        dry_mass_kg: 250.0,
        propellant_mass_kg: 750.0,
        exhaust: Exhaust::Speed {
            exhaust_speed_m_s: 2000.0,
        },
        burn: Burn::Exponential { alpha_per_s: 0.05 },
    }])
    .force(Force::UniformGravity { gravity_m_s2: 9.81 })
    .watch(Watch::apogee(true))
}

// The tests share the counter: one test runs them in turn.
#[test]
fn particle_runs_allocate_only_for_their_report() {
    let (short, short_steps) = allocations_of_a_run(&falling(1.0));
    let (long, long_steps) = allocations_of_a_run(&falling(100.0));
    eprintln!(
        "particle run: {short} allocations ({short_steps} steps), {long} ({long_steps} steps)"
    );
    assert!(long_steps > 50 * short_steps);
    assert_eq!(short, long, "allocations grow with the number of steps");

    let example = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples/tsiolkovsky-vertical.toml"),
    )
    .unwrap();
    let (kept, _) = allocations_of_a_run(&example);

    // The same model run as a fresh copy with a fresh solver each time.
    let events = UserEvents {
        events: Vec::new(),
        scope: Scope::new(4, 0),
    };
    let variables: Vec<Quantity> = ["x", "v", "m", "transferred_engine"]
        .iter()
        .map(|n| Quantity::new(*n, ""))
        .collect();
    let settings = RunSettings {
        options: varmass::integrate::Options::new(Default::default(), 1e-10, 1e-10),
        grid_step_s: None,
    };
    let system = scenario_a().build().unwrap();
    let fresh = |system: &varmass::model::ParticleSystem| {
        let before = allocations();
        let mut model = WithUserEvents::new(system.clone(), &events);
        let end = run_model(&mut model, 1000.0, &variables, &settings, &mut NoObserver).unwrap();
        (allocations() - before, end)
    };
    let _ = fresh(&system);
    let (rebuilt, end_rebuilt) = fresh(&system);
    let mut runner = ModelRunner::new(system);
    let end_kept = runner
        .run(1000.0, &variables, &settings, &events, &mut NoObserver)
        .unwrap();
    let before = allocations();
    let again = runner
        .run(1000.0, &variables, &settings, &events, &mut NoObserver)
        .unwrap();
    let runner_count = allocations() - before;
    eprintln!(
        "scenario A per run: {kept} allocations through the scenario, {runner_count} with a ModelRunner, \
         {rebuilt} with a copied model and a new solver"
    );
    assert_eq!(again, end_kept);
    assert_eq!(end_kept, end_rebuilt);
    assert_eq!(kept, runner_count, "the scenario's run is the runner's");
    assert!(runner_count < rebuilt, "{runner_count} vs {rebuilt}");
    // What is left is the report: the two events (their list and names),
    // the stop's name, the final state.
    assert!(runner_count <= 8, "{runner_count} allocations per run");
}
