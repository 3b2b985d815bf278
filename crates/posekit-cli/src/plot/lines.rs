//! Lines that stay inside their axes and stay solid: plotters draws a wide polyline as
//! one polygon with mitred joins, which spikes far past the axes at the sharp turns of a
//! noisy curve and breaks into double lines where consecutive points nearly coincide.
//! Here each segment is clipped to the plotting range (Liang–Barsky), segments shorter
//! than a pixel are merged away, and each is drawn on its own with a round joint.

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// A 2-D chart with f64 axes.
pub type Chart2d<'a, 'b, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The part of the segment a–b inside `[x0, x1] × [y0, y1]` (Liang–Barsky), if any.
#[must_use]
pub fn clip(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    Some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// The chart's ranges.
fn ranges<DB: DrawingBackend>(chart: &Chart2d<'_, '_, DB>) -> ((f64, f64), (f64, f64)) {
    let (x, y) = (chart.x_range(), chart.y_range());
    ((x.start, x.end), (y.start, y.end))
}

/// Draws the polyline `points` with one colour per segment (`color(k)` for the segment
/// from point k to k + 1), clipped to the chart and solid at every width.
///
/// # Errors
/// The backend's.
pub fn draw_polyline<DB: DrawingBackend>(
    chart: &mut Chart2d<'_, '_, DB>,
    points: &[(f64, f64)],
    width: u32,
    color: impl Fn(usize) -> RGBAColor,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (xr, yr) = ranges(chart);
    let area = chart.plotting_area();
    let to_pixel = |p: (f64, f64)| area.map_coordinate(&p);
    let mut last_pixel: Option<(i32, i32)> = None;
    let mut start: Option<(f64, f64)> = None;
    let mut segments = Vec::with_capacity(points.len());
    for (k, w) in points.windows(2).enumerate() {
        let a = start.unwrap_or(w[0]);
        // A segment that ends within the pixel it starts in is merged into the next one.
        if to_pixel(a) == to_pixel(w[1]) && k + 2 < points.len() {
            start = Some(a);
            continue;
        }
        start = None;
        if let Some((p, q)) = clip(a, w[1], xr, yr) {
            segments.push((p, q, color(k)));
        }
    }
    for (p, q, c) in &segments {
        area.draw(&PathElement::new(vec![*p, *q], c.stroke_width(width)))
            .map_err(err)?;
        let px = to_pixel(*q);
        if width >= 2 && last_pixel != Some(px) {
            // Round joints: without them wide segments leave notches at the turns.
            area.draw(&Circle::new(*q, width / 2, c.filled()))
                .map_err(err)?;
            last_pixel = Some(px);
        }
    }
    Ok(())
}

/// The curve in pieces, broken where x jumps by more than ten times its median step
/// (stretches without matches are gaps, not straight lines).
pub fn split_at_gaps(points: &[(f64, f64)]) -> Vec<&[(f64, f64)]> {
    let mut steps: Vec<f64> = points.windows(2).map(|w| w[1].0 - w[0].0).collect();
    if steps.is_empty() {
        return vec![points];
    }
    steps.sort_by(f64::total_cmp);
    let limit = 10.0 * steps[steps.len() / 2];
    let mut pieces = Vec::new();
    let mut start = 0;
    for i in 1..points.len() {
        if limit > 0.0 && points[i].0 - points[i - 1].0 > limit {
            pieces.push(&points[start..i]);
            start = i;
        }
    }
    pieces.push(&points[start..]);
    pieces
}

/// viridis (matplotlib's default colour map) at `t` ∈ [0, 1], from its published control
/// points every 1/8, interpolated linearly.
#[must_use]
pub fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * 8.0;
    let i = (x.floor() as usize).min(7);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * f).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_are_clipped_to_the_box() {
        let b = ((0.0, 10.0), (0.0, 5.0));
        // Inside: unchanged.
        assert_eq!(
            clip((1.0, 1.0), (2.0, 3.0), b.0, b.1),
            Some(((1.0, 1.0), (2.0, 3.0)))
        );
        // Crossing y = 0 downwards: cut at the axis.
        let (p, q) = clip((2.0, 2.0), (4.0, -2.0), b.0, b.1).unwrap();
        assert_eq!((p, q), ((2.0, 2.0), (3.0, 0.0)));
        // Outside: nothing.
        assert_eq!(clip((11.0, 1.0), (12.0, 3.0), b.0, b.1), None);
        // Through the box: both ends cut.
        let (p, q) = clip((-5.0, 2.5), (15.0, 2.5), b.0, b.1).unwrap();
        assert_eq!((p, q), ((0.0, 2.5), (10.0, 2.5)));
    }

    #[test]
    fn curves_break_at_gaps() {
        let p = [(0.0, 1.0), (1.0, 1.0), (2.0, 1.0), (50.0, 1.0), (51.0, 1.0)];
        let pieces = split_at_gaps(&p);
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[1], &p[3..]);
    }

    #[test]
    fn viridis_ends() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(f64::NAN), RGBColor(68, 1, 84));
    }
}
