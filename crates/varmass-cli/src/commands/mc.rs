//! `varmass mc FILE --samples N [--seed S] [--threads T] [--out DIR]
//! [--shard K/N] [--until-sem OUTPUT=TARGET] [--json]`: Monte Carlo
//! dispersion of a scenario by its `[[dispersion]]` section (see
//! [`crate::monte_carlo`]; `--shard` runs one block of the samples,
//! [`shard`](crate::monte_carlo::shard), `--until-sem` stops early,
//! [`stop_rule`](crate::monte_carlo::stop_rule)).
//!
//! The file is checked first, `[[dispersion]]` included (bad input: exit
//! 2, at its place, before anything is written), then run once as written
//! (the nominal run, whose outputs make the table's columns; its failure is
//! exit 1), then the samples. With `--out DIR`, `samples.csv` (and
//! `samples.parquet`, built with the feature `parquet`),
//! `mc_summary.json` and the plots ([`crate::monte_carlo::plots`]) are
//! written through the same staged folder as `varmass run --out` (a plot
//! that cannot be drawn is a warning: the table and summary are kept). A first Ctrl-C stops the claiming of new samples: those under
//! way finish, the output of the samples done is written, and the command
//! exits with code 130.

use std::time::Instant;

use anyhow::{Context as _, Result};

use crate::cli::McArgs;
use crate::console;
use crate::dispersion;
use crate::error::InputError;
use crate::kinds;
use crate::monte_carlo::columns::{with_events, Columns};
#[cfg(feature = "parquet")]
use crate::monte_carlo::parquet_table::{ParquetWriter, PARQUET_FILE};
use crate::monte_carlo::plots::McPlots;
use crate::monte_carlo::report::{self, InputColumn, RunFacts, Tally};
use crate::monte_carlo::runner::{self, Flow};
use crate::monte_carlo::sample::{run_document, SampleContext};
use crate::monte_carlo::shard::fingerprint;
use crate::monte_carlo::stop_rule::StopCheck;
use crate::monte_carlo::table::{TableWriter, SAMPLES_FILE};
use crate::output::interrupt;
use crate::output::Staging;
use crate::progress::SampleProgress;
use crate::scenario::reader;
use crate::source::Source;

/// Whether `value` has the shape of `mc_summary.json`: an object whose
/// `kind` is `"monte_carlo"`, with `outputs` an object and `inputs` an array.
pub fn is_mc_summary(value: &serde_json::Value) -> bool {
    value.get("kind").and_then(|k| k.as_str()) == Some(report::KIND)
        && value.get("outputs").is_some_and(|o| o.is_object())
        && value.get("inputs").is_some_and(|i| i.is_array())
}

/// Reads the `[[dispersion]]` of `source` (a file the scenario reader has
/// accepted), if it has one.
pub fn read_dispersion(source: &Source) -> Result<Option<dispersion::Plan>, InputError> {
    let root = reader::parse(source)?;
    let top = kinds::top_table(source, &root)?;
    dispersion::read(&top)
}

/// The names of the file's `[[events]]` (a model kind takes them into its
/// model, whose own names do not list them).
fn scenario_event_names(source: &Source) -> Vec<String> {
    let Ok(root) = reader::parse(source) else {
        return Vec::new();
    };
    let Ok(top) = kinds::top_table(source, &root) else {
        return Vec::new();
    };
    let items = top
        .get("events")
        .and_then(|n| n.array().ok())
        .unwrap_or_default();
    items
        .iter()
        .filter_map(|item| {
            item.open_table()
                .ok()?
                .get("name")?
                .string()
                .ok()
                .map(String::from)
        })
        .collect()
}

/// Reads the `[[dispersion]]` of `source`; bad input when it has none.
pub fn read_plan(source: &Source) -> Result<dispersion::Plan, InputError> {
    read_dispersion(source)?.ok_or_else(|| {
        source
            .error(0..0, "the file has no [[dispersion]] section".into())
            .expected("[[dispersion]] entries with `key` (a value of the file) and `distribution`")
    })
}

/// The column of the output that `--until-sem` names: a numeric output of
/// the nominal run, else bad input with the nearest name.
fn stop_column(args: &McArgs, context: &SampleContext<'_>) -> Result<usize> {
    let Some(rule) = &args.until_sem else {
        return Ok(0);
    };
    let numeric = || {
        context
            .columns
            .list
            .iter()
            .zip(&context.columns.numeric)
            .filter(|(_, &numeric)| numeric)
            .map(|((name, _), _)| name.as_str())
    };
    context
        .columns
        .list
        .iter()
        .zip(&context.columns.numeric)
        .position(|((name, _), &numeric)| numeric && *name == rule.output)
        .ok_or_else(|| {
            InputError::without_position(
                &args.file,
                format!(
                    "--until-sem {}={}: the scenario has no numeric output `{}`",
                    rule.output,
                    crate::number::format_number(rule.target),
                    rule.output
                ),
            )
            .expected("an output of mc_summary.json's `outputs`, such as `final.t`")
            .maybe_help(crate::error::did_you_mean(&rule.output, numeric()))
            .into()
        })
}

/// Runs the Monte Carlo dispersion asked for by `args`.
pub fn mc(args: &McArgs) -> Result<()> {
    let started = Instant::now();
    let source = Source::read(&args.file)?;
    let outcome = execute(&source, args, false)?;
    let elapsed = started.elapsed().as_secs_f64();
    let text = if args.json {
        outcome.json
    } else {
        let mut text = outcome.text;
        text.push_str(&format!(
            "time: {} s on {} threads ({} s per sample)\n",
            crate::number::format_rounded(elapsed, 3),
            outcome.threads,
            crate::number::format_rounded(elapsed / outcome.completed.max(1) as f64, 3)
        ));
        if let Some(out) = &args.out {
            text.push_str(&format!("wrote {}\n", out.display()));
        }
        text
    };
    console::print(&text)?;
    if outcome.interrupted {
        std::process::exit(interrupt::EXIT_INTERRUPTED);
    }
    Ok(())
}

/// What a Monte Carlo run gives back besides its files.
#[derive(Debug, Clone)]
pub struct McOutcome {
    /// `mc_summary.json`'s text.
    pub json: String,
    /// The text summary.
    pub text: String,
    /// Whether an interruption stopped it early.
    pub interrupted: bool,
    /// Samples finished.
    pub completed: u64,
    /// Threads it ran on.
    pub threads: usize,
}

/// Runs the Monte Carlo dispersion of `source` asked for by `args` (whose
/// `file` names `source` in the summary), writing `--out` if asked.
/// `in_process` is for a program that embeds the command (the Python
/// bindings): it installs no signal handler and draws no progress bar; the
/// program asks the run to stop with [`interrupt::request`].
pub fn execute(source: &Source, args: &McArgs, in_process: bool) -> Result<McOutcome> {
    let source = source.clone();
    let scenario = kinds::load_source(&source)?;
    let plan = read_plan(&source)?;
    let range = match args.shard {
        Some(shard) if shard.count > args.samples => {
            return Err(InputError::without_position(
                &args.file,
                format!(
                    "--shard {}/{}: more shards than the {} samples",
                    shard.index, shard.count, args.samples
                ),
            )
            .into())
        }
        Some(shard) => shard.range(args.samples),
        None => 0..args.samples,
    };
    let staging = args.out.as_deref().map(Staging::new).transpose()?;
    let document = reader::parse(&source)?;
    let mut nominal = Vec::new();
    run_document(&source, &document, args.tolerances, &mut nominal).map_err(|reason| {
        anyhow::anyhow!("the nominal run (the file as written) failed: {reason}")
    })?;
    let mut events = scenario.simulation.event_names();
    events.extend(scenario.events.events.iter().map(|e| e.name.clone()));
    events.extend(scenario_event_names(&source));
    let nominal = with_events(nominal, &events, scenario.simulation.variables());
    let columns = Columns::from_nominal(&nominal);
    let (nominal_cells, _) = columns.place(nominal);
    let context = SampleContext::new(&source, document, plan, args.seed, args.tolerances, columns);
    let mut table = match &staging {
        Some(s) => {
            let path = s.path().join(SAMPLES_FILE);
            Some(
                TableWriter::create(&path, &context.plan.entries, &context.columns)
                    .with_context(|| format!("cannot write {}", path.display()))?,
            )
        }
        None => None,
    };
    let inputs = InputColumn::of(&context.plan.entries);
    #[cfg(feature = "parquet")]
    let mut parquet = match &staging {
        Some(s) => Some(ParquetWriter::create(
            &s.path().join(PARQUET_FILE),
            &inputs,
            &context.columns,
        )?),
        None => None,
    };
    let title = format!("{} ({})", scenario.name, scenario.simulation.kind());
    let mut plots = staging
        .as_ref()
        .map(|_| McPlots::new(&context.columns, &title));
    let mut stop = match &args.until_sem {
        Some(rule) => Some(StopCheck::new(rule.clone(), stop_column(args, &context)?)),
        None => None,
    };
    let mut tally = Tally::new(&inputs, &context.columns, nominal_cells);
    let threads = args.threads.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    let mut progress = if in_process {
        SampleProgress::hidden(range.end - range.start)
    } else {
        interrupt::keep_finished();
        SampleProgress::for_terminal(range.end - range.start)
    };
    let ending = runner::run(&context, range.clone(), threads, |row| {
        if let Some(table) = &mut table {
            table.row(&row).context("cannot write samples.csv")?;
        }
        #[cfg(feature = "parquet")]
        if let Some(parquet) = &mut parquet {
            parquet.row(&row)?;
        }
        if let Some(plots) = &mut plots {
            plots.add(&row);
        }
        tally.add(&row)?;
        progress.update(tally.completed);
        let reached = stop
            .as_mut()
            .is_some_and(|check| check.reached(&row, tally.completed));
        Ok(if reached { Flow::Stop } else { Flow::Continue })
    })?;
    progress.finish();
    let interrupted = ending.interrupted;
    let numeric_inputs: Vec<bool> = inputs.iter().map(|i| i.numeric).collect();
    let facts = RunFacts {
        scenario: scenario.name.clone(),
        scenario_kind: scenario.simulation.kind().to_string(),
        file: args.file.display().to_string(),
        seed: args.seed,
        samples: args.samples,
        interrupted,
        first: range.start,
        planned: range.end - range.start,
        version: env!("CARGO_PKG_VERSION").to_string(),
        scenario_hash: fingerprint(&source.text),
        tolerance_overrides: (args.tolerances.rtol, args.tolerances.atol),
        stop_rule: stop.as_ref().map(StopCheck::facts),
        shard: args
            .shard
            .map(|shard| shard.facts(&range, &numeric_inputs, tally.unlisted())),
        notes: stop
            .iter()
            .map(|check| check.note(tally.completed))
            .collect(),
    };
    let summary = tally.summary(&facts, &inputs, &context.columns)?;
    let json = serde_json::to_string_pretty(&summary.json)? + "\n";
    if let (Some(staging), Some(table)) = (staging, table) {
        table.finish().context("cannot write samples.csv")?;
        #[cfg(feature = "parquet")]
        if let Some(parquet) = parquet {
            parquet.finish()?;
        }
        let path = staging.path().join(report::SUMMARY_FILE);
        std::fs::write(&path, &json).with_context(|| format!("cannot write {}", path.display()))?;
        if let Some(plots) = &plots {
            // The table and the summary are the run's product: a plot that
            // cannot be drawn is reported, and they are kept.
            if let Err(e) = plots.draw(staging.path()) {
                console::note(&format!("warning: the plots were not drawn: {e:#}"));
            }
        }
        staging.commit()?;
    }
    Ok(McOutcome {
        json,
        text: summary.text,
        interrupted,
        completed: tally.completed,
        threads,
    })
}
