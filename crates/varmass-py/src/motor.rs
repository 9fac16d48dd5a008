//! `motor(path)`: a motor file (RASP `.eng`, RockSim `.rse`, thrust CSV)
//! read by the command line's reader, as the JSON of `varmass motor
//! --json` (designation, impulse class, total impulse, thrust figures,
//! masses, and the curve's points).

use std::path::PathBuf;

use pyo3::prelude::*;
use varmass_cli::commands::motor::summary;
use varmass_cli::motor_files;

use crate::errors::scenario_error;

/// The summary of the motor file at `path`, as JSON text.
#[pyfunction]
pub fn motor(py: Python<'_>, path: PathBuf) -> PyResult<String> {
    let file = motor_files::read(&path).map_err(|e| scenario_error(py, &e))?;
    Ok(summary(&file, &path.display().to_string()).to_string())
}
