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

use crate::output::summary::{Summary, Values};
use crate::simulation::Simulation;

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

/// Where a run's outputs go, one at a time, in the order of the module's
/// list: the nominal run's into a `Vec<Output>` (the columns are made from
/// it), a sample's straight into the table's cells ([`Placing`]), so that
/// a sample makes no string for the ~370 names it has.
pub trait OutputSink {
    /// One output: its name (in a buffer the walk reuses), its unit (asked
    /// for only by a sink that keeps it) and its cell.
    fn output<'u>(&mut self, name: &str, unit: impl FnOnce() -> &'u str, cell: Cell);
}

impl OutputSink for Vec<Output> {
    fn output<'u>(&mut self, name: &str, unit: impl FnOnce() -> &'u str, cell: Cell) {
        self.push((name.to_string(), unit().to_string(), cell));
    }
}

/// Hands a run's outputs to `sink`, in the order of the module's list: the
/// `summary` of the run of `simulation` (the kind's report's numbers are
/// its [`report_numbers`](Simulation::report_numbers)), the unit of a
/// state variable or a quantity by `unit_of` its name (the recorder's,
/// [`Recorder::unit`](crate::record::Recorder::unit)).
pub fn write_outputs<'u>(
    summary: &Summary,
    simulation: &dyn Simulation,
    unit_of: impl Fn(&str) -> &'u str,
    sink: &mut impl OutputSink,
) {
    let names: Vec<&str> = summary.events.iter().map(|e| e.name.as_str()).collect();
    sink.output("events", || "", Cell::Text(names.join(";")));
    sink.output("final.stop", || "", Cell::Text(summary.end.stop.clone()));
    // The name being written: a prefix (`apogee`, `max_speed#2`, `final`)
    // and what follows it, truncated back to the prefix for the next one.
    let mut name = String::new();
    let values = |name: &mut String, values: &Values, sink: &mut _| {
        let prefix = name.len();
        for (quantity, value) in values.iter() {
            // A non-finite value is an empty cell, as `null` in the JSON.
            let cell = if value.is_finite() {
                Cell::Number(value)
            } else {
                Cell::Empty
            };
            name.push('.');
            name.push_str(quantity);
            OutputSink::output(sink, name, || unit_of(quantity), cell);
            name.truncate(prefix);
        }
    };
    let mut seen: HashMap<&str, usize> = HashMap::new();
    for event in &summary.events {
        let count = seen.entry(event.name.as_str()).or_insert(0);
        *count += 1;
        name.clear();
        name.push_str(&event.name);
        if *count > 1 {
            name.push('#');
            name.push_str(&count.to_string());
        }
        let prefix = name.len();
        name.push_str(".t");
        sink.output(&name, || "s", Cell::Number(event.t));
        name.truncate(prefix);
        values(&mut name, &event.state, sink);
    }
    sink.output("final.t", || "s", Cell::Number(summary.end.t));
    name.clear();
    name.push_str("final");
    values(&mut name, &summary.end.state, sink);
    values(&mut name, &summary.end.diagnostics, sink);
    simulation.report_numbers(&mut |path, value| sink.output(path, || "", Cell::Number(value)));
    for (key, count) in [
        ("stats.rhs_evals", summary.stats.rhs_evals),
        ("stats.steps_accepted", summary.stats.steps_accepted),
        ("stats.steps_rejected", summary.stats.steps_rejected),
    ] {
        sink.output(key, || "", Cell::Number(count as f64));
    }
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
    pub fn place(&self, outputs: Vec<Output>) -> (Vec<Cell>, Vec<String>) {
        let mut placing = self.placing();
        for (name, _, cell) in outputs {
            placing.output(&name, || "", cell);
        }
        placing.finish()
    }

    /// A sink that lays outputs out in the columns as they come.
    pub fn placing(&self) -> Placing<'_> {
        Placing {
            columns: self,
            cells: vec![Cell::Empty; self.list.len()],
            unlisted: Vec::new(),
            next: 0,
        }
    }
}

/// Outputs laid out in the table's columns as they come ([`Columns::placing`]).
///
/// A sample's outputs come in the columns' order but for the columns it
/// lacks, so each name is first compared with the column after the last
/// one placed, and looked up only when it is not that one (the names of
/// the columns are distinct: the same column either way).
#[derive(Debug)]
pub struct Placing<'c> {
    columns: &'c Columns,
    cells: Vec<Cell>,
    unlisted: Vec<String>,
    next: usize,
}

impl Placing<'_> {
    /// The cells, and the names that have no column.
    pub fn finish(self) -> (Vec<Cell>, Vec<String>) {
        (self.cells, self.unlisted)
    }
}

impl OutputSink for Placing<'_> {
    fn output<'u>(&mut self, name: &str, _unit: impl FnOnce() -> &'u str, cell: Cell) {
        let column = match self.columns.list.get(self.next) {
            Some((column, _)) if column == name => Some(self.next),
            _ => self.columns.index.get(name).copied(),
        };
        match column {
            Some(i) => {
                self.cells[i] = cell;
                self.next = i + 1;
            }
            None => self.unlisted.push(name.to_string()),
        }
    }
}
