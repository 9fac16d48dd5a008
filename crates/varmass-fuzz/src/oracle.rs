//! What a case's outcome must satisfy, checked independently of the
//! library's own checks:
//!
//! - no panic;
//! - a refusal (an `InputError` in the error's chain, exit code 2) about the
//!   scenario file carries a position inside it: a line from 1 to the number
//!   of lines (the line after a final newline counts, for the end of the
//!   file) and a column from 1 to the line's characters plus one. A refusal
//!   about another file (a motor file, a drag CSV the mutated scenario names)
//!   is counted apart: its position is in that file;
//! - a run that succeeds (exit code 0) has finite times and finite states at
//!   its start, at every event and at its end, and, for the kinds built
//!   from the library's models (every kind but `ode`, whose variables are
//!   the user's), no mass below round-off: a state component named `m` or
//!   `m_...` is at least −1e-9 times the largest mass magnitude of the run;
//!   and it did not stop at the library's phase limit (10 000 phases, or
//!   events re-arming at one instant), which is no right answer.
//!   Diagnostics and a kind's report may hold NaN (a user's diagnostic may
//!   divide by zero); they are not checked.

use serde_json::Value;
use varmass_cli::error::{InputError, SolveFailure};
use varmass_cli::output::summary::Summary;
use varmass_cli::source::Source;

/// How a case ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Class {
    /// Exit code 0, and the result passed the checks.
    Ok,
    /// Exit code 2 with a position inside the scenario file.
    Refused,
    /// Exit code 2 about another file the scenario names.
    RefusedOtherFile,
    /// Exit code 1: a solve failure (time and state).
    SolverFailure,
    /// Exit code 1 for another reason (an output that could not be written,
    /// say): a finding only if it should have been a refusal.
    OtherFailure(String),
    /// A panic, with its message.
    Panic(String),
    /// A refusal of the scenario file without a position inside it.
    BadPosition(String),
    /// Exit code 0 with a non-finite time or state.
    NonFiniteOk(String),
    /// Exit code 0 with a mass below round-off.
    NegativeMass(String),
    /// Exit code 0 at the library's phase limit (10 000 phases, or events
    /// that keep re-arming at one instant): not a right answer.
    PhaseLimitOk(String),
}

impl Class {
    /// The tally's name of the class.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Refused => "refused (2)",
            Self::RefusedOtherFile => "refused, other file (2)",
            Self::SolverFailure => "solver failure (1)",
            Self::OtherFailure(_) => "other failure (1)",
            Self::Panic(_) => "panic",
            Self::BadPosition(_) => "bad position",
            Self::NonFiniteOk(_) => "non-finite ok",
            Self::NegativeMass(_) => "negative mass ok",
            Self::PhaseLimitOk(_) => "phase limit ok",
        }
    }

    /// Whether the class breaks the oracle (a finding).
    pub fn is_finding(&self) -> bool {
        matches!(
            self,
            Self::Panic(_)
                | Self::BadPosition(_)
                | Self::NonFiniteOk(_)
                | Self::NegativeMass(_)
                | Self::PhaseLimitOk(_)
        )
    }

    /// The detail of a finding or a failure, if any.
    pub fn detail(&self) -> Option<&str> {
        match self {
            Self::OtherFailure(s)
            | Self::Panic(s)
            | Self::BadPosition(s)
            | Self::NonFiniteOk(s)
            | Self::NegativeMass(s)
            | Self::PhaseLimitOk(s) => Some(s),
            _ => None,
        }
    }
}

/// The class of a failed case.
pub fn classify_error(source: &Source, error: &anyhow::Error) -> Class {
    if let Some(input) = error
        .chain()
        .find_map(|cause| cause.downcast_ref::<InputError>())
    {
        let ours = source.path.display().to_string();
        if input.path != ours {
            return Class::RefusedOtherFile;
        }
        return match input.position {
            None => Class::BadPosition(format!("no position: {input}")),
            Some(p) => match position_problem(&source.text, p.line, p.column) {
                Some(problem) => Class::BadPosition(format!("{problem}: {input}")),
                None => Class::Refused,
            },
        };
    }
    if error
        .chain()
        .any(|cause| cause.downcast_ref::<SolveFailure>().is_some())
    {
        return Class::SolverFailure;
    }
    Class::OtherFailure(format!("{error:#}"))
}

/// Why (line, column) is not a place in `text`, or `None` when it is.
pub fn position_problem(text: &str, line: usize, column: usize) -> Option<String> {
    let lines: Vec<&str> = text.split('\n').collect();
    if line == 0 || line > lines.len() {
        return Some(format!("line {line} outside 1..={}", lines.len()));
    }
    let characters = lines[line - 1].chars().count();
    if column == 0 || column > characters + 1 {
        return Some(format!(
            "column {column} outside 1..={} of line {line}",
            characters + 1
        ));
    }
    None
}

/// The class of a run that succeeded: [`Class::Ok`] when its summary
/// passes the checks.
pub fn classify_summary(summary: &Summary) -> Class {
    let json = match serde_json::to_value(summary) {
        Ok(json) => json,
        Err(e) => return Class::NonFiniteOk(format!("the summary does not serialize: {e}")),
    };
    let mut points: Vec<(String, &Value)> = Vec::new();
    if let Some(initial) = json.get("initial") {
        points.push(("initial".into(), initial));
    }
    if let Some(Value::Array(events)) = json.get("events") {
        for (k, event) in events.iter().enumerate() {
            let name = event.get("name").and_then(Value::as_str).unwrap_or("?");
            points.push((format!("event {k} ({name})"), event));
        }
    }
    if let Some(end) = json.get("final") {
        points.push(("final".into(), end));
    }
    let mut masses: Vec<(String, f64)> = Vec::new();
    let library_model = summary.kind != "ode";
    for (place, point) in &points {
        // serde_json writes NaN and infinities as null.
        if point.get("t").is_none_or(|t| t.as_f64().is_none()) {
            return Class::NonFiniteOk(format!("{place}: t is {:?}", point.get("t")));
        }
        let Some(Value::Object(state)) = point.get("state") else {
            return Class::NonFiniteOk(format!("{place}: no state"));
        };
        for (name, value) in state {
            let Some(x) = value.as_f64().filter(|x| x.is_finite()) else {
                return Class::NonFiniteOk(format!("{place}: {name} = {value}"));
            };
            if library_model && (name == "m" || name.starts_with("m_")) {
                masses.push((format!("{place}: {name}"), x));
            }
        }
    }
    let largest = masses.iter().fold(0.0_f64, |a, (_, m)| a.max(m.abs()));
    if let Some((place, m)) = masses.iter().find(|(_, m)| *m < -1e-9 * largest) {
        return Class::NegativeMass(format!("{place} = {m:e} (largest |m| {largest:e})"));
    }
    if summary.end.stop == "phase_limit" {
        return Class::PhaseLimitOk(format!(
            "stopped at the phase limit at t = {:e} s after {} events",
            summary.end.t,
            summary.events.len()
        ));
    }
    Class::Ok
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_inside_the_text_pass() {
        let text = "a = 1\nbé = 2\n";
        assert_eq!(position_problem(text, 1, 1), None);
        assert_eq!(position_problem(text, 2, 7), None);
        // The end of the file, after the final newline.
        assert_eq!(position_problem(text, 3, 1), None);
        assert!(position_problem(text, 2, 8).is_some());
        assert!(position_problem(text, 4, 1).is_some());
        assert!(position_problem(text, 0, 1).is_some());
        assert!(position_problem(text, 1, 0).is_some());
    }
}
