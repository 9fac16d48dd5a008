//! # varmass-cli
//!
//! The `varmass` command line: scenario files (TOML) read into the
//! library's models, runs with a summary, trajectories, plots and exit
//! codes. The library (`varmass`) knows nothing of files; everything about
//! them lives here.
//!
//! Module map:
//! - [`cli`]: the command grammar (clap); [`commands`]: what each does.
//! - [`console`]: checked writes to stdout (a closed pipe ends quietly).
//! - [`source`], [`error`]: files in memory, positions, the typed errors
//!   and exit codes (2 bad input, 1 solve failure).
//! - [`scenario`]: the schema, read by hand from a spanned TOML tree
//!   ([`scenario::reader`]), with the shared tables (parameters,
//!   integrator, events, diagnostics, output).
//! - [`formula`]: formulas on `exmex`, checked with positions, evaluated
//!   without allocation.
//! - [`simulation`]: the interface a model kind implements; [`kinds`]: the
//!   kinds and [`kinds::load`], which reads a scenario of any of them.
//! - [`number`]: number formatting, a leaf module.
//! - [`record`], [`output`], [`progress`]: the run's observer, its files
//!   (CSV, summary JSON, plots, atomic folder) and the progress bar.
//! - [`examples`]: the bundled scenarios.
//! - [`dispersion`], [`monte_carlo`]: `[[dispersion]]` and `varmass mc`,
//!   Monte Carlo runs of a scenario with drawn inputs.
//! - [`motor_files`]: motor files (RASP `.eng`, RockSim `.rse`, thrust CSV)
//!   read into the library's thrust curves, for `varmass motor`.
#![warn(missing_docs)]

pub mod cli;
pub mod commands;
pub mod console;
pub mod dispersion;
pub mod error;
pub mod examples;
pub mod formula;
pub mod kinds;
pub mod monte_carlo;
pub mod motor_files;
pub mod number;
pub mod output;
pub mod progress;
pub mod record;
pub mod scenario;
pub mod simulation;
pub mod source;

use std::ffi::OsString;
use std::process::ExitCode;

use clap::Parser;

/// Parses `args` and runs the command; prints any error on stderr and
/// returns the exit code (0 success, 1 failure, 2 bad input). A reader
/// that closed stdout early (`varmass examples | head -1`) is not a failure:
/// the command stops quietly with code 0.
pub fn main_with_args<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match cli::Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            // clap prints help and version on stdout (exit 0), usage errors on stderr (exit 2).
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() {
                error::EXIT_BAD_INPUT
            } else {
                error::EXIT_SUCCESS
            });
        }
    };
    let result = match &cli.command {
        cli::Command::Run(args) => commands::run::run(args),
        cli::Command::Check(args) => commands::check::check(args),
        cli::Command::Examples(args) => commands::examples::examples(args),
        cli::Command::Bench(args) => commands::bench::bench(args),
        cli::Command::Motor(args) => commands::motor::motor(args),
        cli::Command::Mc(args) => commands::mc::mc(args),
        cli::Command::McMerge(args) => commands::mc_merge::mc_merge(args),
    };
    match result {
        Ok(()) => ExitCode::from(error::EXIT_SUCCESS),
        Err(e) if console::is_broken_pipe(&e) => ExitCode::from(error::EXIT_SUCCESS),
        Err(e) => {
            console::note(&format!("error: {e:#}"));
            ExitCode::from(error::exit_code(&e))
        }
    }
}
