//! The per-motor disturbance observer of the decentralized controller [Y97] 3.2.
//!
//! Each motor alone obeys `J thetadd = T - r Delta f - r f_base` with the tension
//! variation `Delta f` treated as constant. With the state `x = (theta, thetad, Delta f)`
//! and the measured angle `y = theta`:
//!
//! `A = [[0, 1, 0], [0, 0, -r/J], [0, 0, 0]]`, `B = [0, 1/J, 0]^T`, `C = [1, 0, 0]`,
//!
//! and the observer `xhat' = A xhat + B (T - r f_base) + L (y - C xhat)` with
//! `L = (k1, k2, k3)^T` has the error dynamics `A - L C` whose characteristic polynomial
//! is `s^3 + k1 s^2 + k2 s - (r/J) k3` [Y97 (3.37)-(3.39)].

use faer::{c64, Mat};

use crate::error::{check_positive, Result};
use crate::linalg::kernels::eigenvalues;
use crate::place::{self, PlaceStatus};

/// The observer gains and the evidence for their poles.
#[derive(Debug, Clone, PartialEq)]
pub struct DecentralizedObserverGains {
    /// Gain on the angle error in the `theta` equation.
    pub k1: f64,
    /// Gain in the `thetad` equation.
    pub k2: f64,
    /// Gain in the `Delta f` equation (negative for stable poles, as `-(r/J) k3 > 0`).
    pub k3: f64,
    /// `A` (3 x 3).
    pub a: Mat<f64>,
    /// `B` (3 x 1), the torque input `T` (the base term enters as `-r f_base` on `T`).
    pub b: Mat<f64>,
    /// `C` (1 x 3).
    pub c: Mat<f64>,
    /// `L = (k1, k2, k3)^T` (3 x 1).
    pub l: Mat<f64>,
    /// The eigenvalues of `A - L C`, `(re, im)`.
    pub achieved_poles: Vec<(f64, f64)>,
    /// Matched relative pole error, as [`crate::place::PlaceSolution::max_pole_error`].
    pub max_pole_error: f64,
    /// `max_i |L_place_observer,i - L_closed_form,i| / max(|L_closed_form,i|, 1)`: the
    /// numerical placement checked against the closed form.
    pub closed_form_discrepancy: f64,
}

/// The per-motor disturbance-observer gains for the poles `p_1, p_2, p_3`:
///
/// with `(s - p_1)(s - p_2)(s - p_3) = s^3 + a_2 s^2 + a_1 s + a_0`,
/// `k1 = a_2 = -sum p_i`, `k2 = a_1 = sum_{i<j} p_i p_j`, `k3 = -(J/r) a_0 = (J/r) p_1 p_2 p_3`.
///
/// The returned gains are the closed form; they are also computed by
/// [`place::place_observer`] and the relative difference is reported.
///
/// # Errors
/// [`crate::SynthError::OutOfRange`] if `r` or `j` is not finite and positive, a complex
/// pole lacks its conjugate, or the gains overflow; [`crate::SynthError::NonFinite`] for a NaN or infinite pole;
/// [`crate::SynthError::Decomposition`] if an eigenvalue computation fails.
///
/// # Examples
/// ```
/// use agon_synth::observer::decentralized::disturbance_observer_gains;
/// // [Y97]: r = 0.01 m, J = 1e-6 kg m^2, poles -20, -30, -50
/// let g = disturbance_observer_gains(0.01, 1e-6, [(-20.0, 0.0), (-30.0, 0.0), (-50.0, 0.0)]).unwrap();
/// assert_eq!((g.k1, g.k2), (100.0, 3100.0));
/// assert!((g.k3 + 3.0).abs() < 1e-12);
/// ```
///
/// # References
/// [Y97] eqs. (3.37)-(3.39) and the gains k = (100, 3100, -3) quoted in 3.2;
/// docs/models.md 4.5.
pub fn disturbance_observer_gains(
    r: f64,
    j: f64,
    poles: [(f64, f64); 3],
) -> Result<DecentralizedObserverGains> {
    check_positive("r", r)?;
    check_positive("J", j)?;
    let grouped = place::parse_poles(&poles, 3)?;
    let ps = place::expand(&grouped);
    // Real polynomial coefficients of prod (s - p_i).
    let a2 = -(ps[0] + ps[1] + ps[2]);
    let a1 = ps[0] * ps[1] + ps[0] * ps[2] + ps[1] * ps[2];
    let a0 = -(ps[0] * ps[1] * ps[2]);
    let (k1, k2, k3) = (a2.re, a1.re, -(j / r) * a0.re);
    if !(k1.is_finite() && k2.is_finite() && k3.is_finite()) {
        return Err(crate::SynthError::OutOfRange {
            what: "poles".into(),
            expected: "poles whose gains are representable in f64 (the gains grow as |p|^3)".into(),
            got: ps.iter().map(|p| p.norm()).fold(0.0, f64::max),
        });
    }

    let a = faer::mat![[0.0, 1.0, 0.0], [0.0, 0.0, -r / j], [0.0, 0.0, 0.0]];
    let b = faer::mat![[0.0], [1.0 / j], [0.0]];
    let c = faer::mat![[1.0, 0.0, 0.0]];
    let l = faer::mat![[k1], [k2], [k3]];

    let numeric = place::place_observer(a.as_ref(), c.as_ref(), &poles)?;
    let closed_form_discrepancy = if numeric.status == PlaceStatus::Placed {
        (0..3)
            .map(|i| (numeric.l[(i, 0)] - l[(i, 0)]).abs() / l[(i, 0)].abs().max(1.0))
            .fold(0.0, f64::max)
    } else {
        f64::INFINITY
    };

    let err = &a - &l * &c;
    let achieved: Vec<c64> = eigenvalues("A - L C", err.as_ref())?;
    let max_pole_error = place::matched_pole_error(&ps, &achieved);
    Ok(DecentralizedObserverGains {
        k1,
        k2,
        k3,
        a,
        b,
        c,
        l,
        achieved_poles: achieved.iter().map(|z| (z.re, z.im)).collect(),
        max_pole_error,
        closed_form_discrepancy,
    })
}
