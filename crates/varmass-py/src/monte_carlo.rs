//! Monte Carlo runs from Python: `monte_carlo(...)`, the samples of a
//! scenario's `[[dispersion]]` as `varmass mc` runs them.

use pyo3::prelude::*;

/// Adds the Monte Carlo functions to the module.
pub fn register(_module: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}
