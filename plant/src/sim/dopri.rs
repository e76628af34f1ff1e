//! Adaptive Dormand-Prince 5(4) with its fourth-order continuous extension.

use crate::error::{check_nonnegative, check_positive, PlantError, Result};

use super::events::Dense;
use super::options::{Dopri5Options, StepControl};
use super::run::{all_finite, Rhs, Run};
use super::trajectory::SimStatus;

// Butcher tableau of DOPRI5 [HNW93] II.5, Table 5.2.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error weights b - bhat (5th minus embedded 4th order), as in dopri5.f.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output of order 4 (Shampine 1986, as in dopri5.f / [HNW93] II.6).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

const SAFETY: f64 = 0.9;
/// Bounds of `h / h_new`: the step grows at most 10x and shrinks at most 5x.
const FAC_MIN: f64 = 0.1;
const FAC_MAX: f64 = 5.0;
/// Step reduction after a trial that produced non-finite values.
const NON_FINITE_SHRINK: f64 = 0.25;

/// The continuous extension of one DOPRI5 step:
/// `x(t0 + th h) = r1 + th (r2 + (1 - th) (r3 + th (r4 + (1 - th) r5)))`.
pub(crate) struct DopriDense<'a> {
    t0: f64,
    h: f64,
    r: &'a [f64],
    nx: usize,
}

impl Dense for DopriDense<'_> {
    fn eval(&self, t: f64, out: &mut [f64]) {
        let th = if self.h > 0.0 {
            (t - self.t0) / self.h
        } else {
            0.0
        };
        let th1 = 1.0 - th;
        let n = self.nx;
        for (i, o) in out.iter_mut().enumerate() {
            let r = |j: usize| self.r[j * n + i];
            *o = r(0) + th * (r(1) + th1 * (r(2) + th * (r(3) + th1 * r(4))));
        }
    }
}

/// Checked tolerances and step bounds.
struct Params {
    rtol: Vec<f64>,
    atol: Vec<f64>,
    h_min: f64,
    h_max: f64,
    beta: f64,
}

fn check(opts: &Dopri5Options, nx: usize, t0: f64, tf: f64) -> Result<Params> {
    let rtol = opts.rtol.expand("rtol", nx, check_positive)?;
    let atol = opts.atol.expand("atol", nx, check_nonnegative)?;
    check_nonnegative("h_min", opts.h_min)?;
    if let Some(h) = opts.h_init {
        check_positive("h_init", h)?;
    }
    let h_max = match opts.h_max {
        Some(h) => {
            check_positive("h_max", h)?;
            h
        }
        None => (tf - t0).max(f64::MIN_POSITIVE),
    };
    if opts.h_min > h_max {
        return Err(PlantError::InvalidOptions {
            what: "h_min".into(),
            reason: format!("h_min {} exceeds h_max {h_max}", opts.h_min),
        });
    }
    if opts.max_steps == 0 {
        return Err(PlantError::InvalidOptions {
            what: "max_steps".into(),
            reason: "must be at least 1".into(),
        });
    }
    let beta = match opts.step_control {
        StepControl::Standard => 0.0,
        StepControl::Pi => 0.04,
    };
    Ok(Params {
        rtol,
        atol,
        h_min: opts.h_min,
        h_max,
        beta,
    })
}

/// The root-mean-square norm `sqrt(1/n sum (v_i / sk_i)^2)`.
fn rms(v: impl Iterator<Item = (f64, f64)>, n: usize) -> f64 {
    if n == 0 {
        return 0.0;
    }
    let s: f64 = v
        .map(|(vi, sk)| {
            let q = vi / sk.max(f64::MIN_POSITIVE);
            q * q
        })
        .sum();
    (s / n as f64).sqrt()
}

/// The starting step of \[HNW93\] II.4, "Starting step size" (a)-(f): with
/// `sk = atol + rtol |x0|`, `d0 = ||x0||`, `d1 = ||f0||`, `h0 = 0.01 d0 / d1`, one
/// explicit Euler step for `d2 = ||f(t0 + h0, x0 + h0 f0) - f0|| / h0`, and
/// `h = min(100 h0, (0.01 / max(d1, d2))^(1/5))`.
#[allow(clippy::too_many_arguments)]
fn initial_step(
    rhs: &mut Rhs<'_>,
    p: &Params,
    t: f64,
    x: &[f64],
    f: &[f64],
    x1: &mut [f64],
    f1: &mut [f64],
) -> Result<f64> {
    let n = x.len();
    let sk = |i: usize| p.atol[i] + p.rtol[i] * x[i].abs();
    let d0 = rms(x.iter().enumerate().map(|(i, &v)| (v, sk(i))), n);
    let d1 = rms(f.iter().enumerate().map(|(i, &v)| (v, sk(i))), n);
    let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(p.h_max);
    for i in 0..n {
        x1[i] = x[i] + h0 * f[i];
    }
    rhs.eval(t + h0, x1, f1)?;
    if !all_finite(f1) {
        return Ok(h0);
    }
    let d2 = rms((0..n).map(|i| (f1[i] - f[i], sk(i))), n) / h0;
    let dm = d1.max(d2);
    let h1 = if dm <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / dm).powf(0.2)
    };
    Ok((100.0 * h0).min(h1).min(p.h_max))
}

/// Stage buffers, allocated once per run.
struct Work {
    x: Vec<f64>,
    x1: Vec<f64>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    k5: Vec<f64>,
    k6: Vec<f64>,
    k7: Vec<f64>,
    tmp: Vec<f64>,
    rcont: Vec<f64>,
}

impl Work {
    fn new(x0: &[f64]) -> Self {
        let n = x0.len();
        let z = || vec![0.0; n];
        Self {
            x: x0.to_vec(),
            x1: z(),
            k1: z(),
            k2: z(),
            k3: z(),
            k4: z(),
            k5: z(),
            k6: z(),
            k7: z(),
            tmp: z(),
            rcont: vec![0.0; 5 * n],
        }
    }

    /// One trial step `t -> t + h`: fills `x1`, `k7 = f(t + h, x1)` and returns the
    /// scaled error `||h sum e_j k_j||` with `sk = atol + rtol max(|x|, |x1|)`.
    fn step(&mut self, rhs: &mut Rhs<'_>, p: &Params, t: f64, h: f64) -> Result<f64> {
        let n = self.x.len();
        let (x, k1) = (&self.x, &self.k1);
        for i in 0..n {
            self.tmp[i] = x[i] + h * A21 * k1[i];
        }
        rhs.eval(t + C2 * h, &self.tmp, &mut self.k2)?;
        for i in 0..n {
            self.tmp[i] = x[i] + h * (A31 * k1[i] + A32 * self.k2[i]);
        }
        rhs.eval(t + C3 * h, &self.tmp, &mut self.k3)?;
        for i in 0..n {
            self.tmp[i] = x[i] + h * (A41 * k1[i] + A42 * self.k2[i] + A43 * self.k3[i]);
        }
        rhs.eval(t + C4 * h, &self.tmp, &mut self.k4)?;
        for i in 0..n {
            self.tmp[i] =
                x[i] + h * (A51 * k1[i] + A52 * self.k2[i] + A53 * self.k3[i] + A54 * self.k4[i]);
        }
        rhs.eval(t + C5 * h, &self.tmp, &mut self.k5)?;
        for i in 0..n {
            self.tmp[i] = x[i]
                + h * (A61 * k1[i]
                    + A62 * self.k2[i]
                    + A63 * self.k3[i]
                    + A64 * self.k4[i]
                    + A65 * self.k5[i]);
        }
        rhs.eval(t + h, &self.tmp, &mut self.k6)?;
        for i in 0..n {
            self.x1[i] = x[i]
                + h * (A71 * k1[i]
                    + A73 * self.k3[i]
                    + A74 * self.k4[i]
                    + A75 * self.k5[i]
                    + A76 * self.k6[i]);
        }
        rhs.eval(t + h, &self.x1, &mut self.k7)?;
        let err = rms(
            (0..n).map(|i| {
                let e = h
                    * (E1 * k1[i]
                        + E3 * self.k3[i]
                        + E4 * self.k4[i]
                        + E5 * self.k5[i]
                        + E6 * self.k6[i]
                        + E7 * self.k7[i]);
                let sk = p.atol[i] + p.rtol[i] * x[i].abs().max(self.x1[i].abs());
                (e, sk)
            }),
            n,
        );
        Ok(err)
    }

    /// The coefficients `r1..r5` of the continuous extension of the last step.
    fn prepare_dense(&mut self, h: f64) {
        let n = self.x.len();
        for i in 0..n {
            let ydiff = self.x1[i] - self.x[i];
            let bspl = h * self.k1[i] - ydiff;
            self.rcont[i] = self.x[i];
            self.rcont[n + i] = ydiff;
            self.rcont[2 * n + i] = bspl;
            self.rcont[3 * n + i] = ydiff - h * self.k7[i] - bspl;
            self.rcont[4 * n + i] = h
                * (D1 * self.k1[i]
                    + D3 * self.k3[i]
                    + D4 * self.k4[i]
                    + D5 * self.k5[i]
                    + D6 * self.k6[i]
                    + D7 * self.k7[i]);
        }
    }
}

/// Integrates with the explicit Runge-Kutta pair of Dormand and Prince, order 5
/// with an embedded order-4 error estimate, local extrapolation and FSAL (seven
/// stages, six new RHS evaluations per step):
///
/// ```text
/// x1 = x + h sum_j b_j k_j,   err = || h sum_j (b_j - bhat_j) k_j ||,
/// ||v|| = sqrt(1/n sum (v_i / (atol_i + rtol_i max(|x_i|, |x1_i|)))^2),
/// ```
///
/// accepting a step when `err <= 1`, with the new step `h err^-(0.2 - 0.75 beta)
/// err_old^beta * 0.9` bounded to `[h/5, 10 h]` (`beta = 0.04` PI control, `beta = 0`
/// standard control), no growth right after a rejection. Steps are shortened to land
/// on sample instants and `tf`; output times and event crossings come from the
/// fourth-order continuous extension. A trial that produces non-finite values is
/// rejected and the step cut by 4; if that drives the step below the underflow
/// limit the run ends with [`SimStatus::NonFinite`], otherwise with
/// [`SimStatus::StepSizeUnderflow`].
///
/// # References
/// \[HNW93\] E. Hairer, S. P. Norsett, G. Wanner, "Solving Ordinary Differential
/// Equations I", 2nd ed., Springer 1993: II.4 (step-size control, starting step
/// size), II.5 Table 5.2 (DOPRI5 coefficients), II.6 (dense output: Shampine's
/// fourth-order continuous extension, coefficients as in the code `DOPRI5`);
/// Dormand, Prince, "A family of embedded Runge-Kutta formulae", J. Comp.
/// Appl. Math. 6 (1980) 19-26.
pub(crate) fn integrate(opts: &Dopri5Options, x0: &[f64], run: Run<'_, '_>) -> Result<SimStatus> {
    let Run { rhs, rec, t0, tf } = run;
    let nx = x0.len();
    let p = check(opts, nx, t0, tf)?;
    let tc = rec.tc;
    let mut w = Work::new(x0);
    let mut t = t0;

    rhs.sample_if_due(t, &w.x, tc)?;
    rhs.eval(t, &w.x, &mut w.k1)?;
    if !all_finite(&rhs.u) || !all_finite(&w.k1) {
        return rec.finish_early(t, &w.x, rhs, SimStatus::NonFinite { t });
    }
    rec.init_events(rhs.dynamics, t, &w.x)?;
    rec.emit_at(t, &w.x, rhs)?;
    if t >= tf - tc {
        return Ok(SimStatus::Completed);
    }

    let mut h = match opts.h_init {
        Some(h) => h.min(p.h_max),
        None => initial_step(rhs, &p, t, &w.x, &w.k1, &mut w.x1, &mut w.k7)?,
    };
    let mut err_old: f64 = 1e-4;
    let mut last_rejected = false;
    let mut non_finite_trial = false;
    let mut n_steps = 0usize;

    loop {
        if t >= tf - tc {
            return Ok(SimStatus::Completed);
        }
        if n_steps >= opts.max_steps {
            return rec.finish_early(t, &w.x, rhs, SimStatus::MaxStepsReached { t });
        }
        h = h.min(p.h_max);
        let b = tf.min(rhs.next_sample());
        let clipped = b - t <= h;
        let (hh, t1) = if clipped { (b - t, b) } else { (h, t + h) };
        if !clipped && h < p.h_min.max(16.0 * f64::EPSILON * t.abs()) {
            let status = if non_finite_trial {
                SimStatus::NonFinite { t }
            } else {
                SimStatus::StepSizeUnderflow { t }
            };
            return rec.finish_early(t, &w.x, rhs, status);
        }
        n_steps += 1;
        let err = w.step(rhs, &p, t, hh)?;
        if !err.is_finite() || !all_finite(&w.x1) || !all_finite(&w.k7) {
            rhs.stats.steps_rejected += 1;
            non_finite_trial = true;
            last_rejected = true;
            h = hh * NON_FINITE_SHRINK;
            continue;
        }
        non_finite_trial = false;
        let fac11 = err.powf(0.2 - 0.75 * p.beta);
        if err <= 1.0 {
            rhs.stats.steps_accepted += 1;
            let fac = (fac11 / err_old.powf(p.beta) / SAFETY).clamp(FAC_MIN, FAC_MAX);
            let mut h_new = hh / fac;
            if last_rejected {
                h_new = h_new.min(hh);
            }
            err_old = err.max(1e-4);
            last_rejected = false;

            w.prepare_dense(hh);
            let dense = DopriDense {
                t0: t,
                h: hh,
                r: &w.rcont,
                nx,
            };
            if let Some(status) = rec.after_step(rhs, &dense, t, t1, &w.x1)? {
                return Ok(status);
            }
            std::mem::swap(&mut w.x, &mut w.x1);
            std::mem::swap(&mut w.k1, &mut w.k7);
            t = t1;
            if rhs.sample_if_due(t, &w.x, tc)? {
                rhs.eval(t, &w.x, &mut w.k1)?;
                if !all_finite(&rhs.u) || !all_finite(&w.k1) {
                    return rec.finish_early(t, &w.x, rhs, SimStatus::NonFinite { t });
                }
            }
            rec.emit_at(t, &w.x, rhs)?;
            h = if clipped { h_new.max(h) } else { h_new };
        } else {
            rhs.stats.steps_rejected += 1;
            last_rejected = true;
            h = hh / (fac11 / SAFETY).min(FAC_MAX);
        }
    }
}
