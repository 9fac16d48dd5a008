//! The table's columns: what one sample's run gives, flattened into named
//! cells, and the fixed set of columns the table has.
//!
//! A run's outputs, in order: `events` (the names of its events, `;`
//! between), `final.stop`; every event's time and state (`apogee.t`,
//! `apogee.x`; a second firing of the same name is `max_speed#2`); the
//! final time, state and diagnostics (`final.t`, `final.x`, `final.energy`,
//! the model's published quantities included); every number of the kind's
//! own report (`flight.apogee.height_m`, `flight.parachutes[0].open.t_s`);
//! the solver's counts (`stats.rhs_evals`, ...). The columns are those of
//! the nominal run (the file as written), with the time and state of every
//! event the model or the scenario names that the nominal run did not reach
//! ([`with_events`]): a sample's output that still has no column (a third
//! firing of an event the nominal run saw twice) is left out and counted,
//! and a column the sample does not have is empty.

use std::collections::HashMap;

use serde_json::Value;

use crate::output::summary::{Summary, Values};

/// One cell of the table.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Nothing (a failed sample, an event that did not happen).
    Empty,
    /// A number.
    Number(f64),
    /// Text (a failure's reason, the events' names, a chosen string).
    Text(String),
}

impl Cell {
    /// The number, or NaN.
    pub fn number(&self) -> f64 {
        match self {
            Cell::Number(v) => *v,
            _ => f64::NAN,
        }
    }
}

/// One output of a run: its name, unit and value.
pub type Output = (String, String, Cell);

/// `a`, `separator` and `b` as one string (what `format!` makes of them,
/// without its formatting machinery: a sample has ~370 names to make).
fn joined(a: &str, separator: char, b: &str) -> String {
    let mut name = String::with_capacity(a.len() + separator.len_utf8() + b.len());
    name.push_str(a);
    name.push(separator);
    name.push_str(b);
    name
}

/// A run's outputs, in the order of the module's list.
pub fn outputs(summary: &Summary) -> Vec<Output> {
    let unit = |name: &str| {
        summary
            .units
            .get(name)
            .and_then(Value::as_str)
            .unwrap_or("")
            .to_string()
    };
    let names: Vec<&str> = summary.events.iter().map(|e| e.name.as_str()).collect();
    let mut out: Vec<Output> = vec![
        ("events".into(), String::new(), Cell::Text(names.join(";"))),
        (
            "final.stop".into(),
            String::new(),
            Cell::Text(summary.end.stop.clone()),
        ),
    ];
    let mut seen: HashMap<&str, usize> = HashMap::new();
    let values = |prefix: &str, values: &Values, out: &mut Vec<Output>| {
        for (name, value) in values.iter() {
            // A non-finite value is an empty cell, as `null` in the JSON.
            let cell = if value.is_finite() {
                Cell::Number(value)
            } else {
                Cell::Empty
            };
            out.push((joined(prefix, '.', name), unit(name), cell));
        }
    };
    for event in &summary.events {
        let count = seen.entry(event.name.as_str()).or_insert(0);
        *count += 1;
        let prefix = match *count {
            1 => event.name.clone(),
            n => format!("{}#{n}", event.name),
        };
        out.push((joined(&prefix, '.', "t"), "s".into(), Cell::Number(event.t)));
        values(&prefix, &event.state, &mut out);
    }
    out.push(("final.t".into(), "s".into(), Cell::Number(summary.end.t)));
    values("final", &summary.end.state, &mut out);
    values("final", &summary.end.diagnostics, &mut out);
    for (name, value) in &summary.report {
        leaves(name, value, &mut out);
    }
    for (name, count) in [
        ("rhs_evals", summary.stats.rhs_evals),
        ("steps_accepted", summary.stats.steps_accepted),
        ("steps_rejected", summary.stats.steps_rejected),
    ] {
        out.push((
            format!("stats.{name}"),
            String::new(),
            Cell::Number(count as f64),
        ));
    }
    out
}

/// `outputs` (the nominal run's) with columns for the events it did not
/// reach among `events` (the model's and the scenario's, by name): each
/// one's time and state, empty, before the final state, so that a sample
/// that reaches one has its columns.
pub fn with_events(
    mut outputs: Vec<Output>,
    events: &[String],
    variables: &[varmass::model::QuantitySpec],
) -> Vec<Output> {
    let at = outputs
        .iter()
        .position(|(name, _, _)| name == "final.t")
        .unwrap_or(outputs.len());
    let mut added = Vec::new();
    for event in events {
        let time = format!("{event}.t");
        if outputs.iter().any(|(name, _, _)| *name == time)
            || added.iter().any(|(name, _, _): &Output| *name == time)
        {
            continue;
        }
        added.push((time, "s".to_string(), Cell::Empty));
        for q in variables {
            added.push((format!("{event}.{}", q.name), q.unit.clone(), Cell::Empty));
        }
    }
    outputs.splice(at..at, added);
    outputs
}

/// The numbers under `value`, by path.
fn leaves(path: &str, value: &Value, out: &mut Vec<Output>) {
    match value {
        Value::Number(n) => {
            if let Some(v) = n.as_f64() {
                out.push((path.to_string(), String::new(), Cell::Number(v)));
            }
        }
        Value::Object(map) => {
            for (key, child) in map {
                leaves(&joined(path, '.', key), child, out);
            }
        }
        Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                leaves(&format!("{path}[{i}]"), child, out);
            }
        }
        _ => {}
    }
}

/// The table's output columns.
#[derive(Debug, Clone, Default)]
pub struct Columns {
    /// Name and unit of each, in order.
    pub list: Vec<(String, String)>,
    /// Whether each holds numbers (not text).
    pub numeric: Vec<bool>,
    index: HashMap<String, usize>,
}

impl Columns {
    /// The columns of the nominal run's outputs.
    pub fn from_nominal(outputs: &[Output]) -> Self {
        let mut columns = Self::default();
        for (name, unit, cell) in outputs {
            if columns.index.contains_key(name) {
                continue;
            }
            columns.index.insert(name.clone(), columns.list.len());
            columns.list.push((name.clone(), unit.clone()));
            columns.numeric.push(!matches!(cell, Cell::Text(_)));
        }
        columns
    }

    /// Number of columns.
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// `outputs` laid out in the columns; the names that have no column.
    ///
    /// A sample's outputs come in the columns' order but for the columns
    /// it lacks, so each name is first compared with the column after the
    /// last one placed, and looked up only when it is not that one (the
    /// names of the columns are distinct: the same column either way).
    pub fn place(&self, outputs: Vec<Output>) -> (Vec<Cell>, Vec<String>) {
        let mut cells: Vec<Cell> = std::iter::repeat_with(|| Cell::Empty)
            .take(self.list.len())
            .collect();
        let mut unlisted = Vec::new();
        let mut next = 0;
        for (name, _, cell) in outputs {
            let column = match self.list.get(next) {
                Some((column, _)) if *column == name => Some(next),
                _ => self.index.get(&name).copied(),
            };
            match column {
                Some(i) => {
                    cells[i] = cell;
                    next = i + 1;
                }
                None => unlisted.push(name),
            }
        }
        (cells, unlisted)
    }
}
