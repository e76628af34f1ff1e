//! Passage points, the structure matrix `W(q)` and the workspace of a planar tendon rig.

use nalgebra::{DMatrix, Vector2};

use crate::error::{check_finite, check_vec, PlantError, Result};
use crate::system::check_out_mat;

/// Smallest distance (m) a workpiece may come to a passage point before a state
/// is refused: below it the tendon direction `b_i = d_i / l_i` is numerically
/// meaningless.
pub const MIN_TENDON_LENGTH: f64 = 1e-9;

/// One tendon at a configuration `q`, as [`TendonGeometry::tendons`] computes it
/// (docs/models.md 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tendon {
    /// Length `l_i = |P_i - q|` (m).
    pub length: f64,
    /// Unit direction `b_i = (P_i - q) / l_i`, column `i` of `W(q)`.
    pub direction: Vector2<f64>,
}

impl Tendon {
    /// `bdot_i = -(I - b_i b_i^T) qd / l_i` (1/s), column `i` of `Wdot(q, qd)`: the
    /// part of the workpiece velocity across the tendon turns it (docs/models.md 2).
    /// The one place this formula is written.
    #[inline]
    pub fn direction_rate(&self, qd: Vector2<f64>) -> Vector2<f64> {
        let b = self.direction;
        -(qd - b * b.dot(&qd)) / self.length
    }
}

/// How a tendon length `l_i = |d_i|` is evaluated. Both are the Euclidean norm
/// and differ only in the last bit; each caller keeps the one it has always
/// used, so that no result moves (the default report is pinned byte for byte).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LengthFormula {
    /// `sqrt(dx^2 + dy^2)`: the models' dynamics and the allocating accessors
    /// ([`TendonGeometry::structure_matrix`], ...).
    #[default]
    SqrtSum,
    /// `hypot(dx, dy)` (libm, no intermediate overflow): the torque allocator's
    /// and the wrench-feasible workspace's `W(q)`.
    Hypot,
}

/// Caller-owned buffers for [`TendonGeometry::kinematics_into`]: the tendon
/// lengths, `W(q)` and `Wdot(q, qd)` at one state. Built once per rig (and
/// thread), overwritten at every state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TendonKinematics {
    /// Tendon lengths `l_i` (m).
    pub lengths: Vec<f64>,
    /// The structure matrix `W(q) = [b_1 ... b_nt]` (2 x n_t).
    pub w: DMatrix<f64>,
    /// Its time derivative `Wdot(q, qd) = [bdot_1 ... bdot_nt]` (2 x n_t, 1/s).
    pub wdot: DMatrix<f64>,
}

impl TendonKinematics {
    /// Zeroed buffers for `n_tendons` tendons.
    pub fn new(n_tendons: usize) -> Self {
        Self {
            lengths: vec![0.0; n_tendons],
            w: DMatrix::zeros(2, n_tendons),
            wdot: DMatrix::zeros(2, n_tendons),
        }
    }
}

/// The fixed passage points `P_i` of a planar tendon positioner and the derived
/// workspace (docs/models.md 2).
///
/// Tendon `i` runs from the workpiece at `q` through `P_i`. With `d_i = P_i - q`,
/// `l_i = |d_i|` and `b_i = d_i / l_i`, the structure matrix is
/// `W(q) = [b_1 ... b_nt]` and a tension `f_i >= 0` pulls with force `f_i b_i`.
///
/// The workspace is the set of `q` at which the `b_i` positively span the plane,
/// so that any force can be made with non-negative tensions: the interior of the
/// convex hull of the passage points. For the thesis rig it is `|x| + |y| < a`.
///
/// # References
/// [Y97] ch. 2, eqs. (2.2)-(2.5); docs/models.md 2 (signs of this sheet, not the thesis's `B(q)`).
#[derive(Debug, Clone, PartialEq)]
pub struct TendonGeometry {
    passage: Vec<Vector2<f64>>,
    /// Convex hull vertices, counter-clockwise.
    hull: Vec<Vector2<f64>>,
}

impl TendonGeometry {
    /// A rig from its passage points, in the order the tendons are numbered.
    ///
    /// # Errors
    /// [`PlantError::TooFewTendons`] for fewer than 3 points,
    /// [`PlantError::NonFinite`] for NaN or infinite coordinates, and
    /// [`PlantError::NoWorkspace`] when two points coincide or all points are
    /// collinear (their convex hull has no interior).
    pub fn new(passage_points: &[[f64; 2]]) -> Result<Self> {
        if passage_points.len() < 3 {
            return Err(PlantError::TooFewTendons {
                got: passage_points.len(),
            });
        }
        for (i, p) in passage_points.iter().enumerate() {
            check_finite(&format!("passage point {}", i + 1), p)?;
        }
        let passage: Vec<Vector2<f64>> = passage_points
            .iter()
            .map(|p| Vector2::new(p[0], p[1]))
            .collect();
        let scale = passage
            .iter()
            .map(|p| p.norm())
            .fold(0.0, f64::max)
            .max(1.0);
        for i in 0..passage.len() {
            for j in 0..i {
                if (passage[i] - passage[j]).norm() <= 1e-12 * scale {
                    return Err(PlantError::NoWorkspace {
                        reason: format!("passage points {} and {} coincide", j + 1, i + 1),
                    });
                }
            }
        }
        let hull = convex_hull(&passage);
        let area = polygon_area(&hull);
        let diameter = hull_diameter(&hull);
        if hull.len() < 3 || area <= 1e-12 * diameter * diameter {
            return Err(PlantError::NoWorkspace {
                reason:
                    "all passage points are collinear, so no point is pulled in every direction"
                        .into(),
            });
        }
        Ok(Self { passage, hull })
    }

    /// The thesis rig's square `P = (-a,0), (0,-a), (a,0), (0,a)` [Y97 (2.2)-(2.5)].
    ///
    /// # Errors
    /// [`PlantError::NonPositive`] unless `a > 0` and finite.
    pub fn square(a: f64) -> Result<Self> {
        crate::error::check_positive("a (passage point distance)", a)?;
        Ok(Self::square_unchecked(a))
    }

    /// The square rig for an `a` already known to be positive and finite.
    pub(crate) fn square_unchecked(a: f64) -> Self {
        let passage = vec![
            Vector2::new(-a, 0.0),
            Vector2::new(0.0, -a),
            Vector2::new(a, 0.0),
            Vector2::new(0.0, a),
        ];
        let hull = convex_hull(&passage);
        Self { passage, hull }
    }

    /// Number of tendons `n_t`.
    pub fn n_tendons(&self) -> usize {
        self.passage.len()
    }

    /// The passage points, in tendon order.
    pub fn passage_points(&self) -> &[Vector2<f64>] {
        &self.passage
    }

    /// Signed distance (m) from `q` to the workspace boundary, positive inside.
    ///
    /// # Errors
    /// Wrong length or non-finite `q`.
    pub fn workspace_margin(&self, q: &[f64]) -> Result<f64> {
        check_vec("q", q, 2)?;
        Ok(self.margin_unchecked(Vector2::new(q[0], q[1])))
    }

    /// Whether `q` lies strictly inside the workspace (and off every passage point).
    pub fn contains(&self, q: &[f64]) -> bool {
        self.check_configuration(q).is_ok()
    }

    fn margin_unchecked(&self, q: Vector2<f64>) -> f64 {
        self.margin_and_edge(q).0
    }

    /// Checks that `q` has length 2, is finite, lies strictly inside the
    /// workspace (the open convex hull of the passage points) and is farther
    /// than [`MIN_TENDON_LENGTH`] from every passage point.
    ///
    /// The test, in this order: within [`MIN_TENDON_LENGTH`] of passage point
    /// `i` (at it, or too close to define tendon `i`'s direction); then the
    /// signed distance `m` to the hull's edges: `|m| <= 16 eps s` (`s` the
    /// coordinates' scale, the rounding of `m`) is on the boundary, `m < 0`
    /// outside (by the Euclidean distance to the hull), `m > 0` inside.
    ///
    /// # Errors
    /// [`PlantError::DimensionMismatch`], [`PlantError::NonFinite`],
    /// [`PlantError::OutsideWorkspace`] (the reason says which of the cases above,
    /// with a positive distance).
    pub fn check_configuration(&self, q: &[f64]) -> Result<()> {
        check_vec("q", q, 2)?;
        let qv = Vector2::new(q[0], q[1]);
        let refuse = |reason: String| {
            Err(PlantError::OutsideWorkspace {
                q: q.to_vec(),
                reason,
            })
        };
        let scale = self.hull.iter().map(|p| p.amax()).fold(qv.amax(), f64::max);
        let tol = 16.0 * f64::EPSILON * scale;
        let nearest = self
            .passage
            .iter()
            .enumerate()
            .map(|(i, p)| (i, (p - qv).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((i, d)) = nearest {
            let p = self.passage[i];
            if d <= tol {
                return refuse(format!(
                    "it is at passage point {} ({}, {}), where tendon {} has no direction",
                    i + 1,
                    p.x,
                    p.y,
                    i + 1
                ));
            }
            if d <= MIN_TENDON_LENGTH {
                return refuse(format!(
                    "it is {} m from passage point {} ({}, {}), too close to define tendon {}'s \
                     direction (closer than {MIN_TENDON_LENGTH:e} m)",
                    length_text(d),
                    i + 1,
                    p.x,
                    p.y,
                    i + 1
                ));
            }
        }
        let (margin, edge) = self.margin_and_edge(qv);
        if margin > tol {
            return Ok(());
        }
        let n = self.hull.len();
        let (a, b) = (self.hull[edge], self.hull[(edge + 1) % n]);
        let index = |v: Vector2<f64>| {
            self.passage
                .iter()
                .position(|p| *p == v)
                .map_or(0, |i| i + 1)
        };
        if margin >= -tol {
            return refuse(format!(
                "it is on the workspace boundary, the edge from passage point {} to passage \
                 point {} (the workspace is the interior of the passage points' convex hull)",
                index(a),
                index(b)
            ));
        }
        let outside = (0..n)
            .map(|k| segment_distance(qv, self.hull[k], self.hull[(k + 1) % n]))
            .fold(f64::INFINITY, f64::min);
        refuse(format!(
            "it is {} m outside the convex hull of the passage points",
            length_text(outside)
        ))
    }

    /// The signed distance to the hull (positive inside) and the edge that attains it.
    fn margin_and_edge(&self, q: Vector2<f64>) -> (f64, usize) {
        let n = self.hull.len();
        let mut best = (f64::INFINITY, 0);
        for k in 0..n {
            let a = self.hull[k];
            let e = self.hull[(k + 1) % n] - a;
            // Inward normal of a counter-clockwise edge is (-e_y, e_x).
            let m = Vector2::new(-e.y, e.x).dot(&(q - a)) / e.norm();
            if m < best.0 {
                best = (m, k);
            }
        }
        best
    }

    /// Every tendon's length `l_i` and direction `b_i` at `q` (and through
    /// [`Tendon::direction_rate`] its `bdot_i`), in tendon order: the one place
    /// these are computed (docs/models.md 2).
    ///
    /// ```text
    /// d_i = P_i - q,   l_i = |d_i|,   b_i = d_i / l_i,   bdot_i = -(I - b_i b_i^T) qd / l_i
    /// ```
    ///
    /// Computed on the fly: no allocation, and no checks, so `q` must have passed
    /// [`TendonGeometry::check_configuration`] (at a passage point `b_i` is NaN).
    ///
    /// # Examples
    /// ```
    /// use agon_plant::TendonGeometry;
    /// use nalgebra::Vector2;
    /// // Thesis rig at the origin moving along x: tendons 2 and 4 (on the y axis,
    /// // length a = 0.08 m) turn at -qd / a, tendons 1 and 3 not at all.
    /// let g = TendonGeometry::square(0.08).unwrap();
    /// let t: Vec<_> = g.tendons(Vector2::zeros()).collect();
    /// let qd = Vector2::new(1.0, 0.0);
    /// assert_eq!(t[2].direction, Vector2::new(1.0, 0.0));
    /// assert_eq!(t[1].direction_rate(qd), Vector2::new(-1.0 / 0.08, 0.0));
    /// assert_eq!(t[0].direction_rate(qd), Vector2::zeros());
    /// ```
    ///
    /// # References
    /// [Y97] ch. 2; docs/models.md 2 (the signs of `W`) and 2.1 (`Wdot`).
    pub fn tendons(&self, q: Vector2<f64>) -> impl Iterator<Item = Tendon> + '_ {
        self.tendons_with(LengthFormula::SqrtSum, q)
    }

    /// [`TendonGeometry::tendons`] with the lengths evaluated by `formula`.
    pub fn tendons_with(
        &self,
        formula: LengthFormula,
        q: Vector2<f64>,
    ) -> impl Iterator<Item = Tendon> + '_ {
        self.passage.iter().map(move |p| {
            let d = p - q;
            let l = match formula {
                LengthFormula::SqrtSum => d.norm(),
                LengthFormula::Hypot => d.x.hypot(d.y),
            };
            Tendon {
                length: l,
                direction: d / l,
            }
        })
    }

    /// Writes `l(q)`, `W(q) = [b_1 ... b_nt]` and `Wdot(q, qd)` (columns `bdot_i`)
    /// into the caller's buffers, from [`TendonGeometry::tendons_with`]; allocates nothing.
    ///
    /// # Errors
    /// As [`TendonGeometry::check_configuration`], a wrong `qd`, or
    /// [`PlantError::DimensionMismatch`] when `out` was built for another tendon count.
    ///
    /// # Examples
    /// ```
    /// use agon_plant::tendon::{LengthFormula, TendonKinematics};
    /// use agon_plant::TendonGeometry;
    /// let g = TendonGeometry::square(0.08).unwrap();
    /// let mut k = TendonKinematics::new(g.n_tendons());
    /// g.kinematics_into(&[0.0, 0.0], &[0.0, 1.0], LengthFormula::SqrtSum, &mut k).unwrap();
    /// assert_eq!(k.lengths, vec![0.08; 4]);
    /// assert_eq!((k.w[(0, 2)], k.w[(1, 2)]), (1.0, 0.0)); // b_3 points to P_3 = (a, 0)
    /// assert_eq!(k.wdot[(1, 0)], -1.0 / 0.08); // tendon 1 turns as q moves along y
    /// ```
    pub fn kinematics_into(
        &self,
        q: &[f64],
        qd: &[f64],
        formula: LengthFormula,
        out: &mut TendonKinematics,
    ) -> Result<()> {
        self.check_configuration(q)?;
        check_vec("qd", qd, 2)?;
        let n = self.n_tendons();
        if out.lengths.len() != n {
            return Err(PlantError::DimensionMismatch {
                what: "tendon lengths (output buffer)".into(),
                expected: n,
                got: out.lengths.len(),
            });
        }
        check_out_mat("W buffer", &out.w, 2, n)?;
        check_out_mat("Wdot buffer", &out.wdot, 2, n)?;
        let (qv, qdv) = (Vector2::new(q[0], q[1]), Vector2::new(qd[0], qd[1]));
        for (i, t) in self.tendons_with(formula, qv).enumerate() {
            out.lengths[i] = t.length;
            out.w.set_column(i, &t.direction);
            out.wdot.set_column(i, &t.direction_rate(qdv));
        }
        Ok(())
    }

    /// The structure matrix `W(q) = [b_1 ... b_nt]` (2 x n_t), allocated; a
    /// loop over states should reuse a [`TendonKinematics`] instead.
    ///
    /// # Errors
    /// As [`TendonGeometry::check_configuration`].
    pub fn structure_matrix(&self, q: &[f64]) -> Result<DMatrix<f64>> {
        Ok(self.kinematics(q, &[0.0, 0.0])?.w)
    }

    /// `Wdot(q, qd)`, columns `bdot_i = -(I - b_i b_i^T) qd / l_i` (docs/models.md 2), allocated.
    ///
    /// # Errors
    /// As [`TendonGeometry::check_configuration`], or a wrong `qd`.
    pub fn structure_matrix_dot(&self, q: &[f64], qd: &[f64]) -> Result<DMatrix<f64>> {
        Ok(self.kinematics(q, qd)?.wdot)
    }

    /// Tendon lengths `l_i(q)`, allocated.
    ///
    /// # Errors
    /// As [`TendonGeometry::check_configuration`].
    pub fn lengths(&self, q: &[f64]) -> Result<Vec<f64>> {
        Ok(self.kinematics(q, &[0.0, 0.0])?.lengths)
    }

    fn kinematics(&self, q: &[f64], qd: &[f64]) -> Result<TendonKinematics> {
        let mut out = TendonKinematics::new(self.n_tendons());
        self.kinematics_into(q, qd, LengthFormula::SqrtSum, &mut out)?;
        Ok(out)
    }

    /// Corners of the workspace polygon (convex hull of the passage points), counter-clockwise.
    pub fn workspace_polygon(&self) -> &[Vector2<f64>] {
        &self.hull
    }
}

/// Distance (m) from `q` to the segment from `a` to `b`.
fn segment_distance(q: Vector2<f64>, a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    let e = b - a;
    let s = ((q - a).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
    (q - (a + e * s)).norm()
}

/// A length for a message: 4 significant digits, fixed between 1 mm and 10 km
/// (`0.02`, `12.5`), scientific otherwise (`7.071e-13`).
fn length_text(d: f64) -> String {
    if (1e-3..1e4).contains(&d) {
        let decimals = (3 - d.log10().floor() as i32).max(0) as usize;
        let s = format!("{d:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        }
    } else {
        let s = format!("{d:.3e}");
        match s.split_once('e') {
            Some((mantissa, exp)) if mantissa.contains('.') => {
                let m = mantissa.trim_end_matches('0').trim_end_matches('.');
                format!("{m}e{exp}")
            }
            _ => s,
        }
    }
}

/// Andrew's monotone chain: convex hull, counter-clockwise, collinear points dropped.
fn convex_hull(points: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    let mut p: Vec<Vector2<f64>> = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let cross = |o: Vector2<f64>, a: Vector2<f64>, b: Vector2<f64>| {
        (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
    };
    let mut hull: Vec<Vector2<f64>> = Vec::with_capacity(2 * p.len());
    for &pt in &p {
        while hull.len() >= 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], pt) <= 0.0 {
            hull.pop();
        }
        hull.push(pt);
    }
    let lower = hull.len() + 1;
    for &pt in p.iter().rev().skip(1) {
        while hull.len() >= lower && cross(hull[hull.len() - 2], hull[hull.len() - 1], pt) <= 0.0 {
            hull.pop();
        }
        hull.push(pt);
    }
    hull.pop();
    hull
}

fn polygon_area(poly: &[Vector2<f64>]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|k| {
            let a = poly[k];
            let b = poly[(k + 1) % n];
            a.x * b.y - b.x * a.y
        })
        .sum::<f64>()
        / 2.0
}

fn hull_diameter(poly: &[Vector2<f64>]) -> f64 {
    let mut d: f64 = 0.0;
    for a in poly {
        for b in poly {
            d = d.max((a - b).norm());
        }
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_square_workspace_is_the_diamond() {
        // [Y97] (2.2)-(2.5): reachable region |x| + |y| < a.
        let g = TendonGeometry::square(0.08).unwrap();
        let m = g.workspace_margin(&[0.0, 0.0]).unwrap();
        assert!((m - 0.08 / 2f64.sqrt()).abs() < 1e-15);
        assert!(g.contains(&[0.03, 0.04]));
        assert!(!g.contains(&[0.05, 0.04]));
    }

    fn reason(g: &TendonGeometry, q: [f64; 2]) -> String {
        match g.check_configuration(&q) {
            Err(PlantError::OutsideWorkspace { reason, .. }) => reason,
            other => panic!("{q:?}: {other:?}"),
        }
    }

    /// Issue 7: `(0.08, 0)` said "-0.000e0 m outside" and `(0.079999999999, 0)`
    /// "-7.071e-13 m outside"; the messages now say what is true, with positive distances.
    #[test]
    fn workspace_messages_tell_the_truth() {
        let g = TendonGeometry::square(0.08).unwrap();
        let r = reason(&g, [0.08, 0.0]);
        assert!(r.contains("at passage point 3 (0.08, 0)"), "{r}");
        let r = reason(&g, [0.079999999999, 0.0]);
        assert!(
            r.contains("m from passage point 3") && r.contains("too close"),
            "{r}"
        );
        assert!(r.contains("it is 1e-12 m from"), "{r}");
        // The midpoint of the edge from P3 = (a, 0) to P4 = (0, a) is on the boundary.
        let r = reason(&g, [0.04, 0.04]);
        assert!(
            r.contains("on the workspace boundary") && r.contains("3 to passage point 4"),
            "{r}"
        );
        // (0.1, 0) is 0.02 m from the nearest hull point P3 (Euclidean, not the edge lines' 0.0141).
        let r = reason(&g, [0.1, 0.0]);
        assert!(r.contains("it is 0.02 m outside"), "{r}");
        let r = reason(&g, [0.05, 0.04]);
        assert!(r.contains("it is 0.007071 m outside"), "{r}");
        // Inside by 1e-12 m, far from every passage point: in the (open) workspace.
        assert!(g.contains(&[0.04 - 1e-12, 0.04 - 1e-12]));
        assert!(!g.contains(&[0.04 + 1e-12, 0.04 + 1e-12]));
        assert_eq!(length_text(7.0710678e-13), "7.071e-13");
        assert_eq!(length_text(12.5), "12.5");
        assert_eq!(length_text(1e-12), "1e-12");
    }

    /// `Wdot` from the one geometry function against a central difference of
    /// `W(q + s qd)` in `s` (docs/models.md 2: `dW/dt = Wdot`), on a rig that is
    /// not the square; the two length formulas agree to rounding, and a buffer
    /// for another tendon count is refused, not indexed out of bounds.
    #[test]
    fn kinematics_into_is_w_and_its_derivative() {
        let g = TendonGeometry::new(&[[-0.1, -0.02], [0.07, -0.09], [0.03, 0.11]]).unwrap();
        let (q, qd) = ([0.01, -0.005], [0.3, -0.7]);
        let mut k = TendonKinematics::new(3);
        g.kinematics_into(&q, &qd, LengthFormula::SqrtSum, &mut k)
            .unwrap();
        let h = 1e-6;
        let w_at = |s: f64| {
            g.structure_matrix(&[q[0] + s * qd[0], q[1] + s * qd[1]])
                .unwrap()
        };
        let fd = (w_at(h) - w_at(-h)) / (2.0 * h);
        assert!((&fd - &k.wdot).amax() < 1e-8, "{fd} vs {}", k.wdot);
        for i in 0..3 {
            let p = g.passage_points()[i];
            let d = Vector2::new(p.x - q[0], p.y - q[1]);
            assert_eq!(k.lengths[i], d.norm());
            assert_eq!((k.w[(0, i)], k.w[(1, i)]), (d.x / d.norm(), d.y / d.norm()));
        }
        let mut kh = TendonKinematics::new(3);
        g.kinematics_into(&q, &qd, LengthFormula::Hypot, &mut kh)
            .unwrap();
        assert!((&kh.w - &k.w).amax() <= 4.0 * f64::EPSILON);
        let mut wrong = TendonKinematics::new(4);
        assert!(matches!(
            g.kinematics_into(&q, &qd, LengthFormula::SqrtSum, &mut wrong),
            Err(PlantError::DimensionMismatch { .. })
        ));
    }

    #[test]
    fn collinear_points_have_no_workspace() {
        let e = TendonGeometry::new(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]).unwrap_err();
        assert!(matches!(e, PlantError::NoWorkspace { .. }));
    }
}
