//! Energies and the gravity vector of a serial chain.
//!
//! `T = sum_k 1/2 m_k |v_ck|^2 + 1/2 w_k^T I_k w_k` from the links' velocities;
//! `V = sum_k m_k (-gamma . c_k)`; `g_k = dV/dq_k = -gamma . sum_{b >= k} m_b dc_b/dq_k`,
//! i.e. `-gamma . (z_k x (h^c_k - m^c_k p_k))` (revolute) or `-m^c_k gamma . z_k`
//! (prismatic), with `h^c_k = sum_{b >= k} m_b c_b`.
//!
//! # References
//! docs/models.md 1; Featherstone, *Rigid Body Dynamics Algorithms*, 2008, sec. 2.13 and 6.2.

use nalgebra::Vector3;

use super::kinematics::{frames_na, with_scratch, FrameNa};
use super::model::{JointKind, SerialChain};
use super::rnea::{forward_pass, Motion};

/// Kinetic energy from the link velocities (inputs already checked).
pub(crate) fn kinetic_energy(model: &SerialChain, q: &[f64], qd: &[f64]) -> f64 {
    with_scratch(q.len(), Motion::zero(), |mo| {
        forward_pass(model, q, qd, None, Vector3::zeros(), mo);
        model
            .data
            .iter()
            .zip(mo.iter())
            .map(|(d, m)| {
                let r = &m.frame.r;
                let c = r * d.com;
                let vc = m.v + m.w.cross(&c);
                let wl = r.transpose() * m.w;
                0.5 * d.mass * vc.norm_squared() + 0.5 * wl.dot(&(d.inertia * wl))
            })
            .sum()
    })
}

/// Potential energy (input already checked).
pub(crate) fn potential_energy(model: &SerialChain, q: &[f64]) -> f64 {
    with_scratch(q.len(), FrameNa::zero(), |fr| {
        frames_na(model, q, fr);
        model
            .data
            .iter()
            .zip(fr.iter())
            .map(|(d, f)| -d.mass * model.gravity.dot(&(f.p + f.r * d.com)))
            .sum()
    })
}

/// Gravity vector `g = dV/dq` into `g` (input already checked).
pub(crate) fn gravity(model: &SerialChain, q: &[f64], g: &mut [f64]) {
    with_scratch(q.len(), FrameNa::zero(), |fr| {
        frames_na(model, q, fr);
        let gamma = model.gravity;
        let mut mc = 0.0;
        let mut hc = Vector3::zeros();
        for k in (0..q.len()).rev() {
            let d = &model.data[k];
            let f = &fr[k];
            mc += d.mass;
            hc += (f.p + f.r * d.com) * d.mass;
            g[k] = match d.kind {
                JointKind::Revolute => -gamma.dot(&f.z.cross(&(hc - f.p * mc))),
                JointKind::Prismatic => -mc * gamma.dot(&f.z),
            };
        }
    });
}
