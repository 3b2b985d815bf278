//! Pictures with plotters: PNG (the bitmap backend, encoded with `png`) or SVG, chosen by
//! the file's extension, written atomically. Text uses DejaVu Sans, embedded in the
//! binary (the `dejavu` crate) and rasterised by ab_glyph: no system fonts are needed.

use crate::out;
use crate::Failure;
use clap::ValueEnum;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use posekit::Vector3;
use std::path::Path;
use std::sync::Once;

mod eval;
pub mod lines;
mod res;

pub use eval::{EvalFigure, EvalRun};
pub use res::ResCurve;

/// A projection plane for the trajectory view.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Plane {
    /// The two axes along which the reference extends most.
    Auto,
    /// x to the right, y up (a top view for z-up data).
    Xy,
    /// x to the right, z up (a top view for KITTI's camera frame, y down).
    Xz,
    /// y to the right, z up.
    Yz,
}

impl Plane {
    /// `Auto` resolved for `points`: drops the axis of the smallest extent.
    pub(crate) fn resolve(self, points: &[Vector3]) -> Self {
        if self != Self::Auto {
            return self;
        }
        let extent = |f: fn(&Vector3) -> f64| {
            let (lo, hi) = min_max(points.iter().map(f));
            hi - lo
        };
        let (x, y, z) = (extent(|p| p.x), extent(|p| p.y), extent(|p| p.z));
        if z <= x && z <= y {
            Self::Xy
        } else if y <= x {
            Self::Xz
        } else {
            Self::Yz
        }
    }

    pub(crate) fn project(self, p: Vector3) -> (f64, f64) {
        match self {
            Self::Auto | Self::Xy => (p.x, p.y),
            Self::Xz => (p.x, p.z),
            Self::Yz => (p.y, p.z),
        }
    }

    pub(crate) const fn axes(self) -> (&'static str, &'static str) {
        match self {
            Self::Auto | Self::Xy => ("x", "y"),
            Self::Xz => ("x", "z"),
            Self::Yz => ("y", "z"),
        }
    }
}

/// The picture kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Png,
    Svg,
}

fn kind_of(path: &Path) -> Option<Kind> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("png") => Some(Kind::Png),
        Some("svg") => Some(Kind::Svg),
        _ => None,
    }
}

/// Checks that `path` names a `.png` or `.svg` file (before any work is done).
///
/// # Errors
/// [`Failure::Input`] otherwise.
pub fn check_extension(path: &Path) -> Result<(), Failure> {
    kind_of(path).map(|_| ()).ok_or_else(|| {
        Failure::Input(format!(
            "--plot {}: expected a file name ending in .png or .svg",
            path.display()
        ))
    })
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // DejaVu Sans is a valid TrueType font: registering it cannot fail.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// Draws `figure` into `path` (PNG or SVG by its extension), atomically.
///
/// # Errors
/// [`Failure::Input`] for another extension, [`Failure::Io`] if the file cannot be
/// written or drawing fails.
pub fn draw_eval(path: &Path, figure: &EvalFigure<'_>) -> Result<(), Failure> {
    render(
        path,
        eval::SIZE,
        |root| eval::draw(root, figure),
        |root| eval::draw(root, figure),
    )
}

/// Draws `posekit res --plot` into `path` (PNG or SVG by its extension), atomically.
///
/// # Errors
/// As [`draw_eval`].
pub fn draw_res(
    path: &Path,
    title: &str,
    unit: &str,
    timed: bool,
    runs: &[ResCurve],
) -> Result<(), Failure> {
    render(
        path,
        res::SIZE,
        |root| res::draw(root, title, unit, timed, runs),
        |root| res::draw(root, title, unit, timed, runs),
    )
}

/// Renders a figure of `size` pixels into `path` (PNG or SVG by its extension) and writes
/// it atomically: `png` and `svg` draw the same picture on either backend.
fn render(
    path: &Path,
    size: (u32, u32),
    png: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), String>,
    svg: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), String>,
) -> Result<(), Failure> {
    check_extension(path)?;
    register_font();
    let name = path.display().to_string();
    let drawing_failed = |e: String| Failure::Io(format!("cannot draw {name}: {e}"));
    let bytes = match kind_of(path) {
        Some(Kind::Svg) => {
            let mut text = String::new();
            {
                let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
                svg(&root).map_err(drawing_failed)?;
                root.present().map_err(|e| drawing_failed(e.to_string()))?;
            }
            text.into_bytes()
        }
        _ => {
            let (w, h) = size;
            let mut rgb = vec![0u8; (w * h * 3) as usize];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
                png(&root).map_err(drawing_failed)?;
                root.present().map_err(|e| drawing_failed(e.to_string()))?;
            }
            encode_png(&rgb, w, h).map_err(|e| drawing_failed(e.to_string()))?
        }
    };
    out::write_bytes_atomically(path, &bytes)
}

fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, png::EncodingError> {
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(rgb)?;
        writer.finish()?;
    }
    Ok(bytes)
}

/// A range with a margin; a zero-width range gets width 1.
pub(crate) fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let w = hi - lo;
    if w <= 0.0 {
        return (lo - 0.5, hi + 0.5);
    }
    (lo - 0.05 * w, hi + 0.05 * w)
}

pub(crate) fn min_max(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    })
}

/// An axis label: at most 4 significant digits, no trailing zeros.
pub(crate) fn short(v: f64) -> String {
    let mut s = String::new();
    crate::table::format_number(v, Some(4), &mut s);
    s
}

/// What `posekit pgo --plot` draws: the trajectory of a pose graph before and after
/// optimisation.
pub struct PgoFigure<'a> {
    /// The title over the panels.
    pub title: String,
    /// A 2D graph (a top view only); else a top view (x–y) and a side view (x–z).
    pub planar: bool,
    /// The positions before (one per vertex).
    pub before: &'a [[f64; 3]],
    /// The positions after (one per vertex).
    pub after: &'a [[f64; 3]],
    /// The odometry edges as polylines of vertex indices: the trajectory line.
    pub chains: &'a [Vec<usize>],
    /// The other edges (loop closures), drawn thin and light between the positions after.
    pub loops: &'a [(usize, usize)],
    /// Legend of `before`.
    pub before_label: String,
    /// Legend of `after`.
    pub after_label: String,
}

/// Draws `figure` into `path` (PNG or SVG by its extension), atomically.
///
/// # Errors
/// As [`draw_eval`].
pub fn draw_pgo(path: &Path, figure: &PgoFigure<'_>) -> Result<(), Failure> {
    let size = if figure.planar {
        (1200, 1000)
    } else {
        (1800, 860)
    };
    render(
        path,
        size,
        |root| draw_pgo_on(root, figure),
        |root| draw_pgo_on(root, figure),
    )
}

const BEFORE_COLOR: RGBColor = RGBColor(230, 115, 20);
const AFTER_COLOR: RGBColor = RGBColor(31, 119, 180);
const LOOP_COLOR: RGBColor = RGBColor(110, 110, 110);

fn draw_pgo_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    f: &PgoFigure<'_>,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root.margin(12, 0, 0, 0);
    let root = root.titled(&f.title, ("sans-serif", 28)).map_err(err)?;
    let (legend, body) = root.split_vertically(34);
    draw_legend_row(
        &legend,
        &[
            (BEFORE_COLOR.stroke_width(3), f.before_label.clone()),
            (AFTER_COLOR.stroke_width(3), f.after_label.clone()),
            (
                LOOP_COLOR.mix(0.7).stroke_width(1),
                format!("loop closures ({})", f.loops.len()),
            ),
        ],
    )?;
    if f.planar {
        pgo_panel(&body, f, (0, 1), "top view (x–y)")
    } else {
        let (w, _) = body.dim_in_pixel();
        let (left, right) = body.split_horizontally(w / 2);
        pgo_panel(&left, f, (0, 1), "top view (x–y)")?;
        pgo_panel(&right, f, (0, 2), "side view (x–z)")
    }
}

/// A legend as one centred row of (line sample, text) items.
fn draw_legend_row<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    items: &[(ShapeStyle, String)],
) -> Result<(), String> {
    const SAMPLE: i32 = 30;
    const GAP: i32 = 8;
    const SPACING: i32 = 44;
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let font = TextStyle::from(("sans-serif", 18).into_font());
    let widths: Vec<i32> = items
        .iter()
        .map(|(_, text)| {
            area.estimate_text_size(text, &font)
                .map_or(0, |(w, _)| i32::try_from(w).unwrap_or(0))
        })
        .collect();
    let count = i32::try_from(items.len()).unwrap_or(1);
    let total = widths.iter().map(|w| SAMPLE + GAP + w).sum::<i32>() + SPACING * (count - 1);
    let (w, h) = area.dim_in_pixel();
    let mut x = ((i32::try_from(w).unwrap_or(0) - total) / 2).max(0);
    let y = i32::try_from(h / 2).unwrap_or(0);
    for ((style, text), width) in items.iter().zip(&widths) {
        area.draw(&PathElement::new(vec![(x, y), (x + SAMPLE, y)], *style))
            .map_err(err)?;
        area.draw(&Text::new(
            text.as_str(),
            (x + SAMPLE + GAP, y),
            font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(err)?;
        x += SAMPLE + GAP + width + SPACING;
    }
    Ok(())
}

/// The margins of a panel's chart, in pixels.
const PANEL_MARGIN: u32 = 18;
const X_LABEL_AREA: u32 = 50;
const Y_LABEL_AREA: u32 = 80;

/// The range `u × v` widened so that one unit of u has as many pixels as `exaggeration`
/// units of v on a `w × h` plotting area (1: an equal aspect ratio).
pub(crate) fn equal_aspect(
    u: (f64, f64),
    v: (f64, f64),
    w: u32,
    h: u32,
    exaggeration: f64,
) -> ((f64, f64), (f64, f64)) {
    let aspect = f64::from(w.max(1)) / f64::from(h.max(1));
    let (du, dv) = (u.1 - u.0, (v.1 - v.0) * exaggeration);
    if du / dv > aspect {
        let extra = (du / aspect - dv) / 2.0 / exaggeration;
        (u, (v.0 - extra, v.1 + extra))
    } else {
        let extra = (dv * aspect - du) / 2.0;
        ((u.0 - extra, u.1 + extra), v)
    }
}

/// The vertical exaggeration of a side view: 1 if at an equal aspect ratio the data fill
/// at least a quarter of the height of a `w × h` plotting area, else the largest of 2, 5,
/// 10, 20, 50, … with which they fill at most 70 % of it.
fn exaggeration(u: (f64, f64), v: (f64, f64), w: u32, h: u32) -> f64 {
    let aspect = f64::from(w.max(1)) / f64::from(h.max(1));
    let fill = (v.1 - v.0) * aspect / (u.1 - u.0);
    if !(fill.is_finite() && fill > 0.0) || fill >= 0.25 {
        return 1.0;
    }
    let target = 0.7 / fill;
    let mut best = 1.0;
    let mut decade = 1.0;
    while decade <= 1e6 {
        for m in [1.0, 2.0, 5.0] {
            if m * decade <= target {
                best = m * decade;
            }
        }
        decade *= 10.0;
    }
    best
}

fn pgo_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    f: &PgoFigure<'_>,
    (a, b): (usize, usize),
    caption: &str,
) -> Result<(), String> {
    const CAPTION: u32 = 30;
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let project = |p: &[f64; 3]| (p[a], p[b]);
    let before: Vec<(f64, f64)> = f.before.iter().map(project).collect();
    let after: Vec<(f64, f64)> = f.after.iter().map(project).collect();
    let u = padded_range(before.iter().chain(&after).map(|p| p.0));
    let v = padded_range(before.iter().chain(&after).map(|p| p.1));
    let (w, h) = area.dim_in_pixel();
    let (pw, ph) = (
        w.saturating_sub(2 * PANEL_MARGIN + Y_LABEL_AREA),
        h.saturating_sub(2 * PANEL_MARGIN + X_LABEL_AREA + CAPTION),
    );
    // A top view is always at an equal aspect ratio; a flat side view is exaggerated
    // vertically (and says so), or it would be a line.
    let e = if b == 2 {
        exaggeration(u, v, pw, ph)
    } else {
        1.0
    };
    let names = ["x", "y", "z"];
    let (caption, v_name) = if e > 1.0 {
        (
            format!("{caption}, {} exaggerated ×{e}", names[b]),
            format!("{} (exaggerated ×{e})", names[b]),
        )
    } else {
        (caption.to_owned(), names[b].to_owned())
    };
    let (caption_area, area) = area.split_vertically(CAPTION);
    caption_area
        .draw(&Text::new(
            caption,
            (
                i32::try_from(w / 2).unwrap_or(0),
                i32::try_from(CAPTION / 2).unwrap_or(0),
            ),
            TextStyle::from(("sans-serif", 20).into_font())
                .pos(Pos::new(HPos::Center, VPos::Center)),
        ))
        .map_err(err)?;
    let (u, v) = equal_aspect(u, v, pw, ph, e);
    let mut chart = ChartBuilder::on(&area)
        .margin(PANEL_MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(u.0..u.1, v.0..v.1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(names[a])
        .y_desc(v_name)
        .x_label_formatter(&|x| short(*x))
        .y_label_formatter(&|x| short(*x))
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .bold_line_style(BLACK.mix(0.08))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;

    let loop_style = LOOP_COLOR.mix(0.18).stroke_width(1);
    chart
        .draw_series(f.loops.iter().filter_map(|&(i, j)| {
            Some(PathElement::new(
                vec![*after.get(i)?, *after.get(j)?],
                loop_style,
            ))
        }))
        .map_err(err)?;
    // Dense graphs get thinner lines, or they would be a blot.
    let width = if after.len() > 2000 { 1 } else { 2 };
    for (points, color) in [(&before, BEFORE_COLOR), (&after, AFTER_COLOR)] {
        for chain in f.chains {
            let line: Vec<(f64, f64)> = chain
                .iter()
                .filter_map(|&k| points.get(k).copied())
                .collect();
            lines::draw_polyline(&mut chart, &line, width, |_| color.to_rgba())?;
        }
        if let Some(&start) = points.first() {
            chart
                .draw_series([Circle::new(start, 5, color.filled())])
                .map_err(err)?;
        }
    }
    Ok(())
}

/// The padded range of `values` (see [`padded`]).
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = min_max(values);
    padded(lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_aspect_widens_the_short_side() {
        // 100 × 50 units on 200 × 200 pixels: v widened to 100 units, centred.
        let (u, v) = equal_aspect((0.0, 100.0), (0.0, 50.0), 200, 200, 1.0);
        assert_eq!((u, v), ((0.0, 100.0), (-25.0, 75.0)));
        let (u, v) = equal_aspect((0.0, 10.0), (0.0, 40.0), 200, 100, 1.0);
        assert_eq!((u, v), ((-35.0, 45.0), (0.0, 40.0)));
        // Exaggerated ×10: one unit of v takes the pixels of ten units of u.
        let (u, v) = equal_aspect((0.0, 100.0), (0.0, 2.0), 100, 100, 10.0);
        assert_eq!(u, (0.0, 100.0));
        assert!(
            (v.0 + 4.0).abs() < 1e-12 && (v.1 - 6.0).abs() < 1e-12,
            "{v:?}"
        );
    }

    #[test]
    fn side_views_are_exaggerated_only_when_flat() {
        // A sphere: no exaggeration.
        assert_eq!(exaggeration((-50.0, 50.0), (-100.0, 0.0), 800, 700), 1.0);
        // 268 m long, 15 m high on a square area: fill 0.056, ×10 fills 0.56 (×20: 1.1).
        assert_eq!(exaggeration((-215.0, 53.0), (-9.0, 6.0), 700, 700), 10.0);
        // Perfectly flat (a planar graph seen from the side): nothing to exaggerate.
        assert_eq!(exaggeration((0.0, 1.0), (0.0, 0.0), 700, 700), 1.0);
    }

    #[test]
    fn extensions() {
        assert!(check_extension(Path::new("a/b.PNG")).is_ok());
        assert!(check_extension(Path::new("b.svg")).is_ok());
        assert!(matches!(
            check_extension(Path::new("b.jpg")),
            Err(Failure::Input(_))
        ));
    }
}
