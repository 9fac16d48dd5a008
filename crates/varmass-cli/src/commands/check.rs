//! `varmass check FILE`: loads and checks a scenario without running it,
//! its `[[dispersion]]` (for `varmass mc`) included.

use anyhow::Result;

use crate::cli::CheckArgs;
use crate::error::shown;
use crate::kinds;
use crate::number::format_number;

/// Most event names the line lists.
pub const SHOWN_EVENTS: usize = 10;

/// `count` and `noun`, plural unless `count` is 1: "1 event", "2 events".
pub fn counted(count: usize, noun: &str) -> String {
    if count == 1 {
        format!("1 {noun}")
    } else {
        format!("{count} {noun}s")
    }
}

/// Checks the file; prints one line saying what it describes: the kind,
/// the state, the time span, and how many parameters, events (the model's
/// own, then the scenario's, by name) and diagnostics it has.
pub fn check(args: &CheckArgs) -> Result<()> {
    let source = crate::source::Source::read(&args.file)?;
    let scenario = kinds::load_source(&source)?;
    let dispersed = crate::commands::mc::read_dispersion(&source)?
        .map(|plan| format!(", {}", counted(plan.entries.len(), "dispersed value")))
        .unwrap_or_default();
    let variables: Vec<&str> = scenario
        .simulation
        .variables()
        .iter()
        .map(|q| q.name.as_str())
        .collect();
    let (t0, t_end) = scenario.simulation.span();
    let mut events = scenario.simulation.event_names();
    events.extend(scenario.events.events.iter().map(|e| e.name.clone()));
    let mut listed: Vec<String> = events.iter().take(SHOWN_EVENTS).map(|n| shown(n)).collect();
    if events.len() > SHOWN_EVENTS {
        listed.push("…".to_string());
    }
    let events = match events.len() {
        0 => counted(0, "event"),
        n => format!("{} ({})", counted(n, "event"), listed.join(", ")),
    };
    crate::console::print(&format!(
        "{}: ok: \"{}\" ({}), state ({}), t from {} s to {} s, {}, {}, {}{dispersed}\n",
        args.file.display(),
        scenario.name,
        scenario.simulation.kind(),
        variables.join(", "),
        format_number(t0),
        format_number(t_end),
        counted(scenario.parameters.entries.len(), "parameter"),
        events,
        counted(
            scenario.diagnostics.list.len() + scenario.simulation.quantities().len(),
            "diagnostic"
        ),
    ))?;
    Ok(())
}
