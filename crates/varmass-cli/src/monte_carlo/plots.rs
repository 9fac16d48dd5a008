//! The plots of `varmass mc --out DIR`, drawn from the rows as they stream
//! in (as SVG and PNG, like `varmass run`'s):
//!
//! - `mc_histograms`: a histogram of each main output. For a flight (a
//!   table with `flight.apogee.height_m` and the landing point): the
//!   apogee's height, the landing point's east and north, its distance from
//!   the launch point, the flight's time and the speed off the rail; for
//!   another scenario, its first [`MAX_HISTOGRAMS`] numeric outputs.
//! - `mc_landing` (flights only): the landing points over the ground, with
//!   the 1σ, 2σ and 3σ ellipses of their covariance ([`Ellipse`]: the
//!   points at Mahalanobis distance k from the mean, which hold 39.3 %,
//!   86.5 % and 98.9 % of a two-dimensional normal).
//! - `mc_running_mean`: the running mean of the apogee's height (or the
//!   first output) against the number of samples, with the band of ±1.96
//!   standard errors of the mean.
//!
//! Memory stays bounded whatever the number of samples: the histograms keep
//! their columns' values as `f32` (4 bytes per sample and column: 24 MB
//! for 10^6 flights), the landing points drawn are thinned to at most
//! [`Kept::LIMIT`] (the ellipses use every point, through running sums),
//! and the running mean keeps at most [`Kept::LIMIT`] points of its curve.
//! The samples are independent, so keeping every k-th one keeps a fair
//! sample of them.

use std::path::Path;

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::monte_carlo::columns::Columns;
use crate::monte_carlo::ellipse::{Ellipse, Kept, PlaneMoments};
use crate::monte_carlo::sample::SampleRow;
use crate::number::format_rounded;
use crate::output::labelled;
use crate::output::plot::{padded_range, register_font, tick_label, PlotFormat, LINE};

/// The files the plots are written to (each as `.svg` and `.png`).
pub const PLOT_STEMS: [&str; 3] = ["mc_histograms", "mc_landing", "mc_running_mean"];

/// Histograms drawn for a scenario that is not a flight.
pub const MAX_HISTOGRAMS: usize = 4;

/// Columns of a flight's table that the plots use.
const APOGEE: &str = "flight.apogee.height_m";
const LANDING_EAST: &str = "flight.landing.east_m";
const LANDING_NORTH: &str = "flight.landing.north_m";
const LANDING_TIME: &str = "flight.landing.t_s";
const RAIL_EXIT_SPEED: &str = "flight.rail_exit.speed_m_s";

/// Landing points drawn at most (the rest are thinned out of the drawing).
const DRAWN_POINTS: usize = 5000;

const ELLIPSE_COLOURS: [RGBColor; 3] = [
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(214, 39, 40),
];

/// What a histogram counts.
#[derive(Debug, Clone, Copy)]
enum Measure {
    /// One column of the table.
    Column(usize),
    /// The distance from the origin of the point of two columns.
    Distance(usize, usize),
}

/// One histogram's values.
#[derive(Debug, Clone)]
struct Series {
    label: String,
    measure: Measure,
    values: Vec<f32>,
}

/// The landing points of a flight's samples.
#[derive(Debug, Clone, Default)]
struct Landing {
    east: usize,
    north: usize,
    moments: PlaneMoments,
    points: Kept<(f32, f32)>,
}

/// The running mean of one column (the library's Welford moments) and its
/// curve.
#[derive(Debug, Clone, Default)]
struct RunningMean {
    label: String,
    column: usize,
    moments: varmass::dispersion::RunningMoments,
    /// (count, mean, standard error) after some of the samples.
    curve: Kept<(u64, f64, f64)>,
}

impl RunningMean {
    fn add(&mut self, value: f64) {
        self.moments.push(value);
        if let Some(point) = self.point() {
            self.curve.push(point);
        }
    }

    /// The current (count, mean, standard error), from two samples on.
    fn point(&self) -> Option<(u64, f64, f64)> {
        let m = &self.moments;
        (m.count() >= 2).then(|| (m.count(), m.mean(), m.standard_error()))
    }
}

/// The plots' data, gathered row by row.
#[derive(Debug, Clone)]
pub struct McPlots {
    title: String,
    histograms: Vec<Series>,
    landing: Option<Landing>,
    running: Option<RunningMean>,
}

impl McPlots {
    /// The plots of a table with `columns`; `title` heads each figure.
    pub fn new(columns: &Columns, title: &str) -> Self {
        let find = |name: &str| columns.list.iter().position(|(n, _)| n == name);
        let label = |i: usize| labelled(&columns.list[i].0, &columns.list[i].1);
        let series = |label: String, measure| Series {
            label,
            measure,
            values: Vec::new(),
        };
        let mut histograms = Vec::new();
        let mut landing = None;
        let flight = (find(APOGEE), find(LANDING_EAST), find(LANDING_NORTH));
        let running_column = if let (Some(apogee), Some(east), Some(north)) = flight {
            histograms.push(series("apogee height [m]".into(), Measure::Column(apogee)));
            histograms.push(series("landing east [m]".into(), Measure::Column(east)));
            histograms.push(series("landing north [m]".into(), Measure::Column(north)));
            histograms.push(series(
                "landing distance from the launch point [m]".into(),
                Measure::Distance(east, north),
            ));
            if let Some(time) = find(LANDING_TIME) {
                histograms.push(series("flight time [s]".into(), Measure::Column(time)));
            }
            if let Some(speed) = find(RAIL_EXIT_SPEED) {
                histograms.push(series(
                    "rail exit speed [m/s]".into(),
                    Measure::Column(speed),
                ));
            }
            landing = Some(Landing {
                east,
                north,
                ..Landing::default()
            });
            Some((apogee, "apogee height [m]".to_string()))
        } else {
            let numeric: Vec<usize> = (0..columns.len())
                .filter(|&i| columns.numeric[i] && !columns.list[i].0.starts_with("stats."))
                .take(MAX_HISTOGRAMS)
                .collect();
            for &i in &numeric {
                histograms.push(series(label(i), Measure::Column(i)));
            }
            numeric.first().map(|&i| (i, label(i)))
        };
        let running = running_column.map(|(column, label)| RunningMean {
            label,
            column,
            ..RunningMean::default()
        });
        Self {
            title: title.to_string(),
            histograms,
            landing,
            running,
        }
    }

    /// Takes in one sample's row (a failed sample has no outputs to add).
    pub fn add(&mut self, row: &SampleRow) {
        let value = |i: usize| row.outputs.get(i).map_or(f64::NAN, |c| c.number());
        for series in &mut self.histograms {
            let v = match series.measure {
                Measure::Column(i) => value(i),
                Measure::Distance(i, j) => value(i).hypot(value(j)),
            };
            // A value beyond f32's range (an output of 1e300) is left out
            // of the histogram rather than binned at infinity.
            let kept = v as f32;
            if kept.is_finite() {
                series.values.push(kept);
            }
        }
        if let Some(landing) = &mut self.landing {
            let (east, north) = (value(landing.east), value(landing.north));
            if east.is_finite() && north.is_finite() {
                landing.moments.add(east, north);
                let point = (east as f32, north as f32);
                if point.0.is_finite() && point.1.is_finite() {
                    landing.points.push(point);
                }
            }
        }
        if let Some(running) = &mut self.running {
            let v = value(running.column);
            if v.is_finite() {
                running.add(v);
            }
        }
    }

    /// Draws the plots into `folder` as SVG and PNG; the names of the files
    /// written.
    pub fn draw(&self, folder: &Path) -> Result<Vec<String>> {
        let mut figures = vec![(PLOT_STEMS[0], Figure::Histograms(self))];
        if self.landing.is_some() {
            figures.push((PLOT_STEMS[1], Figure::Landing(self)));
        }
        if self.running.is_some() {
            figures.push((PLOT_STEMS[2], Figure::RunningMean(self)));
        }
        let mut written = Vec::new();
        for (stem, figure) in figures {
            for format in [PlotFormat::Svg, PlotFormat::Png] {
                let name = format!("{stem}.{}", format.extension());
                render(&folder.join(&name), format, &figure)?;
                written.push(name);
            }
        }
        Ok(written)
    }
}

/// One figure to draw.
enum Figure<'a> {
    Histograms(&'a McPlots),
    Landing(&'a McPlots),
    RunningMean(&'a McPlots),
}

impl Figure<'_> {
    fn size(&self) -> (u32, u32) {
        match self {
            Figure::Histograms(plots) => {
                let rows = plots.histograms.len().div_ceil(2).max(1) as u32;
                (1200, 60 + 320 * rows)
            }
            Figure::Landing(_) => (900, 900),
            Figure::RunningMean(_) => (1100, 560),
        }
    }
}

fn render(path: &Path, format: PlotFormat, figure: &Figure<'_>) -> Result<()> {
    register_font();
    let size = figure.size();
    let fail = |e: &dyn std::fmt::Display| anyhow!("cannot draw {}: {e}", path.display());
    match format {
        PlotFormat::Svg => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            draw_on(&root, figure)
                .and_then(|()| root.present())
                .map_err(|e| fail(&e))
        }
        PlotFormat::Png => {
            let root = BitMapBackend::new(path, size).into_drawing_area();
            draw_on(&root, figure)
                .and_then(|()| root.present())
                .map_err(|e| fail(&e))
        }
    }
}

type DrawResult<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure<'_>,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    match figure {
        Figure::Histograms(plots) => draw_histograms(root, plots),
        Figure::Landing(plots) => draw_landing(root, plots),
        Figure::RunningMean(plots) => draw_running_mean(root, plots),
    }
}

/// Bins of `values`: (low edge, high edge, count), √n of them within 10..=60.
fn bins(values: &[f32]) -> Vec<(f64, f64, u64)> {
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(f64::from(v)), hi.max(f64::from(v)))
        });
    if values.is_empty() {
        return Vec::new();
    }
    let count = ((values.len() as f64).sqrt().ceil() as usize).clamp(10, 60);
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        padded_range([lo].into_iter())
    };
    let width = (hi - lo) / count as f64;
    let mut counts = vec![0u64; count];
    for &v in values {
        let at = ((f64::from(v) - lo) / width) as usize;
        counts[at.min(count - 1)] += 1;
    }
    counts
        .into_iter()
        .enumerate()
        .map(|(i, c)| (lo + i as f64 * width, lo + (i + 1) as f64 * width, c))
        .collect()
}

/// Mean and sample standard deviation of `values`, in f64.
fn mean_and_sd(values: &[f32]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
    let squares: f64 = values.iter().map(|&v| (f64::from(v) - mean).powi(2)).sum();
    (mean, (squares / (n - 1.0)).sqrt())
}

fn draw_histograms<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plots: &McPlots,
) -> DrawResult<DB> {
    let body = root.titled(&format!("{}: histograms", plots.title), ("sans-serif", 24))?;
    let rows = plots.histograms.len().div_ceil(2).max(1);
    let areas = body.split_evenly((rows, 2));
    for (area, series) in areas.iter().zip(&plots.histograms) {
        let bins = bins(&series.values);
        let Some(&(x_lo, _, _)) = bins.first() else {
            continue;
        };
        let x_hi = bins.last().map_or(x_lo + 1.0, |b| b.1);
        let top = bins.iter().map(|b| b.2).max().unwrap_or(1).max(1) as f64 * 1.08;
        let caption = if series.values.len() >= 2 {
            let (mean, sd) = mean_and_sd(&series.values);
            format!(
                "n {}, mean {}, sd {}",
                series.values.len(),
                format_rounded(mean, 5),
                format_rounded(sd, 3)
            )
        } else {
            format!("n {}", series.values.len())
        };
        let mut chart = ChartBuilder::on(area)
            .caption(caption, ("sans-serif", 15))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x_lo..x_hi, 0.0..top)?;
        let x_step = (x_hi - x_lo) / 6.0;
        chart
            .configure_mesh()
            .x_labels(6)
            .x_label_formatter(&|v| tick_label(*v, x_step))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .x_desc(series.label.as_str())
            .y_desc("samples")
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .light_line_style(WHITE)
            .draw()?;
        chart.draw_series(bins.iter().map(|&(lo, hi, count)| {
            Rectangle::new([(lo, 0.0), (hi, count as f64)], LINE.mix(0.75).filled())
        }))?;
        chart.draw_series(bins.iter().map(|&(lo, hi, count)| {
            Rectangle::new([(lo, 0.0), (hi, count as f64)], WHITE.stroke_width(1))
        }))?;
    }
    Ok(())
}

fn draw_landing<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plots: &McPlots,
) -> DrawResult<DB> {
    let Some(landing) = &plots.landing else {
        return Ok(());
    };
    let body = root.titled(
        &format!("{}: landing points", plots.title),
        ("sans-serif", 24),
    )?;
    let moments = landing.moments;
    let ellipses: Vec<Ellipse> = moments
        .covariance()
        .map(|c| {
            (1..=3)
                .filter_map(|k| Ellipse::of_covariance(moments.mean, c, f64::from(k)))
                .collect()
        })
        .unwrap_or_default();
    let kept = landing.points.items();
    let step = kept.len().div_ceil(DRAWN_POINTS).max(1);
    let drawn: Vec<(f64, f64)> = kept
        .iter()
        .step_by(step)
        .map(|&(e, n)| (f64::from(e), f64::from(n)))
        .collect();
    let outlines: Vec<Vec<(f64, f64)>> = ellipses.iter().map(|e| e.outline(180)).collect();
    let every = || {
        drawn
            .iter()
            .copied()
            .chain(outlines.iter().flatten().copied())
            .chain([(0.0, 0.0)])
    };
    let (mut x_lo, mut x_hi) = padded_range(every().map(|p| p.0));
    let (mut y_lo, mut y_hi) = padded_range(every().map(|p| p.1));
    let span = (x_hi - x_lo).max(y_hi - y_lo);
    for (lo, hi) in [(&mut x_lo, &mut x_hi), (&mut y_lo, &mut y_hi)] {
        let middle = 0.5 * (*lo + *hi);
        (*lo, *hi) = (middle - 0.5 * span, middle + 0.5 * span);
    }
    let caption = format!(
        "{} landings ({} drawn); mean east {} m, north {} m",
        moments.count,
        drawn.len(),
        format_rounded(moments.mean.0, 4),
        format_rounded(moments.mean.1, 4)
    );
    let mut chart = ChartBuilder::on(&body)
        .caption(caption, ("sans-serif", 15))
        .margin(16)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)?;
    let step = span / 10.0;
    chart
        .configure_mesh()
        .x_label_formatter(&|v| tick_label(*v, step))
        .y_label_formatter(&|v| tick_label(*v, step))
        .x_desc("east [m]")
        .y_desc("north [m]")
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()?;
    chart.draw_series(
        drawn
            .iter()
            .map(|&p| Circle::new(p, 2, LINE.mix(0.45).filled())),
    )?;
    for (k, (outline, colour)) in outlines.iter().zip(ELLIPSE_COLOURS).enumerate() {
        chart
            .draw_series(LineSeries::new(
                outline.iter().copied(),
                colour.stroke_width(2),
            ))?
            .label(format!("{}σ ellipse", k + 1))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2)));
    }
    chart
        .draw_series([Cross::new(moments.mean, 7, BLACK.stroke_width(2))])?
        .label("mean landing point")
        .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(2)));
    chart
        .draw_series([TriangleMarker::new((0.0, 0.0), 7, BLACK.filled())])?
        .label("launch point")
        .legend(|(x, y)| TriangleMarker::new((x + 10, y), 5, BLACK.filled()));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()?;
    Ok(())
}

fn draw_running_mean<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plots: &McPlots,
) -> DrawResult<DB> {
    let Some(running) = &plots.running else {
        return Ok(());
    };
    let body = root.titled(
        &format!("{}: running mean", plots.title),
        ("sans-serif", 24),
    )?;
    let mut curve: Vec<(u64, f64, f64)> = running.curve.items().to_vec();
    if let Some(last) = running.point() {
        if curve.last().map(|p| p.0) != Some(last.0) {
            curve.push(last);
        }
    }
    let Some(&(last_count, last_mean, last_error)) = curve.last() else {
        return Ok(());
    };
    // The band from a tenth of the samples on sets the vertical range, so
    // that the first few samples' wide band does not flatten the rest.
    let from = (last_count / 10).max(2);
    let shown = curve.iter().filter(|p| p.0 >= from);
    let (y_lo, y_hi) = padded_range(shown.flat_map(|&(_, m, e)| [m - 1.96 * e, m + 1.96 * e]));
    let (x_lo, x_hi) = (0.0, last_count as f64);
    let caption = format!(
        "after {last_count} samples: mean {} ± {} (1.96 standard errors)",
        format_rounded(last_mean, 6),
        format_rounded(1.96 * last_error, 3)
    );
    let mut chart = ChartBuilder::on(&body)
        .caption(caption, ("sans-serif", 15))
        .margin(16)
        .x_label_area_size(40)
        .y_label_area_size(90)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)?;
    let (x_step, y_step) = ((x_hi - x_lo) / 10.0, (y_hi - y_lo) / 10.0);
    chart
        .configure_mesh()
        .x_label_formatter(&|v| tick_label(*v, x_step))
        .y_label_formatter(&|v| tick_label(*v, y_step))
        .x_desc("samples")
        .y_desc(format!("running mean of {}", running.label))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(WHITE)
        .draw()?;
    let clamp = |v: f64| v.clamp(y_lo, y_hi);
    let band: Vec<(f64, f64)> = curve
        .iter()
        .map(|&(n, m, e)| (n as f64, clamp(m + 1.96 * e)))
        .chain(
            curve
                .iter()
                .rev()
                .map(|&(n, m, e)| (n as f64, clamp(m - 1.96 * e))),
        )
        .collect();
    chart
        .draw_series([Polygon::new(band, LINE.mix(0.2).filled())])?
        .label("± 1.96 standard errors of the mean")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], LINE.mix(0.2).filled()));
    chart
        .draw_series(LineSeries::new(
            curve.iter().map(|&(n, m, _)| (n as f64, clamp(m))),
            LINE.stroke_width(2),
        ))?
        .label("running mean")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], LINE.stroke_width(2)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests;
