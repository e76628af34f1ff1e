//! Classical fixed-step fourth-order Runge-Kutta with cubic Hermite dense output.

use crate::error::Result;

use super::events::Dense;
use super::run::{all_finite, Run};
use super::trajectory::SimStatus;

/// Cubic Hermite interpolation on `[t0, t0 + h]` from the values and slopes at both
/// ends: `x(t0 + th h) = h00 x0 + h10 h f0 + h01 x1 + h11 h f1` with
/// `h00 = 2th^3 - 3th^2 + 1`, `h10 = th^3 - 2th^2 + th`, `h01 = 3th^2 - 2th^3`,
/// `h11 = th^3 - th^2`; its error is `O(h^4)`, the order of RK4 itself.
///
/// # References
/// \[HNW93\] II.6, "Hermite interpolation".
pub(crate) struct Hermite<'a> {
    pub t0: f64,
    pub h: f64,
    pub x0: &'a [f64],
    pub f0: &'a [f64],
    pub x1: &'a [f64],
    pub f1: &'a [f64],
}

impl Dense for Hermite<'_> {
    fn eval(&self, t: f64, out: &mut [f64]) {
        let th = if self.h > 0.0 {
            (t - self.t0) / self.h
        } else {
            0.0
        };
        let th2 = th * th;
        let th3 = th2 * th;
        let h00 = 2.0 * th3 - 3.0 * th2 + 1.0;
        let h10 = th3 - 2.0 * th2 + th;
        let h01 = 3.0 * th2 - 2.0 * th3;
        let h11 = th3 - th2;
        for (i, o) in out.iter_mut().enumerate() {
            *o = h00 * self.x0[i]
                + h10 * self.h * self.f0[i]
                + h01 * self.x1[i]
                + h11 * self.h * self.f1[i];
        }
    }
}

/// Integrates with the classical Runge-Kutta method of order 4,
///
/// ```text
/// k1 = f(t, x),               k2 = f(t + h/2, x + h/2 k1),
/// k3 = f(t + h/2, x + h/2 k2), k4 = f(t + h, x + h k3),
/// x1 = x + h/6 (k1 + 2 k2 + 2 k3 + k4),
/// ```
///
/// with steps of `h`, shortened only to land exactly on output times, sample
/// instants and `tf`. `f(t1, x1)` is reused as the next `k1` (and for the Hermite
/// extension used to locate events), so a step costs four RHS evaluations.
///
/// # References
/// \[HNW93\] II.1, Table 1.2 (Kutta 1901).
pub(crate) fn integrate(h: f64, x0: &[f64], run: Run<'_, '_>) -> Result<SimStatus> {
    let Run { rhs, rec, t0, tf } = run;
    let nx = x0.len();
    let tc = rec.tc;
    let mut x = x0.to_vec();
    let mut x1 = vec![0.0; nx];
    let mut f = vec![0.0; nx];
    let mut f1 = vec![0.0; nx];
    let mut k2 = vec![0.0; nx];
    let mut k3 = vec![0.0; nx];
    let mut k4 = vec![0.0; nx];
    let mut tmp = vec![0.0; nx];
    let mut t = t0;

    rhs.sample_if_due(t, &x, tc)?;
    rhs.eval(t, &x, &mut f)?;
    if !all_finite(&rhs.u) || !all_finite(&f) {
        return rec.finish_early(t, &x, rhs, SimStatus::NonFinite { t });
    }
    rec.init_events(rhs.dynamics, t, &x)?;
    rec.emit_at(t, &x, rhs)?;

    loop {
        if t >= tf - tc {
            return Ok(SimStatus::Completed);
        }
        let b = tf.min(rhs.next_sample()).min(rec.next_out_time());
        let t1 = if b - t <= h * (1.0 + 1e-9) { b } else { t + h };
        let hh = t1 - t;

        for i in 0..nx {
            tmp[i] = x[i] + 0.5 * hh * f[i];
        }
        rhs.eval(t + 0.5 * hh, &tmp, &mut k2)?;
        for i in 0..nx {
            tmp[i] = x[i] + 0.5 * hh * k2[i];
        }
        rhs.eval(t + 0.5 * hh, &tmp, &mut k3)?;
        for i in 0..nx {
            tmp[i] = x[i] + hh * k3[i];
        }
        rhs.eval(t1, &tmp, &mut k4)?;
        for i in 0..nx {
            x1[i] = x[i] + hh / 6.0 * (f[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        if !all_finite(&x1) {
            return rec.finish_early(t, &x, rhs, SimStatus::NonFinite { t });
        }
        rhs.eval(t1, &x1, &mut f1)?;
        if !all_finite(&f1) {
            return rec.finish_early(t, &x, rhs, SimStatus::NonFinite { t });
        }
        rhs.stats.steps_accepted += 1;

        let dense = Hermite {
            t0: t,
            h: hh,
            x0: &x,
            f0: &f,
            x1: &x1,
            f1: &f1,
        };
        if let Some(status) = rec.after_step(rhs, &dense, t, t1, &x1)? {
            return Ok(status);
        }
        std::mem::swap(&mut x, &mut x1);
        std::mem::swap(&mut f, &mut f1);
        t = t1;
        if rhs.sample_if_due(t, &x, tc)? {
            rhs.eval(t, &x, &mut f)?;
            if !all_finite(&rhs.u) || !all_finite(&f) {
                return rec.finish_early(t, &x, rhs, SimStatus::NonFinite { t });
            }
        }
        rec.emit_at(t, &x, rhs)?;
    }
}
