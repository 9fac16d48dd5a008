//! # varmass-py
//!
//! The Python extension module `varmass._core`, built by maturin with
//! pyo3's stable ABI (one wheel for CPython 3.9 and later). It is thin on
//! purpose: it hands the command line's own reader and runner
//! ([`varmass_cli::embed`], [`varmass_cli::monte_carlo`]) plain values —
//! text, JSON, and trajectories as bytes of f64 — and the Python package
//! (`python/varmass/`) turns them into numpy arrays, dicts and result
//! objects. So a run from Python is a run of `varmass run`, to the last
//! digit.
//!
//! Module map: [`scenario`] (the `Scenario` class: load, check, run),
//! [`errors`] (the Python exceptions), [`signals`] (solving without the
//! GIL while Ctrl-C is watched), [`motor`] (motor files), [`monte_carlo`]
//! (Monte Carlo runs and shards).
#![warn(missing_docs)]

pub mod errors;
pub mod monte_carlo;
pub mod motor;
pub mod scenario;
pub mod signals;

use pyo3::prelude::*;

/// The module `varmass._core`.
#[pymodule]
fn _core(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    module.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    module.add("SolveError", py.get_type::<errors::SolveError>())?;
    module.add_class::<scenario::Scenario>()?;
    module.add_function(wrap_pyfunction!(scenario::load, module)?)?;
    module.add_function(wrap_pyfunction!(scenario::loads, module)?)?;
    module.add_function(wrap_pyfunction!(scenario::examples, module)?)?;
    module.add_function(wrap_pyfunction!(scenario::example, module)?)?;
    module.add_function(wrap_pyfunction!(motor::motor, module)?)?;
    monte_carlo::register(module)?;
    Ok(())
}
