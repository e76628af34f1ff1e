//! The recursive Newton-Euler algorithm (RNEA) in world coordinates.
//!
//! Forward (velocities and accelerations, base acceleration `a_0 = -gamma`):
//! `w_k = w_{k-1} + z_k qd_k`, `alpha_k = alpha_{k-1} + z_k qdd_k + w_{k-1} x z_k qd_k`
//! (revolute), `a_k = a_{k-1} + alpha_{k-1} x r_k + w_{k-1} x (w_{k-1} x r_k)
//! [+ 2 w_{k-1} x z_k qd_k + z_k qdd_k, prismatic]`, COM acceleration
//! `a_ck = a_k + alpha_k x c_k + w_k x (w_k x c_k)`.
//! Backward (forces): `f_k = m_k a_ck + f_{k+1}`,
//! `n_k = I_k alpha_k + w_k x I_k w_k + c_k x m_k a_ck + n_{k+1} + r_{k+1} x f_{k+1}`,
//! `tau_k = z_k . n_k` (revolute) or `z_k . f_k` (prismatic).
//!
//! An independent path from `M`, `C`, `g`: it never forms a matrix.
//!
//! # References
//! Featherstone, *Rigid Body Dynamics Algorithms*, 2008, sec. 5.3 (RNEA);
//! Luh, Walker, Paul, "On-Line Computational Scheme for Mechanical Manipulators",
//! ASME J. Dyn. Sys. Meas. Control 102, 1980.

use nalgebra::Vector3;

use super::kinematics::{frames_na, with_scratch, FrameNa};
use super::model::{JointKind, SerialChain};

/// Per-link motion of the forward pass.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Motion {
    pub frame: FrameNa,
    /// Angular velocity.
    pub w: Vector3<f64>,
    /// Angular acceleration.
    pub alpha: Vector3<f64>,
    /// Velocity of the link origin.
    pub v: Vector3<f64>,
    /// Acceleration of the link origin.
    pub a: Vector3<f64>,
}

impl Motion {
    pub(crate) fn zero() -> Self {
        Self {
            frame: FrameNa::zero(),
            w: Vector3::zeros(),
            alpha: Vector3::zeros(),
            v: Vector3::zeros(),
            a: Vector3::zeros(),
        }
    }
}

/// The forward pass: link velocities and accelerations for `(q, qd, qdd)` with base
/// acceleration `a0` (`-gamma` for inverse dynamics, `0` for pure kinematics).
pub(crate) fn forward_pass(
    model: &SerialChain,
    q: &[f64],
    qd: &[f64],
    qdd: Option<&[f64]>,
    a0: Vector3<f64>,
    out: &mut [Motion],
) {
    with_scratch(q.len(), FrameNa::zero(), |frames| {
        frames_na(model, q, frames);
        let mut prev = Motion {
            a: a0,
            ..Motion::zero()
        };
        for (k, (d, fr)) in model.data.iter().zip(frames.iter()).enumerate() {
            let qdk = qd[k];
            let qddk = qdd.map_or(0.0, |x| x[k]);
            let z = fr.z;
            let r = fr.p - prev.frame.p;
            let mut m = Motion {
                frame: *fr,
                w: prev.w,
                alpha: prev.alpha,
                v: prev.v + prev.w.cross(&r),
                a: prev.a + prev.alpha.cross(&r) + prev.w.cross(&prev.w.cross(&r)),
            };
            match d.kind {
                JointKind::Revolute => {
                    m.w += z * qdk;
                    m.alpha += z * qddk + prev.w.cross(&z) * qdk;
                }
                JointKind::Prismatic => {
                    m.v += z * qdk;
                    m.a += prev.w.cross(&z) * (2.0 * qdk) + z * qddk;
                }
            }
            if let Some(o) = out.get_mut(k) {
                *o = m;
            }
            prev = m;
        }
    });
}

/// `tau = RNEA(q, qd, qdd)` into `tau` (inputs already checked).
pub(crate) fn rnea(model: &SerialChain, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
    let n = q.len();
    with_scratch(n, Motion::zero(), |mo| {
        forward_pass(model, q, qd, Some(qdd), -model.gravity, mo);
        let mut f_next = Vector3::zeros();
        let mut n_next = Vector3::zeros();
        let mut p_next = Vector3::zeros();
        for k in (0..n).rev() {
            let d = &model.data[k];
            let m = &mo[k];
            let r = &m.frame.r;
            let c = r * d.com;
            let a_c = m.a + m.alpha.cross(&c) + m.w.cross(&m.w.cross(&c));
            let force = a_c * d.mass;
            let iw = r * d.inertia * r.transpose();
            let torque = iw * m.alpha + m.w.cross(&(iw * m.w));
            let f = force + f_next;
            let nk = torque + c.cross(&force) + n_next + (p_next - m.frame.p).cross(&f_next);
            tau[k] = match d.kind {
                JointKind::Revolute => m.frame.z.dot(&nk),
                JointKind::Prismatic => m.frame.z.dot(&f),
            };
            f_next = f;
            n_next = nk;
            p_next = m.frame.p;
        }
    });
}
