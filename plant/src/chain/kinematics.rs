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

/// `Rot(a, q)` from `sin q`, `cos q` (Rodrigues' formula).
#[inline(always)]
fn rodrigues<S: Real>(d: &JointData, s: S, c: S) -> M3<S> {
    let a = &d.axis;
    let k = [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]];
    let mut out = M3::<S>::default();
    for (i, row) in out.0.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            let aat = d.aat[(i, j)];
            let delta = if i == j { 1.0 } else { 0.0 };
            *e = S::cst(aat) + c.scale(delta - aat) + s.scale(k[i][j]);
        }
    }
    out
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
        let z = if first {
            V3::cst(&d.axis)
        } else {
            rp.mul_vc(&d.axis)
        };
        let mut p = pp.add(&rp.mul_vc(&d.trans));
        let r1 = match d.kind {
            JointKind::Revolute => {
                let (s, c) = qi.sin_cos();
                let rot = rodrigues(d, s, c);
                if first {
                    rot
                } else {
                    rp.mul_m(&rot)
                }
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
