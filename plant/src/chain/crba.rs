//! The composite-rigid-body algorithm in world coordinates, generic over the scalar,
//! and the gravity vector from the same composite bodies.
//!
//! `M_ij = S_i^T I^c_max(i,j) S_j`, with `S_k = (z_k, p_k x z_k)` (revolute) or
//! `(0, z_k)` (prismatic) the world-frame motion subspace of joint `k` and
//! `I^c_k = sum_{b >= k} I_b` the composite spatial inertia of links `k..n` about the
//! world origin, stored as (mass `m`, first moment `h = m c`, rotational inertia
//! `Ibar = R I R^T + m (|c|^2 1 - c c^T)`). The composite gravity wrench gives
//! `g_k = dV/dq_k = -S_k^T (h^c_k x gamma, m^c_k gamma)` for gravity `gamma`.
//!
//! Run on `Dual<N>` the same code returns `dM/dq_k` exactly (forward-mode AD).
//!
//! # References
//! Featherstone, *Rigid Body Dynamics Algorithms*, 2008, sec. 6.2 (CRBA) and 2.13
//! (spatial inertia); docs/models.md 1 (`g = dV/dq`).

use nalgebra::Vector3;

use super::ad::{Real, M3, V3};
use super::kinematics::{forward_kinematics, Frame};
use super::model::{JointKind, SerialChain};

/// Per-link scratch of the CRBA.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct CrbaState<S> {
    pub frame: Frame<S>,
    /// Angular part of the motion subspace.
    pub w: V3<S>,
    /// Linear part (at the world origin).
    pub v: V3<S>,
    /// Composite mass.
    pub m: f64,
    /// Composite first moment `sum m c`.
    pub h: V3<S>,
    /// Composite rotational inertia about the world origin.
    pub ibar: M3<S>,
}

/// Runs the CRBA; calls `sink(i, j, M_ij)` for `i <= j` and, if `g` is given, writes
/// the gravity vector for gravity `gamma` into it.
#[inline(always)]
pub(crate) fn crba<S: Real>(
    model: &SerialChain,
    q: &[S],
    st: &mut [CrbaState<S>],
    mut sink: impl FnMut(usize, usize, S),
    g: Option<(&mut [f64], Vector3<f64>)>,
) {
    let n = q.len();
    forward_kinematics(model, q, |k, f| {
        if let Some(s) = st.get_mut(k) {
            s.frame = f;
        }
    });
    for (d, s) in model.data.iter().zip(st.iter_mut()) {
        let f = &s.frame;
        let c = f.p.add(&f.r.mul_vc(&d.com));
        let m = d.mass;
        // Ibar = R I R^T + m (|c|^2 1 - c c^T), with I = iso 1 + sum w u u^T.
        let mut ibar = M3::<S>::default();
        let diag = S::cst(d.inertia_iso) + c.dot(&c).scale(m);
        for (i, row) in ibar.0.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate().skip(i) {
                let mut v = (c.0[i] * c.0[j]).scale(-m);
                if i == j {
                    v += diag;
                }
                *e = v;
            }
        }
        for &(w, u, coord) in &d.inertia_terms {
            if w == 0.0 {
                continue;
            }
            let ru = match coord {
                Some(a) => f.r.column(a),
                None => f.r.mul_vc(&u),
            };
            let wru = ru.scale(w);
            for i in 0..3 {
                for j in i..3 {
                    ibar.0[i][j] += wru.0[i] * ru.0[j];
                }
            }
        }
        for i in 0..3 {
            for j in 0..i {
                ibar.0[i][j] = ibar.0[j][i];
            }
        }
        s.m = m;
        s.h = c.scale(m);
        s.ibar = ibar;
        match d.kind {
            JointKind::Revolute => {
                s.w = f.z;
                s.v = f.p.cross(&f.z);
            }
            JointKind::Prismatic => {
                s.w = V3::default();
                s.v = f.z;
            }
        }
    }
    for k in (0..n.saturating_sub(1)).rev() {
        let (a, b) = st.split_at_mut(k + 1);
        let (sk, sn) = (&mut a[k], &b[0]);
        sk.m += sn.m;
        sk.h = sk.h.add(&sn.h);
        sk.ibar = sk.ibar.add(&sn.ibar);
    }
    for j in 0..n {
        let sj = &st[j];
        let prismatic = model.data[j].kind == JointKind::Prismatic;
        // Spatial force F = I^c_j S_j: n = Ibar w + h x v, f = m v - h x w.
        let (nn, ff) = if prismatic {
            (sj.h.cross(&sj.v), sj.v.scale(sj.m))
        } else {
            (
                sj.ibar.mul_v(&sj.w).add(&sj.h.cross(&sj.v)),
                sj.v.scale(sj.m).sub(&sj.h.cross(&sj.w)),
            )
        };
        for (i, si) in st.iter().enumerate().take(j + 1) {
            let mij = if model.data[i].kind == JointKind::Prismatic {
                si.v.dot(&ff)
            } else {
                si.w.dot(&nn) + si.v.dot(&ff)
            };
            sink(i, j, mij);
        }
    }
    if let Some((g, gamma)) = g {
        for (gk, s) in g.iter_mut().zip(st.iter()) {
            let h: Vector3<f64> = s.h.re();
            let w = s.w.re();
            let v = s.v.re();
            *gk = -(w.dot(&h.cross(&gamma)) + s.m * v.dot(&gamma));
        }
    }
}
