//! `varmass mc-merge DIR...`: the shards of a run ([`super::shard`]) joined
//! into the `samples.csv` and `mc_summary.json` of the single run, byte for
//! byte. The shards must be those of one run — the same version, scenario
//! hash, seed, sample count, tolerance overrides and shard count — each
//! there once, each complete; anything else is bad input naming the folder.
//!
//! The rows are copied in shard order (their text as written) and read back
//! for the statistics: the table writes every number's shortest round-trip
//! digits, so the numbers read are those of the run, and the statistics,
//! computed in index order as a single run computes them, are its bits.
//! With `--out`, the plots are drawn from the same rows, so they are the
//! single run's too; built with the feature `parquet`, `samples.parquet`
//! is written from them as well (whether or not the shards have one), so
//! it is the single run's.

use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context as _, Result};
use serde_json::Value;

use crate::error::InputError;
use crate::monte_carlo::columns::{Cell, Columns, Output};
#[cfg(feature = "parquet")]
use crate::monte_carlo::parquet_table::{ParquetWriter, PARQUET_FILE};
use crate::monte_carlo::plots::McPlots;
use crate::monte_carlo::report::{self, InputColumn, McSummary, RunFacts, Tally};
use crate::monte_carlo::sample::SampleRow;
use crate::monte_carlo::table::SAMPLES_FILE;
use crate::output::labelled;

/// One shard's folder, read.
struct ShardDir {
    dir: PathBuf,
    summary: Value,
    index: u64,
    first: u64,
    end: u64,
}

fn bad(dir: &Path, message: String) -> anyhow::Error {
    InputError::without_position(dir, message).into()
}

/// The fields that shards of one run share, with how each is named.
const SHARED: &[(&str, &str)] = &[
    ("varmass_version", "the varmass version"),
    ("scenario_hash", "the scenario file (its hash)"),
    ("scenario", "the scenario's name"),
    ("seed", "the seed"),
    ("samples", "the sample count"),
    ("tolerance_overrides", "the tolerance overrides"),
];

fn read_shard(dir: &Path) -> Result<ShardDir> {
    let path = dir.join(report::SUMMARY_FILE);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        bad(
            dir,
            format!(
                "cannot read {}: {e} (a folder of `varmass mc --shard K/N --out DIR`)",
                report::SUMMARY_FILE
            ),
        )
    })?;
    let summary: Value = serde_json::from_str(&text)
        .map_err(|e| bad(dir, format!("{} is not JSON: {e}", report::SUMMARY_FILE)))?;
    if !crate::commands::mc::is_mc_summary(&summary) {
        return Err(bad(
            dir,
            format!("{} is not a `varmass mc` summary", report::SUMMARY_FILE),
        ));
    }
    let Some(shard) = summary.get("shard") else {
        return Err(bad(dir, "not a shard: the run had no --shard K/N".into()));
    };
    let field = |name: &str| shard.get(name).and_then(Value::as_u64);
    let (Some(index), Some(first), Some(end)) = (field("index"), field("first"), field("end"))
    else {
        return Err(bad(
            dir,
            "its summary's `shard` lacks index, first or end".into(),
        ));
    };
    let completed = summary
        .get("completed")
        .and_then(Value::as_u64)
        .unwrap_or(0);
    let interrupted = summary.get("interrupted").and_then(Value::as_bool) != Some(false);
    if interrupted || completed != end - first {
        return Err(bad(
            dir,
            format!(
                "shard {index} is incomplete: {completed} of its {} samples ran (run it again)",
                end - first
            ),
        ));
    }
    Ok(ShardDir {
        dir: dir.to_path_buf(),
        summary,
        index,
        first,
        end,
    })
}

/// Reads the shards in `dirs` and checks that they make one run; in order.
fn read_shards(dirs: &[PathBuf]) -> Result<Vec<ShardDir>> {
    let mut shards = Vec::with_capacity(dirs.len());
    for dir in dirs {
        shards.push(read_shard(dir)?);
    }
    let first = &shards[0];
    let count = first.summary["shard"]["count"].as_u64().unwrap_or(0);
    for shard in &shards[1..] {
        for (field, what) in SHARED {
            if shard.summary.get(field) != first.summary.get(field) {
                return Err(bad(
                    &shard.dir,
                    format!(
                        "a shard of another run: {what} differs from {}'s ({} against {})",
                        first.dir.display(),
                        shard.summary.get(field).unwrap_or(&Value::Null),
                        first.summary.get(field).unwrap_or(&Value::Null)
                    ),
                ));
            }
        }
        let other = shard.summary["shard"]["count"].as_u64().unwrap_or(0);
        if other != count {
            return Err(bad(
                &shard.dir,
                format!(
                    "a shard of {other}, but {} is a shard of {count}",
                    first.dir.display()
                ),
            ));
        }
    }
    let mut sorted: Vec<ShardDir> = Vec::with_capacity(shards.len());
    for shard in shards {
        if let Some(twin) = sorted.iter().find(|s| s.index == shard.index) {
            return Err(bad(
                &shard.dir,
                format!(
                    "shard {}/{count} is given twice (also {})",
                    shard.index,
                    twin.dir.display()
                ),
            ));
        }
        sorted.push(shard);
    }
    sorted.sort_by_key(|s| s.index);
    let missing: Vec<String> = (1..=count)
        .filter(|k| !sorted.iter().any(|s| s.index == *k))
        .map(|k| format!("{k}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(bad(
            &sorted[0].dir,
            format!(
                "shard {} missing: a merge needs all {count}",
                missing.join(", ")
            ),
        ));
    }
    let mut next = 0;
    for shard in &sorted {
        if shard.first != next {
            return Err(bad(
                &shard.dir,
                format!("its samples start at {} instead of {next}", shard.first),
            ));
        }
        next = shard.end;
    }
    Ok(sorted)
}

/// The input columns of a shard's summary.
fn input_columns(summary: &Value) -> Vec<InputColumn> {
    let numeric = summary["shard"]["numeric_inputs"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    let text = |item: &Value, key: &str| item[key].as_str().unwrap_or("").to_string();
    summary["inputs"]
        .as_array()
        .map(|items| {
            items
                .iter()
                .enumerate()
                .map(|(i, item)| InputColumn {
                    key: text(item, "key"),
                    distribution: text(item, "distribution"),
                    parameters: text(item, "parameters"),
                    numeric: numeric.get(i).and_then(Value::as_bool).unwrap_or(true),
                })
                .collect()
        })
        .unwrap_or_default()
}

/// The output columns of the table's header `labels` (after `failure`):
/// the numeric ones are those of the summary's `outputs`, in order, with
/// their units; the others hold text. With the nominal run's cells.
fn output_columns(labels: &[String], summary: &Value) -> (Columns, Vec<Cell>) {
    let outputs = summary["outputs"].as_object().cloned().unwrap_or_default();
    let mut numeric = outputs.iter().peekable();
    let mut nominal: Vec<Output> = Vec::with_capacity(labels.len());
    for label in labels {
        let next = numeric.peek().map(|(name, item)| {
            let unit = item["unit"].as_str().unwrap_or("");
            (
                labelled(name, unit) == *label,
                name.to_string(),
                unit.to_string(),
                item["nominal"].as_f64(),
            )
        });
        match next {
            Some((true, name, unit, value)) => {
                numeric.next();
                nominal.push((name, unit, Cell::Number(value.unwrap_or(f64::NAN))));
            }
            _ => nominal.push((label.clone(), String::new(), Cell::Text(String::new()))),
        }
    }
    let columns = Columns::from_nominal(&nominal);
    let (cells, _) = columns.place(nominal);
    (columns, cells)
}

/// Reads one CSV record of `reader` (quoted cells may hold commas, quotes
/// and line breaks) into `raw` (its text, line break included) and its
/// cells; `None` at the end.
fn read_record(
    reader: &mut impl BufRead,
    raw: &mut String,
) -> std::io::Result<Option<Vec<String>>> {
    raw.clear();
    loop {
        if reader.read_line(raw)? == 0 {
            return Ok((!raw.is_empty()).then(|| split_record(raw)));
        }
        // A record ends at a line break outside quotes: an even count.
        if raw.bytes().filter(|&b| b == b'"').count() % 2 == 0 {
            return Ok(Some(split_record(raw)));
        }
    }
}

fn split_record(raw: &str) -> Vec<String> {
    let text = raw.strip_suffix('\n').unwrap_or(raw);
    let text = text.strip_suffix('\r').unwrap_or(text);
    let mut cells = Vec::new();
    let mut cell = String::new();
    let mut quoted = false;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => cells.push(std::mem::take(&mut cell)),
            _ => cell.push(c),
        }
    }
    cells.push(cell);
    cells
}

/// The row of a record: inputs and outputs as numbers where their columns
/// hold numbers; `None` when the record is not a row of this table.
fn row_of(cells: &[String], inputs: &[InputColumn], columns: &Columns) -> Option<SampleRow> {
    if cells.len() != 2 + inputs.len() + columns.len() {
        return None;
    }
    let cell = |text: &str, numeric: bool| -> Option<Cell> {
        Some(if text.is_empty() {
            Cell::Empty
        } else if numeric {
            Cell::Number(text.parse().ok()?)
        } else {
            Cell::Text(text.to_string())
        })
    };
    let index = cells[0].parse().ok()?;
    let mut row = SampleRow {
        index,
        inputs: Vec::with_capacity(inputs.len()),
        failure: None,
        outputs: Vec::with_capacity(columns.len()),
        unlisted: Vec::new(),
    };
    for (text, input) in cells[1..].iter().zip(inputs) {
        row.inputs.push(cell(text, input.numeric)?);
    }
    let failure = &cells[1 + inputs.len()];
    row.failure = (!failure.is_empty()).then(|| failure.clone());
    for (text, &numeric) in cells[2 + inputs.len()..].iter().zip(&columns.numeric) {
        row.outputs.push(cell(text, numeric)?);
    }
    Some(row)
}

/// The table of `shard`: its reader past the header, the header's cells
/// and its text.
fn open_table(shard: &ShardDir) -> Result<(BufReader<File>, Vec<String>, String)> {
    let path = shard.dir.join(SAMPLES_FILE);
    let file = File::open(&path)
        .map_err(|e| bad(&shard.dir, format!("cannot read {SAMPLES_FILE}: {e}")))?;
    let mut reader = BufReader::with_capacity(1 << 16, file);
    let mut raw = String::new();
    let labels = read_record(&mut reader, &mut raw)
        .with_context(|| format!("cannot read {}", path.display()))?
        .ok_or_else(|| bad(&shard.dir, format!("{SAMPLES_FILE} is empty")))?;
    Ok((reader, labels, raw))
}

/// The merged tables being written: `samples.csv` (the rows' text copied)
/// and, built with the feature `parquet`, `samples.parquet` (written from
/// the rows read, whose numbers are the run's bits).
#[derive(Debug)]
struct MergedTables {
    csv: Option<BufWriter<File>>,
    #[cfg(feature = "parquet")]
    parquet: Option<ParquetWriter>,
}

impl MergedTables {
    fn row(&mut self, raw: &str, row: &SampleRow) -> Result<()> {
        if let Some(w) = &mut self.csv {
            w.write_all(raw.as_bytes())
                .context("cannot write samples.csv")?;
        }
        #[cfg(feature = "parquet")]
        if let Some(parquet) = &mut self.parquet {
            parquet.row(row)?;
        }
        #[cfg(not(feature = "parquet"))]
        let _ = row;
        Ok(())
    }

    fn finish(self) -> Result<()> {
        if let Some(w) = self.csv {
            let file = w.into_inner().context("cannot write samples.csv")?;
            file.sync_all().context("cannot write samples.csv")?;
        }
        #[cfg(feature = "parquet")]
        if let Some(parquet) = self.parquet {
            parquet.finish()?;
        }
        Ok(())
    }
}

/// Copies the rows of `shard`'s table (samples `*next..shard.end`) to
/// `tables` and adds them to `tally`.
fn copy_rows(
    shard: &ShardDir,
    mut reader: BufReader<File>,
    (inputs, columns): (&[InputColumn], &Columns),
    next: &mut u64,
    tables: &mut MergedTables,
    tally: &mut Tally,
    plots: &mut Option<McPlots>,
) -> Result<()> {
    let mut raw = String::new();
    while let Some(cells) = read_record(&mut reader, &mut raw)
        .with_context(|| format!("cannot read {}", shard.dir.join(SAMPLES_FILE).display()))?
    {
        let expected = *next;
        let row = row_of(&cells, inputs, columns)
            .filter(|row| row.index == expected && expected < shard.end)
            .ok_or_else(|| {
                bad(
                    &shard.dir,
                    format!("{SAMPLES_FILE}: the row after sample {} is not sample {expected} of this table", expected.saturating_sub(1)),
                )
            })?;
        tables.row(&raw, &row)?;
        if let Some(plots) = plots {
            plots.add(&row);
        }
        tally.add(&row)?;
        *next += 1;
    }
    if *next != shard.end {
        return Err(bad(
            &shard.dir,
            format!("{SAMPLES_FILE} ends at sample {next}, before {}", shard.end),
        ));
    }
    let names: Vec<String> = shard.summary["shard"]["unlisted_names"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    let samples = shard.summary["shard"]["unlisted_samples"]
        .as_u64()
        .unwrap_or(0);
    tally.add_unlisted(samples, &names);
    Ok(())
}

/// Merges the shards in `dirs`; with `out`, writes the joined table and its
/// plots there (the caller's staged folder). The summary of the single run.
pub fn merge(dirs: &[PathBuf], out: Option<&Path>) -> Result<McSummary> {
    let shards = read_shards(dirs)?;
    let head = &shards[0].summary;
    let inputs = input_columns(head);
    let (_, labels, header) = open_table(&shards[0])?;
    let (columns, nominal) = output_columns(labels.get(2 + inputs.len()..).unwrap_or(&[]), head);
    let mut tally = Tally::new(&inputs, &columns, nominal);
    let csv = match out {
        Some(folder) => {
            let path = folder.join(SAMPLES_FILE);
            let file =
                File::create(&path).with_context(|| format!("cannot write {}", path.display()))?;
            let mut writer = BufWriter::with_capacity(1 << 16, file);
            writer
                .write_all(header.as_bytes())
                .context("cannot write samples.csv")?;
            Some(writer)
        }
        None => None,
    };
    let mut tables = MergedTables {
        csv,
        #[cfg(feature = "parquet")]
        parquet: match out {
            Some(folder) => Some(ParquetWriter::create(
                &folder.join(PARQUET_FILE),
                &inputs,
                &columns,
            )?),
            None => None,
        },
    };
    let title = format!(
        "{} ({})",
        head["scenario"].as_str().unwrap_or(""),
        head["scenario_kind"].as_str().unwrap_or("")
    );
    let mut plots = out.map(|_| McPlots::new(&columns, &title));
    let mut next = 0u64;
    for shard in &shards {
        let (reader, _, own) = open_table(shard)?;
        if own != header {
            return Err(bad(
                &shard.dir,
                format!(
                    "{SAMPLES_FILE} has other columns than {}'s",
                    shards[0].dir.display()
                ),
            ));
        }
        copy_rows(
            shard,
            reader,
            (&inputs, &columns),
            &mut next,
            &mut tables,
            &mut tally,
            &mut plots,
        )?;
    }
    tables.finish()?;
    if let (Some(plots), Some(folder)) = (&plots, out) {
        // As `varmass mc`'s: a plot that cannot be drawn is a warning.
        if let Err(e) = plots.draw(folder) {
            crate::console::note(&format!("warning: the plots were not drawn: {e:#}"));
        }
    }
    let text = |key: &str| head[key].as_str().unwrap_or("").to_string();
    let tolerance = |key: &str| head["tolerance_overrides"][key].as_f64();
    let samples = head["samples"].as_u64().unwrap_or(0);
    let facts = RunFacts {
        scenario: text("scenario"),
        scenario_kind: text("scenario_kind"),
        file: text("file"),
        seed: head["seed"].as_u64().unwrap_or(0),
        samples,
        interrupted: false,
        first: 0,
        planned: samples,
        version: text("varmass_version"),
        scenario_hash: text("scenario_hash"),
        tolerance_overrides: (tolerance("rtol"), tolerance("atol")),
        stop_rule: None,
        shard: None,
        notes: Vec::new(),
    };
    tally.summary(&facts, &inputs, &columns)
}
