//! The summary of a run: `summary.json` and `varmass run --json` (a stable
//! contract, documented in `docs/scenarios.md`), and the short text that
//! `varmass run` prints.
//!
//! ```json
//! { "scenario": "...", "kind": "ode",
//!   "units": { "t": "s", "x": "m", ... },
//!   "initial": { "t": 0.0, "state": { ... } },
//!   "events": [ { "name": "apogee", "t": 27.7, "state": { "x": ..., "v": ... } } ],
//!   "final": { "t": ..., "stop": "apogee", "state": { ... } },
//!   "stats": { "rhs_evals": ..., "steps_accepted": ..., "steps_rejected": ... },
//!   "flight": { ... },                         # a kind's own summary, if any
//!   "warnings": [ "..." ],                     # only when there are any
//!   "notes": [ "..." ] }                       # only when there are any
//! ```
//! State keys are the model's variable names, in state order; events are
//! in time order; `diagnostics` objects appear beside `state` when the
//! scenario defines diagnostics.

use serde::Serialize;
use serde_json::{Map, Value};
use varmass::integrate::Stats;

use crate::number::format_rounded;

/// Significant digits of the text summary (the JSON has every digit).
pub const TEXT_DIGITS: usize = 10;
use varmass::model::QuantitySpec as Quantity;

/// Values by name, in order, kept as numbers: the text summary prints a
/// non-finite value as it is (`inf`, `-inf`, `NaN`, as the CSV does), and
/// the JSON writes it as `null` (JSON has no non-finite numbers).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Values(Vec<(String, f64)>);

impl Values {
    /// No values.
    pub fn new() -> Self {
        Self::default()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The value named `name`.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.iter()
            .find_map(|(n, value)| (n == name).then_some(value))
    }

    /// The names and values, in order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, f64)> {
        self.0.iter().map(|(name, value)| (name.as_str(), *value))
    }
}

impl FromIterator<(String, f64)> for Values {
    fn from_iter<I: IntoIterator<Item = (String, f64)>>(iter: I) -> Self {
        Self(iter.into_iter().collect())
    }
}

impl Serialize for Values {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap as _;
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (name, value) in &self.0 {
            // serde_json writes a non-finite f64 as `null`.
            map.serialize_entry(name, value)?;
        }
        map.end()
    }
}

/// The whole summary.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Scenario kind.
    pub kind: String,
    /// Unit of `t`, of every state variable and of every diagnostic.
    pub units: Map<String, Value>,
    /// The start of the run: its time, state and diagnostics, as an event
    /// record without a name (absent only if the run delivered no sample).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial: Option<InitialEntry>,
    /// Events, in time order.
    pub events: Vec<EventEntry>,
    /// The end of the run.
    #[serde(rename = "final")]
    pub end: FinalEntry,
    /// Solver counters.
    pub stats: StatsEntry,
    /// Remarks on the run for its reader (propellant left at burnout, say);
    /// absent when there are none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    /// The actions events ran, in order; absent when there were none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub actions: Vec<ActionEntry>,
    /// The kind's own summary under its name (`"flight": { ... }`); absent
    /// when the kind has none.
    #[serde(flatten)]
    pub report: Map<String, Value>,
    /// Its lines in the text summary.
    #[serde(skip)]
    pub report_text: Vec<String>,
    /// What the reader should look at (a negative stability margin at rail
    /// exit, a parachute that never opened); absent when there is nothing.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// Quantities the text summary leaves out (they are in the JSON and the
    /// CSV): the model's many published quantities beyond its classic few.
    #[serde(skip)]
    pub text_hidden: Vec<String>,
}

/// A kind's own summary of a run ([`Simulation::report`](crate::simulation::Simulation::report)).
#[derive(Debug, Clone, PartialEq)]
pub struct KindReport {
    /// Its key in `summary.json` (`flight`).
    pub name: String,
    /// Its JSON value.
    pub json: Value,
    /// Its lines in the text summary, under `name:`.
    pub text: Vec<String>,
    /// Warnings for the reader.
    pub warnings: Vec<String>,
}

/// One action that an event ran.
#[derive(Debug, Clone, Serialize)]
pub struct ActionEntry {
    /// The event.
    pub event: String,
    /// When, s.
    pub t: f64,
    /// What it did.
    pub action: String,
}

/// One event.
#[derive(Debug, Clone, Serialize)]
pub struct EventEntry {
    /// Its name.
    pub name: String,
    /// Its time, s.
    pub t: f64,
    /// The state there.
    pub state: Values,
    /// The diagnostics there (absent when the scenario has none).
    #[serde(skip_serializing_if = "Values::is_empty")]
    pub diagnostics: Values,
}

/// The start of the run.
#[derive(Debug, Clone, Serialize)]
pub struct InitialEntry {
    /// Initial time, s.
    pub t: f64,
    /// The initial state.
    pub state: Values,
    /// The diagnostics there (absent when the scenario has none).
    #[serde(skip_serializing_if = "Values::is_empty")]
    pub diagnostics: Values,
}

/// The end of the run.
#[derive(Debug, Clone, Serialize)]
pub struct FinalEntry {
    /// Final time, s.
    pub t: f64,
    /// `"end_time"`, or the name of the terminal event.
    pub stop: String,
    /// The final state.
    pub state: Values,
    /// The diagnostics there (absent when the scenario has none).
    #[serde(skip_serializing_if = "Values::is_empty")]
    pub diagnostics: Values,
}

/// Solver counters over the whole run.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct StatsEntry {
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// Accepted steps.
    pub steps_accepted: u64,
    /// Rejected steps.
    pub steps_rejected: u64,
}

impl From<Stats> for StatsEntry {
    fn from(s: Stats) -> Self {
        Self {
            rhs_evals: s.rhs_evals,
            steps_accepted: s.steps_accepted,
            steps_rejected: s.steps_rejected,
        }
    }
}

/// Pairs names with values, in order.
pub fn values(quantities: &[Quantity], values: &[f64]) -> Values {
    quantities
        .iter()
        .zip(values)
        .map(|(q, v)| (q.name.clone(), *v))
        .collect()
}

/// The units object: `t`, then each quantity.
pub fn units<'q>(quantities: impl IntoIterator<Item = &'q Quantity>) -> Map<String, Value> {
    std::iter::once(("t".to_string(), Value::String("s".into())))
        .chain(
            quantities
                .into_iter()
                .map(|q| (q.name.clone(), Value::String(q.unit.clone()))),
        )
        .collect()
}

impl Summary {
    /// The JSON text, pretty-printed.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// `values` without the quantities the text leaves out.
    fn shown(&self, values: &Values) -> Values {
        values
            .iter()
            .filter(|(name, _)| !self.text_hidden.iter().any(|hidden| hidden == name))
            .map(|(name, v)| (name.to_string(), v))
            .collect()
    }

    /// The text `varmass run` prints.
    pub fn to_text(&self) -> String {
        let unit_of = |name: &str| {
            self.units
                .get(name)
                .and_then(Value::as_str)
                .filter(|u| !u.is_empty())
                .map_or(String::new(), |u| format!(" {u}"))
        };
        let show = |values: &Values| -> String {
            values
                .iter()
                .map(|(name, v)| {
                    let text = format_rounded(v, TEXT_DIGITS);
                    format!("{name} = {text}{}", unit_of(name))
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut out = format!("scenario: {} ({})\n", self.scenario, self.kind);
        if self.events.is_empty() {
            out.push_str("events: none\n");
        } else {
            out.push_str("events:\n");
            let width = self.events.iter().map(|e| e.name.len()).max().unwrap_or(0);
            for e in &self.events {
                out.push_str(&format!(
                    "  {:<width$}  t = {} s: {}",
                    e.name,
                    format_rounded(e.t, TEXT_DIGITS),
                    show(&e.state)
                ));
                let shown = self.shown(&e.diagnostics);
                if !shown.is_empty() {
                    out.push_str(&format!("; {}", show(&shown)));
                }
                out.push('\n');
            }
        }
        if !self.actions.is_empty() {
            out.push_str("actions:\n");
            for a in &self.actions {
                out.push_str(&format!(
                    "  t = {} s, {}: {}\n",
                    format_rounded(a.t, TEXT_DIGITS),
                    a.event,
                    a.action
                ));
            }
        }
        out.push_str(&format!(
            "final ({}): t = {} s: {}",
            self.end.stop,
            format_rounded(self.end.t, TEXT_DIGITS),
            show(&self.end.state)
        ));
        let shown = self.shown(&self.end.diagnostics);
        if !shown.is_empty() {
            out.push_str(&format!("; {}", show(&shown)));
        }
        out.push_str(&format!(
            "\nsolver: {} right-hand-side evaluations, {} steps accepted, {} rejected\n",
            self.stats.rhs_evals, self.stats.steps_accepted, self.stats.steps_rejected
        ));
        if let Some(name) = self.report.keys().next() {
            out.push_str(&format!("{name}:\n"));
            for line in &self.report_text {
                out.push_str(&format!("  {line}\n"));
            }
        }
        for warning in &self.warnings {
            out.push_str(&format!("warning: {warning}\n"));
        }
        for note in &self.notes {
            out.push_str(&format!("note: {note}\n"));
        }
        out
    }
}
