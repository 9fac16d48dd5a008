//! The statistics of a Monte Carlo run: every numeric input and output's
//! mean, standard deviation, standard error of the mean, extremes and
//! percentiles 1, 5, 50, 95, 99 (the library's
//! [`Statistics`](varmass::dispersion::Statistics): Welford in sample-index
//! order, type-7 percentiles), as `mc_summary.json` and as text.
//!
//! Inputs count every sample run (a failed sample drew its values too);
//! outputs count the samples that succeeded and have the output (an event
//! that a sample did not reach is missing from it). Nothing in the summary
//! depends on the thread count or the timing, so the same seed gives the
//! same file.

use anyhow::{Context as _, Result};
use serde_json::{json, Map, Value};
use varmass::dispersion::{Statistics, PERCENTILES};

use crate::dispersion::Entry;
use crate::monte_carlo::column_store::ColumnStore;
use crate::monte_carlo::columns::{Cell, Columns};
use crate::monte_carlo::sample::SampleRow;
use crate::number::format_rounded;

/// The summary's file name.
pub const SUMMARY_FILE: &str = "mc_summary.json";

/// The value of `kind` in `mc_summary.json`.
pub const KIND: &str = "monte_carlo";

/// What failed when the values' temporary files did.
const SPILL: &str = "cannot keep the samples' values in a temporary file";

/// Most failures the summary lists one by one (all are counted).
pub const LISTED_FAILURES: usize = 1000;

/// One input column: the entry that draws it, as the summary shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct InputColumn {
    /// The entry's key.
    pub key: String,
    /// Its distribution's name.
    pub distribution: String,
    /// Its parameters in words.
    pub parameters: String,
    /// Whether its values are numbers.
    pub numeric: bool,
}

impl InputColumn {
    /// The input columns of `entries`.
    pub fn of(entries: &[Entry]) -> Vec<Self> {
        entries
            .iter()
            .map(|e| Self {
                key: e.key.clone(),
                distribution: e.distribution.to_string(),
                parameters: e.parameters.clone(),
                numeric: e.numeric,
            })
            .collect()
    }
}

/// Gathers the rows, in index order.
#[derive(Debug)]
pub struct Tally {
    /// Each input's values, by sample (columns `0..inputs`), then each
    /// output's over the samples that succeeded.
    values: ColumnStore,
    /// Number of inputs.
    inputs: usize,
    /// The nominal run's outputs.
    nominal: Vec<Cell>,
    /// Samples run.
    pub completed: u64,
    /// Samples that failed.
    pub failed: u64,
    failures: Vec<(u64, String)>,
    /// Samples that had outputs without a column, and the first such names.
    unlisted_samples: u64,
    unlisted_names: Vec<String>,
}

impl Tally {
    /// A tally for `inputs` and `columns`, beside the nominal run's cells.
    pub fn new(inputs: &[InputColumn], columns: &Columns, nominal: Vec<Cell>) -> Self {
        Self {
            values: ColumnStore::new(inputs.len() + columns.len()),
            inputs: inputs.len(),
            nominal,
            completed: 0,
            failed: 0,
            failures: Vec::new(),
            unlisted_samples: 0,
            unlisted_names: Vec::new(),
        }
    }

    /// Adds the next row (rows come in index order); an error is that of
    /// the values' temporary files.
    pub fn add(&mut self, row: &SampleRow) -> Result<()> {
        self.completed += 1;
        // NaN (an empty cell, a text) is left out, as the statistics leave it.
        for (column, cell) in row.inputs.iter().enumerate() {
            let value = cell.number();
            if !value.is_nan() {
                self.values.push(column, value).context(SPILL)?;
            }
        }
        if let Some(reason) = &row.failure {
            self.failed += 1;
            if self.failures.len() < LISTED_FAILURES {
                self.failures.push((row.index, reason.clone()));
            }
            return Ok(());
        }
        for (column, cell) in row.outputs.iter().enumerate() {
            let value = cell.number();
            if !value.is_nan() {
                self.values
                    .push(self.inputs + column, value)
                    .context(SPILL)?;
            }
        }
        if !row.unlisted.is_empty() {
            self.add_unlisted(1, &row.unlisted);
        }
        Ok(())
    }

    /// Counts `samples` more samples with outputs that have no column,
    /// `names` among them (in index order).
    pub fn add_unlisted(&mut self, samples: u64, names: &[String]) {
        self.unlisted_samples += samples;
        for name in names {
            if self.unlisted_names.len() < LISTED_UNLISTED && !self.unlisted_names.contains(name) {
                self.unlisted_names.push(name.clone());
            }
        }
    }

    /// The samples with outputs that have no column, and the first
    /// [`LISTED_UNLISTED`] such names.
    pub fn unlisted(&self) -> (u64, &[String]) {
        (self.unlisted_samples, &self.unlisted_names)
    }
}

/// Most names of outputs without a column that the summary lists (the
/// first ones in index order; a merge of shards keeps the same ones, since
/// each shard keeps its first as many).
pub const LISTED_UNLISTED: usize = 5;

/// What the summary says of the run around its statistics.
#[derive(Debug, Clone)]
pub struct RunFacts {
    /// The scenario's name and kind.
    pub scenario: String,
    /// Its kind.
    pub scenario_kind: String,
    /// The file, as the user named it.
    pub file: String,
    /// The seed.
    pub seed: u64,
    /// Samples asked for.
    pub samples: u64,
    /// Whether the run was interrupted before all were done.
    pub interrupted: bool,
    /// The first sample's index (0, or a shard's first).
    pub first: u64,
    /// Samples this run was to run (`samples`, or a shard's part).
    pub planned: u64,
    /// The version of varmass that ran it.
    pub version: String,
    /// The hash of the scenario file's text ([`crate::monte_carlo::shard::fingerprint`]).
    pub scenario_hash: String,
    /// The command line's `--rtol` and `--atol`, if given.
    pub tolerance_overrides: (Option<f64>, Option<f64>),
    /// The stop rule and how it ended, if there was one.
    pub stop_rule: Option<Value>,
    /// The shard (its place and what a merge needs), for `--shard`.
    pub shard: Option<Value>,
    /// Notes beside those of the tally.
    pub notes: Vec<String>,
}

fn number(v: f64) -> Value {
    serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number)
}

fn statistics_json(stats: &Statistics) -> Map<String, Value> {
    let mut map = Map::new();
    map.insert("count".into(), json!(stats.count));
    map.insert("mean".into(), number(stats.mean));
    map.insert("sd".into(), number(stats.sd));
    map.insert("standard_error".into(), number(stats.standard_error));
    map.insert("min".into(), number(stats.min));
    map.insert("max".into(), number(stats.max));
    for (p, v) in PERCENTILES.iter().zip(stats.percentiles) {
        map.insert(format!("p{p}"), number(v));
    }
    map
}

/// The summary, built once the rows are in.
#[derive(Debug, Clone)]
pub struct McSummary {
    /// `mc_summary.json`'s content.
    pub json: Value,
    /// The text `varmass mc` prints.
    pub text: String,
}

/// The statistics of one line of the text: name, unit, statistics.
type Line = (String, String, Option<Statistics>);

impl Tally {
    /// The summary of the run.
    pub fn summary(
        &mut self,
        facts: &RunFacts,
        entries: &[InputColumn],
        columns: &Columns,
    ) -> Result<McSummary> {
        let mut inputs = Vec::new();
        let mut lines_in: Vec<Line> = Vec::new();
        for (column, entry) in entries.iter().enumerate() {
            let stats = if entry.numeric {
                self.values.statistics(column).context(SPILL)?
            } else {
                None
            };
            let mut item = Map::new();
            item.insert("key".into(), json!(entry.key));
            item.insert("distribution".into(), json!(entry.distribution));
            item.insert("parameters".into(), json!(entry.parameters));
            if let Some(s) = &stats {
                item.insert("statistics".into(), Value::Object(statistics_json(s)));
            }
            inputs.push(Value::Object(item));
            lines_in.push((
                format!(
                    "{} ({} {})",
                    entry.key, entry.distribution, entry.parameters
                ),
                String::new(),
                stats,
            ));
        }
        let mut outputs = Map::new();
        let mut lines_out: Vec<Line> = Vec::new();
        for (i, (name, unit)) in columns.list.iter().enumerate() {
            if !columns.numeric[i] {
                continue;
            }
            let stats = self.values.statistics(self.inputs + i).context(SPILL)?;
            let mut item = Map::new();
            item.insert("unit".into(), json!(unit));
            item.insert(
                "nominal".into(),
                number(self.nominal.get(i).map_or(f64::NAN, Cell::number)),
            );
            match &stats {
                Some(s) => item.extend(statistics_json(s)),
                None => {
                    item.insert("count".into(), json!(0));
                }
            }
            outputs.insert(name.clone(), Value::Object(item));
            if shown_in_text(name) {
                lines_out.push((name.clone(), unit.clone(), stats));
            }
        }
        let mut notes = Vec::new();
        if self.unlisted_samples > 0 {
            notes.push(format!(
                "{} samples had outputs that the nominal run does not (such as `{}`): they are not in the table",
                self.unlisted_samples,
                self.unlisted_names.join("`, `")
            ));
        }
        if facts.interrupted {
            notes.push(format!(
                "interrupted: {} of {} samples ran (samples {} to {}), and are kept",
                self.completed,
                facts.planned,
                facts.first,
                (facts.first + self.completed).saturating_sub(1)
            ));
        }
        notes.extend(facts.notes.iter().cloned());
        let json = json!({
            "kind": KIND,
            "scenario": facts.scenario,
            "scenario_kind": facts.scenario_kind,
            "file": facts.file,
            "seed": facts.seed,
            "samples": facts.samples,
            "varmass_version": facts.version,
            "scenario_hash": facts.scenario_hash,
            "tolerance_overrides": {
                "rtol": facts.tolerance_overrides.0,
                "atol": facts.tolerance_overrides.1,
            },
            "completed": self.completed,
            "succeeded": self.completed - self.failed,
            "failed": self.failed,
            "interrupted": facts.interrupted,
            "percentiles": PERCENTILES,
            "percentile_rule": "linear between order statistics (type 7): h = (n - 1) p / 100, x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h])",
            "inputs": inputs,
            "outputs": outputs,
            "failures": self.failures.iter().map(|(k, r)| json!({"sample": k, "reason": r})).collect::<Vec<_>>(),
            "notes": notes,
        });
        let mut json = json;
        if let Value::Object(map) = &mut json {
            if let Some(rule) = &facts.stop_rule {
                map.insert("stop_rule".into(), rule.clone());
            }
            if let Some(shard) = &facts.shard {
                map.insert("shard".into(), shard.clone());
            }
        }
        let mut text = format!(
            "monte carlo: \"{}\" ({}), seed {}: {} samples, {} succeeded, {} failed\n",
            facts.scenario,
            facts.scenario_kind,
            facts.seed,
            self.completed,
            self.completed - self.failed,
            self.failed
        );
        text.push_str(&table_text("inputs", &lines_in));
        text.push_str(&table_text("outputs", &lines_out));
        for (k, reason) in self.failures.iter().take(5) {
            text.push_str(&format!("failed: sample {k}: {reason}\n"));
        }
        if self.failed > 5 {
            text.push_str(&format!(
                "failed: ... and {} more (see {SUMMARY_FILE})\n",
                self.failed - 5
            ));
        }
        for note in &notes {
            text.push_str(&format!("note: {note}\n"));
        }
        Ok(McSummary { json, text })
    }
}

/// Whether the text shows output `name`: event times, the final time and
/// state, and the kind's report (the JSON has every output).
fn shown_in_text(name: &str) -> bool {
    !name.starts_with("stats.")
}

/// Significant digits of the text's statistics.
const DIGITS: usize = 7;

fn table_text(title: &str, lines: &[Line]) -> String {
    if lines.is_empty() {
        return String::new();
    }
    let label = |(name, unit, _): &Line| crate::output::labelled(name, unit);
    let width = lines
        .iter()
        .map(|l| label(l).chars().count())
        .max()
        .unwrap_or(0);
    let mut out = format!(
        "{title}:\n  {:<width$}  {:>13}  {:>13}  {:>13}  {:>13}  {:>13}  {:>13}  {:>13}  {:>13}\n",
        "", "mean", "sd", "sem", "p1", "p5", "p50", "p95", "p99"
    );
    for line in lines {
        let cells: Vec<String> = match &line.2 {
            Some(s) => [s.mean, s.sd, s.standard_error]
                .into_iter()
                .chain(s.percentiles)
                .map(|v| {
                    if v.is_nan() {
                        "-".to_string()
                    } else {
                        format_rounded(v, DIGITS)
                    }
                })
                .collect(),
            None => vec!["-".to_string(); 8],
        };
        out.push_str(&format!("  {:<width$}", label(line)));
        for c in cells {
            out.push_str(&format!("  {c:>13}"));
        }
        out.push('\n');
    }
    out
}
