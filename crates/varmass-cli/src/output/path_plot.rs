//! The path of a flight in space, as two panels side by side: the ground
//! track (north against east) and the height against the horizontal
//! distance from the launch point — `path.svg` and `path.png` beside
//! `plot.svg` (the kind chooses the columns,
//! [`Simulation::path_columns`](crate::simulation::Simulation::path_columns)).

use std::path::Path;

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::plot::{padded_range, register_font, tick_label, PlotFormat, LINE};

/// One panel: its axes' labels and its (x, y) points, in order along the path.
#[derive(Debug, Clone)]
pub struct PathPanel {
    /// Horizontal axis label.
    pub x_label: String,
    /// Vertical axis label.
    pub y_label: String,
    /// The points.
    pub points: Vec<(f64, f64)>,
    /// Whether both axes have the same span (a map).
    pub equal_scale: bool,
}

/// The two panels of a path from (east, north, height) samples, m.
pub fn panels(samples: &[(f64, f64, f64)]) -> [PathPanel; 2] {
    [
        PathPanel {
            x_label: "east [m]".into(),
            y_label: "north [m]".into(),
            points: samples.iter().map(|&(e, n, _)| (e, n)).collect(),
            equal_scale: true,
        },
        PathPanel {
            x_label: "horizontal distance from the launch point [m]".into(),
            y_label: "height [m]".into(),
            points: samples.iter().map(|&(e, n, h)| (e.hypot(n), h)).collect(),
            equal_scale: false,
        },
    ]
}

const WIDTH: u32 = 1200;
const HEIGHT: u32 = 560;

/// Draws `panels` side by side into `path`.
pub fn draw(path: &Path, format: PlotFormat, title: &str, panels: &[PathPanel]) -> Result<()> {
    register_font();
    let size = (WIDTH, HEIGHT);
    let fail = |e: &dyn std::fmt::Display| anyhow!("cannot draw {}: {e}", path.display());
    match format {
        PlotFormat::Svg => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            draw_on(&root, title, panels)
                .and_then(|()| root.present())
                .map_err(|e| fail(&e))
        }
        PlotFormat::Png => {
            let root = BitMapBackend::new(path, size).into_drawing_area();
            draw_on(&root, title, panels)
                .and_then(|()| root.present())
                .map_err(|e| fail(&e))
        }
    }
}

fn draw_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[PathPanel],
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let body = root.titled(title, ("sans-serif", 24))?;
    let areas = body.split_evenly((1, panels.len().max(1)));
    for (area, panel) in areas.iter().zip(panels) {
        let (mut x_lo, mut x_hi) = padded_range(panel.points.iter().map(|p| p.0));
        let (mut y_lo, mut y_hi) = padded_range(panel.points.iter().map(|p| p.1));
        if panel.equal_scale {
            let span = (x_hi - x_lo).max(y_hi - y_lo);
            let widen = |lo: &mut f64, hi: &mut f64| {
                let middle = 0.5 * (*lo + *hi);
                (*lo, *hi) = (middle - 0.5 * span, middle + 0.5 * span);
            };
            widen(&mut x_lo, &mut x_hi);
            widen(&mut y_lo, &mut y_hi);
        }
        let mut chart = ChartBuilder::on(area)
            .margin(16)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)?;
        let (x_step, y_step) = ((x_hi - x_lo) / 10.0, (y_hi - y_lo) / 10.0);
        chart
            .configure_mesh()
            .x_label_formatter(&|v| tick_label(*v, x_step))
            .y_label_formatter(&|v| tick_label(*v, y_step))
            .x_desc(panel.x_label.as_str())
            .y_desc(panel.y_label.as_str())
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .light_line_style(WHITE)
            .draw()?;
        chart.draw_series(LineSeries::new(
            panel.points.iter().copied(),
            LINE.stroke_width(2),
        ))?;
        if let (Some(first), Some(last)) = (panel.points.first(), panel.points.last()) {
            chart.draw_series([Circle::new(*first, 4, LINE.filled())])?;
            chart.draw_series([Cross::new(*last, 6, RED.stroke_width(2))])?;
        }
    }
    Ok(())
}
