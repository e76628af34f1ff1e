//! Contour lines of a heat map, by marching squares.

use super::grid::check_grid;
use crate::error::ReportError;
use crate::plot::style::Rgb;

/// A contour line drawn over a heat map.
#[derive(Debug, Clone, PartialEq)]
pub struct Contour {
    /// The value the line follows.
    pub level: f64,
    /// Legend entry; empty keeps it out of the legend.
    pub label: String,
    /// Line colour.
    pub color: Rgb,
}

/// A line segment of a contour, between two points `(x, y)`.
pub type Segment = [(f64, f64); 2];

/// The contour of `z` at `level`, by marching squares over the grid of centres.
///
/// Each square of four neighbouring centres whose values are all finite contributes
/// up to two segments, with end points linearly interpolated along its edges; a
/// value counts as inside when `z >= level`. Saddle squares are resolved by the mean
/// of the four corners. Squares touching a non-finite value contribute nothing, so the
/// contour stops at missing data.
///
/// # Errors
///
/// As the grid checks of [`HeatMap::write_png`](super::HeatMap::write_png): [`ReportError::InvalidInput`] or
/// [`ReportError::DimensionMismatch`].
///
/// # Examples
///
/// ```
/// // z = x on a 3 x 2 grid: the zero contour is the line x = 0.
/// let segs = agon_reports::contour_segments(
///     &[-1.0, 0.5, 2.0],
///     &[0.0, 1.0],
///     &[-1.0, 0.5, 2.0, -1.0, 0.5, 2.0],
///     0.0,
/// )?;
/// assert_eq!(segs.len(), 1);
/// assert!(segs[0].iter().all(|p| p.0.abs() < 1e-12));
/// # Ok::<(), agon_reports::ReportError>(())
/// ```
pub fn contour_segments(
    x: &[f64],
    y: &[f64],
    z: &[f64],
    level: f64,
) -> Result<Vec<Segment>, ReportError> {
    check_grid(x, y, z)?;
    let nx = x.len();
    let mut out = Vec::new();
    for j in 0..y.len().saturating_sub(1) {
        for i in 0..nx.saturating_sub(1) {
            // Corners counter-clockwise from bottom left.
            let p = [
                (x[i], y[j]),
                (x[i + 1], y[j]),
                (x[i + 1], y[j + 1]),
                (x[i], y[j + 1]),
            ];
            let v = [
                z[j * nx + i],
                z[j * nx + i + 1],
                z[(j + 1) * nx + i + 1],
                z[(j + 1) * nx + i],
            ];
            if v.iter().any(|v| !v.is_finite()) {
                continue;
            }
            let inside = v.map(|v| v >= level);
            // Edge k joins corner k and corner k+1.
            let cross = |k: usize| -> Option<(f64, f64)> {
                let (a, b) = (k, (k + 1) % 4);
                if inside[a] == inside[b] {
                    return None;
                }
                let t = (level - v[a]) / (v[b] - v[a]);
                Some((
                    p[a].0 + t * (p[b].0 - p[a].0),
                    p[a].1 + t * (p[b].1 - p[a].1),
                ))
            };
            let e: Vec<(usize, (f64, f64))> =
                (0..4).filter_map(|k| cross(k).map(|q| (k, q))).collect();
            match e.len() {
                2 => out.push([e[0].1, e[1].1]),
                4 => {
                    let pt = |k: usize| e[k].1;
                    let centre_inside = v.iter().sum::<f64>() / 4.0 >= level;
                    if centre_inside == inside[0] {
                        // Corners 0 and 2 connect through the centre: cut off 1 and 3.
                        out.push([pt(0), pt(1)]);
                        out.push([pt(2), pt(3)]);
                    } else {
                        // Cut off corners 0 and 2.
                        out.push([pt(3), pt(0)]);
                        out.push([pt(1), pt(2)]);
                    }
                }
                _ => {}
            }
        }
    }
    Ok(out)
}
