//! The commands: `run`, `check`, `examples`, `bench`, `motor`, `mc` and
//! `mc-merge`. Each returns
//! `anyhow::Result`; `main` turns the error into its exit code.

pub mod bench;
pub mod check;
pub mod examples;
pub mod mc;
pub mod mc_merge;
pub mod motor;
pub mod run;

use crate::cli::Tolerances;
use crate::scenario::Scenario;
use crate::simulation::RunSettings;

/// The settings a run of `scenario` uses, with the command line's
/// tolerance overrides.
pub fn run_settings(scenario: &Scenario, tolerances: Tolerances) -> RunSettings {
    let mut options = scenario.options;
    if let Some(rtol) = tolerances.rtol {
        options.rtol = rtol;
    }
    if let Some(atol) = tolerances.atol {
        options.atol = atol;
    }
    RunSettings {
        options,
        grid_step_s: scenario.output.grid_step_s,
    }
}
