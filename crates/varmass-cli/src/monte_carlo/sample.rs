//! One sample: its values drawn, put in place of the values at their keys
//! in the scenario's parsed document (each keeping the span of the value it
//! replaces), the document read by the normal reader (so every kind works,
//! and a drawn value that the kind refuses is that sample's failure, at its
//! place in the user's file), run as `varmass run` runs it, and its outputs
//! laid out in the table's columns.
//!
//! The file is parsed once for all samples ([`SampleContext::new`]), and the
//! place of each dispersed value in it found once;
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

/// Where a value is in a document: the position of its entry in each table
/// and of its element in each array on the way down to it.
type Place = Vec<usize>;

/// The place of the scalar of `table` (at any depth) whose span is
/// `target`; none when there is none.
fn locate(table: &DeTable<'_>, target: &Range<usize>) -> Option<Place> {
    table.iter().enumerate().find_map(|(position, (_, item))| {
        locate_in(item, target).map(|mut place| {
            place.push(position);
            place
        })
    })
}

/// [`locate`] under `item`, the place's positions from the innermost out.
fn locate_in(item: &Spanned<DeValue<'_>>, target: &Range<usize>) -> Option<Place> {
    match item.get_ref() {
        DeValue::Table(table) => locate(table, target),
        DeValue::Array(array) => array.iter().enumerate().find_map(|(position, element)| {
            locate_in(element, target).map(|mut place| {
                place.push(position);
                place
            })
        }),
        _ if item.span() == *target => Some(Vec::new()),
        _ => None,
    }
}

/// The value of `table` at `place` (its positions from the innermost out).
fn value_at<'d, 'a>(table: &'d mut DeTable<'a>, place: &[usize]) -> Option<&'d mut DeValue<'a>> {
    let (&position, inner) = place.split_last()?;
    let item = table.iter_mut().nth(position)?.1.get_mut();
    value_in(item, inner)
}

fn value_in<'d, 'a>(item: &'d mut DeValue<'a>, place: &[usize]) -> Option<&'d mut DeValue<'a>> {
    match (item, place.split_last()) {
        (item, None) => Some(item),
        (DeValue::Table(table), Some(_)) => value_at(table, place),
        (DeValue::Array(array), Some((&position, inner))) => {
            value_in(array.get_mut(position)?.get_mut(), inner)
        }
        _ => None,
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
    /// Its parsed document, as written, less its `[[dispersion]]` (which
    /// the reader does not read, and a sample's copy need not hold).
    document: Spanned<DeTable<'s>>,
    /// Where each entry's value is in `document`, found once.
    places: Vec<Option<Place>>,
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

impl<'s> SampleContext<'s> {
    /// The context of the samples of `source`, whose parsed document is
    /// `document`.
    pub fn new(
        source: &'s Source,
        mut document: Spanned<DeTable<'s>>,
        plan: Plan,
        seed: u64,
        tolerances: Tolerances,
        columns: Columns,
    ) -> Self {
        // A dispersion's key never names a value of `[[dispersion]]`
        // (`dispersion::keys`).
        document.get_mut().remove("dispersion");
        let places = plan
            .entries
            .iter()
            .map(|entry| locate(document.get_ref(), &entry.target))
            .collect();
        Self {
            source,
            document,
            places,
            plan,
            seed,
            tolerances,
            columns,
        }
    }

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
        for ((entry, text), place) in self.plan.entries.iter().zip(texts).zip(&self.places) {
            let value = DeValue::parse(text)
                .map_err(|e| {
                    format!(
                        "bad input: `{}` drawn as `{text}`: {}",
                        entry.key,
                        e.message().trim()
                    )
                })?
                .into_inner();
            match place
                .as_deref()
                .and_then(|place| value_at(document.get_mut(), place))
            {
                Some(item) => *item = value,
                // Not reached: the entry's target is a value of the file.
                None => {
                    return Err(format!(
                        "internal error: no value of `{}` to replace",
                        entry.key
                    ))
                }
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
    write_outputs(
        &summary,
        scenario.simulation.as_ref(),
        |name| recorder.unit(name),
        sink,
    );
    Ok(())
}
