//! One sample: its values drawn, written into the scenario's text at their
//! keys, the text read again by the normal reader (so every kind works, and
//! a drawn value that the kind refuses is that sample's failure), run as
//! `varmass run` runs it, and its outputs laid out in the table's columns.

use std::ops::Range;
use std::path::PathBuf;

use crate::cli::Tolerances;
use crate::commands::run_settings;
use crate::dispersion::Plan;
use crate::kinds;
use crate::monte_carlo::columns::{outputs, Cell, Columns};
use crate::progress::Progress;
use crate::record::Recorder;
use crate::source::Source;

/// The scenario's text cut at the values the dispersion draws.
#[derive(Debug, Clone)]
pub struct Template {
    /// The text between the drawn values: one more piece than `slots`.
    pieces: Vec<String>,
    /// Which entry fills each gap, in the order of the text.
    slots: Vec<usize>,
}

impl Template {
    /// Cuts `text` at `targets` (entry `i`'s value at `targets[i]`; they do
    /// not overlap).
    pub fn new(text: &str, targets: &[Range<usize>]) -> Self {
        let mut order: Vec<usize> = (0..targets.len()).collect();
        order.sort_by_key(|&i| targets[i].start);
        let mut pieces = Vec::with_capacity(order.len() + 1);
        let mut at = 0;
        for &i in &order {
            pieces.push(text[at..targets[i].start].to_string());
            at = targets[i].end;
        }
        pieces.push(text[at..].to_string());
        Self {
            pieces,
            slots: order,
        }
    }

    /// The text with entry i's value written as `values[i]`.
    pub fn render(&self, values: &[String]) -> String {
        let length = self.pieces.iter().map(String::len).sum::<usize>()
            + values.iter().map(String::len).sum::<usize>();
        let mut text = String::with_capacity(length);
        for (piece, &slot) in self.pieces.iter().zip(&self.slots) {
            text.push_str(piece);
            text.push_str(&values[slot]);
        }
        if let Some(last) = self.pieces.last() {
            text.push_str(last);
        }
        text
    }
}

/// A number as a TOML float, with every digit (the shortest text that reads
/// back to the same bits): `2500.0`, `1.5e-7`, `-3.25`; infinities as
/// `inf` and `-inf` (which the reader then refuses, as a sample's failure).
pub fn toml_number(value: f64) -> String {
    if value.is_nan() {
        "nan".into()
    } else if value.is_infinite() {
        if value > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        // Debug writes the shortest round-trip digits, always with a `.` or
        // an exponent, so the TOML reads a float.
        format!("{value:?}")
    }
}

/// What a sample run needs, shared by every thread.
#[derive(Debug)]
pub struct SampleContext {
    /// The scenario file's path (the reader resolves the files it names
    /// from it).
    pub path: PathBuf,
    /// Its text, cut at the drawn values.
    pub template: Template,
    /// The dispersion.
    pub plan: Plan,
    /// The seed.
    pub seed: u64,
    /// The command line's tolerance overrides.
    pub tolerances: Tolerances,
    /// The table's output columns.
    pub columns: Columns,
}

/// One sample's row of the table.
#[derive(Debug, Clone)]
pub struct SampleRow {
    /// Its index.
    pub index: u64,
    /// The values drawn, one per entry.
    pub inputs: Vec<Cell>,
    /// Why it failed (bad input for the kind, or the solve), if it did.
    pub failure: Option<String>,
    /// Its outputs in the table's columns (empty cells when it failed).
    pub outputs: Vec<Cell>,
    /// Outputs it had that the table has no column for.
    pub unlisted: Vec<String>,
}

impl SampleContext {
    /// The values of sample `index` (one cell per entry) and their text in
    /// the file.
    pub fn draw(&self, index: u64) -> (Vec<Cell>, Vec<String>) {
        let values = self.plan.dispersion.draw_vec(self.seed, index);
        let mut cells = Vec::with_capacity(values.len());
        let mut texts = Vec::with_capacity(values.len());
        for (entry, &value) in self.plan.entries.iter().zip(&values) {
            match &entry.choices {
                Some(choices) => match choices.get(value as usize) {
                    Some(choice) => {
                        cells.push(match choice.number {
                            Some(number) => Cell::Number(number),
                            None => Cell::Text(choice.shown.clone()),
                        });
                        texts.push(choice.text.clone());
                    }
                    None => {
                        // Not reached: the choice draws an index into its values.
                        cells.push(Cell::Empty);
                        texts.push(toml_number(value));
                    }
                },
                None => {
                    cells.push(Cell::Number(value));
                    texts.push(toml_number(value));
                }
            }
        }
        (cells, texts)
    }

    /// Runs sample `index`.
    pub fn run(&self, index: u64) -> SampleRow {
        let (inputs, texts) = self.draw(index);
        let text = self.template.render(&texts);
        let empty = || vec![Cell::Empty; self.columns.len()];
        match run_text(&self.path, text, self.tolerances) {
            Ok(outputs) => {
                let (outputs, unlisted) = self.columns.place(outputs);
                SampleRow {
                    index,
                    inputs,
                    failure: None,
                    outputs,
                    unlisted,
                }
            }
            Err(reason) => SampleRow {
                index,
                inputs,
                failure: Some(reason),
                outputs: empty(),
                unlisted: Vec::new(),
            },
        }
    }
}

/// Why a run of a scenario's text failed: bad input (its message, without
/// the position, which is in the sample's text and not the user's file) or
/// the solve's failure (its first line).
pub type Failure = String;

/// Reads `text` as the scenario at `path` and runs it as `varmass run`
/// does (without output files); its outputs.
pub fn run_text(
    path: &std::path::Path,
    text: String,
    tolerances: Tolerances,
) -> Result<Vec<crate::monte_carlo::columns::Output>, Failure> {
    let source = Source::new(path, text);
    let mut scenario = kinds::load_source(&source).map_err(|e| {
        let mut reason = format!("bad input: {}", e.message);
        if let Some(expected) = &e.expected {
            reason.push_str(&format!(" (expected {expected})"));
        }
        reason
    })?;
    let settings = run_settings(&scenario, tolerances);
    let progress = Progress::new(scenario.simulation.span(), false);
    let mut recorder =
        Recorder::new(&scenario, None, progress).map_err(|e| format!("cannot record: {e:#}"))?;
    let end = scenario
        .simulation
        .run(&settings, &scenario.events, &mut recorder)
        .map_err(|failure| {
            failure
                .to_string()
                .lines()
                .next()
                .unwrap_or("the solve failed")
                .to_string()
        })?;
    let summary = recorder.summary(&scenario, &end);
    Ok(outputs(&summary))
}
