//! Forward kinematics of a serial chain, generic over the scalar (`f64` or a dual number).
//!
//! `R_k = R_{k-1} Rot(a_k, q_k) R^place_k`, `p_k = p_{k-1} + R_{k-1} (t_k + a_k q_k [prismatic])`,
//! world joint axis `z_k = R_{k-1} a_k`, with `Rot(a, q) = a a^T + cos q (I - a a^T) + sin q [a]x`
//! (Rodrigues).
//!
//! # References
//! Featherstone, *Rigid Body Dynamics Algorithms*, 2008, sec. 2.8 and 4.1;
//! Murray, Li, Sastry, *A Mathematical Introduction to Robotic Manipulation*, 1994, eq. (2.14).

use nalgebra::{Matrix3, Vector3};

use super::ad::{Real, M3, V3};
use super::model::{JointData, JointKind, SerialChain};

/// Chains up to this many joints keep their per-call scratch on the stack.
pub(crate) const MAX_STACK: usize = 8;

/// Runs `f` on a scratch slice of length `n`: on the stack for `n <= MAX_STACK`,
/// otherwise on the heap.
#[inline(always)]
pub(crate) fn with_scratch<T: Copy, R>(n: usize, init: T, f: impl FnOnce(&mut [T]) -> R) -> R {
    if n <= MAX_STACK {
        let mut a = [init; MAX_STACK];
        f(&mut a[..n])
    } else {
        let mut v = vec![init; n];
        f(&mut v)
    }
}

/// As [`with_scratch`] with the stack size `N` chosen by the caller (e.g. `N = nq`
/// for a kernel monomorphized per chain size, so no more than needed is zeroed).
#[inline(always)]
pub(crate) fn with_scratch_n<const N: usize, T: Copy, R>(
    n: usize,
    init: T,
    f: impl FnOnce(&mut [T]) -> R,
) -> R {
    if n <= N {
        let mut a = [init; N];
        f(&mut a[..n])
    } else {
        let mut v = vec![init; n];
        f(&mut v)
    }
}

/// World pose of one link frame and its joint axis.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Frame<S> {
    /// Rotation from link frame to world.
    pub r: M3<S>,
    /// World position of the link-frame origin (a point on the joint axis).
    pub p: V3<S>,
    /// World joint axis (unit).
    pub z: V3<S>,
}

/// `R Rot(a, q)` from `sin q`, `cos q` (Rodrigues' formula,
/// `R (a a^T + c (I - a a^T) + s [a]x)`), with a sparse fast path for coordinate axes.
/// `r = None` stands for the identity.
#[inline(always)]
fn times_rot<S: Real>(r: Option<&M3<S>>, d: &JointData, s: S, c: S) -> M3<S> {
    if let Some((a, sign)) = d.coord_axis {
        let s = s.scale(sign);
        let (b, e) = ((a + 1) % 3, (a + 2) % 3);
        // Rot_a maps e_b -> c e_b + s e_e and e_e -> -s e_b + c e_e.
        return match r {
            None => {
                let mut out = M3::<S>::identity();
                out.0[b][b] = c;
                out.0[e][b] = s;
                out.0[b][e] = -s;
                out.0[e][e] = c;
                out
            }
            Some(r) => {
                let mut out = *r;
                for row in 0..3 {
                    let (xb, xe) = (r.0[row][b], r.0[row][e]);
                    out.0[row][b] = c * xb + s * xe;
                    out.0[row][e] = c * xe - s * xb;
                }
                out
            }
        };
    }
    let ax = &d.axis;
    let k = [
        [0.0, -ax[2], ax[1]],
        [ax[2], 0.0, -ax[0]],
        [-ax[1], ax[0], 0.0],
    ];
    let mut rot = M3::<S>::default();
    for (i, row) in rot.0.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            let aat = d.aat[(i, j)];
            let delta = if i == j { 1.0 } else { 0.0 };
            *e = S::cst(aat) + c.scale(delta - aat) + s.scale(k[i][j]);
        }
    }
    match r {
        None => rot,
        Some(r) => r.mul_m(&rot),
    }
}

/// Forward kinematics; calls `out(k, frame_k)` for each link, base first.
#[inline(always)]
pub(crate) fn forward_kinematics<S: Real>(
    model: &SerialChain,
    q: &[S],
    mut out: impl FnMut(usize, Frame<S>),
) {
    let mut rp = M3::<S>::identity();
    let mut pp = V3::<S>::default();
    let mut first = true;
    for (k, (d, &qi)) in model.data.iter().zip(q).enumerate() {
        let z = match (first, d.coord_axis) {
            (true, _) => V3::cst(&d.axis),
            (false, Some((a, sign))) if sign > 0.0 => rp.column(a),
            (false, Some((a, _))) => rp.column(a).scale(-1.0),
            (false, None) => rp.mul_vc(&d.axis),
        };
        let mut p = if d.trans == Vector3::zeros() {
            pp
        } else if first {
            V3::cst(&d.trans)
        } else {
            pp.add(&rp.mul_vc(&d.trans))
        };
        let prev = if first { None } else { Some(&rp) };
        let r1 = match d.kind {
            JointKind::Revolute => {
                let (s, c) = qi.sin_cos();
                times_rot(prev, d, s, c)
            }
            JointKind::Prismatic => {
                p = p.add(&z.mul_s(qi));
                rp
            }
        };
        let r = match &d.rot {
            Some(rot) => r1.mul_mc(rot),
            None => r1,
        };
        out(k, Frame { r, p, z });
        rp = r;
        pp = p;
        first = false;
    }
}

/// An `f64` frame as nalgebra types.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FrameNa {
    pub r: Matrix3<f64>,
    pub p: Vector3<f64>,
    pub z: Vector3<f64>,
}

impl FrameNa {
    pub(crate) fn zero() -> Self {
        Self {
            r: Matrix3::identity(),
            p: Vector3::zeros(),
            z: Vector3::zeros(),
        }
    }
}

/// Forward kinematics in `f64`, as nalgebra types.
pub(crate) fn frames_na(model: &SerialChain, q: &[f64], out: &mut [FrameNa]) {
    forward_kinematics(model, q, |k, f| {
        if let Some(o) = out.get_mut(k) {
            let m = &f.r.0;
            *o = FrameNa {
                r: Matrix3::new(
                    m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2],
                ),
                p: f.p.re(),
                z: f.z.re(),
            };
        }
    });
}
