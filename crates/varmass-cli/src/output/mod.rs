//! What `varmass run --out DIR` writes: `trajectory.csv` ([`csv`]),
//! `summary.json` ([`summary`]) and plots ([`plot`], and a flight's
//! [`path_plot`]), into a temporary
//! sibling folder that replaces DIR only when everything is written, and
//! only if DIR is a previous output ([`staging`]), so an existing DIR is
//! never left half-written nor anything else in it lost. `varmass motor
//! --out DIR` writes `motor.json` and `thrust.svg`/`thrust.png` the same way,
//! and `varmass mc --out DIR` `samples.csv` and `mc_summary.json`.

pub mod csv;
pub mod interrupt;
pub mod path_plot;
pub mod plot;
pub mod staging;
pub mod summary;

pub use staging::{Staging, MARKER, MC_MARKER, MOTOR_MARKER, OUTPUT_FILES};

/// `name [unit]`, or `name` when the unit is empty.
pub fn labelled(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        name.to_string()
    } else {
        format!("{name} [{unit}]")
    }
}
