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
//! # References
//! Featherstone, *Rigid Body Dynamics Algorithms*, 2008, 6.2 (CRBA) and 2.13 (spatial
//! inertia); a test checks the enclosure against [`agon_plant::SerialChain`]'s `M(q)`.
//! The first coordinate enters only `E_1`, which the algorithm never uses: `M` does
//! not depend on `q_1` (the whole chain moves rigidly).

use agon_plant::chain::JointKind;
use agon_plant::SerialChain;
use serde::{Deserialize, Serialize};

use crate::interval::Interval;

type V3 = [Interval; 3];
type M3 = [[Interval; 3]; 3];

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

fn dot(a: &V3, b: &V3) -> Interval {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn mat_vec(m: &M3, v: &V3) -> V3 {
    [0, 1, 2].map(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

/// `m^T v`.
fn mat_t_vec(m: &M3, v: &V3) -> V3 {
    [0, 1, 2].map(|i| m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2])
}

fn mat_mul(a: &M3, b: &M3) -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j]))
}

fn transpose(m: &M3) -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[j][i]))
}

fn point_mat(m: &[[f64; 3]; 3]) -> M3 {
    m.map(|r| r.map(p))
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

    /// `M(q)` over the box `q` (row-major, `n x n`, into `m`).
    pub fn mass_matrix(&self, q: &[Interval], m: &mut [Interval]) {
        let n = self.nq();
        // Per joint: E_k, r_k (in the parent frame), S_k = (w, v) in frame k.
        let mut e_k: Vec<M3> = Vec::with_capacity(n);
        let mut r_k: Vec<V3> = Vec::with_capacity(n);
        let mut s_k: Vec<(V3, V3)> = Vec::with_capacity(n);
        let zero: V3 = [p(0.0); 3];
        for (j, &qk) in self.joints.iter().zip(q) {
            let a = Self::unit_axis(j);
            let rot0 = point_mat(&j.rotation);
            let t = j.translation.map(p);
            let axis_in_k = mat_t_vec(&rot0, &a);
            if j.kind == "prismatic" {
                e_k.push(rot0);
                r_k.push([0, 1, 2].map(|i| t[i] + a[i] * qk));
                s_k.push((zero, axis_in_k));
            } else {
                let (s, c) = (qk.sin(), qk.cos());
                let rod: M3 = [0, 1, 2].map(|i| {
                    [0, 1, 2].map(|jj| {
                        let aa = a[i] * a[jj];
                        let delta = if i == jj { 1.0 } else { 0.0 };
                        let k = match (i, jj) {
                            (0, 1) => -a[2],
                            (0, 2) => a[1],
                            (1, 0) => a[2],
                            (1, 2) => -a[0],
                            (2, 0) => -a[1],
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
        let body = |j: &JointSpec| -> (Interval, V3, M3) {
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
        let mut comp: Vec<(Interval, V3, M3)> = self.joints.iter().map(body).collect();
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
                    let d = if a == b { rr * mc + rh * 2.0 } else { p(0.0) };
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
            let mut nn: V3 = [0, 1, 2].map(|i| iw[i] + hv[i]);
            let mut ff: V3 = [0, 1, 2].map(|i| v[i] * mc - hw[i]);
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
