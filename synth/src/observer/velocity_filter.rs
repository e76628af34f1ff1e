//! Velocities from measured positions by filtering [Y97 (4.9)-(4.13)], docs/models.md 4.6.
//!
//! Each measured coordinate `y` (a workpiece coordinate `q_k`, or a pulley angle
//! `theta_i` of the decentralized controller) is differentiated through the first-order
//! filter
//!
//! ```text
//! vhat = b s / (s + a) y,      realized as   xi' = a (b y - xi),   vhat = b y - xi
//! ```
//!
//! (`(s + a) vhat = b s y` follows from `vhat' = b y' - xi' = b y' - a vhat`). With
//! `a = b` the filter is a unit-gain differentiator below `a` rad/s and a gain `b`
//! above; its state is the only memory (one number per coordinate).

use agon_plant::NaturalSystem;
use nalgebra::DMatrix;

use crate::error::{check_len, check_positive, Result};
use crate::laws::LyapunovValue;

/// The velocity filter `vhat = b s / (s + a) y` on every measured coordinate (the
/// same `a`, `b` for each, i.e. `A = a I`, `B = b I` in [Y97 (4.17)]).
///
/// # References
/// [Y97] eqs. (4.9)-(4.13); docs/models.md 4.6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityFilter {
    /// Pole `a` (rad/s, > 0): the filter's bandwidth.
    pub a: f64,
    /// Gain `b` (rad/s, > 0); `b = a` differentiates with unit gain at low frequency.
    pub b: f64,
}

impl VelocityFilter {
    /// A filter with pole `a` and gain `b`.
    ///
    /// # Errors
    /// [`crate::SynthError::OutOfRange`] unless both are finite and positive.
    ///
    /// # Examples
    /// ```
    /// use agon_synth::VelocityFilter;
    /// let f = VelocityFilter::new(1000.0, 1000.0).unwrap();
    /// // At rest on y = 0.02 the state is b y and the estimate is zero.
    /// let xi = f.initial_state(0.02, 0.0);
    /// assert!((xi - 20.0).abs() < 1e-12 && f.estimate(0.02, xi).abs() < 1e-12);
    /// ```
    pub fn new(a: f64, b: f64) -> Result<Self> {
        check_positive("velocity filter a", a)?;
        check_positive("velocity filter b", b)?;
        Ok(Self { a, b })
    }

    /// The unit-gain differentiator `a = b = bandwidth`.
    ///
    /// # Errors
    /// As [`VelocityFilter::new`].
    pub fn unit_gain(bandwidth: f64) -> Result<Self> {
        Self::new(bandwidth, bandwidth)
    }

    /// The estimate `vhat = b y - xi`.
    pub fn estimate(&self, y: f64, xi: f64) -> f64 {
        self.b * y - xi
    }

    /// The state's rate `xi' = a (b y - xi) = a vhat`.
    pub fn rate(&self, y: f64, xi: f64) -> f64 {
        self.a * self.estimate(y, xi)
    }

    /// The state that makes the estimate `vhat0` at the measurement `y0`:
    /// `xi0 = b y0 - vhat0` (a start at rest takes `vhat0 = 0`).
    pub fn initial_state(&self, y0: f64, vhat0: f64) -> f64 {
        self.b * y0 - vhat0
    }

    /// The Lyapunov function of a set-point PD law with gravity compensation that
    /// uses the filtered velocity, `w = g(q) - k_p (q - q_d) - k_v vhat`, with
    /// `vhat = b q - xi` [Y97 (4.17)-(4.18)]:
    ///
    /// ```text
    /// V    = 1/2 qd^T M(q) qd + 1/2 k_p qt^T qt + 1/2 (k_v / b) |xi - b q|^2,   qt = q - q_d
    /// Vdot = -(k_v a / b) |xi - b q|^2 <= 0
    /// ```
    ///
    /// Derivation: `d/dt 1/2 qd^T M qd = qd^T (w - g)` (`Mdot - 2C` skew),
    /// `= -k_p qd^T qt - k_v qd^T vhat`; the second term adds `k_p qt^T qd`; with
    /// `z = xi - b q = -vhat`, `z' = -a z - b qd`, the third adds
    /// `(k_v / b) z^T z' = -(k_v a / b) |z|^2 + k_v vhat^T qd`. The sum is `Vdot`.
    /// `Vdot` vanishes only at `vhat = 0`; there `xi' = 0` and LaSalle's principle
    /// leaves `qt = 0`. It certifies set points only: for a moving `q_d(t)` the
    /// law needs feed-forward terms the function does not account for.
    ///
    /// # Errors
    /// The model's errors for a bad state; wrong lengths or non-finite
    /// `q_d`, `xi`, gains that are not finite and positive.
    ///
    /// # References
    /// [Y97] eqs. (4.17)-(4.18); docs/models.md 4.6.
    pub fn pd_lyapunov(
        &self,
        sys: &dyn NaturalSystem,
        gains: (f64, f64),
        state: (&[f64], &[f64]),
        q_d: &[f64],
        xi: &[f64],
    ) -> Result<LyapunovValue> {
        let ((kp, kv), (q, qd)) = (gains, state);
        check_positive("k_p", kp)?;
        check_positive("k_v", kv)?;
        let n = sys.nq();
        sys.check_state(q, qd)?;
        check_len("q_d", q_d, n)?;
        check_len("xi (filter state)", xi, n)?;
        let mut m = DMatrix::zeros(n, n);
        sys.mass_matrix(q, &mut m)?;
        let (mut kin, mut qt2, mut z2) = (0.0, 0.0, 0.0);
        for i in 0..n {
            for j in 0..n {
                kin += qd[i] * m[(i, j)] * qd[j];
            }
            qt2 += (q[i] - q_d[i]).powi(2);
            z2 += (xi[i] - self.b * q[i]).powi(2);
        }
        Ok(LyapunovValue {
            v: 0.5 * kin + 0.5 * kp * qt2 + 0.5 * kv / self.b * z2,
            vdot: -kv * self.a / self.b * z2,
        })
    }
}
