//! A property's margin over the plane of two configuration coordinates: the data of a
//! heat map with its zero contour (the boundary where the property stops holding).

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::Property;
use crate::sampling::Sampler;

/// Most other coordinates whose box corners a margin map evaluates at each grid point
/// (`2^4 = 16` corners).
pub const MAX_CORNER_DIMS: usize = 4;

/// Margins on an `nx x ny` grid over the first two coordinates of block `q`: at each grid
/// point the smallest margin over the corners of the other coordinates' box (when there
/// are at most [`MAX_CORNER_DIMS`] of them) and `inner` scrambled-Sobol draws of them
/// (NaN where no draw lies in the domain or the model refused them all). The corners
/// matter: a force box's worst force is one of its corners for the static bound
/// properties (the distance of a point to a convex set is convex, so its maximum over a
/// box is at a vertex), which random draws rarely hit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MarginMap {
    /// Grid abscissae (first coordinate of `q`).
    pub x: Vec<f64>,
    /// Grid ordinates (second coordinate of `q`).
    pub y: Vec<f64>,
    /// Row-major margins, `margin[j * nx + i]` at `(x[i], y[j])`.
    pub margin: Vec<f64>,
    /// Draws of the other coordinates per grid point (the box's corners included).
    pub inner: u64,
    /// Axis labels: `x [m]`, `y [m]` for a tendon rig's workspace, `q1`, `q2` otherwise.
    pub axes: [String; 2],
}

/// The margin map of `p` on an `nx x ny` grid, or `None` when its domain has no block
/// `q` of at least two coordinates.
pub fn margin_map<P: Property>(
    p: &P,
    nx: usize,
    ny: usize,
    inner: u64,
    seed: u64,
) -> Option<MarginMap> {
    let domain = p.domain();
    let mut offset = 0;
    let mut found = None;
    for b in &domain.blocks {
        if b.name == "q" && b.lo.len() >= 2 {
            found = Some((offset, b));
            break;
        }
        offset += b.lo.len();
    }
    let (k0, q) = found?;
    let (nx, ny) = (nx.max(2), ny.max(2));
    let axis = |lo: f64, hi: f64, n: usize| -> Vec<f64> {
        (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect()
    };
    let xs = axis(q.lo[0], q.hi[0], nx);
    let ys = axis(q.lo[1], q.hi[1], ny);
    let d = domain.dim();
    let inner = inner.max(1);
    let others = d - 2;
    let corners: u64 = if others <= MAX_CORNER_DIMS {
        1 << others
    } else {
        0
    };
    let margin: Vec<f64> = (0..nx * ny)
        .into_par_iter()
        .map_init(
            || (p.workspace(), vec![0.0; d], vec![0.0; d]),
            |(ws, u, x), cell| {
                let (i, j) = (cell % nx, cell / nx);
                let mut worst = f64::NAN;
                for k in 0..corners + inner {
                    if k < corners {
                        // Corner k: bit i of k picks the low or high end of the i-th
                        // other coordinate.
                        let mut bit = 0;
                        for (c, v) in u.iter_mut().enumerate() {
                            if c == k0 || c == k0 + 1 {
                                continue;
                            }
                            *v = if (k >> bit) & 1 == 1 { 1.0 } else { 0.0 };
                            bit += 1;
                        }
                    } else {
                        Sampler::Sobol.unit_point(k - corners, inner, seed, u);
                    }
                    domain.map_unit(u, x);
                    x[k0] = xs[i];
                    x[k0 + 1] = ys[j];
                    if !domain.contains(x) {
                        continue;
                    }
                    if let Ok(e) = p.evaluate(x, ws) {
                        if !e.margin.is_nan() && (worst.is_nan() || e.margin < worst) {
                            worst = e.margin;
                        }
                    }
                }
                worst
            },
        )
        .collect();
    let axes = if q.workspace.is_some() {
        ["x [m]".to_string(), "y [m]".to_string()]
    } else {
        ["q1".to_string(), "q2".to_string()]
    };
    Some(MarginMap {
        x: xs,
        y: ys,
        margin,
        inner: corners + inner,
        axes,
    })
}
