//! A serial chain's mass matrix over a box of joint coordinates, in interval
//! arithmetic: the composite-rigid-body algorithm in link coordinates, so that each
//! transform depends on one joint only and interval wrapping stays per joint.
//!
//! Frames follow the chain's convention (plant/src/chain/kinematics.rs): link `k`'s
//! frame sits at `p_k = p_(k-1) + R_(k-1) (t_k + a_k q_k [prismatic])` with
//! `R_k = R_(k-1) E_k`, `E_k = Rot(a_k, q_k) R^0_k` (Rodrigues:
//! `Rot(a, q) = a a^T + cos q (I - a a^T) + sin q [a]x`, `a_k` the unit axis). In
//! frame `k` the joint's motion subspace is `S_k = (R^0_k^T a_k, 0)` (revolute) or
//! `(0, R^0_k^T a_k)` (prismatic).
//!
//! A composite body (mass `m`, first moment `h = m c`, rotational inertia `Ibar` about
//! the frame origin) moves to the parent frame by `h <- m r + E h`,
//! `Ibar <- E Ibar E^T + m (|r|^2 1 - r r^T) + 2 (r.h') 1 - r h'^T - h' r^T`
//! (`h' = E h`, `r = t_k (+ a_k q_k)`, the parallel-axis theorem with a first moment).
//! Then `F_j = I^c_j S_j` with `n = Ibar w + h x v`, `f = m v - h x w`,
//! `M_jj = S_j . F_j`, and `F` moves to the parent as `f <- E f`, `n <- E n + r x f`,
//! giving `M_ij = S_i . F` for `i < j`.
//!
//! The same code runs on [`Dual`] numbers, so [`ChainSpec::mass_matrix`] intersects the
//! natural extension with the mean-value form `M(q_c) + sum_k dM/dq_k([q]) ([q_k] - q_c,k)`
//! (second-order overestimation on small boxes; see [`super::dual`]).
//!
//! # References
//! Featherstone, *Rigid Body Dynamics Algorithms*, 2008, 6.2 (CRBA) and 2.13 (spatial
//! inertia); a test checks the enclosure against [`agon_plant::SerialChain`]'s `M(q)`.
//! The first coordinate enters only `E_1`, which the algorithm never uses: `M` does
//! not depend on `q_1` (the whole chain moves rigidly).

use agon_plant::chain::JointKind;
use agon_plant::SerialChain;
use serde::{Deserialize, Serialize};

use super::dual::{Dual, Scalar};
use crate::interval::Interval;

/// Most joints for which [`ChainSpec::mass_matrix`] adds the mean-value form.
pub const MVF_JOINTS: usize = 6;

type V3<S = Interval> = [S; 3];
type M3<S = Interval> = [[S; 3]; 3];

/// One joint and the link it carries, as the certificate records them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointSpec {
    /// `revolute` or `prismatic`.
    pub kind: String,
    /// Joint axis (normalized here, as the chain does).
    pub axis: [f64; 3],
    /// Fixed placement rotation `R^0_k`, row-major.
    pub rotation: [[f64; 3]; 3],
    /// Fixed placement translation `t_k` (m).
    pub translation: [f64; 3],
    /// Link mass (kg).
    pub mass: f64,
    /// Link centre of mass in its frame (m).
    pub com: [f64; 3],
    /// Link rotational inertia about its centre of mass, in its frame (kg m^2).
    pub inertia: [[f64; 3]; 3],
}

/// A serial chain's inertial model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChainSpec {
    /// The joints, base first.
    pub joints: Vec<JointSpec>,
}

fn p(x: f64) -> Interval {
    Interval::point(x)
}

fn dot<S: Scalar>(a: &V3<S>, b: &V3<S>) -> S {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross<S: Scalar>(a: &V3<S>, b: &V3<S>) -> V3<S> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn mat_vec<S: Scalar>(m: &M3<S>, v: &V3<S>) -> V3<S> {
    [0, 1, 2].map(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

/// `m^T v`.
fn mat_t_vec<S: Scalar>(m: &M3<S>, v: &V3<S>) -> V3<S> {
    [0, 1, 2].map(|i| m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2])
}

fn mat_mul<S: Scalar>(a: &M3<S>, b: &M3<S>) -> M3<S> {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j]))
}

fn transpose<S: Scalar>(m: &M3<S>) -> M3<S> {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[j][i]))
}

impl ChainSpec {
    /// The chain's joints and links.
    pub fn from_chain(chain: &SerialChain) -> Self {
        let joints = chain
            .joints()
            .iter()
            .zip(chain.links())
            .map(|(j, l)| {
                let r = j.rotation.matrix();
                JointSpec {
                    kind: match j.kind {
                        JointKind::Revolute => "revolute",
                        JointKind::Prismatic => "prismatic",
                    }
                    .into(),
                    axis: [j.axis[0], j.axis[1], j.axis[2]],
                    rotation: [0, 1, 2].map(|a| [0, 1, 2].map(|b| r[(a, b)])),
                    translation: [j.translation[0], j.translation[1], j.translation[2]],
                    mass: l.mass,
                    com: [l.com[0], l.com[1], l.com[2]],
                    inertia: [0, 1, 2].map(|a| [0, 1, 2].map(|b| l.inertia[(a, b)])),
                }
            })
            .collect();
        Self { joints }
    }

    /// Number of joints.
    pub fn nq(&self) -> usize {
        self.joints.len()
    }

    /// The unit axis: exact for a coordinate axis `+-e_k`, else `a / |a|` enclosed.
    fn unit_axis(j: &JointSpec) -> V3 {
        let a = j.axis;
        let nonzero = a.iter().filter(|x| **x != 0.0).count();
        if nonzero == 1 && a.iter().any(|x| x.abs() == 1.0) {
            return a.map(p);
        }
        let v = a.map(p);
        let n = dot(&v, &v).sqrt();
        v.map(|x| x / n)
    }

    /// `M(q)` over the box `q` (row-major, `n x n`, into `m`): the natural interval
    /// extension intersected, for up to [`MVF_JOINTS`] joints, with the mean-value form
    /// `M(q_c) + sum_k dM/dq_k([q]) ([q_k] - q_c,k)` (see [`super::dual`]).
    pub fn mass_matrix(&self, q: &[Interval], m: &mut [Interval]) {
        self.crba(q, m);
        let n = self.nq();
        if n > MVF_JOINTS || q.iter().all(|x| x.lo == x.hi) {
            return;
        }
        match n {
            1 => self.mean_value::<1>(q, m),
            2 => self.mean_value::<2>(q, m),
            3 => self.mean_value::<3>(q, m),
            4 => self.mean_value::<4>(q, m),
            5 => self.mean_value::<5>(q, m),
            _ => self.mean_value::<MVF_JOINTS>(q, m),
        }
    }

    /// Intersects `m` with the mean-value form of `M` over `q` (`N >= nq` partials).
    fn mean_value<const N: usize>(&self, q: &[Interval], m: &mut [Interval]) {
        let n = self.nq();
        let qc: Vec<Interval> = q.iter().map(|x| Interval::point(x.mid())).collect();
        let mut mc = vec![Interval::point(0.0); n * n];
        self.crba(&qc, &mut mc);
        let qd: Vec<Dual<N>> = q
            .iter()
            .enumerate()
            .map(|(k, &x)| Dual::var(x, k))
            .collect();
        let mut md = vec![Dual::lift(Interval::point(0.0)); n * n];
        self.crba(&qd, &mut md);
        for (e, (c, d)) in m.iter_mut().zip(mc.iter().zip(&md)) {
            let mut f = *c;
            // k = 0 is skipped: M does not depend on q_1 (see the module docs).
            for k in 1..n {
                f = f + d.d[k] * (q[k] - qc[k]);
            }
            let (lo, hi) = (e.lo.max(f.lo), e.hi.min(f.hi));
            if lo <= hi {
                *e = Interval::new(lo, hi);
            }
        }
    }

    /// The composite-rigid-body algorithm of the module docs on any [`Scalar`].
    fn crba<S: Scalar>(&self, q: &[S], m: &mut [S]) {
        let p = |x: f64| S::lift(Interval::point(x));
        let n = self.nq();
        // Per joint: E_k, r_k (in the parent frame), S_k = (w, v) in frame k.
        let mut e_k: Vec<M3<S>> = Vec::with_capacity(n);
        let mut r_k: Vec<V3<S>> = Vec::with_capacity(n);
        let mut s_k: Vec<(V3<S>, V3<S>)> = Vec::with_capacity(n);
        let zero: V3<S> = [p(0.0); 3];
        for (j, &qk) in self.joints.iter().zip(q) {
            let a = Self::unit_axis(j).map(S::lift);
            let rot0: M3<S> = j.rotation.map(|r| r.map(p));
            let t = j.translation.map(p);
            let axis_in_k = mat_t_vec(&rot0, &a);
            if j.kind == "prismatic" {
                e_k.push(rot0);
                r_k.push([0, 1, 2].map(|i| t[i] + a[i] * qk));
                s_k.push((zero, axis_in_k));
            } else {
                let (s, c) = (qk.sin(), qk.cos());
                let rod: M3<S> = [0, 1, 2].map(|i| {
                    [0, 1, 2].map(|jj| {
                        let aa = a[i] * a[jj];
                        let delta = if i == jj { 1.0 } else { 0.0 };
                        let k = match (i, jj) {
                            (0, 1) => p(0.0) - a[2],
                            (0, 2) => a[1],
                            (1, 0) => a[2],
                            (1, 2) => p(0.0) - a[0],
                            (2, 0) => p(0.0) - a[1],
                            (2, 1) => a[0],
                            _ => p(0.0),
                        };
                        aa + c * (p(delta) - aa) + s * k
                    })
                });
                e_k.push(mat_mul(&rod, &rot0));
                r_k.push(t);
                s_k.push((axis_in_k, zero));
            }
        }
        // Composite bodies, outermost first, each in its own frame.
        let body = |j: &JointSpec| -> (S, V3<S>, M3<S>) {
            let mass = p(j.mass);
            let c = j.com.map(p);
            let cc = dot(&c, &c);
            let ibar = [0, 1, 2].map(|a| {
                [0, 1, 2].map(|b| {
                    let d = if a == b { cc } else { p(0.0) };
                    p(j.inertia[a][b]) + mass * (d - c[a] * c[b])
                })
            });
            (mass, c.map(|x| x * mass), ibar)
        };
        let mut comp: Vec<(S, V3<S>, M3<S>)> = self.joints.iter().map(body).collect();
        for k in (1..n).rev() {
            let (mc, hc, ic) = comp[k];
            let (e, r) = (&e_k[k], &r_k[k]);
            let h1 = mat_vec(e, &hc);
            let h = [0, 1, 2].map(|i| r[i] * mc + h1[i]);
            let eie = mat_mul(&mat_mul(e, &ic), &transpose(e));
            let rr = dot(r, r);
            let rh = dot(r, &h1);
            let ibar = [0, 1, 2].map(|a| {
                [0, 1, 2].map(|b| {
                    let d = if a == b { rr * mc + rh + rh } else { p(0.0) };
                    eie[a][b] + d - mc * r[a] * r[b] - r[a] * h1[b] - h1[a] * r[b]
                })
            });
            let parent = &mut comp[k - 1];
            parent.0 = parent.0 + mc;
            parent.1 = [0, 1, 2].map(|i| parent.1[i] + h[i]);
            parent.2 = [0, 1, 2].map(|a| [0, 1, 2].map(|b| parent.2[a][b] + ibar[a][b]));
        }
        for j in 0..n {
            let (mc, hc, ic) = comp[j];
            let (w, v) = s_k[j];
            let hv = cross(&hc, &v);
            let hw = cross(&hc, &w);
            let iw = mat_vec(&ic, &w);
            let mut nn: V3<S> = [0, 1, 2].map(|i| iw[i] + hv[i]);
            let mut ff: V3<S> = [0, 1, 2].map(|i| v[i] * mc - hw[i]);
            m[j * n + j] = dot(&w, &nn) + dot(&v, &ff);
            for i in (0..j).rev() {
                let (e, r) = (&e_k[i + 1], &r_k[i + 1]);
                ff = mat_vec(e, &ff);
                let en = mat_vec(e, &nn);
                let rf = cross(r, &ff);
                nn = [0, 1, 2].map(|a| en[a] + rf[a]);
                let (wi, vi) = s_k[i];
                let mij = dot(&wi, &nn) + dot(&vi, &ff);
                m[i * n + j] = mij;
                m[j * n + i] = mij;
            }
        }
    }
}
