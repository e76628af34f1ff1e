//! Closed-loop runs of the decentralized controller on the stiff tendon rig [Y97 3.2],
//! docs/models.md 4.5: the plant, the per-motor disturbance observers (and velocity
//! filters) integrated together, the correction applied continuously or sampled and held,
//! and a per-sample record with a summary of what happened (docs/experiments.md Y8-Y10).

use agon_plant::sim::{
    simulate, ControlMode, Controller, Direction, Dynamics, EventAction, EventSpec, Method,
    SimOptions, SimStatus, Trajectory,
};
use agon_plant::tendon::LEFT_WORKSPACE;
use agon_plant::{DcMotor, PlantError, StiffTendonPositioner};
use agon_synth::{
    motor_certificate, DecentralizedController, DecentralizedDesign, MotorCertificate, Reference,
    SynthError,
};
use serde::Serialize;

use crate::error::{Result, VerifyError};
use crate::setup::IntegratorKind;

/// Everything a decentralized closed-loop run needs, as typed values.
#[derive(Debug, Clone, PartialEq)]
pub struct DecentralizedSetup {
    /// The plant (its `coulomb_friction` is simulated; the controller does not know it).
    pub plant: StiffTendonPositioner,
    /// The motors (one per tendon), for the voltages.
    pub motor: DcMotor,
    /// Gains `k_p`, `k_v`, the bias `N`, the observer gains and the velocity source.
    pub design: DecentralizedDesign,
    /// The reference `q_d(t)`.
    pub reference: Reference,
    /// Initial workpiece position (m); the encoders are zeroed there.
    pub q0: [f64; 2],
    /// Initial workpiece velocity (m/s).
    pub qd0: [f64; 2],
    /// Simulated time (s).
    pub duration: f64,
    /// Output sample interval (s).
    pub output_step: f64,
    /// Integrator of the plant and the controller states.
    pub integrator: IntegratorKind,
    /// How the correction reaches the motors: [`ControlMode::Sampled`] (zero-order
    /// hold; the default period is 1e-4 s) or [`ControlMode::Continuous`].
    pub control: ControlMode,
    /// Time (s) after which the orbit error counts as settled.
    pub settle_time: f64,
    /// Tracking error (m) past which, after `settle_time`, the loop counts as lost.
    pub divergence_threshold: f64,
}

use crate::setup::DEFAULT_CONTROL_PERIOD;

impl DecentralizedSetup {
    /// The thesis rig with the Clifton motors, tracking the circle of `radius` about
    /// the origin at 5 rad/s (phase 0) from `start` at rest, for 3 s: RK4 with a step
    /// of 1e-4 s, output every 1 ms, the correction sampled every 1e-4 s, the orbit
    /// error measured after 1 s, the loop lost past 1 cm of tracking error
    /// (docs/experiments.md Y8).
    ///
    /// # Errors
    /// As [`agon_synth::Reference::circle`].
    pub fn thesis_circle(
        radius: f64,
        start: [f64; 2],
        design: DecentralizedDesign,
    ) -> Result<Self> {
        Ok(Self {
            plant: StiffTendonPositioner::thesis_rig(),
            motor: DcMotor::clifton_jdth_2250(),
            design,
            reference: Reference::circle([0.0, 0.0], radius, 5.0, 0.0)?,
            q0: start,
            qd0: [0.0; 2],
            duration: 3.0,
            output_step: 1e-3,
            integrator: IntegratorKind::Rk4 { step: 1e-4 },
            control: ControlMode::Sampled {
                period: DEFAULT_CONTROL_PERIOD,
            },
            settle_time: 1.0,
            divergence_threshold: 0.01,
        })
    }
}

/// One output sample of a decentralized run (one entry per motor in the vectors).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DecentralizedSample {
    /// Time (s).
    pub t: f64,
    /// Workpiece position `(x, y)` (m).
    pub q: [f64; 2],
    /// Workpiece velocity `(xd, yd)` (m/s).
    pub qd: [f64; 2],
    /// Reference position (m).
    pub q_ref: [f64; 2],
    /// `|q - c| - R` for a circle, else `|q - q_d|` (m).
    pub radial_error: f64,
    /// `|q - q_d|` (m).
    pub tracking_error: f64,
    /// Applied torques `T_1..T_n` (N m).
    pub torques: Vec<f64>,
    /// Tensions `f_1..f_n` (N), docs/models.md 2.1.
    pub tensions: Vec<f64>,
    /// Voltages `V_1..V_n` (V), docs/models.md 2.4.
    pub voltages: Vec<f64>,
    /// Observer estimates `Delta f_hat_1..n` (N).
    pub disturbance: Vec<f64>,
    /// The actual variations `Delta f_i = f_i - T_base,i / r` (N).
    pub disturbance_true: Vec<f64>,
    /// Each motor's Lyapunov function `V_i = z_i^T P z_i` ([`MotorCertificate`]) at
    /// the true state (NaN without a certificate).
    pub lyapunov: Vec<f64>,
}

/// What a run did, in numbers a report and a test read.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DecentralizedSummary {
    /// Whether the run reached its end time.
    pub completed: bool,
    /// How it ended, in words.
    pub end: String,
    /// When it stopped early (left the workspace or diverged), if it did.
    pub stopped_at: Option<f64>,
    /// Largest `|radial error|` (m) after `settle_time` (NaN if no sample is that late).
    pub orbit_error: f64,
    /// RMS radial error (m) after `settle_time`.
    pub orbit_error_rms: f64,
    /// Largest tracking error `|q - q_d|` (m) after `settle_time`.
    pub tracking_error: f64,
    /// Largest `|radial error|` per revolution of the circle (per 0.25 s for a set
    /// point) from `settle_time`: `(window start (s), error (m))`.
    pub orbit_error_windows: Vec<(f64, f64)>,
    /// Last window's error over the first's: above 1 the orbit error grows.
    pub orbit_growth: f64,
    /// The first time after `settle_time` the tracking error exceeded
    /// `divergence_threshold` (or the stop time of a run that stopped early).
    pub lost_at: Option<f64>,
    /// Smallest tension (N), when (s) and on which motor (1-based).
    pub min_tension: (f64, f64, usize),
    /// Smallest and largest applied torque (N m).
    pub torque_range: [f64; 2],
    /// Largest `|V_i|` (V).
    pub max_abs_voltage: f64,
    /// Samples with a voltage above the motor's limit.
    pub voltage_violations: usize,
    /// Largest relative rise of a motor's Lyapunov function between consecutive
    /// samples after `settle_time`, `max (V(t+) - V(t)) / max(V(t), tiny)`: what the
    /// coupling through the tensions does to the per-motor certificate.
    pub lyapunov_max_rise: f64,
}

/// A simulated decentralized closed loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DecentralizedRun {
    /// The per-motor certificate the record evaluates.
    #[serde(skip)]
    pub certificate: MotorCertificate,
    /// Samples on the output grid.
    pub samples: Vec<DecentralizedSample>,
    /// Summary.
    pub summary: DecentralizedSummary,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
}

/// The plant and the controller states as one ODE: `x = (q, qd, x_c)`,
/// `u = (T, Delta T)` (the torques for the plant, the correction for the observers).
struct LoopDynamics<'a> {
    model: &'a StiffTendonPositioner,
    ctrl: DecentralizedController<'a>,
}

impl Dynamics for LoopDynamics<'_> {
    fn nx(&self) -> usize {
        4 + self.ctrl.n_states()
    }

    fn nu(&self) -> usize {
        2 * self.ctrl.n_motors()
    }

    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xd: &mut [f64]) -> agon_plant::Result<()> {
        let n = self.ctrl.n_motors();
        let (q, rest) = x.split_at(2);
        let (qd, xc) = rest.split_at(2);
        let (xd_q, rest) = xd.split_at_mut(2);
        let (xd_qd, xd_c) = rest.split_at_mut(2);
        xd_q.copy_from_slice(qd);
        let plant = self.model.acceleration_into(q, qd, &u[..n], xd_qd);
        let ctrl = plant
            .map_err(SynthError::Plant)
            .and_then(|()| self.ctrl.state_rates_into(q, xc, &u[n..], xd_c));
        match ctrl {
            Ok(()) => Ok(()),
            // Leaving the workspace is an outcome: a NaN derivative stops the run,
            // the workspace event says why.
            Err(SynthError::Plant(PlantError::OutsideWorkspace { .. })) => {
                xd.fill(f64::NAN);
                Ok(())
            }
            Err(SynthError::Plant(e)) => Err(e),
            Err(_) => Err(PlantError::Numerical {
                what: "decentralized observer".into(),
                reason: "the controller states could not be advanced".into(),
            }),
        }
    }

    fn n_events(&self) -> usize {
        1
    }

    fn event_values(&self, _t: f64, x: &[f64], out: &mut [f64]) -> agon_plant::Result<()> {
        out[0] = self.model.geometry.workspace_margin(&x[..2])?;
        Ok(())
    }

    fn event_info(&self, _k: usize) -> EventSpec {
        EventSpec {
            name: LEFT_WORKSPACE.into(),
            direction: Direction::Falling,
            action: EventAction::Stop,
        }
    }
}

/// The controller's side of the loop: the command at `(t, x)`.
struct LoopController<'a> {
    ctrl: DecentralizedController<'a>,
    failure: Option<SynthError>,
}

impl Controller for LoopController<'_> {
    fn nu(&self) -> usize {
        2 * self.ctrl.n_motors()
    }

    fn control(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> agon_plant::Result<()> {
        let n = self.ctrl.n_motors();
        match self.ctrl.command_into(t, &x[..2], &x[2..4], &x[4..]) {
            Ok(()) => {
                let c = self.ctrl.command();
                u[..n].copy_from_slice(&c.torques);
                u[n..].copy_from_slice(&c.correction);
                Ok(())
            }
            Err(e) => {
                agon_synth::command_failure(e, u, &mut self.failure, "the decentralized controller")
            }
        }
    }
}

/// Simulates the decentralized controller on the stiff rig: the plant
/// `qdd = M^-1 (r W (T + tau_fric) - C qd)` (docs/models.md 2.1) and the controller
/// states (observers, filters) integrated together by the setup's integrator, the
/// torques `T = T_base + Delta T` [Y97 (3.31)] applied as the setup's control mode
/// says, and every output sample recorded with the tensions, voltages, the observers'
/// and the true tension variations and each motor's Lyapunov function
/// ([`agon_synth::MotorCertificate`]).
///
/// # Errors
/// The controller's, the model's and the simulator's errors for malformed input (a
/// start or reference outside the workspace, bad gains or options), each as its own
/// type. A run that leaves the workspace or diverges is an outcome: the summary
/// says when.
///
/// # References
/// [Y97] 3.2; docs/models.md 4.5, 7.4.
pub fn run_decentralized(setup: &DecentralizedSetup) -> Result<DecentralizedRun> {
    let model = &setup.plant;
    let p = &model.params;
    let certificate = motor_certificate(&setup.design, p.pulley_radius, p.rotor_inertia)?;
    let ctrl = DecentralizedController::new(model, setup.design, &setup.reference, &setup.q0)?;
    let mut x0: Vec<f64> = setup.q0.iter().chain(&setup.qd0).copied().collect();
    x0.extend(ctrl.initial_states());
    let dynamics = LoopDynamics {
        model,
        ctrl: ctrl.clone(),
    };
    let mut lc = LoopController {
        ctrl,
        failure: None,
    };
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
    let traj = match simulate(&dynamics, &mut lc, &x0, &opts) {
        Ok(traj) => traj,
        Err(e) => {
            return Err(lc
                .failure
                .take()
                .map_or(VerifyError::Plant(e), VerifyError::Synth))
        }
    };
    let (completed, end, stopped_at) = match &traj.status {
        SimStatus::Completed => (true, "completed".to_string(), None),
        SimStatus::StoppedByEvent { name, t, .. } => {
            (false, format!("stopped at t = {t:.4} s: {name}"), Some(*t))
        }
        SimStatus::NonFinite { t } => (
            false,
            format!("diverged at t = {t:.4} s: the state became non-finite"),
            Some(*t),
        ),
        other => (false, format!("{other:?}"), traj.t.last().copied()),
    };
    let samples = record(setup, &traj, &mut lc.ctrl, &certificate)?;
    let summary = summarize(setup, &samples, completed, end, stopped_at);
    Ok(DecentralizedRun {
        certificate,
        samples,
        summary,
        rhs_evals: traj.stats.rhs_evals,
    })
}

/// The samples of a run, up to the first one that can no longer be evaluated.
fn record(
    setup: &DecentralizedSetup,
    traj: &Trajectory,
    ctrl: &mut DecentralizedController<'_>,
    cert: &MotorCertificate,
) -> Result<Vec<DecentralizedSample>> {
    let model = &setup.plant;
    let n = ctrl.n_motors();
    let r = model.params.pulley_radius;
    let mut z = vec![0.0; cert.f.nrows()];
    let mut out = Vec::with_capacity(traj.len());
    for i in 0..traj.len() {
        let (Some(x), Some(u)) = (traj.x_at(i), traj.u_at(i)) else {
            break;
        };
        let (q, qd, xc) = (&x[..2], &x[2..4], &x[4..]);
        let torques = &u[..n];
        if x.iter().chain(u).any(|v| !v.is_finite()) || !model.geometry.contains(q) {
            break;
        }
        let t = traj.t[i];
        let Ok(qdd) = model.acceleration(q, qd, torques) else {
            break;
        };
        let tensions = model.tensions(q, qd, qdd.as_slice(), torques)?;
        let speeds = model.pulley_speeds(q, qd)?;
        // The command at this state: its base torque and the motors' references.
        if ctrl.command_into(t, q, qd, xc).is_err() {
            break;
        }
        let mut lyapunov = Vec::with_capacity(n);
        let mut disturbance_true = Vec::with_capacity(n);
        for (k, &f) in tensions.iter().enumerate() {
            disturbance_true.push(f - ctrl.command().base[k] / r);
            ctrl.motor_errors_into(k, f, xc, &mut z)?;
            lyapunov.push(cert.value(&z).map_or(f64::NAN, |v| v.v));
        }
        let rp = setup.reference.at(t);
        let tracking_error = ((q[0] - rp.q[0]).powi(2) + (q[1] - rp.q[1]).powi(2)).sqrt();
        let radial_error = match setup.reference {
            Reference::Circle { .. } => setup.reference.radial_error(q),
            _ => tracking_error,
        };
        out.push(DecentralizedSample {
            t,
            q: [q[0], q[1]],
            qd: [qd[0], qd[1]],
            q_ref: [rp.q[0], rp.q[1]],
            radial_error,
            tracking_error,
            torques: torques.to_vec(),
            voltages: torques
                .iter()
                .zip(&speeds)
                .map(|(&ti, &wi)| setup.motor.voltage(ti, wi))
                .collect(),
            tensions,
            disturbance: xc[2 * n..3 * n].to_vec(),
            disturbance_true,
            lyapunov,
        });
    }
    Ok(out)
}

fn summarize(
    setup: &DecentralizedSetup,
    samples: &[DecentralizedSample],
    completed: bool,
    end: String,
    stopped_at: Option<f64>,
) -> DecentralizedSummary {
    let settled: Vec<&DecentralizedSample> = samples
        .iter()
        .filter(|s| s.t >= setup.settle_time)
        .collect();
    let (orbit_error, orbit_error_rms, tracking_error) = if settled.is_empty() {
        (f64::NAN, f64::NAN, f64::NAN)
    } else {
        let max_r = settled
            .iter()
            .map(|s| s.radial_error.abs())
            .fold(0.0, f64::max);
        let rms = (settled.iter().map(|s| s.radial_error.powi(2)).sum::<f64>()
            / settled.len() as f64)
            .sqrt();
        let max_t = settled.iter().map(|s| s.tracking_error).fold(0.0, f64::max);
        (max_r, rms, max_t)
    };
    let window = match setup.reference {
        Reference::Circle { omega, .. } if omega != 0.0 => std::f64::consts::TAU / omega.abs(),
        _ => 0.25,
    };
    let mut windows: Vec<(f64, f64)> = Vec::new();
    for s in &settled {
        let k = ((s.t - setup.settle_time) / window).floor();
        let start = setup.settle_time + k * window;
        match windows.last_mut() {
            Some((w0, e)) if (*w0 - start).abs() < 1e-9 => *e = e.max(s.radial_error.abs()),
            _ => windows.push((start, s.radial_error.abs())),
        }
    }
    let orbit_growth = match (windows.first(), windows.last()) {
        (Some(a), Some(b)) if a.1 > 0.0 => b.1 / a.1,
        _ => f64::NAN,
    };
    let lost_at = settled
        .iter()
        .find(|s| s.tracking_error > setup.divergence_threshold)
        .map(|s| s.t)
        .or(stopped_at);
    let mut min_tension = (f64::INFINITY, f64::NAN, 0);
    let mut torque_range = [f64::INFINITY, f64::NEG_INFINITY];
    let (mut max_v, mut v_viol) = (0.0f64, 0);
    for s in samples {
        for (k, &f) in s.tensions.iter().enumerate() {
            if f < min_tension.0 {
                min_tension = (f, s.t, k + 1);
            }
        }
        for &tq in &s.torques {
            torque_range = [torque_range[0].min(tq), torque_range[1].max(tq)];
        }
        let v = s.voltages.iter().map(|v| v.abs()).fold(0.0, f64::max);
        max_v = max_v.max(v);
        if v > setup.motor.voltage_limit {
            v_viol += 1;
        }
    }
    let mut rise = 0.0f64;
    for w in settled.windows(2) {
        for (a, b) in w[0].lyapunov.iter().zip(&w[1].lyapunov) {
            if a.is_finite() && b.is_finite() {
                rise = rise.max((b - a) / a.max(1e-300));
            }
        }
    }
    DecentralizedSummary {
        completed,
        end,
        stopped_at,
        orbit_error,
        orbit_error_rms,
        tracking_error,
        orbit_error_windows: windows,
        orbit_growth,
        lost_at,
        min_tension,
        torque_range,
        max_abs_voltage: max_v,
        voltage_violations: v_viol,
        lyapunov_max_rise: rise,
    }
}
