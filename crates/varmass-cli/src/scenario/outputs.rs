//! The `[output]` table: how the trajectory is sampled and what is plotted
//! when `varmass run --out DIR` writes its folder.
//!
//! ```toml
//! [output]
//! grid_step = 0.1           # sample every 0.1 s (dense output); default: every step
//! plot = ["x", "v"]         # quantities to plot against t, each once, at most 8; [] for no plot
//! plot_formats = ["svg", "png"]
//! ```

pub use crate::output::plot::{PlotFormat, MAX_PANELS};
use crate::scenario::reader::{quoted_list, Node, Result, Table};

/// Keys of `[output]`.
pub const KEYS: &[&str] = &["grid_step", "plot", "plot_formats"];

/// Most samples a grid may have (its times are held in memory).
pub const MAX_GRID_POINTS: f64 = 1e7;

/// Most values (samples times columns: `t`, the state, the model's
/// quantities, the diagnostics) a grid may give over the whole span: about
/// 400 MB of `trajectory.csv` and seconds of work. Calisto's 67 columns
/// at `grid_step = 6e-5` (1e7 samples) took 10.6 s to sample without
/// writing anything (the class of the fuzzers' "hangs"), and wrote 269 MB
/// with its plots in 4.8 s at `grid_step = 0.001` (3e5 samples flown of
/// the 6e5 its span allows, now refused: the bound takes the whole span).
pub const MAX_GRID_VALUES: f64 = 2e7;

/// What `[output]` says.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSettings {
    /// Sampling interval, s (none: every step).
    pub grid_step_s: Option<f64>,
    /// Quantities to plot (none: the model's default).
    pub plot: Option<Vec<String>>,
    /// Where each plotted name was written, for messages.
    pub plot_nodes: Vec<std::ops::Range<usize>>,
    /// Image formats.
    pub formats: Vec<PlotFormat>,
}

impl Default for OutputSettings {
    fn default() -> Self {
        Self {
            grid_step_s: None,
            plot: None,
            plot_nodes: Vec::new(),
            formats: vec![PlotFormat::Svg, PlotFormat::Png],
        }
    }
}

/// Reads `[output]` (absent means the defaults); `span` is the model's time
/// span and `columns` the trajectory's (`t`, the state, the model's
/// quantities, the diagnostics), to bound the grid.
pub fn read(table: Option<Table<'_>>, span: (f64, f64), columns: usize) -> Result<OutputSettings> {
    let mut settings = OutputSettings::default();
    let Some(table) = table else {
        return Ok(settings);
    };
    if let Some(node) = table.get("grid_step") {
        let step = node.positive()?;
        let points = (span.1 - span.0).abs() / step;
        if points > MAX_GRID_POINTS {
            return Err(node
                .error(format!(
                    "a grid step of {} s gives {points:.3e} samples",
                    crate::number::format_number(step)
                ))
                .expected(format!("at most {MAX_GRID_POINTS:e} samples; leave `grid_step` out to sample every step")));
        }
        let values = points * columns as f64;
        if values > MAX_GRID_VALUES {
            return Err(node
                .error(format!(
                    "a grid step of {} s gives {points:.3e} samples of {columns} columns, {values:.3e} values",
                    crate::number::format_number(step)
                ))
                .expected(format!(
                    "at most {MAX_GRID_VALUES:e} values (a grid step of at least {} s here); leave `grid_step` out to sample every step",
                    crate::number::format_number((span.1 - span.0).abs() * columns as f64 / MAX_GRID_VALUES)
                )));
        }
        settings.grid_step_s = Some(step);
    }
    if let Some(node) = table.get("plot") {
        let mut names: Vec<String> = Vec::new();
        for (k, item) in node.array()?.iter().enumerate() {
            let name = item.string()?;
            if let Some(first) = names.iter().position(|n| n == name) {
                return Err(item
                    .error(format!(
                        "`{name}` is plotted twice (entries {} and {} of `{}`)",
                        first + 1,
                        k + 1,
                        node.path
                    ))
                    .expected("each quantity once"));
            }
            if k == MAX_PANELS {
                return Err(item
                    .error(format!(
                        "`{}` has more than {MAX_PANELS} entries: a plot has at most {MAX_PANELS} panels",
                        node.path
                    ))
                    .expected(format!("at most {MAX_PANELS} quantities to plot")));
            }
            names.push(name.to_string());
            settings.plot_nodes.push(item.span.clone());
        }
        settings.plot = Some(names);
    }
    if let Some(node) = table.get("plot_formats") {
        settings.formats = read_formats(&node)?;
    }
    Ok(settings)
}

fn read_formats(node: &Node<'_>) -> Result<Vec<PlotFormat>> {
    let choices = ["svg", "png"];
    let mut formats = Vec::new();
    for item in node.array()? {
        let format = match item
            .choice(&choices)
            .map_err(|e| e.expected(format!("one of {}", quoted_list(&choices))))?
        {
            "png" => PlotFormat::Png,
            _ => PlotFormat::Svg,
        };
        if !formats.contains(&format) {
            formats.push(format);
        }
    }
    Ok(formats)
}
