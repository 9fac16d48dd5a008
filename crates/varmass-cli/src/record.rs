//! The observer of `varmass run`: it computes the diagnostics at each
//! sample, streams rows to `trajectory.csv`, keeps thinned samples for the
//! plots, records every event with its state, and moves the progress bar.
//! At the end it writes the folder's files and builds the [`Summary`].
//!
//! A recorder [for the table's outputs](Recorder::for_outputs) (`varmass
//! mc`'s samples) keeps only what [`write_outputs`](crate::monte_carlo::columns::write_outputs)
//! reads of the summary: the events' times and states (not their
//! diagnostics), the final entry and the counts; the units it gives by
//! name ([`Recorder::unit`]), and the kind's report's numbers come from the
//! kind. The run itself is the same: it samples as `varmass run`
//! does, so the solve takes the same steps.

use std::path::Path;

use anyhow::{Context as _, Result};

use crate::output::csv::CsvWriter;
use crate::output::labelled;
use crate::output::path_plot;
use crate::output::plot::PlotFormat;
use crate::output::plot::{self, Panel, Thinned, MAX_PANELS};
use crate::output::summary::{self, EventEntry, FinalEntry, InitialEntry, Summary};
use crate::progress::Progress;
use crate::scenario::{Diagnostics, Scenario};
use crate::simulation::{Quantity, RunEnd, RunObserver, Scope};

/// The model quantities the text summary shows (the others are in the JSON
/// and the CSV).
const TEXT_QUANTITIES: &[&str] = &[
    "altitude",
    "downrange",
    "flight_path_angle",
    "momentum",
    "speed",
    "kinetic_energy",
    "potential_energy",
    "mechanical_energy",
    // The drum's and the chain's (what the drum's text showed when they
    // were diagnostics of the kind's own).
    "energy",
    "tension",
    "support_force",
];

/// Records a run.
pub struct Recorder {
    variables: Vec<Quantity>,
    /// How many of `diagnostic_quantities` are the model's quantities
    /// (after the variables in every row).
    quantity_count: usize,
    quantity_values: Vec<f64>,
    diagnostics: Diagnostics,
    /// The model's quantities, then the scenario's diagnostics.
    diagnostic_quantities: Vec<Quantity>,
    scope: Scope,
    /// Variables then diagnostics, for the current sample.
    row: Vec<f64>,
    diagnostic_values: Vec<f64>,
    csv: Option<CsvWriter>,
    /// Which columns of `row` are plotted, and their samples.
    plot: Option<(Vec<usize>, Thinned)>,
    /// The columns of a path's east, north and height, and their samples.
    path: Option<([usize; 3], Thinned)>,
    events: Vec<EventEntry>,
    /// The first sample: the start of the run.
    initial: Option<InitialEntry>,
    progress: Progress,
    /// Time of the last sample written.
    last_t: Option<f64>,
    /// The trajectory kept in memory ([`keep_in_memory`](Self::keep_in_memory)):
    /// each sample's t then its row, one after the other.
    memory: Option<Vec<f64>>,
    /// Only what the table's outputs read (module docs).
    lean: bool,
}

impl Recorder {
    /// A recorder for `scenario`; with `folder`, it writes the trajectory
    /// there (and keeps samples for plots).
    pub fn new(scenario: &Scenario, folder: Option<&Path>, progress: Progress) -> Result<Self> {
        let variables = scenario.simulation.variables().to_vec();
        let quantities = scenario.simulation.quantities();
        let diagnostic_quantities: Vec<Quantity> = quantities
            .iter()
            .cloned()
            .chain(scenario.diagnostics.list.iter().map(|d| d.quantity.clone()))
            .collect();
        let row_length = variables.len() + diagnostic_quantities.len();
        let path = match (folder, scenario.simulation.path_columns()) {
            (Some(_), Some(names)) if !scenario.output.formats.is_empty() => {
                let find = |name: &str| {
                    variables
                        .iter()
                        .chain(&diagnostic_quantities)
                        .position(|q| q.name == name)
                };
                match (find(names[0]), find(names[1]), find(names[2])) {
                    (Some(e), Some(n), Some(h)) => Some(([e, n, h], Thinned::new(3))),
                    _ => None,
                }
            }
            _ => None,
        };
        let (csv, plot) = match folder {
            Some(folder) => {
                let columns: Vec<Quantity> = variables
                    .iter()
                    .chain(&diagnostic_quantities)
                    .cloned()
                    .collect();
                let path = folder.join("trajectory.csv");
                let csv = CsvWriter::create(&path, &columns)
                    .with_context(|| format!("cannot write {}", path.display()))?;
                let wanted = scenario.output.plot.clone().unwrap_or_else(|| {
                    // The kind's choice, then the scenario's own diagnostics.
                    let mut names = scenario.simulation.default_plots();
                    names.extend(diagnostic_quantities.iter().map(|q| q.name.clone()));
                    names
                });
                let indices: Vec<usize> = wanted
                    .iter()
                    .filter_map(|name| columns.iter().position(|q| &q.name == name))
                    .take(MAX_PANELS)
                    .collect();
                let plot =
                    (!indices.is_empty() && !scenario.output.formats.is_empty()).then(|| {
                        let buffer = Thinned::new(indices.len());
                        (indices, buffer)
                    });
                (Some(csv), plot)
            }
            None => (None, None),
        };
        Ok(Self {
            quantity_values: vec![0.0; quantities.len()],
            quantity_count: quantities.len(),
            row: vec![0.0; row_length],
            diagnostic_values: vec![0.0; diagnostic_quantities.len()],
            variables,
            diagnostics: scenario.diagnostics.clone(),
            diagnostic_quantities,
            scope: scenario.scope(),
            csv,
            plot,
            path,
            events: Vec::new(),
            initial: None,
            progress,
            last_t: None,
            memory: None,
            lean: false,
        })
    }

    /// A recorder that keeps only what the table's outputs read of the
    /// summary (module docs), writing nothing.
    pub fn for_outputs(scenario: &Scenario, progress: Progress) -> Result<Self> {
        let mut recorder = Self::new(scenario, None, progress)?;
        recorder.lean = true;
        Ok(recorder)
    }

    /// Keeps the trajectory in memory as well (for a program that embeds
    /// the command line, such as the Python bindings): every sample's `t`
    /// and row, in the columns of `trajectory.csv`
    /// ([`columns`](Self::columns)).
    pub fn keep_in_memory(&mut self) {
        self.memory = Some(Vec::new());
    }

    /// The trajectory's columns after `t`: the state variables, then the
    /// model's quantities and the scenario's diagnostics (as in
    /// `trajectory.csv`).
    pub fn columns(&self) -> Vec<Quantity> {
        self.variables
            .iter()
            .chain(&self.diagnostic_quantities)
            .cloned()
            .collect()
    }

    /// The trajectory kept in memory, row after row (`t` then the
    /// [`columns`](Self::columns)), if [`keep_in_memory`](Self::keep_in_memory)
    /// was asked; it is left empty.
    pub fn take_memory(&mut self) -> Option<Vec<f64>> {
        self.memory.take()
    }

    /// Evaluates the diagnostics at (t, state) with the model's
    /// `quantities` there into `diagnostic_values` (the quantities first),
    /// each once, after those it uses (whose values it reads from its
    /// slot in the scope).
    fn diagnose(&mut self, t: f64, state: &[f64], quantities: &[f64]) {
        let q = self.quantity_count;
        if quantities.len() == q {
            self.quantity_values.copy_from_slice(quantities);
        } else {
            self.quantity_values.fill(f64::NAN);
        }
        self.diagnostic_values[..q].copy_from_slice(&self.quantity_values);
        let diagnostics = &self.diagnostics;
        if diagnostics.list.is_empty() {
            return;
        }
        self.scope.set(t, state);
        self.scope.derived_mut(q + diagnostics.list.len())[..q]
            .copy_from_slice(&self.quantity_values);
        for &i in &diagnostics.order {
            let value = diagnostics.list[i].formula.eval(self.scope.values());
            self.scope.set_slot(diagnostics.first_slot + i, value);
            self.diagnostic_values[q + i] = value;
        }
    }

    /// Builds the summary of the run that ended with `end`.
    ///
    /// A recorder [for the table's outputs](Self::for_outputs) hands over
    /// its events (once) and leaves out the units (see [`unit`](Self::unit)),
    /// the kind's report (its numbers come from
    /// [`Simulation::report_numbers`](crate::simulation::Simulation::report_numbers)),
    /// the notes, the text and the warnings.
    pub fn summary(&mut self, scenario: &Scenario, end: &RunEnd) -> Summary {
        self.diagnose(end.t, &end.state, &end.quantities);
        let events = if self.lean {
            std::mem::take(&mut self.events)
        } else {
            self.events.clone()
        };
        let mut summary = Summary {
            scenario: scenario.name.clone(),
            kind: scenario.simulation.kind().to_string(),
            units: if self.lean {
                serde_json::Map::new()
            } else {
                summary::units(self.variables.iter().chain(&self.diagnostic_quantities))
            },
            initial: self.initial.clone(),
            events,
            end: FinalEntry {
                t: end.t,
                stop: end.stop.clone(),
                state: summary::values(&self.variables, &end.state),
                diagnostics: summary::values(&self.diagnostic_quantities, &self.diagnostic_values),
            },
            stats: end.stats.into(),
            notes: Vec::new(),
            actions: end
                .actions
                .iter()
                .map(|a| summary::ActionEntry {
                    event: a.event.to_string(),
                    t: a.t,
                    action: a.action.to_string(),
                })
                .collect(),
            report: serde_json::Map::new(),
            report_text: Vec::new(),
            warnings: Vec::new(),
            text_hidden: Vec::new(),
        };
        if self.lean {
            return summary;
        }
        summary.text_hidden = self.diagnostic_quantities[..self.quantity_count]
            .iter()
            .map(|q| q.name.clone())
            .filter(|n| !TEXT_QUANTITIES.contains(&n.as_str()))
            .collect();
        summary.notes = scenario.simulation.notes(&summary);
        if let Some(report) = scenario.simulation.report() {
            summary.report.insert(report.name, report.json);
            summary.report_text = report.text;
            summary.warnings = report.warnings;
        }
        summary
    }

    /// The unit of `t`, a variable or a diagnostic by name, as the
    /// summary's `units` give it; empty for another name.
    pub fn unit(&self, name: &str) -> &str {
        // The last of a name, as the units object keeps it.
        self.variables
            .iter()
            .chain(&self.diagnostic_quantities)
            .rev()
            .find(|q| q.name == name)
            .map(|q| q.unit.as_str())
            .or((name == "t").then_some("s"))
            .unwrap_or("")
    }

    /// Finishes the files in `folder`: the CSV, `summary.json`, the plots.
    pub fn write_files(
        &mut self,
        folder: &Path,
        summary: &Summary,
        formats: &[PlotFormat],
    ) -> Result<()> {
        self.progress.finish();
        if let Some(csv) = self.csv.take() {
            csv.finish().context("cannot write trajectory.csv")?;
        }
        let path = folder.join(crate::output::MARKER);
        std::fs::write(&path, summary.to_json() + "\n")
            .with_context(|| format!("cannot write {}", path.display()))?;
        if let Some((indices, buffer)) = &self.plot {
            let columns: Vec<&Quantity> = self
                .variables
                .iter()
                .chain(&self.diagnostic_quantities)
                .collect();
            let panels: Vec<Panel> = indices
                .iter()
                .enumerate()
                .map(|(k, &i)| Panel {
                    label: labelled(&columns[i].name, &columns[i].unit),
                    points: buffer.points(k),
                })
                .collect();
            let events: Vec<(String, f64)> = summary
                .events
                .iter()
                .map(|e| (e.name.clone(), e.t))
                .collect();
            let title = format!("{} ({})", summary.scenario, summary.kind);
            for format in formats {
                let path = folder.join(format!("plot.{}", format.extension()));
                plot::draw(&path, *format, &title, &panels, &events)?;
            }
        }
        if let Some((_, buffer)) = &self.path {
            let (east, north, height) = (buffer.points(0), buffer.points(1), buffer.points(2));
            let samples: Vec<(f64, f64, f64)> = east
                .iter()
                .zip(&north)
                .zip(&height)
                .map(|((e, n), h)| (e.1, n.1, h.1))
                .collect();
            let panels = path_plot::panels(&samples);
            let title = format!("{} ({}): path", summary.scenario, summary.kind);
            for format in formats {
                let path = folder.join(format!("path.{}", format.extension()));
                path_plot::draw(&path, *format, &title, &panels)?;
            }
        }
        Ok(())
    }

    /// Ends the trajectory at the run's final point, when the samples
    /// (on a grid, say) did not reach it.
    pub fn end_trajectory(&mut self, end: &RunEnd) {
        if self.last_t != Some(end.t) && self.keeps_rows() {
            self.sample(end.t, &end.state, &end.quantities);
        }
    }

    /// Whether the samples' rows go anywhere (a file, a plot, memory).
    fn keeps_rows(&self) -> bool {
        self.csv.is_some() || self.plot.is_some() || self.memory.is_some()
    }

    /// Removes the progress bar.
    pub fn finish_progress(&mut self) {
        self.progress.finish();
    }
}

impl RunObserver for Recorder {
    /// Always: `varmass run` solves the same way with or without `--out`
    /// (and whether stderr is a terminal), sampling as `[output]` says, so
    /// that `--json` and `summary.json` report the same run, down to the
    /// dense-output evaluations of a `grid_step` in `rhs_evals`.
    fn wants_samples(&self) -> bool {
        true
    }

    /// No quantity (`Some(&[])`) for a recorder of a Monte Carlo sample
    /// (`for_outputs`) that keeps no rows: it reads the samples' times
    /// alone (the progress); all of them (`None`) otherwise.
    fn sample_quantities(&self) -> Option<&[usize]> {
        (self.lean && !self.keeps_rows()).then_some(&[])
    }

    fn sample(&mut self, t: f64, state: &[f64], quantities: &[f64]) {
        self.progress.update(t);
        if self.initial.is_none() && !self.lean {
            // The start (once per run: not in the step loop's steady state).
            self.diagnose(t, state, quantities);
            self.initial = Some(InitialEntry {
                t,
                state: summary::values(&self.variables, state),
                diagnostics: summary::values(&self.diagnostic_quantities, &self.diagnostic_values),
            });
        }
        if !self.keeps_rows() {
            return;
        }
        self.last_t = Some(t);
        self.diagnose(t, state, quantities);
        let n = state.len().min(self.variables.len());
        self.row[..n].copy_from_slice(&state[..n]);
        let offset = self.variables.len();
        self.row[offset..].copy_from_slice(&self.diagnostic_values);
        if let Some(csv) = &mut self.csv {
            csv.row(t, &self.row);
        }
        if let Some(memory) = &mut self.memory {
            memory.push(t);
            memory.extend_from_slice(&self.row);
        }
        if let Some((columns, buffer)) = &mut self.path {
            buffer.push(t, &columns.map(|i| self.row[i]));
        }
        if let Some((indices, buffer)) = &mut self.plot {
            let mut selected = [0.0; MAX_PANELS];
            for (slot, &i) in selected.iter_mut().zip(indices.iter()) {
                *slot = self.row[i];
            }
            buffer.push(t, &selected[..indices.len()]);
        }
    }

    /// An event's state as the model's change there leaves it for masses:
    /// a mass (a state variable in kg) that the event's location left a
    /// hair below zero, such as an element that empties at the event
    /// (−2.7e-15 kg), is shown as 0, as the final state shows it after the
    /// model's change (which clamps it). See [`settle_round_off_masses`].
    fn event(&mut self, name: &str, t: f64, state: &[f64], quantities: &[f64]) {
        let mut state = state.to_vec();
        settle_round_off_masses(&self.variables, &mut state);
        let state = state.as_slice();
        let diagnostics = if self.lean {
            summary::Values::new()
        } else {
            self.diagnose(t, state, quantities);
            summary::values(&self.diagnostic_quantities, &self.diagnostic_values)
        };
        self.events.push(EventEntry {
            name: name.to_string(),
            t,
            state: summary::values(&self.variables, state),
            diagnostics,
        });
    }
}

/// Sets to 0 the masses (state variables in kg) that are negative by no
/// more than round-off: 1e-12 of the largest mass in the state (at least
/// 1 kg), the threshold at which the library's models count an element as
/// empty. A mass further below zero is left as it is, to be seen.
pub fn settle_round_off_masses(variables: &[Quantity], state: &mut [f64]) {
    let masses = || {
        variables
            .iter()
            .zip(0..state.len())
            .filter(|(q, _)| q.unit == "kg")
            .map(|(_, i)| i)
    };
    let scale = masses().map(|i| state[i].abs()).fold(1.0, f64::max);
    for i in masses().collect::<Vec<_>>() {
        if state[i] < 0.0 && state[i] >= -1e-12 * scale {
            state[i] = 0.0;
        }
    }
}
