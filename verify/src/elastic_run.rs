//! Closed-loop runs of the elastic-tendon rig under the composite law (docs/models.md 2.2,
//! 4.4), optionally with the elastic-case observer in the loop (4.6), and their record.

use agon_plant::sim::{simulate, ControlMode, Controller, Method, SimOptions, SimStatus};
use agon_plant::tendon::ElasticTendonDynamics;
use agon_plant::{DcMotor, ElasticTendonPositioner, NaturalSystem, PlantError};
use agon_synth::{
    rest_pretension, CompositeController, CompositeDesign, CompositeLyapunov, ElasticLpv,
    ElasticObserver, ObserverDesign, Reference,
};
use nalgebra::DMatrix;
use serde::Serialize;

use crate::error::{Result, VerifyError};
use crate::setup::IntegratorKind;

/// Where the elastic rig's free lengths come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Pretension {
    /// Rebuild the rig with [`ElasticTendonPositioner::with_pretension`] so that it
    /// starts at rest in equilibrium at `q0` with the slow allocation's tensions at
    /// rest ([`rest_pretension`]): `l_i0 = l_i(q0) - f_i / k`.
    FromAllocation,
    /// Keep the plant's free lengths as given.
    AsGiven,
}

/// The thesis's elastic experiment rows (docs/experiments.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ElasticRow {
    /// Composite control, no sliding term.
    Y5,
    /// Y5 with the sliding-mode term.
    Y6,
    /// Y6 with the elastic-case observer in the loop.
    Y7,
}

/// Where the gain of the observer in an elastic loop comes from (docs/models.md 4.6).
#[derive(Debug, Clone, PartialEq)]
pub enum ObserverGain {
    /// The Kalman-Bucy gain at the design's nominal point ([`ElasticObserver::design`]):
    /// the thesis's fallback, a design file's `observer = "lqe-nominal"`.
    Lqe(ObserverDesign),
    /// A given constant gain ([`ElasticObserver::with_gain`]), e.g. the LMI gain of
    /// [`agon_synth::elastic::design_lmi_observer`] (`observer = "lmi"`).
    Given {
        /// `L` (`(4 + 2 n) x (2 + n)`, SI, states `(q, qd, v, z)`, outputs `(q, z)`).
        l: DMatrix<f64>,
        /// Where it came from and what certifies it, in words (for the summary).
        about: String,
        /// The quadratic certificate the gain was designed with, when there is one.
        certificate: Option<ObserverCertificate>,
    },
}

/// The quadratic certificate of an LMI observer design: `P > 0` with
/// `(F(q) - L H)^T P + P (F(q) - L H) <= -2 alpha P` imposed at the design's LMI points of
/// the region `|x| + |y| <= region_radius` (docs/models.md 4.6). Whether it holds on the
/// whole region is a separate check (`agon_synth::elastic::robust::vertex_decay_rate` at
/// the parameter polytope's vertices).
#[derive(Debug, Clone, PartialEq)]
pub struct ObserverCertificate {
    /// `P` (`nx x nx`, SI).
    pub p: DMatrix<f64>,
    /// The decay rate `alpha` (1/s) the LMIs imposed.
    pub decay: f64,
    /// The region's size `R` (m).
    pub region_radius: f64,
    /// Where the LMIs were imposed, in words (e.g. "the 5 x 5 grid").
    pub points: String,
}

impl ObserverGain {
    /// The observer of `plant` with this gain, started at `xhat0` (the LPV state).
    ///
    /// # Errors
    /// The observer's construction errors (shapes, finiteness, the LQE's outcome).
    pub fn build(&self, plant: &ElasticTendonPositioner, xhat0: &[f64]) -> Result<ElasticObserver> {
        Ok(match self {
            ObserverGain::Lqe(d) => ElasticObserver::design(plant, d, xhat0)?,
            ObserverGain::Given { l, .. } => ElasticObserver::with_gain(plant, l, xhat0)?,
        })
    }

    /// The gain `L` for `plant` (the LQE gain is designed here).
    ///
    /// # Errors
    /// As [`ObserverGain::build`].
    pub fn gain(&self, plant: &ElasticTendonPositioner) -> Result<DMatrix<f64>> {
        let nx = ElasticLpv::new(plant).nx();
        Ok(self.build(plant, &vec![0.0; nx])?.gain().clone())
    }

    /// The gain in words, for the summary.
    pub fn describe(&self) -> String {
        match self {
            ObserverGain::Lqe(d) => format!(
                "lqe-nominal: the Kalman gain of the LPV model frozen at q = ({}, {}) m (certified only there)",
                d.nominal[0], d.nominal[1]
            ),
            ObserverGain::Given { about, .. } => about.clone(),
        }
    }
}

/// One elastic closed-loop run to simulate: everything [`run_elastic`] needs.
#[derive(Debug, Clone, PartialEq)]
pub struct ElasticSetup {
    /// The plant (its free lengths are replaced when `pretension` is
    /// [`Pretension::FromAllocation`]).
    pub plant: ElasticTendonPositioner,
    /// Where the free lengths come from.
    pub pretension: Pretension,
    /// The motors (one per tendon), for the voltages `u_V = (R / k_t) T + k_e thetad`.
    pub motor: DcMotor,
    /// The composite design.
    pub design: CompositeDesign,
    /// The observer in the loop, or `None` for full-state feedback.
    pub observer: Option<ObserverGain>,
    /// With an observer: its initial estimation error `xhat(0) - x(0)` in the LPV
    /// coordinates `(q, qd, v, z)` (`4 + 2 n` entries, SI); empty: the observer starts
    /// at the true initial state.
    pub observer_initial_error: Vec<f64>,
    /// The reference the slow law tracks.
    pub reference: Reference,
    /// Initial workpiece position (m); pulley angles start at 0.
    pub q0: [f64; 2],
    /// Initial workpiece velocity (m/s); pulleys start at rest.
    pub qd0: [f64; 2],
    /// Simulated time (s).
    pub duration: f64,
    /// Output sample interval (s).
    pub output_step: f64,
    /// How the controller is applied: [`ControlMode::Sampled`] (a digital controller,
    /// default period 1e-4 s) or [`ControlMode::Continuous`] (for comparison; not with
    /// an observer).
    pub control: ControlMode,
    /// The integrator.
    pub integrator: IntegratorKind,
}

use crate::setup::DEFAULT_CONTROL_PERIOD;

impl ElasticSetup {
    /// The thesis's row `row` (docs/experiments.md Y5-Y7): the thesis rig with
    /// elastic tendons `k = 1000` N/m, the Clifton motor, [`CompositeDesign::thesis`]
    /// (with the sliding term for Y6, Y7), the observer [`ObserverDesign::thesis`] for
    /// Y7, the circle of radius 0.04 m about the origin at 5 rad/s, started on the
    /// circle at rest (`q0 = (0.04, 0)`, the reference at `t = 0`), the pretension of the
    /// bias allocation at `q0`, 3 s at a 1e-4 s control period, RK4 with step 5e-5 s and
    /// output every 1e-3 s.
    ///
    /// # Errors
    /// None in practice (fixed, valid values); the types of the builders.
    pub fn thesis(row: ElasticRow) -> Result<Self> {
        let plant = ElasticTendonPositioner::thesis_rig();
        let n = plant.n_tendons();
        Ok(Self {
            plant,
            pretension: Pretension::FromAllocation,
            motor: DcMotor::clifton_jdth_2250(),
            design: CompositeDesign::thesis(row != ElasticRow::Y5)?,
            observer: (row == ElasticRow::Y7).then(|| ObserverGain::Lqe(ObserverDesign::thesis(n))),
            observer_initial_error: Vec::new(),
            reference: Reference::circle([0.0, 0.0], 0.04, 5.0, 0.0)?,
            q0: [0.04, 0.0],
            qd0: [0.0, 0.0],
            duration: 3.0,
            output_step: 1e-3,
            control: ControlMode::Sampled {
                period: DEFAULT_CONTROL_PERIOD,
            },
            integrator: IntegratorKind::Rk4 { step: 5e-5 },
        })
    }
}

/// One output sample of an elastic run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ElasticSample {
    /// Time (s).
    pub t: f64,
    /// Workpiece position `(x, y)` (m).
    pub q: [f64; 2],
    /// Reference position `(xd, yd)` (m).
    pub q_ref: [f64; 2],
    /// Workpiece velocity (m/s).
    pub qd: [f64; 2],
    /// Applied motor torques `T_1..T_n` (N m).
    pub torques: Vec<f64>,
    /// Tendon tensions `f_1..f_n` (N), from the plant's state.
    pub tensions: Vec<f64>,
    /// Motor voltages `V_1..V_n` (V), `(R / k_t) T_i + k_e thetad_i` (docs/models.md 2.4).
    pub voltages: Vec<f64>,
    /// The fast variable `eta = z - zbar` (N) at the true state.
    pub eta: Vec<f64>,
    /// `|q - c| - R` for a circle, else `|q - q_ref|` (m).
    pub radial_error: f64,
    /// The composite law's Lyapunov function and its certified derivative at the true
    /// state ([`CompositeController::lyapunov`]).
    pub lyapunov: CompositeLyapunov,
    /// With an observer in the loop: its estimate at this time.
    pub estimate: Option<ObserverEstimate>,
}

/// What the observer estimated at an output time: the estimate the law used at the
/// last controller call at or before it (the prediction `xhat(t_k)` from `t_{k-1}`;
/// with the 1e-3 s output step on the 1e-4 s control period, the call at that time).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObserverEstimate {
    /// Time of that controller call (s).
    pub t: f64,
    /// Estimated workpiece velocity `qd_hat` (m/s).
    pub qd: [f64; 2],
    /// Estimated tensions `z_hat` (N) ([`ElasticObserver::tensions`]).
    pub tensions: Vec<f64>,
}

/// How far an observer's estimates were from the truth along a run: velocity errors
/// `|qd_hat - qd|` (m/s, Euclidean) and tension errors `max_i |z_hat_i - f_i|` (N).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EstimationError {
    /// Velocity error at the first sample.
    pub velocity_initial: f64,
    /// Largest velocity error over the run.
    pub velocity_peak: f64,
    /// Largest velocity error over the settled window.
    pub velocity_settled: f64,
    /// Velocity error at the last sample.
    pub velocity_final: f64,
    /// Tension error at the first sample.
    pub tension_initial: f64,
    /// Largest tension error over the run.
    pub tension_peak: f64,
    /// Largest tension error over the settled window.
    pub tension_settled: f64,
    /// Tension error at the last sample.
    pub tension_final: f64,
}

impl ElasticSample {
    /// `(|qd_hat - qd|, max_i |z_hat_i - f_i|)` with an observer's estimate.
    pub fn estimation_error(&self) -> Option<(f64, f64)> {
        let e = self.estimate.as_ref()?;
        let v = (e.qd[0] - self.qd[0]).hypot(e.qd[1] - self.qd[1]);
        let f = e
            .tensions
            .iter()
            .zip(&self.tensions)
            .fold(0.0, |m: f64, (a, b)| m.max((a - b).abs()));
        Some((v, f))
    }
}

/// A tendon going slack or taut during a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SlackEvent {
    /// Located time (s).
    pub t: f64,
    /// Tendon, 1-based.
    pub tendon: usize,
    /// `true` when it went slack, `false` when it became taut again.
    pub slack: bool,
}

/// The figures of an elastic run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ElasticSummary {
    /// Whether the run reached its end time.
    pub completed: bool,
    /// How it ended, in words.
    pub end: String,
    /// The window the settled figures are taken over: the last revolution of a
    /// circle `[t_end - 2 pi / |omega|, t_end]` (clipped at 0), else the last 10 %.
    pub window: [f64; 2],
    /// Mean of `|q - c|` over the window (m), for a circle.
    pub radius_mean: Option<f64>,
    /// `[min, max]` of `|q - c|` over the window (m), for a circle.
    pub radius_band: Option<[f64; 2]>,
    /// Mean radial error `radius_mean - R` (m), for a circle; else the mean tracking error.
    pub radial_error_mean: f64,
    /// Largest `|radial error|` over the window (m).
    pub radial_error_max: f64,
    /// Smallest tension over the run (N), its time (s) and tendon (1-based).
    pub min_tension: (f64, f64, usize),
    /// Every slack and taut event, in time order.
    pub slack_events: Vec<SlackEvent>,
    /// `[min, max]` of the applied torques over the run (N m).
    pub torque_range: [f64; 2],
    /// Largest `|V|` over the run (V), its time (s) and motor (1-based).
    pub max_voltage: (f64, f64, usize),
    /// The motors' supply limit (V).
    pub voltage_limit: f64,
    /// Largest `max_i |eta_i|` over the run (N).
    pub eta_peak: f64,
    /// Largest `max_i |eta_i|` over the window (N).
    pub eta_settled: f64,
    /// The first time after which `max_i |eta_i|` stays within
    /// `eta_settled + 0.1 (eta_peak - eta_settled)` (s): how fast `eta` decays.
    pub eta_decay_time: f64,
    /// Controller calls.
    pub controller_calls: usize,
    /// Calls whose slow wrench the allocation could not produce within the bounds.
    pub bound_violations: usize,
    /// The pretension the rig started with (N).
    pub pretension: Vec<f64>,
    /// Estimator poles `(re, im)` at the nominal point, with an observer
    /// (`F(0) - L H` for a given gain).
    pub observer_poles: Option<Vec<(f64, f64)>>,
    /// The observer's gain in words ([`ObserverGain::describe`]), with an observer.
    pub observer: Option<String>,
    /// How far its estimates were from the truth, with an observer.
    pub estimation_error: Option<EstimationError>,
    /// `[min, max]` of the composite Lyapunov function `V = V_s + V_f` over the run.
    pub lyapunov_range: [f64; 2],
    /// Largest certified derivative `Vdot_s + Vdot_f` over the samples where the slow
    /// part is certified (never positive: the sum of two analytic decreases).
    pub lyapunov_vdot_max: f64,
    /// Fraction of the samples at which `Vdot_s <= 0` is certified (inside the
    /// sliding term's boundary layer; all of them without a sliding term).
    pub lyapunov_certified_fraction: f64,
}

/// A simulated elastic closed loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ElasticRun {
    /// Samples on the output grid (up to the last finite one).
    pub samples: Vec<ElasticSample>,
    /// The figures.
    pub summary: ElasticSummary,
}

impl ElasticRun {
    /// Whether the run had an observer in the loop (its samples carry estimates).
    pub fn has_estimates(&self) -> bool {
        self.samples.first().is_some_and(|s| s.estimate.is_some())
    }

    /// Column names of [`ElasticRun::row`]: `t, x, y, xd, yd, T1..Tn, f1..fn, V1..Vn`
    /// (the `agon simulate` timeseries of a tendon design; `xd, yd` is the reference
    /// position, as in every tendon table), and with an observer in the loop also the
    /// true and estimated workpiece velocity `vx, vy, vx_hat, vy_hat` (m/s) and the
    /// estimated tensions `f1_hat..fn_hat` (N).
    pub fn columns(&self) -> Vec<String> {
        let n = self.samples.first().map_or(0, |s| s.torques.len());
        let mut c: Vec<String> = ["t", "x", "y", "xd", "yd"].map(String::from).to_vec();
        for p in ["T", "f", "V"] {
            c.extend((1..=n).map(|i| format!("{p}{i}")));
        }
        if self.has_estimates() {
            c.extend(["vx", "vy", "vx_hat", "vy_hat"].map(String::from));
            c.extend((1..=n).map(|i| format!("f{i}_hat")));
        }
        c
    }

    /// Sample `i` as the values of [`ElasticRun::columns`].
    pub fn row(&self, i: usize) -> Option<Vec<f64>> {
        let s = self.samples.get(i)?;
        let mut r = vec![s.t, s.q[0], s.q[1], s.q_ref[0], s.q_ref[1]];
        r.extend(&s.torques);
        r.extend(&s.tensions);
        r.extend(&s.voltages);
        if self.has_estimates() {
            r.extend(s.qd);
            match &s.estimate {
                Some(e) => {
                    r.extend(e.qd);
                    r.extend(&e.tensions);
                }
                None => r.resize(r.len() + 2 + s.tensions.len(), f64::NAN),
            }
        }
        Some(r)
    }
}

/// What an observer estimated at the controller calls an output sample can read:
/// `t, qd_hat, z_hat` per call, in one flat buffer reserved for the whole run. A call
/// is kept only while it is the last one at or before some output time `k dt` (within
/// `tol`), so the log holds about one entry per output sample, not one per call.
struct EstimateLog {
    buf: Vec<f64>,
    /// Entries per call: `t`, `qd_hat` (2), `z_hat` (n).
    stride: usize,
    /// The output step (s), output times `k dt` from 0.
    dt: f64,
    /// Times closer than this coincide (s).
    tol: f64,
}

impl EstimateLog {
    /// The first output time index `k` with `k dt >= t - tol`: two calls with the same
    /// index have no output time between them that the earlier one could serve.
    fn next_output(&self, t: f64) -> f64 {
        ((t - self.tol) / self.dt).ceil()
    }

    /// Records a call at `t`, replacing the previous entry when no output reads it.
    fn push(&mut self, t: f64, qd: [f64; 2], z: &[f64]) {
        let w = self.stride;
        if let Some(&prev) = self.buf.len().checked_sub(w).and_then(|k| self.buf.get(k)) {
            if self.next_output(prev) == self.next_output(t) {
                self.buf.truncate(self.buf.len() - w);
            }
        }
        self.buf.push(t);
        self.buf.extend(qd);
        self.buf.extend_from_slice(z);
    }

    /// The entry of the last call at or before `t` (within `tol`), searched from entry
    /// `from` on: `(its index, the estimate)`.
    fn at(&self, t: f64, from: usize) -> (usize, Option<ObserverEstimate>) {
        let (w, tol) = (self.stride, self.tol);
        let calls = self.buf.len() / w;
        let mut k = from;
        while k + 1 < calls && self.buf[(k + 1) * w] <= t + tol {
            k += 1;
        }
        let e = (k < calls && self.buf[k * w] <= t + tol).then(|| {
            let r = &self.buf[k * w..(k + 1) * w];
            ObserverEstimate {
                t: r[0],
                qd: [r[1], r[2]],
                tensions: r[3..].to_vec(),
            }
        });
        (k, e)
    }
}

/// The composite controller with its observer's estimate logged at every call.
struct Recording<'c, 'a> {
    ctrl: &'c mut CompositeController<'a>,
    log: EstimateLog,
}

impl Controller for Recording<'_, '_> {
    fn nu(&self) -> usize {
        self.ctrl.nu()
    }

    fn control(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> agon_plant::Result<()> {
        self.ctrl.control(t, x, u)?;
        if let Some(o) = self.ctrl.observer() {
            self.log.push(t, o.velocity(), o.tensions());
        }
        Ok(())
    }

    fn control_at_output(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> agon_plant::Result<()> {
        self.ctrl.control_at_output(t, x, u)
    }
}

/// Simulates an elastic setup: the composite law (fed by the observer, if any) on the
/// elastic rig from `(q0, qd0)` with pulleys at rest and angle 0, and records every
/// output sample and the summary.
///
/// # Errors
/// [`PlantError::InvalidOptions`] for an observer under continuous control (the
/// observer is a digital one); the plant's, the law's, the observer's and the
/// simulator's errors for malformed input, each as its own type.
pub fn run_elastic(setup: &ElasticSetup) -> Result<ElasticRun> {
    if setup.observer.is_some() && setup.control == ControlMode::Continuous {
        return Err(VerifyError::Plant(PlantError::InvalidOptions {
            what: "simulation.control_period".into(),
            reason: "the elastic observer runs as a digital observer: give a control period (sampled control), not continuous control".into(),
        }));
    }
    let stiff = setup.plant.stiff_limit();
    let n = setup.plant.n_tendons();
    let plant = match setup.pretension {
        Pretension::FromAllocation => {
            let f = rest_pretension(&stiff, &setup.design.slow, &setup.q0)?;
            let p = &setup.plant;
            ElasticTendonPositioner::with_pretension(
                p.geometry.clone(),
                p.params,
                p.stiffness,
                p.damping,
                &setup.q0,
                &f,
            )?
        }
        Pretension::AsGiven => setup.plant.clone(),
    };
    let nq = plant.nq();
    let mut x0 = vec![0.0; 2 * nq];
    x0[..2].copy_from_slice(&setup.q0);
    x0[nq..nq + 2].copy_from_slice(&setup.qd0);
    let pretension = plant.tensions(&x0[..nq], &x0[nq..])?;
    let mut ctrl = CompositeController::new(&plant, &stiff, &setup.design, &setup.reference)?;
    if let Some(og) = &setup.observer {
        let lpv = ElasticLpv::new(&plant);
        let mut xhat0 = vec![0.0; lpv.nx()];
        lpv.state_of(&plant, &x0, &mut xhat0)?;
        let e = &setup.observer_initial_error;
        if !e.is_empty() {
            if e.len() != xhat0.len() || e.iter().any(|v| !v.is_finite()) {
                return Err(VerifyError::InvalidOption {
                    what: "observer initial error".into(),
                    reason: format!(
                        "expected {} finite numbers (q, qd, v, z) or none, got {} entries",
                        xhat0.len(),
                        e.len()
                    ),
                });
            }
            xhat0.iter_mut().zip(e).for_each(|(x, d)| *x += d);
        }
        ctrl = ctrl.with_observer(og.build(&plant, &xhat0)?);
    }
    let observer_poles = ctrl.observer().map(|o| o.poles().to_vec());
    let dynamics = ElasticTendonDynamics { model: &plant };
    let method = match setup.integrator {
        IntegratorKind::Rk4 { step } => Method::Rk4 { h: step },
        IntegratorKind::Dopri5 { rtol, atol } => {
            let mut o = agon_plant::sim::Dopri5Options::new(rtol, atol);
            o.max_steps = 10_000_000;
            Method::Dopri5(o)
        }
    };
    let mut opts = SimOptions::new(0.0, setup.duration, setup.output_step, method);
    opts.control = setup.control;
    // Output and sample times are multiples of their steps: they coincide to rounding.
    let tol = 1e-9 * setup.duration.abs().max(1.0);
    let outputs = if setup.observer.is_some() {
        (setup.duration / setup.output_step).ceil().min(1e6) as usize + 2
    } else {
        0
    };
    let mut rec = Recording {
        log: EstimateLog {
            buf: Vec::with_capacity(outputs * (3 + n)),
            stride: 3 + n,
            dt: setup.output_step,
            tol,
        },
        ctrl: &mut ctrl,
    };
    let traj = match simulate(&dynamics, &mut rec, &x0, &opts) {
        Ok(traj) => traj,
        Err(e) => {
            return Err(ctrl
                .take_failure()
                .map_or(VerifyError::Plant(e), VerifyError::Synth))
        }
    };
    let log = rec.log;
    let (completed, end) = match &traj.status {
        SimStatus::Completed => (true, "completed".to_string()),
        SimStatus::StoppedByEvent { name, t, .. } => {
            (false, format!("stopped at t = {t:.4} s: {name}"))
        }
        SimStatus::NonFinite { t } => (
            false,
            format!("diverged at t = {t:.4} s: the state became non-finite"),
        ),
        other => (false, format!("{other:?}")),
    };
    let (calls, violations) = (ctrl.calls, ctrl.bound_violations);
    // The record: eta from the true state with a full-state copy of the law.
    let mut probe = CompositeController::new(&plant, &stiff, &setup.design, &setup.reference)?;
    let mut samples = Vec::with_capacity(traj.len());
    let mut call = 0;
    for i in 0..traj.len() {
        let (Some(x), Some(u)) = (traj.x_at(i), traj.u_at(i)) else {
            break;
        };
        if x.iter().chain(u).any(|v| !v.is_finite()) || !plant.geometry.contains(&x[..2]) {
            break;
        }
        let t = traj.t[i];
        let estimate = if setup.observer.is_some() {
            let (k, e) = log.at(t, call);
            call = k;
            e
        } else {
            None
        };
        let (q, qd) = x.split_at(nq);
        let lyapunov = probe.lyapunov(t, x)?;
        let tensions = plant.tensions(q, qd)?;
        let voltages = u
            .iter()
            .zip(&qd[2..])
            .map(|(&ti, &wi)| setup.motor.voltage(ti, wi))
            .collect();
        let r = setup.reference.at(t);
        let radial_error = match setup.reference {
            Reference::Circle { .. } => setup.reference.radial_error(q),
            _ => ((q[0] - r.q[0]).powi(2) + (q[1] - r.q[1]).powi(2)).sqrt(),
        };
        samples.push(ElasticSample {
            t,
            q: [q[0], q[1]],
            q_ref: [r.q[0], r.q[1]],
            qd: [qd[0], qd[1]],
            torques: u.to_vec(),
            tensions,
            voltages,
            eta: probe.fast_variable().to_vec(),
            radial_error,
            lyapunov,
            estimate,
        });
    }
    let slack_events = traj
        .events
        .iter()
        .filter(|e| e.index < 2 * n)
        .map(|e| SlackEvent {
            t: e.t,
            tendon: e.index % n + 1,
            slack: e.index < n,
        })
        .collect();
    let summary = summarize(
        &samples,
        &setup.reference,
        SummaryInputs {
            completed,
            end,
            slack_events,
            voltage_limit: setup.motor.voltage_limit,
            controller_calls: calls,
            bound_violations: violations,
            pretension,
            observer_poles,
            observer: setup.observer.as_ref().map(ObserverGain::describe),
        },
    );
    Ok(ElasticRun { samples, summary })
}

struct SummaryInputs {
    completed: bool,
    end: String,
    slack_events: Vec<SlackEvent>,
    voltage_limit: f64,
    controller_calls: usize,
    bound_violations: usize,
    pretension: Vec<f64>,
    observer_poles: Option<Vec<(f64, f64)>>,
    observer: Option<String>,
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn summarize(samples: &[ElasticSample], reference: &Reference, i: SummaryInputs) -> ElasticSummary {
    let t_end = samples.last().map_or(0.0, |s| s.t);
    let (window_start, circle) = match reference {
        Reference::Circle {
            center,
            radius,
            omega,
            ..
        } if *omega != 0.0 => (
            (t_end - 2.0 * std::f64::consts::PI / omega.abs()).max(0.0),
            Some((*center, *radius)),
        ),
        _ => (0.9 * t_end, None),
    };
    let settled: Vec<&ElasticSample> = samples.iter().filter(|s| s.t >= window_start).collect();
    let count = settled.len().max(1) as f64;
    let (radius_mean, radius_band, radial_error_mean) = match circle {
        Some((c, r0)) => {
            let radii: Vec<f64> = settled
                .iter()
                .map(|s| ((s.q[0] - c[0]).powi(2) + (s.q[1] - c[1]).powi(2)).sqrt())
                .collect();
            let mean = radii.iter().sum::<f64>() / count;
            let band = radii
                .iter()
                .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], &r| {
                    [lo.min(r), hi.max(r)]
                });
            (Some(mean), Some(band), mean - r0)
        }
        None => (
            None,
            None,
            settled.iter().map(|s| s.radial_error).sum::<f64>() / count,
        ),
    };
    let radial_error_max = settled
        .iter()
        .fold(0.0, |m: f64, s| m.max(s.radial_error.abs()));
    let mut min_tension = (f64::INFINITY, 0.0, 0);
    let mut max_voltage = (0.0, 0.0, 0);
    let mut torque_range = [f64::INFINITY, f64::NEG_INFINITY];
    let mut eta_peak: f64 = 0.0;
    for s in samples {
        for (k, &f) in s.tensions.iter().enumerate() {
            if f < min_tension.0 {
                min_tension = (f, s.t, k + 1);
            }
        }
        for (k, &v) in s.voltages.iter().enumerate() {
            if v.abs() > max_voltage.0 {
                max_voltage = (v.abs(), s.t, k + 1);
            }
        }
        for &t in &s.torques {
            torque_range = [torque_range[0].min(t), torque_range[1].max(t)];
        }
        eta_peak = eta_peak.max(max_abs(&s.eta));
    }
    let mut lyapunov_range = [f64::INFINITY, f64::NEG_INFINITY];
    let (mut vdot_max, mut certified) = (f64::NEG_INFINITY, 0usize);
    for s in samples {
        let l = &s.lyapunov;
        lyapunov_range = [lyapunov_range[0].min(l.v), lyapunov_range[1].max(l.v)];
        if l.slow_certified {
            certified += 1;
            vdot_max = vdot_max.max(l.vdot);
        }
    }
    let eta_settled = settled.iter().fold(0.0, |m: f64, s| m.max(max_abs(&s.eta)));
    let estimation_error = estimation_errors(samples, window_start);
    let level = eta_settled + 0.1 * (eta_peak - eta_settled);
    let eta_decay_time = samples
        .iter()
        .rposition(|s| max_abs(&s.eta) > level)
        .and_then(|k| samples.get(k + 1))
        .map_or(samples.first().map_or(0.0, |s| s.t), |s| s.t);
    ElasticSummary {
        completed: i.completed,
        end: i.end,
        window: [window_start, t_end],
        radius_mean,
        radius_band,
        radial_error_mean,
        radial_error_max,
        min_tension,
        slack_events: i.slack_events,
        torque_range,
        max_voltage,
        voltage_limit: i.voltage_limit,
        eta_peak,
        eta_settled,
        eta_decay_time,
        controller_calls: i.controller_calls,
        bound_violations: i.bound_violations,
        pretension: i.pretension,
        observer_poles: i.observer_poles,
        observer: i.observer,
        estimation_error,
        lyapunov_range,
        lyapunov_vdot_max: vdot_max,
        lyapunov_certified_fraction: certified as f64 / samples.len().max(1) as f64,
    }
}

/// The estimation errors of a run with an observer (`None` without, or when a sample
/// has no estimate).
fn estimation_errors(samples: &[ElasticSample], window_start: f64) -> Option<EstimationError> {
    let errs: Vec<(f64, f64, f64)> = samples
        .iter()
        .map(|s| s.estimation_error().map(|(v, f)| (s.t, v, f)))
        .collect::<Option<_>>()?;
    let (first, last) = (errs.first()?, errs.last()?);
    let peak = |settled: bool| {
        errs.iter()
            .filter(|e| !settled || e.0 >= window_start)
            .fold((0.0, 0.0), |(v, f): (f64, f64), e| (v.max(e.1), f.max(e.2)))
    };
    let (vp, fp) = peak(false);
    let (vs, fs) = peak(true);
    Some(EstimationError {
        velocity_initial: first.1,
        velocity_peak: vp,
        velocity_settled: vs,
        velocity_final: last.1,
        tension_initial: first.2,
        tension_peak: fp,
        tension_settled: fs,
        tension_final: last.2,
    })
}
