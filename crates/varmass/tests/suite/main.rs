//! The library's integration tests, in one test binary (one link instead of
//! one per file): each module checks one thing, and is named after it.
//! `counting` is the counting allocator the allocation tests read; it is
//! this binary's global allocator, and it counts per thread, so that tests
//! running in parallel do not see each other's allocations.
//!
//! One module: `cargo test --release -p varmass --test suite event_location`.

mod counting;

/// Calisto's builders, shared with the `calisto_flight` bench.
#[path = "../../benches/common/calisto.rs"]
mod calisto;

#[global_allocator]
static ALLOCATOR: counting::Counting = counting::Counting;

mod aerodynamic_loads;
mod arenstorf_orbit;
mod barrowman_surfaces;
mod calisto_flight;
mod calisto_flight_allocation;
mod closed_form_burnout;
mod convergence_orders;
mod dispersion_moments;
mod dispersion_streams;
mod drum_and_chain_quantities;
mod drum_rope;
mod engine_edge_cases;
mod event_location;
mod flight_invariants;
mod flight_summary;
mod gravity_models;
mod impulsive_burns;
mod integrator_limits;
mod launch_rail;
mod library_api;
mod meshcherskiy_particle;
mod motor_thrust_curves;
mod non_rolling_axes;
mod output_sampling;
mod parachute_wind;
mod phase_driver_edge_cases;
mod rigid_body_closed_forms;
mod rigid_body_exit_models;
mod rigid_body_forces;
mod rigid_body_held_attitude;
mod rigid_body_quantities;
mod rigid_body_separation;
mod rodas_stiff_problems;
mod round_planet;
mod scenario_mechanisms;
mod scenarios_as_plain_odes;
mod scenarios_through_the_general_model;

mod simultaneous_terminal_events;
mod solid_motor_grains;
mod standard_atmospheres;
mod step_loop_allocation;
mod stiffness_detection;
mod stream_laws;
mod trajectories_against_closed_forms;
mod typed_failures;
mod wanted_quantities;
mod weather_profiles;
mod wind_and_somigliana_forces;
