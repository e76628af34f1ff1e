//! The wrench-feasible workspace of a planar tendon rig on a grid.
//!
//! At `q` the producible net forces form the zonotope
//! `Z(q) = { W(q) f : f_min <= f <= f_max }` (`f = T / r`), with centre
//! `c = W (f_min + f_max) / 2` and generators `g_i = b_i (f_max,i - f_min,i) / 2`.
//! In 2-D its facets are normal to the generators, so with
//! `h_Z(n) = n^T c + sum_i |n^T g_i|` and the unit normals `n = ±perp(g_i)`,
//!
//! ```text
//! margin(q) = min_n ( h_Z(n) - h_S(n) )
//! ```
//!
//! for the required set `S`: the largest `delta` with `S + delta B ⊆ Z(q)`
//! (B the unit disk), in N, when positive; when negative, the largest facet
//! violation (a lower bound on the distance by which `S` leaves `Z`).
//! `h_S` is exact for the three sets: box and list (maximum over the points;
//! a box's vertices suffice since `Z` is convex) and disk (`n^T c + rho`).
//! A net force `F` is producible iff the allocation with `w = r^2 F`
//! (`w = r W T`, `T = r f`) is feasible.

use agon_plant::tendon::LengthFormula;
use agon_plant::{TendonGeometry, TendonKinematics};
use nalgebra::DMatrix;
use ndarray::Array2;
use serde::Serialize;

use crate::error::{check_len, Result, SynthError};
use crate::torque_bounds::TorqueBounds;

/// The net forces (N) the workpiece must be able to receive.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum WrenchSet {
    /// `[fx_min, fx_max] x [fy_min, fy_max]`.
    Box {
        /// `[fx_min, fx_max]`.
        fx: [f64; 2],
        /// `[fy_min, fy_max]`.
        fy: [f64; 2],
    },
    /// A disk of radius `radius` about `center`.
    Disk {
        /// Centre (N).
        center: [f64; 2],
        /// Radius (N), >= 0.
        radius: f64,
    },
    /// Explicit forces, e.g. what a trajectory needs including its accelerations.
    List(Vec<[f64; 2]>),
}

impl WrenchSet {
    fn check(&self) -> Result<()> {
        match self {
            Self::Box { fx, fy } => {
                check_len("wrench box fx", fx, 2)?;
                check_len("wrench box fy", fy, 2)?;
                for (what, r) in [("fx", fx), ("fy", fy)] {
                    if r[0] > r[1] {
                        return Err(SynthError::OutOfRange {
                            what: format!("wrench box {what}[0]"),
                            expected: format!("<= {what}[1] = {}", r[1]),
                            got: r[0],
                        });
                    }
                }
                Ok(())
            }
            Self::Disk { center, radius } => {
                check_len("wrench disk centre", center, 2)?;
                if !radius.is_finite() || *radius < 0.0 {
                    return Err(SynthError::OutOfRange {
                        what: "wrench disk radius".into(),
                        expected: "a finite number >= 0".into(),
                        got: *radius,
                    });
                }
                Ok(())
            }
            Self::List(v) => {
                if v.is_empty() {
                    return Err(SynthError::DimensionMismatch {
                        what: "wrench list".into(),
                        expected: "at least one force".into(),
                        got: "none".into(),
                    });
                }
                v.iter()
                    .try_for_each(|f| check_len("wrench list entry", f, 2))
            }
        }
    }

    /// Support function `h_S(n) = max_{F in S} n^T F`.
    fn support(&self, n: [f64; 2]) -> f64 {
        let dot = |f: [f64; 2]| n[0] * f[0] + n[1] * f[1];
        match self {
            Self::Box { fx, fy } => {
                let x = if n[0] >= 0.0 { fx[1] } else { fx[0] };
                let y = if n[1] >= 0.0 { fy[1] } else { fy[0] };
                dot([x, y])
            }
            Self::Disk { center, radius } => dot(*center) + radius * n[0].hypot(n[1]),
            Self::List(v) => v.iter().map(|f| dot(*f)).fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

/// The margin over a grid: `margin[[iy, ix]]` at `(x[ix], y[iy])`, NaN outside
/// the workspace.
#[derive(Debug, Clone, PartialEq)]
pub struct WrenchFeasibleMap {
    /// Grid abscissae (m).
    pub x: Vec<f64>,
    /// Grid ordinates (m).
    pub y: Vec<f64>,
    /// Margin (N), `ny x nx`; NaN outside the workspace.
    pub margin: Array2<f64>,
    /// `margin >= 0`: every force of the set can be produced (false outside).
    pub feasible: Array2<bool>,
}

impl WrenchFeasibleMap {
    /// CSV with header `x,y,margin,feasible`, one row per grid point (x fastest);
    /// NaN margins are written as `NaN`.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("x,y,margin,feasible\n");
        for (iy, y) in self.y.iter().enumerate() {
            for (ix, x) in self.x.iter().enumerate() {
                s.push_str(&format!(
                    "{x},{y},{},{}\n",
                    self.margin[[iy, ix]],
                    self.feasible[[iy, ix]]
                ));
            }
        }
        s
    }
}

/// The bounds this map needs: one pair per tendon, and a finite `T_max` (the
/// zonotope must be bounded).
fn check_bounds(geometry: &TendonGeometry, bounds: &TorqueBounds) -> Result<()> {
    bounds.require_motors(geometry.n_tendons())?;
    bounds.require_finite_upper()?;
    Ok(())
}

/// `margin(q) = min_n (h_Z(q)(n) - h_S(n))` over the facet normals of the
/// feasible-force zonotope (see the module docs), in N.
///
/// # Errors
/// [`SynthError::Plant`] for `q` outside the workspace,
/// [`SynthError::TorqueBounds`] for bounds of another length than the tendon
/// count or with an infinite `T_max`, dimension and range errors for the
/// radius and the set.
///
/// # Examples
/// ```
/// use agon_plant::TendonGeometry;
/// use agon_synth::allocation::TorqueBounds;
/// use agon_synth::workspace_map::{wrench_margin, WrenchSet};
/// // Thesis rig at q = 0: forces along x range over f_3 - f_1 in [-19, 19] N
/// // (f in [1, 20] N), so a disk of 1 N about 0 can grow by 18 N.
/// let g = TendonGeometry::square(0.08).unwrap();
/// let set = WrenchSet::Disk { center: [0.0, 0.0], radius: 1.0 };
/// let bounds = TorqueBounds::uniform(4, 0.01, 0.2).unwrap();
/// let m = wrench_margin(&g, 0.01, &bounds, &set, &[0.0, 0.0]).unwrap();
/// assert!((m - 18.0).abs() < 1e-12);
/// ```
///
/// # References
/// P. Bosscher, A. T. Riechel, I. Ebert-Uphoff, "Wrench-feasible workspace
/// generation for cable-driven robots", IEEE T-RO 22(5), 2006 (the facet /
/// support-function test); docs/models.md 2, 4.3.
pub fn wrench_margin(
    geometry: &TendonGeometry,
    pulley_radius: f64,
    bounds: &TorqueBounds,
    set: &WrenchSet,
    q: &[f64],
) -> Result<f64> {
    let mut k = TendonKinematics::new(geometry.n_tendons());
    wrench_margin_with(geometry, pulley_radius, bounds, set, q, &mut k)
}

/// As [`wrench_margin`], with the kinematics buffer `k` (sized for the geometry's
/// tendons) supplied by the caller, so that a sweep allocates nothing per point.
///
/// # Errors
/// As [`wrench_margin`], and a `k` sized for another tendon count.
pub fn wrench_margin_with(
    geometry: &TendonGeometry,
    pulley_radius: f64,
    bounds: &TorqueBounds,
    set: &WrenchSet,
    q: &[f64],
    k: &mut TendonKinematics,
) -> Result<f64> {
    crate::error::check_positive("pulley radius r", pulley_radius)?;
    check_bounds(geometry, bounds)?;
    set.check()?;
    geometry.kinematics_into(q, &[0.0, 0.0], LengthFormula::Hypot, k)?;
    Ok(margin_unchecked(&k.w, pulley_radius, bounds, set))
}

/// The margin for the structure matrix `w_q = W(q)` of a checked `q`.
fn margin_unchecked(w_q: &DMatrix<f64>, r: f64, bounds: &TorqueBounds, set: &WrenchSet) -> f64 {
    let (t_min, t_max) = (bounds.lower(), bounds.upper());
    let nt = w_q.ncols();
    let dirs = |i: usize| [w_q[(0, i)], w_q[(1, i)]];
    let mut c = [0.0; 2];
    for i in 0..nt {
        let b = dirs(i);
        let mid = (t_min[i] + t_max[i]) / (2.0 * r);
        c[0] += b[0] * mid;
        c[1] += b[1] * mid;
    }
    let gen = |i: usize| {
        let b = dirs(i);
        let h = (t_max[i] - t_min[i]) / (2.0 * r);
        [b[0] * h, b[1] * h]
    };
    let h_z = |n: [f64; 2]| {
        let mut h = n[0] * c[0] + n[1] * c[1];
        for i in 0..nt {
            let g = gen(i);
            h += (n[0] * g[0] + n[1] * g[1]).abs();
        }
        h
    };
    let mut margin = f64::INFINITY;
    let mut any = false;
    for i in 0..nt {
        let g = gen(i);
        let len = g[0].hypot(g[1]);
        if len <= 0.0 {
            continue;
        }
        any = true;
        for s in [1.0, -1.0] {
            let n = [-s * g[1] / len, s * g[0] / len];
            margin = margin.min(h_z(n) - set.support(n));
        }
    }
    if !any {
        // All bounds tight: Z is the single point c.
        let dirs8 = (0..8).map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 8.0;
            [a.cos(), a.sin()]
        });
        for n in dirs8 {
            margin = margin.min(h_z(n) - set.support(n));
        }
    }
    margin
}

/// The wrench-feasible workspace on an `nx x ny` grid over the bounding box of
/// the workspace polygon: [`wrench_margin`] at every grid point inside the
/// workspace, NaN (and not feasible) outside.
///
/// # Errors
/// As [`wrench_margin`] for the radius, the bounds and the set; `nx, ny >= 2`.
///
/// # Examples
/// ```
/// use agon_plant::TendonGeometry;
/// use agon_synth::allocation::TorqueBounds;
/// use agon_synth::workspace_map::{wrench_feasible_map, WrenchSet};
/// let g = TendonGeometry::square(0.08).unwrap();
/// let set = WrenchSet::Box { fx: [-1.0, 1.0], fy: [-1.0, 1.0] };
/// let bounds = TorqueBounds::uniform(4, 0.01, 0.2).unwrap();
/// let map = wrench_feasible_map(&g, 0.01, &bounds, &set, 5, 5).unwrap();
/// // The centre of the 5 x 5 grid is q = 0: margin 19 - 1 = 18 N along the x facets.
/// assert!((map.margin[[2, 2]] - 18.0).abs() < 1e-12);
/// assert!(map.margin[[0, 0]].is_nan()); // a corner of the bounding box
/// ```
///
/// # References
/// Bosscher, Riechel, Ebert-Uphoff 2006, IEEE T-RO 22(5); docs/models.md 2.
pub fn wrench_feasible_map(
    geometry: &TendonGeometry,
    pulley_radius: f64,
    bounds: &TorqueBounds,
    set: &WrenchSet,
    nx: usize,
    ny: usize,
) -> Result<WrenchFeasibleMap> {
    crate::error::check_positive("pulley radius r", pulley_radius)?;
    check_bounds(geometry, bounds)?;
    set.check()?;
    if nx < 2 || ny < 2 {
        return Err(SynthError::DimensionMismatch {
            what: "grid size".into(),
            expected: "nx, ny >= 2".into(),
            got: format!("{nx} x {ny}"),
        });
    }
    let poly = geometry.workspace_polygon();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in poly {
        x0 = x0.min(p.x);
        x1 = x1.max(p.x);
        y0 = y0.min(p.y);
        y1 = y1.max(p.y);
    }
    let lin = |a: f64, b: f64, n: usize| -> Vec<f64> {
        (0..n)
            .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
            .collect()
    };
    let x = lin(x0, x1, nx);
    let y = lin(y0, y1, ny);
    let mut margin = Array2::from_elem((ny, nx), f64::NAN);
    let mut feasible = Array2::from_elem((ny, nx), false);
    let mut k = TendonKinematics::new(geometry.n_tendons());
    for (iy, &yv) in y.iter().enumerate() {
        for (ix, &xv) in x.iter().enumerate() {
            // Outside the workspace (the only way a grid point fails): NaN.
            if geometry
                .kinematics_into(&[xv, yv], &[0.0, 0.0], LengthFormula::Hypot, &mut k)
                .is_ok()
            {
                let m = margin_unchecked(&k.w, pulley_radius, bounds, set);
                margin[[iy, ix]] = m;
                feasible[[iy, ix]] = m >= 0.0;
            }
        }
    }
    Ok(WrenchFeasibleMap {
        x,
        y,
        margin,
        feasible,
    })
}
