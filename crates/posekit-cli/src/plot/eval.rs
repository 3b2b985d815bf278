//! The picture of `posekit eval --plot`: the error over time with its statistics; the
//! estimate coloured by its error over the reference in a plane (evo's map view); a 3-D
//! view. With several estimates: their error curves and trajectories in one colour each.

use super::lines::{draw_polyline, split_at_gaps, viridis, Chart2d};
use super::{equal_aspect, min_max, padded, short, Plane};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use posekit::Vector3;

/// One estimate's errors and trajectory.
pub struct EvalRun<'a> {
    /// Its name (legend).
    pub name: &'a str,
    /// Seconds from the start of each error, if the files have timestamps.
    pub times: Option<&'a [f64]>,
    /// The matched-pose index of each error.
    pub indices: &'a [usize],
    /// The errors.
    pub errors: &'a [f64],
    /// rmse, mean and median.
    pub rmse: f64,
    /// Mean.
    pub mean: f64,
    /// Median.
    pub median: f64,
    /// The matched (aligned) estimate positions.
    pub positions: &'a [Vector3],
}

/// What `posekit eval --plot` draws.
pub struct EvalFigure<'a> {
    /// The title over the panels.
    pub title: String,
    /// The y label of the error panel.
    pub error_label: String,
    /// The matched reference positions (of the first estimate).
    pub reference: &'a [Vector3],
    /// The reference's name.
    pub reference_name: &'a str,
    /// The estimates.
    pub runs: Vec<EvalRun<'a>>,
    /// The map view's plane.
    pub plane: Plane,
}

/// A point of the 3-D view.
type Point3d = (f64, f64, f64);

/// The size of the figure in pixels.
pub const SIZE: (u32, u32) = (1800, 1500);

const GT_COLOR: RGBColor = RGBColor(120, 120, 120);
const RMSE_COLOR: RGBColor = RGBColor(214, 39, 40);
const MEAN_COLOR: RGBColor = RGBColor(44, 160, 44);
const MEDIAN_COLOR: RGBColor = RGBColor(255, 127, 14);
/// matplotlib's tab10, for several estimates.
const RUN_COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

fn run_color(k: usize) -> RGBColor {
    RUN_COLORS[k % RUN_COLORS.len()]
}

/// Draws `f` on `root`.
///
/// # Errors
/// The backend's.
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    f: &EvalFigure<'_>,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root.margin(10, 0, 0, 0);
    let root = root.titled(&f.title, ("sans-serif", 26)).map_err(err)?;
    let (w, h) = root.dim_in_pixel();
    let (top, bottom) = root.split_vertically(h * 2 / 5);
    errors_panel(&top, f)?;
    let (left, right) = bottom.split_horizontally(w / 2);
    map_panel(&left, f)?;
    view_3d(&right, f)
}

fn errors_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    f: &EvalFigure<'_>,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let xs = |r: &EvalRun<'_>| -> Vec<f64> {
        match r.times {
            Some(t) => t.to_vec(),
            None => r.indices.iter().map(|&i| i as f64).collect(),
        }
    };
    let timed = f.runs.iter().all(|r| r.times.is_some());
    let (x_lo, x_hi) = min_max(f.runs.iter().flat_map(&xs));
    let (x_lo, x_hi) = padded(x_lo, x_hi);
    let (_, e_hi) = min_max(
        f.runs
            .iter()
            .flat_map(|r| r.errors.iter().copied().chain([r.rmse])),
    );
    let y_hi = if e_hi.is_finite() && e_hi > 0.0 {
        e_hi * 1.05
    } else {
        1.0
    };
    let mut chart = ChartBuilder::on(area)
        .margin(20)
        .x_label_area_size(45)
        .y_label_area_size(90)
        .build_cartesian_2d(x_lo..x_hi, 0.0..y_hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(if timed { "t (s)" } else { "index" })
        .y_desc(f.error_label.as_str())
        .x_label_formatter(&|v| short(*v))
        .y_label_formatter(&|v| short(*v))
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    let single = f.runs.len() == 1;
    for (k, r) in f.runs.iter().enumerate() {
        let pts: Vec<(f64, f64)> = xs(r).into_iter().zip(r.errors.iter().copied()).collect();
        let c = if single { RUN_COLORS[0] } else { run_color(k) };
        for piece in split_at_gaps(&pts) {
            draw_polyline(&mut chart, piece, 2, |_| c.to_rgba())?;
        }
        let label = if single {
            "error".to_owned()
        } else {
            format!("{} (rmse {})", r.name, short(r.rmse))
        };
        legend_entry(&mut chart, label, c)?;
    }
    if let [r] = f.runs.as_slice() {
        for (name, value, color) in [
            ("rmse", r.rmse, RMSE_COLOR),
            ("mean", r.mean, MEAN_COLOR),
            ("median", r.median, MEDIAN_COLOR),
        ] {
            draw_polyline(&mut chart, &[(x_lo, value), (x_hi, value)], 2, |_| {
                color.to_rgba()
            })?;
            legend_entry(&mut chart, format!("{name} {}", short(value)), color)?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .label_font(("sans-serif", 16))
        .draw()
        .map_err(err)?;
    Ok(())
}

/// A legend entry without drawing anything (the lines are drawn by [`draw_polyline`]).
fn legend_entry<DB: DrawingBackend>(
    chart: &mut Chart2d<'_, '_, DB>,
    label: String,
    color: RGBColor,
) -> Result<(), String> {
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
        .map_err(|e| e.to_string())?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3)));
    Ok(())
}

/// The colour of segment k (pose k → k + 1) of a run's trajectory: that of the first
/// error at or after pose k + 1 (APE: the pose's own; RPE: the pair ending there).
fn segment_errors(r: &EvalRun<'_>) -> Vec<f64> {
    let n = r.positions.len();
    let mut out = Vec::with_capacity(n.saturating_sub(1));
    let mut e = 0;
    for k in 0..n.saturating_sub(1) {
        while e + 1 < r.indices.len() && r.indices[e] < k + 1 {
            e += 1;
        }
        out.push(r.errors.get(e).copied().unwrap_or(0.0));
    }
    out
}

fn map_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    f: &EvalFigure<'_>,
) -> Result<(), String> {
    const COLORBAR: u32 = 110;
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let plane = f.plane.resolve(f.reference);
    let gt: Vec<(f64, f64)> = f.reference.iter().map(|&p| plane.project(p)).collect();
    let runs: Vec<Vec<(f64, f64)>> = f
        .runs
        .iter()
        .map(|r| r.positions.iter().map(|&p| plane.project(p)).collect())
        .collect();
    let all = || gt.iter().chain(runs.iter().flatten());
    let (u_lo, u_hi) = min_max(all().map(|p| p.0));
    let (v_lo, v_hi) = min_max(all().map(|p| p.1));
    let single = f.runs.len() == 1;
    let (chart_area, bar_area) = if single {
        let (w, _) = area.dim_in_pixel();
        area.split_horizontally(w.saturating_sub(COLORBAR))
    } else {
        (area.clone(), area.clone())
    };
    let (w, h) = chart_area.dim_in_pixel();
    let (u, v) = equal_aspect(
        padded(u_lo, u_hi),
        padded(v_lo, v_hi),
        w.saturating_sub(2 * 20 + 80),
        h.saturating_sub(2 * 20 + 50),
        1.0,
    );
    let (u_name, v_name) = plane.axes();
    let mut chart = ChartBuilder::on(&chart_area)
        .margin(20)
        .caption(
            if single {
                "estimate coloured by its error"
            } else {
                "trajectories"
            },
            ("sans-serif", 20),
        )
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(u.0..u.1, v.0..v.1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(u_name)
        .y_desc(v_name)
        .x_label_formatter(&|x| short(*x))
        .y_label_formatter(&|x| short(*x))
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .bold_line_style(BLACK.mix(0.08))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    draw_polyline(&mut chart, &gt, 2, |_| GT_COLOR.mix(0.6))?;
    legend_entry(
        &mut chart,
        format!("reference {}", f.reference_name),
        GT_COLOR,
    )?;
    let (mut e_lo, mut e_hi) = (0.0, 1.0);
    for (k, (r, pts)) in f.runs.iter().zip(&runs).enumerate() {
        if single {
            let seg = segment_errors(r);
            (e_lo, e_hi) = min_max(r.errors.iter().copied());
            let span = if e_hi > e_lo { e_hi - e_lo } else { 1.0 };
            draw_polyline(&mut chart, pts, 3, |s| {
                viridis((seg[s] - e_lo) / span).to_rgba()
            })?;
            legend_entry(&mut chart, format!("estimate {}", r.name), viridis(0.5))?;
        } else {
            draw_polyline(&mut chart, pts, 2, |_| run_color(k).to_rgba())?;
            legend_entry(&mut chart, r.name.to_owned(), run_color(k))?;
        }
        if let Some(&p) = pts.first() {
            chart
                .draw_series([Circle::new(p, 6, BLACK.filled())])
                .map_err(err)?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .label_font(("sans-serif", 16))
        .draw()
        .map_err(err)?;
    if single {
        colorbar(&bar_area, e_lo, e_hi, &f.error_label)?;
    }
    Ok(())
}

/// A vertical colour bar from `lo` (bottom) to `hi` (top).
fn colorbar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lo: f64,
    hi: f64,
    label: &str,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (_, h) = area.dim_in_pixel();
    let h = i32::try_from(h).unwrap_or(0);
    let (top, bottom, x0, x1) = (80, h - 90, 10, 40);
    let steps = (bottom - top).max(1);
    for y in top..bottom {
        let t = f64::from(bottom - y) / f64::from(steps);
        area.draw(&Rectangle::new([(x0, y), (x1, y + 1)], viridis(t).filled()))
            .map_err(err)?;
    }
    area.draw(&Rectangle::new(
        [(x0, top), (x1, bottom)],
        BLACK.stroke_width(1),
    ))
    .map_err(err)?;
    let font = TextStyle::from(("sans-serif", 15).into_font());
    for (y, v) in [
        (top, hi),
        ((top + bottom) / 2, (lo + hi) / 2.0),
        (bottom, lo),
    ] {
        area.draw(&Text::new(
            short(v),
            (x1 + 6, y),
            font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(err)?;
    }
    area.draw(&Text::new(
        label.to_owned(),
        (x0, top - 30),
        font.pos(Pos::new(HPos::Left, VPos::Center)),
    ))
    .map_err(err)?;
    Ok(())
}

fn view_3d<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    f: &EvalFigure<'_>,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    // The axis the map view drops (the one of least extent) points up: z for a ground
    // robot, y for KITTI's cameras; (a, b) span the horizontal plane.
    let (a, b, up) = match f.plane.resolve(f.reference) {
        Plane::Xz => (0, 2, 1),
        Plane::Yz => (1, 2, 0),
        _ => (0, 1, 2),
    };
    let names = ["x", "y", "z"];
    let (na, nb, nu) = (names[a], names[b], names[up]);
    let pick = |p: &Vector3| {
        let v = p.to_array();
        (v[a], v[up], v[b])
    };
    let all = || {
        f.reference
            .iter()
            .chain(f.runs.iter().flat_map(|r| r.positions.iter()))
            .map(pick)
    };
    let (x_lo, x_hi) = min_max(all().map(|p| p.0));
    let (y_lo, y_hi) = min_max(all().map(|p| p.2));
    let (z_lo, z_hi) = min_max(all().map(|p| p.1));
    // One scale on all three axes: a cube around the data.
    let half = [x_hi - x_lo, y_hi - y_lo, z_hi - z_lo]
        .into_iter()
        .fold(0.0_f64, f64::max)
        .max(1e-9)
        * 0.55;
    let c = [
        (x_lo + x_hi) / 2.0,
        (y_lo + y_hi) / 2.0,
        (z_lo + z_hi) / 2.0,
    ];
    if !c.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    let mut chart = ChartBuilder::on(area)
        .margin(20)
        .caption("3-D view (equal axes)", ("sans-serif", 20))
        .build_cartesian_3d(
            c[0] - half..c[0] + half,
            c[2] - half..c[2] + half,
            c[1] - half..c[1] + half,
        )
        .map_err(err)?;
    chart.with_projection(|mut p| {
        p.pitch = 0.45;
        p.yaw = 0.7;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(("sans-serif", 14))
        .x_formatter(&|v| format!("{na} {}", short(*v)))
        .y_formatter(&|v| format!("{nu} {}", short(*v)))
        .z_formatter(&|v| format!("{nb} {}", short(*v)))
        .light_grid_style(BLACK.mix(0.05))
        .max_light_lines(2)
        .draw()
        .map_err(err)?;
    // plotters' 3-D y axis is up.
    let to3 = pick;
    let single = f.runs.len() == 1;
    let mut series: Vec<(Vec<Point3d>, RGBColor)> =
        vec![(f.reference.iter().map(to3).collect(), GT_COLOR)];
    for (k, r) in f.runs.iter().enumerate() {
        let color = if single { RUN_COLORS[0] } else { run_color(k) };
        series.push((r.positions.iter().map(to3).collect(), color));
    }
    for (pts, color) in series {
        // Segments one by one (a wide polyline as one polygon spikes at its turns).
        chart
            .draw_series(
                pts.windows(2)
                    .map(|w| PathElement::new(vec![w[0], w[1]], color.stroke_width(1))),
            )
            .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_take_the_error_that_ends_them() {
        let pos = vec![Vector3::ZERO; 6];
        // RPE with pairs ending at poses 2 and 4.
        let r = EvalRun {
            name: "e",
            times: None,
            indices: &[2, 4],
            errors: &[1.0, 2.0],
            rmse: 0.0,
            mean: 0.0,
            median: 0.0,
            positions: &pos,
        };
        assert_eq!(segment_errors(&r), [1.0, 1.0, 2.0, 2.0, 2.0]);
    }
}
