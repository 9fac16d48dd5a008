//! `varmass mc FILE --samples N [--seed S] [--threads T] [--out DIR]
//! [--json]`: Monte Carlo dispersion of a scenario by its `[[dispersion]]`
//! section (see [`crate::monte_carlo`]).
//!
//! The file is checked first, `[[dispersion]]` included (bad input: exit
//! 2, at its place, before anything is written), then run once as written
//! (the nominal run, whose outputs make the table's columns; its failure is
//! exit 1), then the samples. With `--out DIR`, `samples.csv`,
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
use crate::monte_carlo::plots::McPlots;
use crate::monte_carlo::report::{self, RunFacts, Tally};
use crate::monte_carlo::runner;
use crate::monte_carlo::sample::{run_text, SampleContext, Template};
use crate::monte_carlo::table::{TableWriter, SAMPLES_FILE};
use crate::output::interrupt;
use crate::output::Staging;
use crate::progress::SampleProgress;
use crate::scenario::reader::{self, Table};
use crate::scenario::SHARED_SECTIONS;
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
    let mut allowed: Vec<&str> = SHARED_SECTIONS.to_vec();
    allowed.extend(kinds::KINDS.iter().map(|k| k.name));
    let top = Table::root(source, &root, &allowed)?;
    dispersion::read(&top)
}

/// The names of the file's `[[events]]` (a model kind takes them into its
/// model, whose own names do not list them).
fn scenario_event_names(source: &Source) -> Vec<String> {
    let Ok(root) = reader::parse(source) else {
        return Vec::new();
    };
    let mut allowed: Vec<&str> = SHARED_SECTIONS.to_vec();
    allowed.extend(kinds::KINDS.iter().map(|k| k.name));
    let Ok(top) = Table::root(source, &root, &allowed) else {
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

/// Runs the Monte Carlo dispersion asked for by `args`.
pub fn mc(args: &McArgs) -> Result<()> {
    let started = Instant::now();
    let source = Source::read(&args.file)?;
    let scenario = kinds::load_source(&source)?;
    let plan = read_plan(&source)?;
    let staging = args.out.as_deref().map(Staging::new).transpose()?;
    let nominal = run_text(&args.file, source.text.clone(), args.tolerances).map_err(|reason| {
        anyhow::anyhow!("the nominal run (the file as written) failed: {reason}")
    })?;
    let mut events = scenario.simulation.event_names();
    events.extend(scenario.events.events.iter().map(|e| e.name.clone()));
    events.extend(scenario_event_names(&source));
    let nominal = with_events(nominal, &events, scenario.simulation.variables());
    let columns = Columns::from_nominal(&nominal);
    let (nominal_cells, _) = columns.place(nominal);
    let targets: Vec<_> = plan.entries.iter().map(|e| e.target.clone()).collect();
    let context = SampleContext {
        path: args.file.clone(),
        template: Template::new(&source.text, &targets),
        plan,
        seed: args.seed,
        tolerances: args.tolerances,
        columns,
    };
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
    let title = format!("{} ({})", scenario.name, scenario.simulation.kind());
    let mut plots = staging
        .as_ref()
        .map(|_| McPlots::new(&context.columns, &title));
    let mut tally = Tally::new(&context.plan.entries, &context.columns, nominal_cells);
    let threads = args.threads.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    let mut progress = SampleProgress::for_terminal(args.samples);
    interrupt::keep_finished();
    let interrupted = runner::run(&context, 0..args.samples, threads, |row| {
        if let Some(table) = &mut table {
            table.row(&row).context("cannot write samples.csv")?;
        }
        if let Some(plots) = &mut plots {
            plots.add(&row);
        }
        tally.add(&row);
        progress.update(tally.completed);
        Ok(())
    })?;
    progress.finish();
    let facts = RunFacts {
        scenario: scenario.name.clone(),
        scenario_kind: scenario.simulation.kind().to_string(),
        file: args.file.display().to_string(),
        seed: args.seed,
        samples: args.samples,
        interrupted,
    };
    let summary = tally.summary(&facts, &context.plan.entries, &context.columns);
    let json = serde_json::to_string_pretty(&summary.json)? + "\n";
    if let (Some(staging), Some(table)) = (staging, table) {
        table.finish().context("cannot write samples.csv")?;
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
    let elapsed = started.elapsed().as_secs_f64();
    let text = if args.json {
        json
    } else {
        let mut text = summary.text;
        text.push_str(&format!(
            "time: {} s on {threads} threads ({} s per sample)\n",
            crate::number::format_rounded(elapsed, 3),
            crate::number::format_rounded(elapsed / tally.completed.max(1) as f64, 3)
        ));
        if let Some(out) = &args.out {
            text.push_str(&format!("wrote {}\n", out.display()));
        }
        text
    };
    console::print(&text)?;
    if interrupted {
        std::process::exit(interrupt::EXIT_INTERRUPTED);
    }
    Ok(())
}
