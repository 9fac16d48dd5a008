//! Monte Carlo runs from Python: `monte_carlo(...)` is `varmass mc` on a
//! scenario's text (its `[[dispersion]]`), writing `samples.csv` and
//! `mc_summary.json` into an output folder as `--out` does (streamed, so
//! memory stays flat however many samples), and `merge(...)` is `varmass
//! mc-merge`. The Python layer reads the folder back into a table.
//!
//! Ctrl-C asks the run to stop claiming samples
//! ([`varmass_cli::output::interrupt::request`]); the samples under way
//! finish, the folder is written with the samples done, and then
//! `KeyboardInterrupt` is raised.

use std::path::PathBuf;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use varmass_cli::cli::{McArgs, Tolerances};
use varmass_cli::commands::mc::execute;
use varmass_cli::commands::mc_merge::merge_into;
use varmass_cli::monte_carlo::shard::Shard;
use varmass_cli::monte_carlo::stop_rule::StopRule;
use varmass_cli::output::interrupt;

use crate::errors::to_python;
use crate::scenario::Scenario;
use crate::signals::run_watched;

/// Runs `samples` samples of `scenario`'s dispersion with `seed` on
/// `threads` threads (default: every core), only the `shard` (k, n) if
/// given, stopping early by `until_sem` ("OUTPUT=TARGET") if given, into
/// the folder `out` (which must not exist, or hold an earlier varmass
/// output); returns `mc_summary.json`'s text and whether Ctrl-C stopped it.
#[pyfunction]
#[pyo3(signature = (scenario, samples, seed, out, threads = None, shard = None, until_sem = None, rtol = None, atol = None))]
#[allow(clippy::too_many_arguments)] // Python's keyword arguments, one per flag of `varmass mc`.
pub fn monte_carlo(
    py: Python<'_>,
    scenario: &Scenario,
    samples: u64,
    seed: u64,
    out: PathBuf,
    threads: Option<usize>,
    shard: Option<(u64, u64)>,
    until_sem: Option<String>,
    rtol: Option<f64>,
    atol: Option<f64>,
) -> PyResult<(String, bool)> {
    let shard = shard
        .map(|(k, n)| Shard::parse(&format!("{k}/{n}")))
        .transpose()
        .map_err(|e| PyValueError::new_err(format!("shard: {e}")))?;
    let until_sem = until_sem
        .as_deref()
        .map(StopRule::parse)
        .transpose()
        .map_err(|e| PyValueError::new_err(format!("until_sem: {e}")))?;
    let source = scenario.source.clone();
    let args = McArgs {
        file: source.path.clone(),
        samples,
        seed,
        threads,
        out: Some(out),
        json: true,
        shard,
        until_sem,
        tolerances: Tolerances { rtol, atol }
            .checked()
            .map_err(PyValueError::new_err)?,
    };
    interrupt::clear();
    let outcome = run_watched(
        py,
        move || execute(&source, &args, true),
        interrupt::request,
        true,
    );
    interrupt::clear();
    let outcome = outcome?.map_err(|e| to_python(py, &e))?;
    Ok((outcome.json, outcome.interrupted))
}

/// Joins the shards' folders `dirs` into `out`, as `varmass mc-merge`
/// does; returns the merged `mc_summary.json`'s text.
#[pyfunction]
pub fn merge(py: Python<'_>, dirs: Vec<PathBuf>, out: PathBuf) -> PyResult<String> {
    let outcome = run_watched(
        py,
        move || -> anyhow::Result<String> { Ok(merge_into(&dirs, Some(&out))?.1) },
        || {},
        true,
    )?;
    outcome.map_err(|e| to_python(py, &e))
}

/// Adds the Monte Carlo functions to the module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_function(wrap_pyfunction!(monte_carlo, module)?)?;
    module.add_function(wrap_pyfunction!(merge, module)?)?;
    Ok(())
}
