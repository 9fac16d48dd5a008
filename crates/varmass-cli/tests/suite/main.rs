//! The command line's integration tests, in one test binary (one link
//! instead of one per file): each module checks one thing, and is named
//! after it. `common` runs the built `varmass` binary and holds the shared
//! helpers; `counting` is the counting allocator the allocation tests read;
//! it is this binary's global allocator, and it counts per thread, so that
//! tests running in parallel do not see each other's allocations.
//!
//! One module: `cargo test --release -p varmass-cli --test suite output_folder_safety`.

mod common;

/// Calisto's builders, shared with the library's `calisto_flight` bench and
/// tests.
#[path = "../../../varmass/benches/common/calisto.rs"]
mod calisto;
mod counting;

#[global_allocator]
static GLOBAL: counting::Counting = counting::Counting;

mod atmosphere_scenarios;
mod bad_input_positions;
mod chattering_events;
mod command_happy_paths;
mod drum_and_chain_quantities;
mod drum_kind;
mod error_key_positions;
mod event_names;
mod formula_and_ode_allocation;
mod formula_conditionals;
mod grid_size_limits;
mod impulsive_burns_and_invariants;
mod input_gaps;
mod interrupted_runs;
mod killed_writes;
mod launch_rail_scenarios;
mod mc_against_rocketpy;
mod mc_dispersion;
#[cfg(feature = "parquet")]
mod mc_parquet;
mod mc_plots;
mod mc_shards_and_stop_rule;
mod measured_flights;
mod message_wording;
mod model_bridge;
mod motor_command;
mod motor_files;
mod output_folder_safety;
mod output_paths;
mod particle_bad_input;
mod particle_examples;
mod particle_options;
mod particle_run_allocation;
mod plot_list_limits;
mod rigid_and_drum_allocation;
mod rigid_body_actions;
mod rigid_body_bad_input;
mod rigid_body_kind;
mod rocket_flight_keys;
mod rocket_flight_kind;
mod round_planet_scenarios;
mod run_reports;
mod scenario_actions_and_integrals;
mod solver_limits;
mod stdout_errors;
mod stiff_problems;
mod stream_switch_actions;
mod wind_profile_scenarios;
