//! The exceptions: `ScenarioError` (bad input, with the file, line, column
//! and message of the command line's refusal; a `ValueError`) and
//! `SolveError` (a solve that could not go on, with the time and the state
//! there; a `RuntimeError`). Any other failure is a `RuntimeError` with
//! the command line's message; nothing panics into the interpreter.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use varmass_cli::error::{InputError, SolveFailure};

create_exception!(
    _core,
    ScenarioError,
    PyValueError,
    "Bad input: a scenario (or motor) file, or an override, that varmass refuses. Attributes: `file`, `line` and `column` (1-based; None when the error is about the whole file or an argument), `message`, `expected`, `help`."
);
create_exception!(
    _core,
    SolveError,
    PyRuntimeError,
    "A solve that could not go on. Attributes: `message`, `time` (s) and `state` (a dict of the state variables there)."
);

/// The Python exception for a command-line error: its [`InputError`] or
/// [`SolveFailure`] if it has one in its chain, else a `RuntimeError`.
pub fn to_python(py: Python<'_>, error: &anyhow::Error) -> PyErr {
    if let Some(input) = error.downcast_ref::<InputError>() {
        return scenario_error(py, input);
    }
    if let Some(failure) = error.downcast_ref::<SolveFailure>() {
        return solve_error(py, failure);
    }
    for cause in error.chain() {
        if let Some(input) = cause.downcast_ref::<InputError>() {
            return scenario_error(py, input);
        }
        if let Some(failure) = cause.downcast_ref::<SolveFailure>() {
            return solve_error(py, failure);
        }
    }
    PyRuntimeError::new_err(format!("{error:#}"))
}

/// `ScenarioError` for `input`, its text being the command line's
/// (`file:line:column: message`, the line, what was expected).
pub fn scenario_error(py: Python<'_>, input: &InputError) -> PyErr {
    let error = ScenarioError::new_err(input.to_string());
    let value = error.value(py);
    let attributes = || -> PyResult<()> {
        value.setattr("file", &input.path)?;
        value.setattr("line", input.position.map(|p| p.line))?;
        value.setattr("column", input.position.map(|p| p.column))?;
        value.setattr("message", &input.message)?;
        value.setattr("expected", input.expected.as_deref())?;
        value.setattr("help", input.help.as_deref())?;
        Ok(())
    };
    match attributes() {
        Ok(()) => error,
        Err(e) => e,
    }
}

/// `SolveError` for `failure`.
pub fn solve_error(py: Python<'_>, failure: &SolveFailure) -> PyErr {
    let error = SolveError::new_err(failure.to_string());
    let value = error.value(py);
    let attributes = || -> PyResult<()> {
        value.setattr("message", &failure.message)?;
        value.setattr("time", failure.t)?;
        let state = PyDict::new(py);
        for (name, _, x) in &failure.state {
            state.set_item(name, x)?;
        }
        value.setattr("state", state)?;
        Ok(())
    };
    match attributes() {
        Ok(()) => error,
        Err(e) => e,
    }
}
