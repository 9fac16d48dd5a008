//! The `Scenario` class and the functions that make one: `load(path)`,
//! `loads(text, path)`, `examples()`, `example(name)`.
//!
//! A `Scenario` holds the file's path and text, read and checked by the
//! command line's reader when it is made (a refusal is a `ScenarioError`).
//! `run` writes the overrides into the text at their keys
//! ([`varmass_cli::embed::with_overrides`]), reads it again and runs it as
//! `varmass run` does, with the GIL released; it returns the summary as
//! JSON text and the trajectory as bytes (see [`Scenario::run`]).

use std::path::PathBuf;

use pyo3::exceptions::{PyKeyError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyFloat, PyInt, PyString};
use varmass_cli::cli::Tolerances;
use varmass_cli::embed::{self, Override};
use varmass_cli::examples::EXAMPLES;
use varmass_cli::kinds;
use varmass_cli::source::Source;

use crate::errors::{scenario_error, to_python};
use crate::signals::run_watched;

/// A scenario file, read and checked.
#[pyclass(module = "varmass._core", frozen)]
pub struct Scenario {
    /// Where the file is (the files it names are found from its folder).
    pub source: Source,
}

/// The folder of the repository's `examples/`, where the bundled examples'
/// data files (motor and drag tables) are: this crate is built from the
/// repository (`pip install ./crates/varmass-py`).
const EXAMPLES_FOLDER: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");

/// Reads and checks `source`.
fn checked(py: Python<'_>, source: Source) -> PyResult<Scenario> {
    match kinds::load_source(&source) {
        Ok(_) => Ok(Scenario { source }),
        Err(e) => Err(scenario_error(py, &e)),
    }
}

/// Reads and checks the scenario file at `path`.
#[pyfunction]
pub fn load(py: Python<'_>, path: PathBuf) -> PyResult<Scenario> {
    let source = Source::read(&path).map_err(|e| scenario_error(py, &e))?;
    checked(py, source)
}

/// Reads and checks a scenario from its TOML text; the files it names are
/// found from the folder of `path` (by default the working folder), and
/// errors name `path`.
#[pyfunction]
#[pyo3(signature = (text, path = None))]
pub fn loads(py: Python<'_>, text: String, path: Option<PathBuf>) -> PyResult<Scenario> {
    let path = path.unwrap_or_else(|| PathBuf::from("<string>.toml"));
    checked(py, Source::new(path, text))
}

/// The bundled examples: (name, title) pairs.
#[pyfunction]
pub fn examples() -> Vec<(&'static str, &'static str)> {
    EXAMPLES.iter().map(|e| (e.name, e.title())).collect()
}

/// The bundled example `name`, as a scenario (its path in the repository's
/// `examples/`, for the data files it names).
#[pyfunction]
pub fn example(py: Python<'_>, name: &str) -> PyResult<Scenario> {
    let Some(found) = EXAMPLES.iter().find(|e| e.name == name) else {
        let names: Vec<&str> = EXAMPLES.iter().map(|e| e.name).collect();
        return Err(PyKeyError::new_err(format!(
            "no example `{name}`; the examples are {}",
            names.join(", ")
        )));
    };
    let path = PathBuf::from(EXAMPLES_FOLDER).join(format!("{name}.toml"));
    checked(py, Source::new(path, found.text.to_string()))
}

/// One override's value, from Python: a bool, an int, a float or a str.
fn override_value(value: &Bound<'_, PyAny>) -> PyResult<Override> {
    if value.is_instance_of::<PyBool>() {
        Ok(Override::Boolean(value.extract()?))
    } else if value.is_instance_of::<PyInt>() {
        Ok(Override::Integer(value.extract()?))
    } else if value.is_instance_of::<PyFloat>() {
        Ok(Override::Number(value.extract()?))
    } else if value.is_instance_of::<PyString>() {
        Ok(Override::Text(value.extract()?))
    } else if let Ok(number) = value.extract::<f64>() {
        // numpy's floats and anything with __float__.
        Ok(Override::Number(number))
    } else {
        Err(PyTypeError::new_err(format!(
            "an override must be a number, a bool or a str, not {}",
            value.get_type().name()?
        )))
    }
}

/// What `run` returns: the summary's JSON, the trajectory's columns
/// (name, unit) after `t`, the number of rows, and the trajectory as bytes
/// of native f64, column after column (`t` first).
type RunParts<'py> = (String, Vec<(String, String)>, usize, Bound<'py, PyBytes>);

#[pymethods]
impl Scenario {
    /// The file's path.
    #[getter]
    fn path(&self) -> PathBuf {
        self.source.path.clone()
    }

    /// The file's text.
    #[getter]
    fn text(&self) -> &str {
        &self.source.text
    }

    /// What `varmass check` says of it, as JSON: name, kind, variables,
    /// quantities, span and events.
    fn describe(&self, py: Python<'_>) -> PyResult<String> {
        let scenario = kinds::load_source(&self.source).map_err(|e| scenario_error(py, &e))?;
        Ok(embed::describe(&scenario).to_string())
    }

    /// This scenario with `overrides` ((key, value) pairs) written in.
    fn with_overrides(
        &self,
        py: Python<'_>,
        overrides: Vec<(String, Bound<'_, PyAny>)>,
    ) -> PyResult<Scenario> {
        let source = overridden(py, &self.source, &overrides)?;
        checked(py, source)
    }

    /// Runs it as `varmass run` does, with `overrides` ((key, value) pairs)
    /// written in and the tolerances replaced if given; without the GIL.
    /// Returns the summary (JSON), the trajectory's columns, its row count
    /// and its values (column-major f64 bytes; empty without `trajectory`).
    #[pyo3(signature = (overrides, rtol = None, atol = None, trajectory = true))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        overrides: Vec<(String, Bound<'py, PyAny>)>,
        rtol: Option<f64>,
        atol: Option<f64>,
        trajectory: bool,
    ) -> PyResult<RunParts<'py>> {
        let source = overridden(py, &self.source, &overrides)?;
        let tolerances = Tolerances { rtol, atol }
            .checked()
            .map_err(pyo3::exceptions::PyValueError::new_err)?;
        let outcome = run_watched(
            py,
            move || {
                embed::run(&source, tolerances, trajectory).map(|run| {
                    let width = run.columns.len() + 1;
                    let rows = run.rows.len() / width;
                    // Column-major, so that each column is one contiguous
                    // numpy array over the bytes.
                    let mut bytes = Vec::with_capacity(run.rows.len() * 8);
                    for column in 0..width {
                        for row in 0..rows {
                            bytes.extend_from_slice(&run.rows[row * width + column].to_ne_bytes());
                        }
                    }
                    let columns: Vec<(String, String)> =
                        run.columns.into_iter().map(|q| (q.name, q.unit)).collect();
                    (run.summary.to_json(), columns, rows, bytes)
                })
            },
            || {},
            false,
        )?;
        let (summary, columns, rows, bytes) = outcome.map_err(|e| to_python(py, &e))?;
        Ok((summary, columns, rows, PyBytes::new(py, &bytes)))
    }
}

/// `source` with the Python overrides written in.
pub fn overridden(
    py: Python<'_>,
    source: &Source,
    overrides: &[(String, Bound<'_, PyAny>)],
) -> PyResult<Source> {
    let values = overrides
        .iter()
        .map(|(key, value)| Ok((key.clone(), override_value(value)?)))
        .collect::<PyResult<Vec<_>>>()?;
    embed::with_overrides(source, &values).map_err(|e| scenario_error(py, &e))
}
