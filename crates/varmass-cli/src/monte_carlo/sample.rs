//! One sample: its values drawn, put in place of the values at their keys
//! in the scenario's parsed document (each keeping the span of the value it
//! replaces), the document read by the normal reader (so every kind works,
//! and a drawn value that the kind refuses is that sample's failure, at its
//! place in the user's file), run as `varmass run` runs it, and its outputs
//! laid out in the table's columns.
//!
//! The file is parsed once for all samples ([`SampleContext::document`]);
//! a drawn value is written as the TOML text of its number (or the
//! choice's text) and parsed as a TOML value, so a sample reads exactly
//! what `varmass run` reads of the file with that text written at the key.

use std::ops::Range;

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use crate::cli::Tolerances;
use crate::commands::run_settings;
use crate::dispersion::Plan;
use crate::kinds;
use crate::monte_carlo::columns::{write_outputs, Cell, Columns, OutputSink};
use crate::progress::Progress;
use crate::record::Recorder;
use crate::source::Source;

/// Puts `value` in place of the scalar of `table` (at any depth) whose span
/// is `target`, keeping that span; false when there is none.
fn replace<'a>(table: &mut DeTable<'a>, target: &Range<usize>, value: &DeValue<'a>) -> bool {
    table
        .iter_mut()
        .any(|(_, item)| replace_in(item, target, value))
}

fn replace_in<'a>(
    item: &mut Spanned<DeValue<'a>>,
    target: &Range<usize>,
    value: &DeValue<'a>,
) -> bool {
    let span = item.span();
    match item.get_mut() {
        DeValue::Table(table) => replace(table, target, value),
        DeValue::Array(array) => array
            .iter_mut()
            .any(|element| replace_in(element, target, value)),
        scalar if span == *target => {
            *scalar = value.clone();
            true
        }
        _ => false,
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
pub struct SampleContext<'s> {
    /// The scenario file (the reader resolves the files it names from its
    /// path; every message points into it).
    pub source: &'s Source,
    /// Its parsed document, as written.
    pub document: Spanned<DeTable<'s>>,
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

impl SampleContext<'_> {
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
        let mut placing = self.columns.placing();
        let outcome = self.document_with(&texts).and_then(|document| {
            run_document(self.source, &document, self.tolerances, &mut placing)
        });
        match outcome {
            Ok(()) => {
                let (outputs, unlisted) = placing.finish();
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
                outputs: vec![Cell::Empty; self.columns.len()],
                unlisted: Vec::new(),
            },
        }
    }

    /// The document with entry i's value written as `texts[i]` (TOML).
    fn document_with<'t>(&'t self, texts: &'t [String]) -> Result<Spanned<DeTable<'t>>, Failure> {
        let mut document: Spanned<DeTable<'t>> = self.document.clone();
        for (entry, text) in self.plan.entries.iter().zip(texts) {
            let value = DeValue::parse(text)
                .map_err(|e| {
                    format!(
                        "bad input: `{}` drawn as `{text}`: {}",
                        entry.key,
                        e.message().trim()
                    )
                })?
                .into_inner();
            if !replace(document.get_mut(), &entry.target, &value) {
                // Not reached: the entry's target is a value of the file.
                return Err(format!(
                    "internal error: no value of `{}` to replace",
                    entry.key
                ));
            }
        }
        Ok(document)
    }
}

/// Why a run of a sample failed: bad input (`bad input: file:line:column:
/// message`, at its place in the user's file) or the solve's failure (its
/// first line).
pub type Failure = String;

/// Reads `document` (the parse of `source`, its values possibly replaced)
/// as the scenario and runs it as `varmass run` does (without output
/// files), handing its outputs to `sink`.
pub fn run_document(
    source: &Source,
    document: &Spanned<DeTable<'_>>,
    tolerances: Tolerances,
    sink: &mut impl OutputSink,
) -> Result<(), Failure> {
    let mut scenario = kinds::load_document(source, document).map_err(|e| {
        let mut reason = format!("bad input: {}", e.path);
        if let Some(p) = e.position {
            reason.push_str(&format!(":{}:{}", p.line, p.column));
        }
        reason.push_str(&format!(": {}", e.message));
        if let Some(expected) = &e.expected {
            reason.push_str(&format!(" (expected {expected})"));
        }
        reason
    })?;
    let settings = run_settings(&scenario, tolerances);
    let progress = Progress::new(scenario.simulation.span(), false);
    let mut recorder =
        Recorder::for_outputs(&scenario, progress).map_err(|e| format!("cannot record: {e:#}"))?;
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
    write_outputs(&summary, sink);
    Ok(())
}
