//! Locating event crossings on an integrator's continuous extension.

use crate::error::Result;

use super::dynamics::Dynamics;

/// A continuous extension `x(t)` of one accepted step `[t_a, t_b]`.
pub(crate) trait Dense {
    /// Writes `x(t)`, `t_a <= t <= t_b`, into `out`.
    fn eval(&self, t: f64, out: &mut [f64]);
}

/// Scratch for [`locate`], allocated once per run.
#[derive(Debug)]
pub(crate) struct LocateScratch {
    pub x: Vec<f64>,
    pub g: Vec<f64>,
}

/// The crossing time of event `k` in `(t_a, t_b]`, where `g_a` and `g_b` are its values
/// at the step ends and lie on opposite sides of zero (or `g_b = 0`).
///
/// Illinois (modified regula falsi) iteration on `t -> g_k(t, x(t))` with `x(t)` the
/// step's continuous extension, until the bracket is shorter than `tol`; the returned
/// time is the bracket end on the after-crossing side, so that the event has happened
/// at the returned time. A bisection step replaces any secant point outside the
/// bracket.
///
/// # References
/// Dowell, Jarratt, "A modified regula falsi method for computing the root of an
/// equation", BIT 11 (1971) 168-174; \[HNW93\] II.6 "Dense output, discontinuities".
#[allow(clippy::too_many_arguments)]
pub(crate) fn locate(
    dynamics: &dyn Dynamics,
    dense: &dyn Dense,
    k: usize,
    (t_a, g_a): (f64, f64),
    (t_b, g_b): (f64, f64),
    tol: f64,
    s: &mut LocateScratch,
) -> Result<f64> {
    if g_b == 0.0 {
        return Ok(t_b);
    }
    let (mut a, mut fa, mut b, mut fb) = (t_a, g_a, t_b, g_b);
    // Which end was kept last: +1 = b moved (a kept), -1 = a moved (b kept).
    let mut side = 0i8;
    for iter in 0..200 {
        if (b - a).abs() <= tol {
            break;
        }
        let mut c = (a * fb - b * fa) / (fb - fa);
        if !(c > a && c < b) || iter >= 100 {
            c = 0.5 * (a + b);
        }
        dense.eval(c, &mut s.x);
        dynamics.event_values(c, &s.x, &mut s.g)?;
        let fc = s.g[k];
        if fc == 0.0 || !fc.is_finite() {
            return Ok(c);
        }
        if (fc > 0.0) == (fb > 0.0) {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    Ok(b)
}
