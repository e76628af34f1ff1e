//! Closed-loop runs of serial chains: a law of [TA81] or [K87] on a chain with its
//! output map, a set point, a path from start to target or the crank, a digital (ZOH)
//! or continuous controller, the crank's holonomic constraint by Lagrange multipliers
//! with Baumgarte stabilization; the per-sample record and its summary.

use std::cell::RefCell;
use std::sync::Arc;

use agon_plant::sim::{
    simulate, Controller, Dopri5Options, Dynamics, Method, SimOptions, SimStatus,
};
use agon_plant::{ChainOutput, Data, NaturalSystem, OutputMap, PlantError, SerialChain};
use agon_synth::{
    ControlLaw, CrankTaskMap, LawInput, LawWorkspace, ReferencePoint, Space, SynthError,
};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::error::{Result, VerifyError};
use crate::reach::{reachability, Reachability};
use crate::run::RunEnd;
use crate::setup::IntegratorKind;

/// The output map of an arm run: the coordinates `y` it records and its reference is
/// written in (the law must be built for the same map).
#[derive(Debug, Clone, PartialEq)]
pub enum ArmOutput {
    /// A chain plant's own map (`(x, y, z, phi_4)` of [TA81], or a point).
    Chain(ChainOutput),
    /// The crank coordinates `(r, phi, z, phi_4)` of [TA81] sec. 4.
    Crank(CrankTaskMap),
}

impl OutputMap for ArmOutput {
    fn ny(&self) -> usize {
        match self {
            Self::Chain(h) => h.ny(),
            Self::Crank(h) => h.ny(),
        }
    }
    fn nq_out(&self) -> usize {
        match self {
            Self::Chain(h) => h.nq_out(),
            Self::Crank(h) => h.nq_out(),
        }
    }
    fn output(&self, q: &[f64], y: &mut DVector<f64>) -> agon_plant::Result<()> {
        match self {
            Self::Chain(h) => h.output(q, y),
            Self::Crank(h) => h.output(q, y),
        }
    }
    fn jacobian(&self, q: &[f64], j: &mut DMatrix<f64>) -> agon_plant::Result<()> {
        match self {
            Self::Chain(h) => h.jacobian(q, j),
            Self::Crank(h) => h.jacobian(q, j),
        }
    }
    fn jacobian_dot_qd(
        &self,
        q: &[f64],
        qd: &[f64],
        out: &mut DVector<f64>,
    ) -> agon_plant::Result<()> {
        match self {
            Self::Chain(h) => h.jacobian_dot_qd(q, qd, out),
            Self::Crank(h) => h.jacobian_dot_qd(q, qd, out),
        }
    }
}

/// How a path from start to target moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PathProfile {
    /// Constant velocity: `y_d = y_0 + (y_1 - y_0) t / T`; the velocity jumps at `t = 0`
    /// and at `t = T` (the straight-line trajectory of [TA81] sec. 5).
    Ramp,
    /// Minimum jerk: `s = 10 tau^3 - 15 tau^4 + 6 tau^5`, `tau = t / T`; velocity and
    /// acceleration continuous, zero at both ends.
    Quintic,
}

/// The reference of an arm run, in the law's reference space (task coordinates `y`
/// for the task-space laws, joint angles for [TA81 (22)]).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ArmReference {
    /// A constant set point (docs/experiments.md T1).
    SetPoint {
        /// The target.
        y: Vec<f64>,
    },
    /// From `start` to `target` in `duration` seconds, then at rest (T2).
    Path {
        /// Where it starts (the arm's initial `y` for T2).
        start: Vec<f64>,
        /// Where it ends.
        target: Vec<f64>,
        /// Its duration `T` (s, > 0).
        duration: f64,
        /// The time law.
        profile: PathProfile,
    },
    /// The crank (T3): `y_d = (r, phi_0 + 2 pi t / period, z, phi_4)` in the crank map.
    Crank {
        /// Crank radius (m).
        radius: f64,
        /// Crank height (m).
        height: f64,
        /// Crank angle at `t = 0` (rad).
        phi0: f64,
        /// Time of one turn (s, > 0).
        period: f64,
        /// Hand orientation `phi_4` (rad).
        phi4: f64,
    },
}

impl ArmReference {
    /// Dimension.
    pub fn dim(&self) -> usize {
        match self {
            Self::SetPoint { y } => y.len(),
            Self::Path { target, .. } => target.len(),
            Self::Crank { .. } => 4,
        }
    }

    /// The reference point `(y_d, yd_d, ydd_d)` at `t`, into `out` (no allocation once
    /// `out` has the dimension).
    pub fn at_into(&self, t: f64, out: &mut ReferencePoint) {
        let n = self.dim();
        for v in [&mut out.q, &mut out.qd, &mut out.qdd] {
            v.resize(n, 0.0);
        }
        match self {
            Self::SetPoint { y } => {
                out.q.copy_from_slice(y);
                out.qd.fill(0.0);
                out.qdd.fill(0.0);
            }
            Self::Path {
                start,
                target,
                duration,
                profile,
            } => {
                let tau = (t / duration).clamp(0.0, 1.0);
                let inside = t >= 0.0 && t < *duration;
                let (s, sd, sdd) = match profile {
                    PathProfile::Ramp => (tau, if inside { 1.0 / duration } else { 0.0 }, 0.0),
                    PathProfile::Quintic => {
                        let (t2, t3) = (tau * tau, tau * tau * tau);
                        let s = 10.0 * t3 - 15.0 * t3 * tau + 6.0 * t3 * t2;
                        let sd = (30.0 * t2 - 60.0 * t3 + 30.0 * t2 * t2) / duration;
                        let sdd = (60.0 * tau - 180.0 * t2 + 120.0 * t3) / (duration * duration);
                        (s, sd, sdd)
                    }
                };
                for i in 0..n {
                    let d = target[i] - start[i];
                    out.q[i] = start[i] + s * d;
                    out.qd[i] = sd * d;
                    out.qdd[i] = sdd * d;
                }
            }
            Self::Crank {
                radius,
                height,
                phi0,
                period,
                phi4,
            } => {
                let w = 2.0 * std::f64::consts::PI / period;
                out.q
                    .copy_from_slice(&[*radius, phi0 + w * t, *height, *phi4]);
                out.qd.copy_from_slice(&[0.0, w, 0.0, 0.0]);
                out.qdd.fill(0.0);
            }
        }
    }

    /// The set point, if the reference is one.
    pub fn set_point(&self) -> Option<&[f64]> {
        match self {
            Self::SetPoint { y } => Some(y),
            _ => None,
        }
    }

    /// Checks the reference's values (lengths, finiteness, positive durations).
    fn check(&self) -> Result<()> {
        let bad = |what: &str, reason: String| {
            Err(VerifyError::InvalidOption {
                what: what.into(),
                reason,
            })
        };
        match self {
            Self::SetPoint { y } if y.iter().any(|v| !v.is_finite()) => {
                bad("reference.y", format!("expected finite values, got {y:?}"))
            }
            Self::Path {
                start,
                target,
                duration,
                ..
            } => {
                if start.len() != target.len() {
                    return bad(
                        "reference.start",
                        format!(
                            "expected {} values like target, got {}",
                            target.len(),
                            start.len()
                        ),
                    );
                }
                if !(duration.is_finite() && *duration > 0.0) {
                    return bad(
                        "reference.duration",
                        format!("expected a finite number > 0, got {duration}"),
                    );
                }
                Ok(())
            }
            Self::Crank { period, radius, .. } => {
                if !(period.is_finite() && *period > 0.0 && radius.is_finite() && *radius > 0.0) {
                    return bad(
                        "reference.crank",
                        format!("expected a finite period > 0 and radius > 0, got period {period}, radius {radius}"),
                    );
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
}

/// How the controller reaches the plant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ArmControl {
    /// A digital controller: sampled at `period` (s), the torque held in between (ZOH).
    Sampled {
        /// Control period (s, > 0).
        period: f64,
    },
    /// `tau(t) = k(t, x(t))` at every integrator stage, for comparison.
    Continuous,
}

pub use crate::setup::DEFAULT_CONTROL_PERIOD;

/// The crank's holonomic constraint `c(q) = (r(q) - radius, z(q) - height) = 0` in the
/// crank map, enforced by Lagrange multipliers with Baumgarte stabilization:
///
/// ```text
/// M qdd + C qd + g = tau + A^T lambda,      A = dc/dq (rows r, z of the crank J)
/// A qdd = -Adot qd - 2 alpha A qd - beta^2 c
/// ```
///
/// # References
/// J. Baumgarte, "Stabilization of constraints and integrals of motion in dynamical
/// systems", *Comput. Methods Appl. Mech. Eng.* 1, 1972; [TA81] sec. 4.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CrankConstraint {
    /// Crank radius (m).
    pub radius: f64,
    /// Crank height (m).
    pub height: f64,
    /// Baumgarte velocity gain `alpha` (1/s).
    pub alpha: f64,
    /// Baumgarte position gain `beta` (1/s).
    pub beta: f64,
}

/// Everything an arm run needs, as typed values.
#[derive(Debug, Clone)]
pub struct ArmSetup {
    /// The chain.
    pub chain: SerialChain,
    /// The coordinates `y` recorded, and of the reference for a task-space law.
    pub output: ArmOutput,
    /// The control law (built for `output` if it is a task-space law).
    pub law: Arc<dyn ControlLaw>,
    /// The reference, in the law's reference space.
    pub reference: ArmReference,
    /// Initial joint angles (rad; relative angles for the [TA81] arm).
    pub q0: Vec<f64>,
    /// Initial joint rates (rad/s).
    pub qd0: Vec<f64>,
    /// Simulated time (s).
    pub duration: f64,
    /// Output sample interval (s).
    pub output_step: f64,
    /// Digital (ZOH) or continuous control.
    pub control: ArmControl,
    /// Integrator.
    pub integrator: IntegratorKind,
    /// The crank's constraint (needs `output = ArmOutput::Crank`).
    pub constraint: Option<CrankConstraint>,
    /// Half-width of the band `|y - y_d| <= band` the settling time is measured to.
    pub settle_band: f64,
}

impl ArmSetup {
    /// A setup with the defaults: at rest, 3 s, output every 1 ms, sampled at
    /// [`DEFAULT_CONTROL_PERIOD`] with RK4 steps of the same length, no constraint,
    /// settling band 1 mm (1 mrad).
    pub fn new(
        chain: SerialChain,
        output: ArmOutput,
        law: Arc<dyn ControlLaw>,
        reference: ArmReference,
        q0: Vec<f64>,
    ) -> Self {
        let n = q0.len();
        Self {
            chain,
            output,
            law,
            reference,
            qd0: vec![0.0; n],
            q0,
            duration: 3.0,
            output_step: 1e-3,
            control: ArmControl::Sampled {
                period: DEFAULT_CONTROL_PERIOD,
            },
            integrator: IntegratorKind::Rk4 {
                step: DEFAULT_CONTROL_PERIOD,
            },
            constraint: None,
            settle_band: 1e-3,
        }
    }
}

/// One output sample of an arm run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArmSample {
    /// Time (s).
    pub t: f64,
    /// Joint angles (rad).
    pub q: Vec<f64>,
    /// Joint rates (rad/s).
    pub qd: Vec<f64>,
    /// Task coordinates `y = h(q)` of the setup's output map.
    pub y: Vec<f64>,
    /// Desired `y_d(t)` (for a joint-space law, `h(q_d(t))`).
    pub y_d: Vec<f64>,
    /// Joint torques in effect (N m).
    pub tau: Vec<f64>,
    /// The law's Lyapunov function `V` at the sample.
    pub v: f64,
    /// Its analytic derivative along the exact closed loop.
    pub vdot: f64,
}

/// What an arm run amounts to.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArmSummary {
    /// `|y - y_d|` at the last sample (Euclidean over all task coordinates).
    pub final_task_error: f64,
    /// `y - y_d` at the last sample, per coordinate.
    pub final_error: Vec<f64>,
    /// Where `y` ended.
    pub final_y: Vec<f64>,
    /// The first time after which `|y - y_d|` stays within the band (s), if it does.
    pub settling_time: Option<f64>,
    /// The band (the setup's `settle_band`).
    pub settle_band: f64,
    /// `max_i |tau_i|` over the run (N m).
    pub tau_max: f64,
    /// `max_i |tau_i|` at `t = 0` (N m).
    pub tau_start: f64,
    /// `max_i |tau_i - g_i(q)|` at `t = 0`: the feedback torque `u` beyond gravity (N m).
    pub u_start: f64,
    /// `max_i |tau_i - g_i(q)|` over the run (N m).
    pub u_max: f64,
    /// `max |c(q)|` over the run for a constrained run (m): the constraint drift.
    pub constraint_drift: Option<f64>,
    /// `max |A qd|` over the run for a constrained run (m/s).
    pub constraint_rate_drift: Option<f64>,
    /// `[min V, max V]` over the run.
    pub v_range: [f64; 2],
    /// The largest increase of `V` between consecutive samples.
    pub v_max_increase: f64,
    /// Whether `V` never rose by more than `1e-9 max(V(0), 1)` between samples.
    pub v_non_increasing: bool,
    /// The set point's reachability, checked before simulating (task-space set points
    /// on a chain's own map).
    pub reach: Option<Reachability>,
    /// How the run ended.
    pub end: RunEnd,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Law evaluations by the simulator.
    pub control_calls: usize,
}

/// A simulated arm loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArmRun {
    /// Samples on the output grid.
    pub samples: Vec<ArmSample>,
    /// The summary.
    pub summary: ArmSummary,
}

impl ArmRun {
    /// The time-series columns `agon simulate` writes for arms:
    /// `t, q1..qn, qd1..qdn, y1..ym, yd1..ydm, tau1..taun`.
    pub fn csv_header(&self) -> Vec<String> {
        let (n, m) = self
            .samples
            .first()
            .map_or((0, 0), |s| (s.q.len(), s.y.len()));
        let mut h = vec!["t".to_string()];
        for (p, k) in [("q", n), ("qd", n), ("y", m), ("yd", m), ("tau", n)] {
            h.extend((1..=k).map(|i| format!("{p}{i}")));
        }
        h
    }

    /// Sample `i` in the order of [`ArmRun::csv_header`].
    pub fn csv_row(&self, i: usize) -> Option<Vec<f64>> {
        let s = self.samples.get(i)?;
        let mut r = vec![s.t];
        for v in [&s.q, &s.qd, &s.y, &s.y_d, &s.tau] {
            r.extend_from_slice(v);
        }
        Some(r)
    }

    /// The whole time series as CSV text (header line, one line per sample).
    pub fn to_csv(&self) -> String {
        let mut out = self.csv_header().join(",");
        out.push('\n');
        for i in 0..self.samples.len() {
            if let Some(r) = self.csv_row(i) {
                let cells: Vec<String> = r.iter().map(|v| format!("{v:.9e}")).collect();
                out.push_str(&cells.join(","));
                out.push('\n');
            }
        }
        out
    }
}

/// The law as a simulator controller: `x = (q, qd)`, the reference at `t`, one
/// workspace for the run; a law's refusal is kept and reported as itself.
struct LawController<'a> {
    sys: &'a SerialChain,
    law: &'a dyn ControlLaw,
    reference: &'a ArmReference,
    ws: LawWorkspace,
    r: ReferencePoint,
    failure: Option<SynthError>,
}

impl Controller for LawController<'_> {
    fn nu(&self) -> usize {
        self.sys.nq()
    }

    fn control(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> agon_plant::Result<()> {
        let n = self.sys.nq();
        let (q, qd) = x.split_at(n);
        self.reference.at_into(t, &mut self.r);
        let at = LawInput {
            sys: self.sys,
            q,
            qd,
            r: &self.r,
        };
        match self.law.wrench(&at, &mut self.ws, u) {
            Ok(()) => Ok(()),
            Err(SynthError::Plant(e)) => Err(e),
            Err(e) => {
                let reason = e.to_string();
                self.failure = Some(e);
                Err(PlantError::InvalidOptions {
                    what: "control law".into(),
                    reason,
                })
            }
        }
    }
}

/// Scratch of [`ArmDynamics`].
struct DynScratch {
    data: Data,
    qdd: DVector<f64>,
    m: DMatrix<f64>,
    c: DMatrix<f64>,
    g: DVector<f64>,
    j: DMatrix<f64>,
    jdqd: DVector<f64>,
    y: DVector<f64>,
    /// `C qd + g` and the right-hand side `tau - C qd - g`.
    bias: DVector<f64>,
    /// Zero joint accelerations, for the bias by the RNEA.
    zeros: Vec<f64>,
    /// The Cholesky factor's storage (taken out and put back every call).
    factor: DMatrix<f64>,
}

/// The chain's dynamics `x = (q, qd)`, `u = tau`, free or under the crank constraint.
struct ArmDynamics<'a> {
    chain: &'a SerialChain,
    crank: Option<(&'a CrankTaskMap, CrankConstraint)>,
    scratch: RefCell<DynScratch>,
}

impl<'a> ArmDynamics<'a> {
    fn new(chain: &'a SerialChain, crank: Option<(&'a CrankTaskMap, CrankConstraint)>) -> Self {
        let n = chain.nq();
        Self {
            chain,
            crank,
            scratch: RefCell::new(DynScratch {
                data: chain.data(),
                qdd: DVector::zeros(n),
                m: DMatrix::zeros(n, n),
                c: DMatrix::zeros(n, n),
                g: DVector::zeros(n),
                j: DMatrix::zeros(4, n),
                jdqd: DVector::zeros(4),
                y: DVector::zeros(4),
                bias: DVector::zeros(n),
                zeros: vec![0.0; n],
                factor: DMatrix::zeros(n, n),
            }),
        }
    }
}

/// `qdd` of the constrained chain, and `lambda`: with `h = C qd + g`,
/// `M qdd = tau - h + A^T lambda`, `A qdd = gamma`, so
/// `(A M^-1 A^T) lambda = gamma - A M^-1 (tau - h)`.
fn constrained_qdd(
    m: &DMatrix<f64>,
    f: &DVector<f64>,
    a: &DMatrix<f64>,
    gamma: &DVector<f64>,
) -> Option<DVector<f64>> {
    let chol = m.clone().cholesky()?;
    let y0 = chol.solve(f);
    let x = chol.solve(&a.transpose());
    let s = a * &x;
    let lambda = s.cholesky()?.solve(&(gamma - a * &y0));
    Some(y0 + x * lambda)
}

impl Dynamics for ArmDynamics<'_> {
    fn nx(&self) -> usize {
        2 * self.chain.nq()
    }

    fn nu(&self) -> usize {
        self.chain.nq()
    }

    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xd: &mut [f64]) -> agon_plant::Result<()> {
        let n = self.chain.nq();
        let (q, qd) = x.split_at(n);
        let mut s = self.scratch.borrow_mut();
        let s = &mut *s;
        match &self.crank {
            None => {
                // qdd = M^-1 (tau - b), b = C qd + g by the RNEA at qdd = 0 (cheaper
                // than forming C), M by the CRBA, Cholesky in reused storage.
                self.chain.mass_matrix_with(&mut s.data, q, &mut s.m)?;
                self.chain.inverse_dynamics(q, qd, &s.zeros, &mut s.bias)?;
                for (b, t) in s.bias.iter_mut().zip(u) {
                    *b = t - *b;
                }
                let mut factor = std::mem::replace(&mut s.factor, DMatrix::zeros(0, 0));
                if factor.shape() != (n, n) {
                    // Only after a failed factorization dropped the storage.
                    factor = DMatrix::zeros(n, n);
                }
                factor.copy_from(&s.m);
                let chol =
                    nalgebra::Cholesky::new(factor).ok_or_else(|| PlantError::Numerical {
                        what: "forward dynamics".into(),
                        reason: "mass matrix is not positive definite".into(),
                    })?;
                chol.solve_mut(&mut s.bias);
                s.factor = chol.unpack_dirty();
                s.qdd.copy_from(&s.bias);
            }
            Some((map, k)) => {
                self.chain.mass_matrix_with(&mut s.data, q, &mut s.m)?;
                self.chain
                    .coriolis_matrix_with(&mut s.data, q, qd, &mut s.c)?;
                self.chain.gravity_with(&mut s.data, q, &mut s.g)?;
                map.output(q, &mut s.y)?;
                map.jacobian(q, &mut s.j)?;
                map.jacobian_dot_qd(q, qd, &mut s.jdqd)?;
                let qdv = DVector::from_column_slice(qd);
                let f = DVector::from_column_slice(u) - &s.c * &qdv - &s.g;
                let a = DMatrix::from_fn(2, n, |i, c| s.j[(2 * i, c)]);
                let cval = [s.y[0] - k.radius, s.y[2] - k.height];
                let aqd = &a * &qdv;
                let gamma = DVector::from_fn(2, |i, _| {
                    -s.jdqd[2 * i] - 2.0 * k.alpha * aqd[i] - k.beta * k.beta * cval[i]
                });
                let qdd = constrained_qdd(&s.m, &f, &a, &gamma).ok_or_else(|| {
                    PlantError::InvalidModel {
                        what: "crank constraint".into(),
                        reason: format!(
                            "A M^-1 A^T is singular at q = {q:?}: the constraint's Jacobian lost rank (the hand on the crank axis?)"
                        ),
                    }
                })?;
                s.qdd.copy_from(&qdd);
            }
        }
        xd[..n].copy_from_slice(qd);
        xd[n..].copy_from_slice(s.qdd.as_slice());
        Ok(())
    }
}

/// Simulates an arm setup and records every output sample (docs/models.md 7.6).
///
/// Before simulating, a task-space set point on a chain's own map is checked for
/// reachability ([`reachability`]); an unreachable one is reported in the summary
/// with its distance, and the run goes ahead to show where the loop settles.
///
/// # Errors
/// [`VerifyError::InvalidOption`] for a reference whose dimension is not the law's
/// reference space, a law built for another chain, a constraint without the crank map,
/// or malformed reference values; the law's own refusal ([`SynthError`], e.g.
/// [`SynthError::SingularJacobian`]) if it refuses during the run; the model's and the
/// simulator's errors for malformed input.
pub fn run_arm(setup: &ArmSetup) -> Result<ArmRun> {
    let chain = &setup.chain;
    let (nq, ny) = (chain.nq(), setup.output.ny());
    let law = &*setup.law;
    let invalid = |what: &str, reason: String| VerifyError::InvalidOption {
        what: what.into(),
        reason,
    };
    if law.nq() != nq || setup.output.nq_out() != nq {
        return Err(invalid(
            "law",
            format!(
                "built for nq = {} on an output map of nq = {}, the chain has nq = {nq}",
                law.nq(),
                setup.output.nq_out()
            ),
        ));
    }
    let space = law.reference_space();
    let dim = space.dim(nq, ny);
    if setup.reference.dim() != dim {
        return Err(invalid(
            "reference",
            format!(
                "the law tracks {space:?} coordinates of dimension {dim}, the reference has {}",
                setup.reference.dim()
            ),
        ));
    }
    setup.reference.check()?;
    chain.check_state(&setup.q0, &setup.qd0)?;
    let crank = match (&setup.constraint, &setup.output) {
        (None, _) => None,
        (Some(k), ArmOutput::Crank(map)) => Some((map, *k)),
        (Some(_), _) => {
            return Err(invalid(
                "constraint",
                "the crank constraint needs the crank output map (r, phi, z, phi_4)".into(),
            ))
        }
    };
    let reach = match (&setup.output, setup.reference.set_point(), space) {
        (ArmOutput::Chain(out), Some(y), Space::Task) => Some(reachability(chain, out, y)?),
        _ => None,
    };
    let method = match setup.integrator {
        IntegratorKind::Rk4 { step } => Method::Rk4 { h: step },
        IntegratorKind::Dopri5 { rtol, atol } => {
            let mut o = Dopri5Options::new(rtol, atol);
            o.max_steps = 10_000_000;
            Method::Dopri5(o)
        }
    };
    let mut opts = SimOptions::new(0.0, setup.duration, setup.output_step, method);
    if let ArmControl::Sampled { period } = setup.control {
        opts = opts.sampled(period);
    }
    let dynamics = ArmDynamics::new(chain, crank);
    let mut ctrl = LawController {
        sys: chain,
        law,
        reference: &setup.reference,
        ws: LawWorkspace::for_system(chain),
        r: ReferencePoint::zeros(dim),
        failure: None,
    };
    let x0: Vec<f64> = setup.q0.iter().chain(&setup.qd0).copied().collect();
    let traj = match simulate(&dynamics, &mut ctrl, &x0, &opts) {
        Ok(t) => t,
        Err(e) => {
            return Err(ctrl
                .failure
                .take()
                .map_or(VerifyError::Plant(e), VerifyError::Synth))
        }
    };
    let end = match &traj.status {
        SimStatus::Completed => RunEnd {
            completed: true,
            reason: "completed".into(),
        },
        SimStatus::NonFinite { t } => RunEnd {
            completed: false,
            reason: format!("diverged at t = {t:.4} s: the state became non-finite"),
        },
        other => RunEnd {
            completed: false,
            reason: format!("{other:?}"),
        },
    };
    record(setup, &traj, &mut ctrl.ws, dim, end, reach)
}

fn record(
    setup: &ArmSetup,
    traj: &agon_plant::sim::Trajectory,
    ws: &mut LawWorkspace,
    dim: usize,
    end: RunEnd,
    reach: Option<Reachability>,
) -> Result<ArmRun> {
    let chain = &setup.chain;
    let (nq, ny) = (chain.nq(), setup.output.ny());
    let law = &*setup.law;
    let joint_space = law.reference_space() == Space::Configuration;
    let mut r = ReferencePoint::zeros(dim);
    let mut y = DVector::zeros(ny);
    let mut yd = DVector::zeros(ny);
    let mut g = DVector::zeros(nq);
    let mut j = DMatrix::zeros(ny, nq);
    let mut samples = Vec::with_capacity(traj.len());
    let (mut tau_max, mut u_max, mut u_start, mut tau_start) = (0.0f64, 0.0f64, 0.0, 0.0);
    let (mut drift, mut rate_drift) = (0.0f64, 0.0f64);
    for i in 0..traj.len() {
        let (Some(x), Some(tau)) = (traj.x_at(i), traj.u_at(i)) else {
            break;
        };
        if x.iter().chain(tau).any(|v| !v.is_finite()) {
            break;
        }
        let t = traj.t[i];
        let (q, qd) = x.split_at(nq);
        setup.reference.at_into(t, &mut r);
        setup.output.output(q, &mut y)?;
        if joint_space {
            setup.output.output(&r.q, &mut yd)?;
        } else {
            yd.copy_from_slice(&r.q);
        }
        let lv = law.lyapunov(
            &LawInput {
                sys: chain,
                q,
                qd,
                r: &r,
            },
            ws,
        )?;
        chain.gravity(q, &mut g)?;
        let tm = tau.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let um = tau
            .iter()
            .zip(g.iter())
            .fold(0.0f64, |a, (t, g)| a.max((t - g).abs()));
        if i == 0 {
            tau_start = tm;
            u_start = um;
        }
        tau_max = tau_max.max(tm);
        u_max = u_max.max(um);
        if let Some(k) = &setup.constraint {
            drift = drift.max((y[0] - k.radius).hypot(y[2] - k.height));
            setup.output.jacobian(q, &mut j)?;
            let (mut a0, mut a2) = (0.0, 0.0);
            for c in 0..nq {
                a0 += j[(0, c)] * qd[c];
                a2 += j[(2, c)] * qd[c];
            }
            rate_drift = rate_drift.max(a0.hypot(a2));
        }
        samples.push(ArmSample {
            t,
            q: q.to_vec(),
            qd: qd.to_vec(),
            y: y.as_slice().to_vec(),
            y_d: yd.as_slice().to_vec(),
            tau: tau.to_vec(),
            v: lv.v,
            vdot: lv.vdot,
        });
    }
    let err = |s: &ArmSample| {
        s.y.iter()
            .zip(&s.y_d)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let band = setup.settle_band;
    let settling_time = match samples.iter().rposition(|s| err(s) > band) {
        None => samples.first().map(|s| s.t),
        Some(k) => samples.get(k + 1).map(|s| s.t),
    };
    let last = samples.last();
    let final_error: Vec<f64> = last.map_or(vec![], |s| {
        s.y.iter().zip(&s.y_d).map(|(a, b)| a - b).collect()
    });
    let (mut vmin, mut vmax, mut vinc) = (f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for (k, s) in samples.iter().enumerate() {
        vmin = vmin.min(s.v);
        vmax = vmax.max(s.v);
        if k > 0 {
            vinc = vinc.max(s.v - samples[k - 1].v);
        }
    }
    let v0 = samples.first().map_or(0.0, |s| s.v);
    let vinc = if samples.len() > 1 { vinc } else { 0.0 };
    let constrained = setup.constraint.is_some();
    let summary = ArmSummary {
        final_task_error: last.map_or(f64::NAN, err),
        final_y: last.map_or(vec![], |s| s.y.clone()),
        final_error,
        settling_time,
        settle_band: band,
        tau_max,
        tau_start,
        u_start,
        u_max,
        constraint_drift: constrained.then_some(drift),
        constraint_rate_drift: constrained.then_some(rate_drift),
        v_range: [vmin, vmax],
        v_max_increase: vinc,
        v_non_increasing: vinc <= 1e-9 * v0.max(1.0),
        reach,
        end,
        rhs_evals: traj.stats.rhs_evals,
        control_calls: traj.stats.control_calls,
    };
    Ok(ArmRun { samples, summary })
}
