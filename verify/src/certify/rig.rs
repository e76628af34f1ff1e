//! The planar tendon rig over a box of workpiece positions, in interval arithmetic:
//! the tendon directions, `M(q)`, the wrench-feasible margin of a force set and the
//! bias allocation's torques.
//!
//! - Directions: `d_i = P_i - q`, `l_i = sqrt(d_x^2 + d_y^2)`, `b_i = d_i / l_i`
//!   (docs/models.md 2).
//! - Mass matrix: `M = m r^2 I + J sum_i b_i b_i^T` [Y97 (2.16)].
//! - Feasibility: the producible forces `Z(q) = { W f : f_min <= f <= f_max }` form a
//!   zonotope whose facet normals are the perpendiculars `n = s (-b_iy, b_ix)`,
//!   `s = +-1`, of the cable directions, so a force set `S` lies in `Z(q)` iff
//!   `h_Z(n) - h_S(n) >= 0` for those normals, with
//!   `h_Z(n) = sum_j (n.b_j) (f_min,j + f_max,j) / 2 + |n.b_j| (f_max,j - f_min,j) / 2`
//!   and `n.b_j = s (b_i x b_j)` (Bosscher, Riechel, Ebert-Uphoff, IEEE T-RO 22(5),
//!   2006; Gouttefarde and Krut, "Characterization of parallel manipulator available
//!   wrench set facets", ARK 2010). The margin is the smallest difference (N).
//! - Bias allocation: `T = B^+ w + (I - B^+ B) N = N + B^+ (w - B N)` with `B = r W`,
//!   `w = r^2 F`, `B^+ = B^T (B B^T)^-1` and the 2 x 2 inverse in closed form
//!   [Y97 (3.6)]; over a disk of forces `T_i` ranges over
//!   `N + p_i . (r^2 c - r N sum_j b_j) +- r^2 rho |p_i|`, `p_i` row `i` of `B^+`.

use serde::{Deserialize, Serialize};

use super::ForceSet;
use crate::interval::Interval;

type V2 = [Interval; 2];

/// The rig's geometry and inertias, as the certificate records them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RigSpec {
    /// Passage points `P_i` (m), in tendon order.
    pub passage_points: Vec<[f64; 2]>,
    /// Workpiece mass `m` (kg).
    pub mass: f64,
    /// Pulley radius `r` (m).
    pub pulley_radius: f64,
    /// Rotor inertia `J` (kg m^2).
    pub rotor_inertia: f64,
}

fn p(x: f64) -> Interval {
    Interval::point(x)
}

fn cross(a: &V2, b: &V2) -> Interval {
    a[0] * b[1] - a[1] * b[0]
}

impl RigSpec {
    /// The unit directions `b_i` over the box `q` (`None` if a tendon may have zero
    /// length there).
    pub fn directions(&self, q: &[Interval]) -> Option<Vec<V2>> {
        self.passage_points
            .iter()
            .map(|pt| {
                let d = [p(pt[0]) - q[0], p(pt[1]) - q[1]];
                let l = (d[0].sqr() + d[1].sqr()).sqrt();
                (l.lo > 0.0).then(|| [d[0] / l, d[1] / l])
            })
            .collect()
    }

    /// `M(q)` over the box (row-major 2 x 2 into `m`).
    pub fn mass_matrix(&self, q: &[Interval], m: &mut [Interval]) {
        let Some(b) = self.directions(q) else {
            m.iter_mut().for_each(|e| *e = Interval::ENTIRE);
            return;
        };
        let r = p(self.pulley_radius);
        let d = p(self.mass) * r * r;
        let j = p(self.rotor_inertia);
        let (mut a, mut c, mut o) = (d, d, p(0.0));
        for bi in &b {
            a = a + j * bi[0].sqr();
            c = c + j * bi[1].sqr();
            o = o + j * bi[0] * bi[1];
        }
        m.copy_from_slice(&[a, o, o, c]);
    }

    /// `h_S(n)` over the normals `n` of the enclosure (`n` unit).
    fn support(set: &ForceSet, n: &V2) -> Interval {
        let dot = |f: [f64; 2]| n[0] * p(f[0]) + n[1] * p(f[1]);
        match set {
            ForceSet::Disk { center, radius } => dot(*center) + p(*radius),
            ForceSet::Box { fx, fy } => {
                let mut h = dot([fx[0], fy[0]]);
                for v in [[fx[1], fy[0]], [fx[0], fy[1]], [fx[1], fy[1]]] {
                    h = h.max(dot(v));
                }
                h
            }
            ForceSet::List(l) => l
                .iter()
                .map(|f| dot(*f))
                .reduce(Interval::max)
                .unwrap_or(Interval::ENTIRE),
        }
    }

    /// The wrench-feasible margin (N) over the box for torque bounds
    /// `[t_min, t_max]` (N m, per motor): `min_(i, s) h_Z(n) - h_S(n)`.
    pub fn feasibility_margin(
        &self,
        q: &[Interval],
        t_min: &[f64],
        t_max: &[f64],
        set: &ForceSet,
    ) -> Interval {
        let Some(b) = self.directions(q) else {
            return Interval::ENTIRE;
        };
        let r = p(self.pulley_radius);
        let mid: Vec<Interval> = (0..b.len())
            .map(|j| (p(t_min[j]) + p(t_max[j])) / (r * 2.0))
            .collect();
        let half: Vec<Interval> = (0..b.len())
            .map(|j| (p(t_max[j]) - p(t_min[j])) / (r * 2.0))
            .collect();
        let mut margin: Option<Interval> = None;
        for (i, bi) in b.iter().enumerate() {
            let crosses: Vec<Interval> = b.iter().map(|bj| cross(bi, bj)).collect();
            for s in [1.0, -1.0] {
                let n = [-bi[1] * s, bi[0] * s];
                let mut h = p(0.0);
                for j in 0..b.len() {
                    if j == i {
                        continue;
                    }
                    h = h + crosses[j] * s * mid[j] + crosses[j].abs() * half[j];
                }
                let m = h - Self::support(set, &n);
                margin = Some(margin.map_or(m, |a| a.min(m)));
            }
        }
        margin.unwrap_or(Interval::ENTIRE)
    }

    /// The bias allocation's torque margin (N m) over the box: the smallest of
    /// `T_i - t_min,i` and `t_max,i - T_i` over the motors and the force set.
    pub fn bias_torque_margin(
        &self,
        q: &[Interval],
        t_min: &[f64],
        t_max: &[f64],
        bias: f64,
        set: &ForceSet,
    ) -> Interval {
        let Some(b) = self.directions(q) else {
            return Interval::ENTIRE;
        };
        let r = p(self.pulley_radius);
        let nb = p(bias);
        // B B^T = r^2 sum b b^T = [[a, o], [o, c]]; its inverse [[c, -o], [-o, a]] / det.
        let (mut a, mut c, mut o) = (p(0.0), p(0.0), p(0.0));
        let mut sum_b = [p(0.0), p(0.0)];
        for bi in &b {
            a = a + bi[0].sqr();
            c = c + bi[1].sqr();
            o = o + bi[0] * bi[1];
            sum_b = [sum_b[0] + bi[0], sum_b[1] + bi[1]];
        }
        let (a, c, o) = (a * r * r, c * r * r, o * r * r);
        let det = a * c - o.sqr();
        if det.lo <= 0.0 {
            return Interval::ENTIRE;
        }
        let r2 = r * r;
        let bias_w = [r * nb * sum_b[0], r * nb * sum_b[1]];
        let mut margin: Option<Interval> = None;
        for (i, bi) in b.iter().enumerate() {
            // p_i = r b_i^T (B B^T)^-1.
            let pi = [
                r * (bi[0] * c - bi[1] * o) / det,
                r * (bi[1] * a - bi[0] * o) / det,
            ];
            let at = |f: [f64; 2]| {
                nb + pi[0] * (r2 * p(f[0]) - bias_w[0]) + pi[1] * (r2 * p(f[1]) - bias_w[1])
            };
            // Enclosures of min_F T_i and max_F T_i over the set.
            let (t_lo, t_hi) = match set {
                ForceSet::Disk { center, radius } => {
                    let spread = r2 * p(*radius) * (pi[0].sqr() + pi[1].sqr()).sqrt();
                    let t0 = at(*center);
                    (t0 - spread, t0 + spread)
                }
                ForceSet::Box { fx, fy } => {
                    let v = [
                        [fx[0], fy[0]],
                        [fx[1], fy[0]],
                        [fx[0], fy[1]],
                        [fx[1], fy[1]],
                    ]
                    .map(at);
                    let lo = v.iter().copied().reduce(Interval::min);
                    let hi = v.iter().copied().reduce(Interval::max);
                    (
                        lo.unwrap_or(Interval::ENTIRE),
                        hi.unwrap_or(Interval::ENTIRE),
                    )
                }
                ForceSet::List(l) => {
                    let v: Vec<Interval> = l.iter().map(|f| at(*f)).collect();
                    let lo = v.iter().copied().reduce(Interval::min);
                    let hi = v.iter().copied().reduce(Interval::max);
                    (
                        lo.unwrap_or(Interval::ENTIRE),
                        hi.unwrap_or(Interval::ENTIRE),
                    )
                }
            };
            let m = (t_lo - p(t_min[i])).min(p(t_max[i]) - t_hi);
            margin = Some(margin.map_or(m, |x| x.min(m)));
        }
        margin.unwrap_or(Interval::ENTIRE)
    }

    /// Whether the box lies outside the open convex hull of the passage points (the
    /// workspace): some hull edge `(v, w)` has `(w - v) x (x - v) <= 0` at all four
    /// corners (`hull` counter-clockwise).
    pub fn box_outside(hull: &[[f64; 2]], q: &[Interval]) -> bool {
        let n = hull.len();
        (0..n).any(|k| {
            let (v, w) = (hull[k], hull[(k + 1) % n]);
            let e = [p(w[0]) - p(v[0]), p(w[1]) - p(v[1])];
            [q[0].lo, q[0].hi].iter().all(|&x| {
                [q[1].lo, q[1].hi].iter().all(|&y| {
                    let d = [p(x) - p(v[0]), p(y) - p(v[1])];
                    cross(&e, &d).hi <= 0.0
                })
            })
        })
    }
}
