//! The picture of `posekit res --plot`: the runs' error curves, and their statistics as
//! grouped bars.

use super::lines::{draw_polyline, split_at_gaps};
use super::{min_max, padded, short};
use plotters::coord::Shift;
use plotters::prelude::*;
use posekit_traj::Stats;

/// One run of `posekit res`.
pub struct ResCurve {
    /// Its label.
    pub label: String,
    /// Seconds (or indices) of its errors.
    pub x: Vec<f64>,
    /// Its errors.
    pub errors: Vec<f64>,
    /// Its statistics.
    pub stats: Stats,
}

/// The size of the figure in pixels.
pub const SIZE: (u32, u32) = (1800, 800);

/// matplotlib's tab10.
const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Draws the comparison.
///
/// # Errors
/// The backend's.
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    unit: &str,
    timed: bool,
    runs: &[ResCurve],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .margin(10, 0, 0, 0)
        .titled(title, ("sans-serif", 24))
        .map_err(err)?;
    let (w, _) = root.dim_in_pixel();
    let (left, right) = root.split_horizontally(w * 3 / 5);
    let (x_lo, x_hi) = min_max(runs.iter().flat_map(|r| r.x.iter().copied()));
    let (x_lo, x_hi) = padded(x_lo, x_hi);
    let (_, e_hi) = min_max(runs.iter().flat_map(|r| r.errors.iter().copied()));
    let y_hi = if e_hi.is_finite() && e_hi > 0.0 {
        e_hi * 1.05
    } else {
        1.0
    };
    let mut chart = ChartBuilder::on(&left)
        .margin(20)
        .x_label_area_size(45)
        .y_label_area_size(90)
        .build_cartesian_2d(x_lo..x_hi, 0.0..y_hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(if timed { "t (s)" } else { "index" })
        .y_desc(format!("error ({unit})"))
        .x_label_formatter(&|v| short(*v))
        .y_label_formatter(&|v| short(*v))
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    for (k, r) in runs.iter().enumerate() {
        let c = COLORS[k % COLORS.len()];
        let pts: Vec<(f64, f64)> = r.x.iter().copied().zip(r.errors.iter().copied()).collect();
        for piece in split_at_gaps(&pts) {
            draw_polyline(&mut chart, piece, 2, |_| c.to_rgba())?;
        }
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(err)?
            .label(r.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(3)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .label_font(("sans-serif", 15))
        .draw()
        .map_err(err)?;
    // Grouped bars: one group per statistic, one bar per run.
    let stats = ["rmse", "mean", "median", "std"];
    let top = runs
        .iter()
        .flat_map(|r| stats.iter().filter_map(|s| r.stats.get(s)))
        .fold(0.0_f64, f64::max);
    let top = if top > 0.0 { top * 1.1 } else { 1.0 };
    let groups = stats.len() as f64;
    let mut bars = ChartBuilder::on(&right)
        .margin(20)
        .x_label_area_size(45)
        .y_label_area_size(90)
        .build_cartesian_2d(0.0..groups, 0.0..top)
        .map_err(err)?;
    bars.configure_mesh()
        .disable_x_mesh()
        .x_labels(stats.len() * 2 + 1)
        .x_label_formatter(&|v| {
            let i = v.floor() as usize;
            if (v - v.floor() - 0.5).abs() < 1e-9 && i < stats.len() {
                stats[i].to_owned()
            } else {
                String::new()
            }
        })
        .y_desc(unit)
        .y_label_formatter(&|v| short(*v))
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    let n = runs.len().max(1) as f64;
    let width = 0.8 / n;
    for (k, r) in runs.iter().enumerate() {
        let c = COLORS[k % COLORS.len()];
        bars.draw_series(stats.iter().enumerate().filter_map(|(g, s)| {
            let v = r.stats.get(s)?;
            let x0 = g as f64 + 0.1 + k as f64 * width;
            Some(Rectangle::new(
                [(x0, 0.0), (x0 + width * 0.9, v)],
                c.filled(),
            ))
        }))
        .map_err(err)?;
    }
    Ok(())
}
