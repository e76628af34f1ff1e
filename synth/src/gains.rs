//! PD gains from a natural frequency and damping ratio, and their `M(q0)` scaling.

use nalgebra::DMatrix;
use serde::Serialize;

use crate::error::{check_positive, Result};

/// Scalar PD gains of the error dynamics `edd + k_v edot + k_p e = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PdGains {
    /// Position gain `k_p = wn^2` (1/s^2).
    pub kp: f64,
    /// Velocity gain `k_v = 2 zeta wn` (1/s).
    pub kv: f64,
    /// Natural frequency `wn` (rad/s) the gains place.
    pub wn: f64,
    /// Damping ratio `zeta`.
    pub zeta: f64,
}

impl PdGains {
    /// Gains given directly as `k_p > 0`, `k_v > 0` (checked by the caller), with the
    /// `wn = sqrt(k_p)` and `zeta = k_v / (2 wn)` they place [Y97 (3.3)].
    pub fn from_kp_kv(kp: f64, kv: f64) -> Self {
        let wn = kp.sqrt();
        Self {
            kp,
            kv,
            wn,
            zeta: kv / (2.0 * wn),
        }
    }

    /// The error `e(t)` of `e'' + k_v e' + k_p e = 0` from `e(0) = e0`, `e'(0) = v0`, in
    /// closed form for each damping case (under-, critically and over-damped): what a
    /// computed-torque loop with these gains does while no bound acts [Y97 (3.3)].
    pub fn error_response(&self, e0: f64, v0: f64, t: f64) -> f64 {
        let (kp, kv) = (self.kp, self.kv);
        let disc = kv * kv - 4.0 * kp;
        if disc < 0.0 {
            let (s, wd) = (-kv / 2.0, (-disc).sqrt() / 2.0);
            (s * t).exp() * (e0 * (wd * t).cos() + (v0 - s * e0) / wd * (wd * t).sin())
        } else if disc == 0.0 {
            let s = -kv / 2.0;
            (s * t).exp() * (e0 + (v0 - s * e0) * t)
        } else {
            let (s1, s2) = ((-kv + disc.sqrt()) / 2.0, (-kv - disc.sqrt()) / 2.0);
            let a = (v0 - s2 * e0) / (s1 - s2);
            a * (s1 * t).exp() + (e0 - a) * (s2 * t).exp()
        }
    }
}

/// `k_p = wn^2`, `k_v = 2 zeta wn`: the gains that give each error coordinate the
/// characteristic polynomial `s^2 + 2 zeta wn s + wn^2`.
///
/// The thesis's wn = 125.6 rad/s (20 Hz), zeta = 0.707 give k_v = 177.6 and
/// k_p = 15775.36 [Y97 3.1.1, docs/experiments.md Y1].
///
/// # Errors
/// [`crate::SynthError::OutOfRange`] unless `wn > 0` and `zeta > 0` are finite and
/// the gains they give are finite (`wn^2` overflows past `wn = 1.34e154`).
///
/// # Examples
/// ```
/// let g = agon_synth::pd_gains(125.6, 0.707).unwrap();
/// assert!((g.kp - 15775.36).abs() < 1e-9);
/// assert!((g.kv - 177.5984).abs() < 1e-9);
/// ```
///
/// # References
/// [Y97] 3.1.1, eq. (3.3) error dynamics; docs/experiments.md Y1.
pub fn pd_gains(wn: f64, zeta: f64) -> Result<PdGains> {
    check_positive("wn (natural frequency, rad/s)", wn)?;
    check_positive("zeta (damping ratio)", zeta)?;
    let (kp, kv) = (wn * wn, 2.0 * zeta * wn);
    if kp < f64::MIN_POSITIVE {
        return Err(crate::SynthError::OutOfRange {
            what: "wn (natural frequency, rad/s)".into(),
            expected: format!(
                "wn^2 = kp a normal positive number, i.e. wn > {:.4e}",
                f64::MIN_POSITIVE.sqrt()
            ),
            got: wn,
        });
    }
    if !kp.is_finite() {
        return Err(crate::SynthError::OutOfRange {
            what: "wn (natural frequency, rad/s)".into(),
            expected: format!("wn^2 = kp finite, i.e. wn < {:.4e}", f64::MAX.sqrt()),
            got: wn,
        });
    }
    if !kv.is_finite() {
        return Err(crate::SynthError::OutOfRange {
            what: "zeta (damping ratio)".into(),
            expected: format!(
                "2 zeta wn = kv finite, i.e. zeta < {:.4e}",
                f64::MAX / (2.0 * wn)
            ),
            got: zeta,
        });
    }
    Ok(PdGains { kp, kv, wn, zeta })
}

/// Matrix gains `K_p = M(q0) k_p`, `K_v = M(q0) k_v` for the PD+ law, which
/// make the linearization at `q0` match the computed-torque error dynamics.
#[derive(Debug, Clone, PartialEq)]
pub struct ScaledGains {
    /// `K_p = M(q0) k_p`.
    pub kp: DMatrix<f64>,
    /// `K_v = M(q0) k_v`.
    pub kv: DMatrix<f64>,
}

/// `K = M(q0) k` [Y97 (3.17)].
///
/// # References
/// [Y97] eq. (3.17).
pub fn scale_gains(gains: &PdGains, m_q0: &DMatrix<f64>) -> ScaledGains {
    ScaledGains {
        kp: m_q0 * gains.kp,
        kv: m_q0 * gains.kv,
    }
}
