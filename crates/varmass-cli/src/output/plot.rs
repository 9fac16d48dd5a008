//! Plots of quantities against time, one panel each, with the events drawn
//! as labelled vertical lines: SVG, and PNG whose text is drawn with an
//! embedded font (DejaVu Sans, from the `dejavu` crate), so that it renders
//! on a machine without any system font.
//!
//! The samples for plotting are kept by a [`Thinned`] buffer of bounded
//! size: when it fills, every other sample is dropped and only every
//! second one is kept from then on, so a run of any length plots from at
//! most [`Thinned::LIMIT`] points per quantity.

use std::path::Path;
use std::sync::Once;

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Most panels in one plot (`[output] plot` may not list more; of the
/// kind's default choice, the first ones are drawn).
pub const MAX_PANELS: usize = 8;

/// An image format for plots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlotFormat {
    /// Scalable vector graphics.
    Svg,
    /// A bitmap, text drawn with the embedded font.
    Png,
}

impl PlotFormat {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            PlotFormat::Svg => "svg",
            PlotFormat::Png => "png",
        }
    }
}

/// Samples kept for plotting, thinned to a bounded number.
#[derive(Debug, Clone)]
pub struct Thinned {
    times: Vec<f64>,
    values: Vec<Vec<f64>>,
    stride: u64,
    seen: u64,
    last: Option<(f64, Vec<f64>)>,
}

impl Thinned {
    /// Most samples kept (between LIMIT / 2 and LIMIT once thinning starts).
    pub const LIMIT: usize = 4000;

    /// A buffer for `columns` quantities.
    pub fn new(columns: usize) -> Self {
        Self {
            times: Vec::with_capacity(Self::LIMIT),
            values: vec![Vec::with_capacity(Self::LIMIT); columns],
            stride: 1,
            seen: 0,
            last: None,
        }
    }

    /// Offers one sample (one value per column).
    pub fn push(&mut self, t: f64, values: &[f64]) {
        let keep = self.seen % self.stride == 0;
        self.seen += 1;
        if !keep {
            match &mut self.last {
                Some((lt, lv)) => {
                    *lt = t;
                    lv.clear();
                    lv.extend_from_slice(values);
                }
                None => self.last = Some((t, values.to_vec())),
            }
            return;
        }
        self.last = None;
        self.times.push(t);
        for (column, v) in self.values.iter_mut().zip(values) {
            column.push(*v);
        }
        if self.times.len() >= Self::LIMIT {
            let halve = |v: &mut Vec<f64>| {
                let kept: Vec<f64> = v.iter().step_by(2).copied().collect();
                *v = kept;
            };
            halve(&mut self.times);
            self.values.iter_mut().for_each(halve);
            self.stride *= 2;
        }
    }

    /// The points of column `index`, with the latest sample at the end.
    pub fn points(&self, index: usize) -> Vec<(f64, f64)> {
        let Some(column) = self.values.get(index) else {
            return Vec::new();
        };
        let mut points: Vec<(f64, f64)> = self
            .times
            .iter()
            .copied()
            .zip(column.iter().copied())
            .collect();
        if let Some((t, values)) = &self.last {
            if let Some(&v) = values.get(index) {
                points.push((*t, v));
            }
        }
        points.retain(|(t, v)| t.is_finite() && v.is_finite());
        points
    }
}

/// Points drawn per panel when the samples are few: the curve between
/// samples is then the monotone cubic (PCHIP) through them. (Segments
/// shorter than a few pixels make plotters' thick bitmap lines ragged.)
pub const SMOOTH_POINTS: usize = 150;

/// Most points drawn per panel: more samples are reduced to the least and
/// the greatest of each run of samples, which keeps the envelope of fast
/// oscillations.
pub const DRAWN_POINTS: usize = 800;

/// Reduces `points` to at most about `limit`: the samples are cut into
/// `limit / 2` runs, and the least and greatest value of each run are
/// kept, in time order, with the first and last samples.
pub fn reduce(points: &[(f64, f64)], limit: usize) -> Vec<(f64, f64)> {
    let buckets = (limit / 2).max(1);
    if points.len() <= limit {
        return points.to_vec();
    }
    let size = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets + 2);
    out.push(points[0]);
    for chunk in points.chunks(size) {
        let (mut low, mut high) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[low].1 {
                low = i;
            }
            if p.1 > chunk[high].1 {
                high = i;
            }
        }
        let (a, b) = (low.min(high), low.max(high));
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    if let Some(&last) = points.last() {
        out.push(last);
    }
    out
}

/// The samples with points added between them on the monotone cubic
/// Hermite interpolant of Fritsch and Carlson (PCHIP): smooth where the
/// trajectory is, never overshooting a sample. Intervals of zero length
/// (a jump at an event) stay jumps.
pub fn smooth(points: &[(f64, f64)], target: usize) -> Vec<(f64, f64)> {
    let n = points.len();
    if n < 3 || n >= target {
        return points.to_vec();
    }
    let per_interval = (target / (n - 1)).max(1);
    let secant: Vec<f64> = points
        .windows(2)
        .map(|w| {
            let dt = w[1].0 - w[0].0;
            if dt != 0.0 {
                (w[1].1 - w[0].1) / dt
            } else {
                f64::NAN
            }
        })
        .collect();
    let mut slope = vec![0.0; n];
    for i in 0..n {
        let left = if i > 0 { secant[i - 1] } else { f64::NAN };
        let right = if i + 1 < n { secant[i] } else { f64::NAN };
        slope[i] = match (left.is_finite(), right.is_finite()) {
            (true, true) if left * right > 0.0 => {
                // Weighted harmonic mean (Fritsch & Butland).
                let h0 = points[i].0 - points[i - 1].0;
                let h1 = points[i + 1].0 - points[i].0;
                let (w0, w1) = (2.0 * h1 + h0, h1 + 2.0 * h0);
                (w0 + w1) / (w0 / left + w1 / right)
            }
            (true, true) => 0.0,
            (true, false) => left,
            (false, true) => right,
            (false, false) => 0.0,
        };
    }
    let mut out = Vec::with_capacity(target + n);
    for i in 0..n - 1 {
        let ((t0, y0), (t1, y1)) = (points[i], points[i + 1]);
        out.push((t0, y0));
        let h = t1 - t0;
        if !secant[i].is_finite() || h == 0.0 {
            continue;
        }
        for k in 1..per_interval {
            let s = k as f64 / per_interval as f64;
            let (s2, s3) = (s * s, s * s * s);
            let y = (2.0 * s3 - 3.0 * s2 + 1.0) * y0
                + (s3 - 2.0 * s2 + s) * h * slope[i]
                + (-2.0 * s3 + 3.0 * s2) * y1
                + (s3 - s2) * h * slope[i + 1];
            out.push((t0 + s * h, y));
        }
    }
    out.push(points[n - 1]);
    out
}

/// One panel: a label with its unit, and its points.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Axis label, e.g. `x [m]`.
    pub label: String,
    /// (t, value) points.
    pub points: Vec<(f64, f64)>,
}

static FONT: Once = Once::new();

/// Registers the embedded font under the family names plotters asks for.
pub(crate) fn register_font() {
    FONT.call_once(|| {
        for family in ["sans-serif", "serif", "monospace"] {
            // The font is embedded and valid; a failure only means no text.
            let _ =
                plotters::style::register_font(family, FontStyle::Normal, dejavu::sans::regular());
            let _ = plotters::style::register_font(family, FontStyle::Bold, dejavu::sans::bold());
        }
    });
}

pub(crate) const LINE: RGBColor = RGBColor(31, 119, 180);
const EVENT: RGBColor = RGBColor(214, 39, 40);
const WIDTH: u32 = 1000;
const PANEL_HEIGHT: u32 = 240;
const TITLE_HEIGHT: u32 = 50;

/// Draws `panels` stacked, sharing the time axis, with `events` (name,
/// time) as vertical lines, into `path`.
pub fn draw(
    path: &Path,
    format: PlotFormat,
    title: &str,
    panels: &[Panel],
    events: &[(String, f64)],
) -> Result<()> {
    register_font();
    let height = TITLE_HEIGHT + PANEL_HEIGHT * panels.len().max(1) as u32;
    let size = (WIDTH, height);
    match format {
        PlotFormat::Svg => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            draw_on(&root, title, panels, events, false)
                .map_err(|e| anyhow!("cannot draw {}: {e}", path.display()))?;
            root.present()
                .map_err(|e| anyhow!("cannot write {}: {e}", path.display()))
        }
        PlotFormat::Png => {
            let root = BitMapBackend::new(path, size).into_drawing_area();
            draw_on(&root, title, panels, events, true)
                .map_err(|e| anyhow!("cannot draw {}: {e}", path.display()))?;
            root.present()
                .map_err(|e| anyhow!("cannot write {}: {e}", path.display()))
        }
    }
}

/// The range of `values`, widened a little (and made non-empty).
pub(crate) fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()) || span == 0.0 {
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - pad, hi + pad);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// A tick's text, with as many decimals as ticks `step` apart need, no
/// "-0", and scientific notation for very large or small values.
pub(crate) fn tick_label(value: f64, step: f64) -> String {
    let step = step.abs();
    if value.abs() <= 1e-9 * step {
        return "0".to_string();
    }
    let magnitude = value.abs().max(step);
    if !(1e-3..1e6).contains(&magnitude) {
        return format!("{value:.2e}");
    }
    let decimals = if step > 0.0 {
        (-step.log10().floor()).max(0.0) as usize
    } else {
        2
    };
    format!("{value:.decimals$}")
}

/// At most this many events get a dashed line (more would hide the curves).
pub const MAX_EVENT_LINES: usize = 60;
/// At most this many events are labelled each; beyond, only the first event
/// of each name is.
pub const MAX_EVENT_LABELS: usize = 12;
/// Rows of event labels under the top edge.
const LABEL_ROWS: usize = 3;

/// A value subtracted from a panel whose values vary by less than a
/// millionth of their size (a conserved quantity), so that its ticks are
/// readable; `None` when not needed.
fn offset_of(lo: f64, hi: f64) -> Option<f64> {
    let size = lo.abs().max(hi.abs());
    if size.is_nan() || size <= 0.0 || hi - lo >= 1e-6 * size {
        return None;
    }
    let middle = 0.5 * (lo + hi);
    // Rounded to a few digits, so that the label is short.
    format!("{middle:.6e}").parse().ok()
}

fn draw_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[Panel],
    events: &[(String, f64)],
    bitmap: bool,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let body = root.titled(title, ("sans-serif", 24))?;
    let (t_lo, t_hi) = {
        let times = panels.iter().flat_map(|p| p.points.iter().map(|(t, _)| *t));
        let (lo, hi) = times.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), t| {
            (lo.min(t), hi.max(t))
        });
        if lo.is_finite() && hi > lo {
            (lo, hi)
        } else {
            padded_range([lo, hi].into_iter().filter(|v| v.is_finite()))
        }
    };
    let events: Vec<&(String, f64)> = events
        .iter()
        .filter(|(_, t)| (t_lo..=t_hi).contains(t))
        .collect();
    let draw_lines = events.len() <= MAX_EVENT_LINES;
    let areas = body.split_evenly((panels.len().max(1), 1));
    for (index, (area, panel)) in areas.iter().zip(panels).enumerate() {
        let (raw_lo, raw_hi) = panel
            .points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, v)| {
                (lo.min(*v), hi.max(*v))
            });
        let offset = offset_of(raw_lo, raw_hi);
        let shift = offset.unwrap_or(0.0);
        let points: Vec<(f64, f64)> = panel.points.iter().map(|&(t, v)| (t, v - shift)).collect();
        let label = match offset {
            Some(o) => format!("{} − {}", panel.label, crate::number::format_number(o)),
            None => panel.label.clone(),
        };
        let (y_lo, y_hi) = padded_range(points.iter().map(|(_, v)| *v));
        let mut chart = ChartBuilder::on(area)
            .margin_left(10)
            .margin_right(30)
            .margin_top(if index == 0 { 22 } else { 8 })
            .margin_bottom(4)
            .x_label_area_size(36)
            .y_label_area_size(90)
            .build_cartesian_2d(t_lo..t_hi, y_lo..y_hi)?;
        let y_step = (y_hi - y_lo) / 10.0;
        let x_step = (t_hi - t_lo) / 10.0;
        chart
            .configure_mesh()
            .x_label_formatter(&|v| tick_label(*v, x_step))
            .y_label_formatter(&|v| tick_label(*v, y_step))
            .x_desc("t [s]")
            .y_desc(label.as_str())
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .light_line_style(WHITE)
            .draw()?;
        let curve = smooth(&reduce(&points, DRAWN_POINTS), SMOOTH_POINTS);
        if bitmap {
            // plotters draws thick bitmap lines of short segments raggedly:
            // three one-pixel lines, a pixel apart, make a clean thick line.
            let (width, height) = chart.plotting_area().dim_in_pixel();
            let dt = (t_hi - t_lo) / f64::from(width.max(1));
            let dy = (y_hi - y_lo) / f64::from(height.max(1));
            for (sx, sy) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)] {
                let shifted = curve.iter().map(|&(t, v)| (t + sx * dt, v + sy * dy));
                chart.draw_series(LineSeries::new(shifted, LINE.stroke_width(1)))?;
            }
        } else {
            chart.draw_series(LineSeries::new(curve, LINE.stroke_width(2)))?;
        }
        if !draw_lines {
            continue;
        }
        let mut rows: Vec<i32> = Vec::new();
        let mut labelled: Vec<&str> = Vec::new();
        for (name, t) in &events {
            chart.draw_series(DashedLineSeries::new(
                [(*t, y_lo), (*t, y_hi)],
                6,
                4,
                EVENT.stroke_width(1),
            ))?;
            let wanted = events.len() <= MAX_EVENT_LABELS || !labelled.contains(&name.as_str());
            if index != 0 || !wanted {
                continue;
            }
            // Labels go in rows under the top edge; a label takes the first
            // row where it does not overlap the previous one, right of its
            // line, or left of it where it would pass the right edge.
            let font = ("sans-serif", 14).into_font();
            let width = font
                .box_size(name)
                .map_or(8 * name.len() as i32, |(w, _)| w as i32);
            let line_x = chart.backend_coord(&(*t, y_hi)).0;
            let right_edge = chart.backend_coord(&(t_hi, y_hi)).0;
            let offset = if line_x + 4 + width > right_edge {
                -4 - width
            } else {
                4
            };
            let x = line_x + offset;
            let row = rows.iter().position(|&end| end < x).unwrap_or(rows.len());
            if row >= LABEL_ROWS {
                continue;
            }
            if row == rows.len() {
                rows.push(i32::MIN);
            }
            rows[row] = x + width + 6;
            labelled.push(name);
            let text = EmptyElement::at((*t, y_hi))
                + Text::new(
                    name.clone(),
                    (offset, 3 + 17 * row as i32),
                    font.color(&EVENT),
                );
            chart.plotting_area().draw(&text)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_bounds_memory_and_keeps_the_ends() {
        let mut buffer = Thinned::new(1);
        let n = 1_000_003;
        for i in 0..n {
            buffer.push(i as f64, &[2.0 * i as f64]);
        }
        let points = buffer.points(0);
        assert!(points.len() <= Thinned::LIMIT + 1, "{}", points.len());
        assert!(points.len() >= Thinned::LIMIT / 2);
        assert_eq!(points[0], (0.0, 0.0));
        assert_eq!(
            *points.last().unwrap(),
            ((n - 1) as f64, 2.0 * (n - 1) as f64)
        );
        assert!(points.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn reduction_keeps_the_envelope() {
        let points: Vec<(f64, f64)> = (0..100_000)
            .map(|i| (i as f64, (i as f64 * 0.37).sin()))
            .collect();
        let drawn = reduce(&points, 800);
        assert!(drawn.len() <= 803);
        let high = drawn.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let low = drawn.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert!(high > 0.999 && low < -0.999);
        assert!(drawn.windows(2).all(|w| w[0].0 <= w[1].0));
        assert_eq!(drawn.last(), points.last());
    }

    #[test]
    fn smoothing_keeps_samples_and_monotonicity() {
        let points: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, (i as f64).powi(2))).collect();
        let curve = smooth(&points, 200);
        assert!(curve.len() > 150);
        for p in &points {
            assert!(curve.contains(p), "sample {p:?} kept");
        }
        assert!(curve
            .windows(2)
            .all(|w| w[0].0 < w[1].0 && w[0].1 <= w[1].1));
        // A step (two samples at the same time) stays a step.
        let jump = [(0.0, 1.0), (1.0, 1.0), (1.0, 0.5), (2.0, 0.5)];
        let curve = smooth(&jump, 40);
        assert!(curve.iter().all(|&(_, y)| y == 1.0 || y == 0.5));
    }

    #[test]
    fn tick_labels_have_no_negative_zero() {
        assert_eq!(tick_label(-1e-17, 0.2), "0");
        assert_eq!(tick_label(0.4, 0.2), "0.4");
        assert_eq!(tick_label(2500.0, 250.0), "2500");
        assert_eq!(tick_label(3.5e-6, 1e-6), "3.50e-6");
    }

    #[test]
    fn conserved_quantities_are_plotted_about_an_offset() {
        assert_eq!(offset_of(1.9999999999998, 2.0000000000001), Some(2.0));
        assert_eq!(offset_of(0.0, 1.0), None);
        assert_eq!(offset_of(0.0, 0.0), None);
    }

    #[test]
    fn ranges_are_never_empty() {
        let (lo, hi) = padded_range([3.0, 3.0].into_iter());
        assert!((lo - 2.7).abs() < 1e-12 && (hi - 3.3).abs() < 1e-12);
        assert_eq!(padded_range([0.0].into_iter()), (-1.0, 1.0));
        assert_eq!(padded_range(std::iter::empty()), (0.0, 1.0));
        let (lo, hi) = padded_range([0.0, 10.0].into_iter());
        assert!((lo + 0.5).abs() < 1e-12 && (hi - 10.5).abs() < 1e-12);
    }
}
