//! The command line's reader and runner in-process, for programs that
//! embed them (the Python bindings, `crates/varmass-py`): a scenario's text
//! with some of its values replaced ([`with_overrides`]), a run that keeps
//! its trajectory in memory instead of writing files ([`run`]), and what
//! `varmass check` says of a scenario, as JSON ([`describe`]).
//!
//! Everything goes through the same reader, kinds, recorder and summary as
//! `varmass run`, so a run here gives the numbers of the command line to
//! the last digit.

use anyhow::Result;
use serde_json::{json, Value as Json};
use toml::de::DeValue;

use crate::cli::Tolerances;
use crate::commands::run_settings;
use crate::dispersion::keys;
use crate::error::InputError;
use crate::kinds;
use crate::monte_carlo::sample::toml_number;
use crate::output::summary::Summary;
use crate::progress::Progress;
use crate::record::Recorder;
use crate::scenario::reader;
use crate::scenario::Scenario;
use crate::simulation::Quantity;
use crate::source::Source;

/// A value that replaces one written in a scenario file.
#[derive(Debug, Clone, PartialEq)]
pub enum Override {
    /// A number, written with every digit (as a TOML float).
    Number(f64),
    /// An integer.
    Integer(i64),
    /// A boolean.
    Boolean(bool),
    /// A string (a formula, a name, a file), written as a TOML string.
    Text(String),
}

impl Override {
    /// The value as TOML text.
    fn toml(&self) -> String {
        match self {
            Self::Number(x) => toml_number(*x),
            Self::Integer(i) => i.to_string(),
            Self::Boolean(b) => b.to_string(),
            // A JSON string is a TOML basic string: the same escapes
            // (`\"`, `\\`, `\n`, `\uXXXX`).
            Self::Text(s) => Json::String(s.clone()).to_string(),
        }
    }
}

/// `source` with the value at each dotted key (`parameters.thrust`,
/// `rocket.stages[0].dry_mass`, the keys of `[[dispersion]]`) replaced by
/// its override. A key must name a value written in the file; one that
/// does not is refused with the nearest existing key suggested, and so is a
/// key given twice. The new text is not checked here: reading it does, and
/// places its refusals at the value's line in the file.
pub fn with_overrides(
    source: &Source,
    overrides: &[(String, Override)],
) -> Result<Source, InputError> {
    if overrides.is_empty() {
        return Ok(source.clone());
    }
    let root = reader::parse(source)?;
    let top = kinds::top_table(source, &root)?;
    let mut targets = Vec::with_capacity(overrides.len());
    let mut paths: Vec<String> = Vec::with_capacity(overrides.len());
    for (key, _) in overrides {
        let node = keys::find(&top, key).map_err(|miss| {
            InputError::without_position(
                &source.path,
                format!("override `{key}`: {}", miss.message),
            )
            .expected(miss.expected)
            .maybe_help(miss.help)
        })?;
        if matches!(node.value, DeValue::Table(_) | DeValue::Array(_)) {
            return Err(InputError::without_position(
                &source.path,
                format!(
                    "override `{key}`: `{}` is {}, not one value",
                    node.path,
                    reader::type_name(node.value)
                ),
            )
            .expected("a key of a number, a string or a boolean"));
        }
        if paths.contains(&node.path) {
            return Err(InputError::without_position(
                &source.path,
                format!("override `{key}`: `{}` is overridden twice", node.path),
            )
            .expected("each value overridden once"));
        }
        paths.push(node.path.clone());
        targets.push(node.span.clone());
    }
    let mut order: Vec<usize> = (0..targets.len()).collect();
    order.sort_by_key(|&i| targets[i].start);
    let mut text = String::with_capacity(source.text.len());
    let mut at = 0;
    for i in order {
        text.push_str(&source.text[at..targets[i].start]);
        text.push_str(&overrides[i].1.toml());
        at = targets[i].end;
    }
    text.push_str(&source.text[at..]);
    Ok(Source::new(source.path.clone(), text))
}

/// A finished run, as `varmass run` would report it.
#[derive(Debug, Clone)]
pub struct Run {
    /// The summary (`summary.json`).
    pub summary: Summary,
    /// The trajectory's columns after `t` (those of `trajectory.csv`).
    pub columns: Vec<Quantity>,
    /// The trajectory, row after row: `t`, then one value per column
    /// (empty when it was not asked for).
    pub rows: Vec<f64>,
}

/// Reads `source` (bad input: an [`InputError`] in the chain) and runs it
/// as `varmass run` does, with the command line's tolerance overrides;
/// with `trajectory`, keeps its samples in memory (the rows of
/// `trajectory.csv`). A failed solve is a
/// [`SolveFailure`](crate::error::SolveFailure) in the error's chain.
pub fn run(source: &Source, tolerances: Tolerances, trajectory: bool) -> Result<Run> {
    let mut scenario = kinds::load_source(source)?;
    run_scenario(&mut scenario, tolerances, trajectory)
}

/// Runs a scenario already read (see [`run`]).
pub fn run_scenario(
    scenario: &mut Scenario,
    tolerances: Tolerances,
    trajectory: bool,
) -> Result<Run> {
    let settings = run_settings(scenario, tolerances);
    let progress = Progress::new(scenario.simulation.span(), false);
    let mut recorder = Recorder::new(scenario, None, progress)?;
    if trajectory {
        recorder.keep_in_memory();
    }
    let end = scenario
        .simulation
        .run(&settings, &scenario.events, &mut recorder)?;
    recorder.end_trajectory(&end);
    let summary = recorder.summary(scenario, &end);
    Ok(Run {
        summary,
        columns: recorder.columns(),
        rows: recorder.take_memory().unwrap_or_default(),
    })
}

/// What `varmass check` reports of a scenario that reads, as JSON: its
/// name, kind, state variables with their units, the quantities its
/// trajectory holds, its time span and its events.
pub fn describe(scenario: &Scenario) -> Json {
    let variables: Vec<Json> = scenario
        .simulation
        .variables()
        .iter()
        .map(|q| json!({ "name": q.name, "unit": q.unit }))
        .collect();
    let quantities: Vec<Json> = scenario
        .simulation
        .quantities()
        .iter()
        .chain(scenario.diagnostics.list.iter().map(|d| &d.quantity))
        .map(|q| json!({ "name": q.name, "unit": q.unit }))
        .collect();
    let (t0, t_end) = scenario.simulation.span();
    let mut events = scenario.simulation.event_names();
    events.extend(scenario.events.events.iter().map(|e| e.name.clone()));
    json!({
        "name": scenario.name,
        "kind": scenario.simulation.kind(),
        "variables": variables,
        "quantities": quantities,
        "span_s": [t0, t_end],
        "events": events,
    })
}
