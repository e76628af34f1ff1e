//! Decentralized control of the stiff tendon rig [Y97 3.2], docs/models.md 4.5: every
//! motor controlled on its own from its pulley angle, with a per-motor disturbance
//! observer for the tension it feels.
//!
//! The pulley angles follow from the tendon lengths, `theta_i = (l_i0 - l_i(q)) / r`
//! (docs/models.md 2.1; `l_i0 = l_i(q(0))`, the encoders zeroed at the start), and the
//! reference `q_d(t)` becomes one reference per motor through the same map:
//!
//! ```text
//! theta_d,i   = (l_i0 - l_i(q_d)) / r
//! thetad_d,i  = b_i(q_d)^T qd_d / r
//! thetadd_d,i = (b_i(q_d)^T qdd_d + bdot_i(q_d, qd_d)^T qd_d) / r
//! ```
//!
//! Motor `i` alone obeys `J thetadd_i = T_i - r f_i`. The torque is the null-space
//! base torque plus a per-motor correction,
//!
//! ```text
//! T = T_base + Delta T,      T_base = (I - B^+ B) N,  B = r W(q)                       [Y97 (3.31)]
//! Delta T_i = J (thetadd_d,i + k_p (theta_d,i - theta_i) + k_v (thetad_d,i - thetad_i)) + r Delta f_hat_i
//! ```
//!
//! where `B T_base = 0`, so the base torques alone hold the workpiece at rest with the
//! tensions `f_base = T_base / r`, and `Delta f_i = f_i - f_base,i` is the tension
//! variation the observer of [`crate::observer::decentralized`] estimates
//! [Y97 (3.37)-(3.39)]:
//!
//! ```text
//! theta_hat'  = thetad_hat + k_1 (theta - theta_hat)
//! thetad_hat' = (Delta T - r Delta f_hat) / J + k_2 (theta - theta_hat)
//! Delta f_hat' = k_3 (theta - theta_hat)
//! ```
//!
//! (the input `T - r f_base` of docs/models.md 4.5 is `Delta T`). `thetad_i` in the
//! correction is the measured pulley rate, the observer's `thetad_hat`, or the filtered
//! angle of [`crate::VelocityFilter`] ([`VelocitySource`]).
//!
//! **Where the observer lives.** Its states (and the filter's) are continuous-time
//! states of the controller, integrated with the plant by the simulator (an analog
//! observer fed the measured angles and the correction the controller applies); the
//! correction itself may be sampled and held. [`DecentralizedController`] gives the
//! command at a state and the rates of its states; the closed loop is assembled in
//! `agon_verify::decentralized_run`.

use agon_plant::tendon::{LengthFormula, TendonKinematics};
use agon_plant::{NaturalSystem, StiffTendonPositioner};
use faer::Mat;
use nalgebra::{DMatrix, Vector2};

use crate::bias_allocation::{bias_allocation_into, BiasAllocation};
use crate::error::{check_len, check_positive, Result, SynthError};
use crate::laws::LyapunovValue;
use crate::linalg::convert::to_nalgebra;
use crate::linalg::kernels::eigenvalues;
use crate::lyapunov::{lyap_t, LyapunovStatus};
use crate::observer::velocity_filter::VelocityFilter;
use crate::reference::{Reference, ReferencePoint};

/// Which pulley rate the correction `Delta T_i` uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VelocitySource {
    /// The measured rate `thetad_i = b_i^T qd / r` (a tachometer).
    Measured,
    /// The filtered angle, `thetad_hat_i = b s / (s + a) theta_i` [Y97 (4.9)-(4.13)].
    Filter(VelocityFilter),
    /// The disturbance observer's own estimate `thetad_hat_i`.
    Observer,
}

/// The gains of the decentralized controller (the same on every motor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecentralizedDesign {
    /// `k_p` (1/s^2) of each motor's error dynamics.
    pub kp: f64,
    /// `k_v` (1/s).
    pub kv: f64,
    /// The bias `N` (N m) of the base torque `(I - B^+ B) N`, the same on every motor.
    pub bias_torque: f64,
    /// Observer gains `(k_1, k_2, k_3)` ([`crate::disturbance_observer_gains`]).
    pub observer: [f64; 3],
    /// The pulley rate the correction uses.
    pub velocity: VelocitySource,
}

impl DecentralizedDesign {
    /// Checks the gains: `k_p`, `k_v` finite and positive, `N` and the observer
    /// gains finite (an unstable observer is an outcome, shown by
    /// [`motor_certificate`], not an error).
    ///
    /// # Errors
    /// [`SynthError::OutOfRange`] or [`SynthError::NonFinite`] naming the gain.
    pub fn check(&self) -> Result<()> {
        check_positive("decentralized k_p", self.kp)?;
        check_positive("decentralized k_v", self.kv)?;
        check_len("bias torque N", &[self.bias_torque], 1)?;
        check_len("observer gains (k1, k2, k3)", &self.observer, 3)
    }

    /// Controller states per motor: the observer's three, plus the filter's one.
    pub fn states_per_motor(&self) -> usize {
        match self.velocity {
            VelocitySource::Filter(_) => 4,
            _ => 3,
        }
    }
}

/// The command at one state, with what it was made from (one entry per motor).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DecentralizedCommand {
    /// `T = T_base + Delta T` (N m).
    pub torques: Vec<f64>,
    /// The correction `Delta T` (N m), the observer's input.
    pub correction: Vec<f64>,
    /// The base torque `T_base = (I - B^+ B) N` (N m).
    pub base: Vec<f64>,
    /// Pulley angle `theta_i = (l_i0 - l_i(q)) / r` (rad).
    pub theta: Vec<f64>,
    /// Measured pulley rate `b_i^T qd / r` (rad/s).
    pub thetad: Vec<f64>,
    /// The rate the correction used (rad/s), per [`VelocitySource`].
    pub thetad_used: Vec<f64>,
    /// Reference angle, rate and acceleration of each motor.
    pub theta_d: Vec<f64>,
    /// `thetad_d` (rad/s).
    pub thetad_d: Vec<f64>,
    /// `thetadd_d` (rad/s^2).
    pub thetadd_d: Vec<f64>,
    /// The observer's `Delta f_hat` (N).
    pub disturbance: Vec<f64>,
}

impl DecentralizedCommand {
    fn new(n: usize) -> Self {
        let z = vec![0.0; n];
        Self {
            torques: z.clone(),
            correction: z.clone(),
            base: z.clone(),
            theta: z.clone(),
            thetad: z.clone(),
            thetad_used: z.clone(),
            theta_d: z.clone(),
            thetad_d: z.clone(),
            thetadd_d: z.clone(),
            disturbance: z,
        }
    }
}

/// The decentralized controller of a stiff rig: the command at `(t, q, qd, x_c)` and
/// the rates of its states `x_c` (module docs). The controller state is laid out
/// by blocks of `n_t` entries: `theta_hat`, `thetad_hat`, `Delta f_hat`, and for
/// [`VelocitySource::Filter`] the filter states `xi`. Scratch memory is built once;
/// [`DecentralizedController::command_into`] allocates nothing on the 4-tendon rig.
///
/// # References
/// [Y97] 3.2, eqs. (3.31), (3.37)-(3.39); docs/models.md 4.5.
#[derive(Debug, Clone)]
pub struct DecentralizedController<'a> {
    model: &'a StiffTendonPositioner,
    reference: &'a Reference,
    design: DecentralizedDesign,
    l0: Vec<f64>,
    point: ReferencePoint,
    kin: TendonKinematics,
    b: DMatrix<f64>,
    bias: Vec<f64>,
    base: BiasAllocation,
    command: DecentralizedCommand,
}

impl<'a> DecentralizedController<'a> {
    /// The controller for `model` tracking `reference` from the initial position
    /// `q0` (which zeroes the encoders: `l_i0 = l_i(q0)`).
    ///
    /// # Errors
    /// As [`DecentralizedDesign::check`]; the model's errors for a `q0` or `q_d(0)`
    /// outside the workspace; a reference that is not planar.
    pub fn new(
        model: &'a StiffTendonPositioner,
        design: DecentralizedDesign,
        reference: &'a Reference,
        q0: &[f64],
    ) -> Result<Self> {
        design.check()?;
        check_len("q0", q0, 2)?;
        if reference.dim() != 2 {
            return Err(SynthError::DimensionMismatch {
                what: "reference of the decentralized controller".into(),
                expected: "2 (the workpiece position)".into(),
                got: reference.dim().to_string(),
            });
        }
        let point = reference.at(0.0);
        model.check_configuration(&point.q)?;
        let n = model.n_tendons();
        let l0 = model.geometry.lengths(q0)?;
        Ok(Self {
            model,
            reference,
            design,
            l0,
            point,
            kin: TendonKinematics::new(n),
            b: DMatrix::zeros(2, n),
            bias: vec![design.bias_torque; n],
            base: BiasAllocation {
                torques: Vec::with_capacity(n),
                violations: Vec::new(),
            },
            command: DecentralizedCommand::new(n),
        })
    }

    /// Number of motors.
    pub fn n_motors(&self) -> usize {
        self.l0.len()
    }

    /// Length of the controller state `x_c`.
    pub fn n_states(&self) -> usize {
        self.design.states_per_motor() * self.n_motors()
    }

    /// Its design.
    pub fn design(&self) -> &DecentralizedDesign {
        &self.design
    }

    /// The controller state at the start, at rest on `q0`: `theta(q0) = 0`, so every
    /// estimate is zero (and the filter state `xi = b theta = 0`).
    pub fn initial_states(&self) -> Vec<f64> {
        vec![0.0; self.n_states()]
    }

    /// The last command computed.
    pub fn command(&self) -> &DecentralizedCommand {
        &self.command
    }

    fn check_states(&self, xc: &[f64]) -> Result<()> {
        if xc.len() != self.n_states() {
            return Err(SynthError::DimensionMismatch {
                what: "decentralized controller state".into(),
                expected: format!("length {}", self.n_states()),
                got: format!("length {}", xc.len()),
            });
        }
        Ok(())
    }

    /// The command at time `t`, workpiece state `(q, qd)` and controller state `xc`,
    /// into [`DecentralizedController::command`] (module docs for the equations), with
    /// the pulley angles and rates of the stiff rig, `theta_i = (l_i0 - l_i(q)) / r`,
    /// `thetad_i = b_i^T qd / r`.
    ///
    /// # Errors
    /// The model's errors for a state or reference point outside the workspace;
    /// wrong lengths.
    pub fn command_into(&mut self, t: f64, q: &[f64], qd: &[f64], xc: &[f64]) -> Result<()> {
        let n = self.n_motors();
        let r = self.model.params.pulley_radius;
        self.model
            .geometry
            .kinematics_into(q, qd, LengthFormula::SqrtSum, &mut self.kin)?;
        let c = &mut self.command;
        for i in 0..n {
            c.theta[i] = (self.l0[i] - self.kin.lengths[i]) / r;
            c.thetad[i] = (self.kin.w[(0, i)] * qd[0] + self.kin.w[(1, i)] * qd[1]) / r;
        }
        self.finish_command(t, xc)
    }

    /// As [`DecentralizedController::command_into`] with measured pulley angles
    /// `theta` and rates `thetad` (an elastic rig's own coordinates, zero at the
    /// start); `q` (the workpiece position) gives only `B = r W(q)` of the base torque.
    ///
    /// # Errors
    /// As [`DecentralizedController::command_into`].
    pub fn command_with_angles_into(
        &mut self,
        t: f64,
        q: &[f64],
        theta: &[f64],
        thetad: &[f64],
        xc: &[f64],
    ) -> Result<()> {
        let n = self.n_motors();
        check_len("theta (pulley angles)", theta, n)?;
        check_len("thetad (pulley rates)", thetad, n)?;
        self.model.geometry.kinematics_into(
            q,
            &[0.0, 0.0],
            LengthFormula::SqrtSum,
            &mut self.kin,
        )?;
        self.command.theta.copy_from_slice(theta);
        self.command.thetad.copy_from_slice(thetad);
        self.finish_command(t, xc)
    }

    /// The command from the angles and rates in `self.command` and `W(q)` in
    /// `self.kin`.
    fn finish_command(&mut self, t: f64, xc: &[f64]) -> Result<()> {
        self.check_states(xc)?;
        let n = self.n_motors();
        let p = &self.model.params;
        let (r, j) = (p.pulley_radius, p.rotor_inertia);
        let g = &self.model.geometry;
        self.reference.at_into(t, &mut self.point);
        g.check_configuration(&self.point.q)?;
        let pt = &self.point;
        let (qd_d, qdd_d) = (
            Vector2::new(pt.qd[0], pt.qd[1]),
            Vector2::new(pt.qdd[0], pt.qdd[1]),
        );
        let c = &mut self.command;
        for (i, td) in g.tendons(Vector2::new(pt.q[0], pt.q[1])).enumerate() {
            c.theta_d[i] = (self.l0[i] - td.length) / r;
            c.thetad_d[i] = td.direction.dot(&qd_d) / r;
            c.thetadd_d[i] = (td.direction.dot(&qdd_d) + td.direction_rate(qd_d).dot(&qd_d)) / r;
        }
        for i in 0..n {
            c.thetad_used[i] = match self.design.velocity {
                VelocitySource::Measured => c.thetad[i],
                VelocitySource::Observer => xc[n + i],
                VelocitySource::Filter(f) => f.estimate(c.theta[i], xc[3 * n + i]),
            };
        }
        // T_base = B^+ 0 + (I - B^+ B) N with B = r W(q) [Y97 (3.31)].
        self.b.copy_from(&self.kin.w);
        self.b *= r;
        bias_allocation_into(&self.b, &[0.0, 0.0], &self.bias, None, &mut self.base)?;
        let (kp, kv) = (self.design.kp, self.design.kv);
        for i in 0..n {
            let df_hat = xc[2 * n + i];
            let dt = j
                * (c.thetadd_d[i]
                    + kp * (c.theta_d[i] - c.theta[i])
                    + kv * (c.thetad_d[i] - c.thetad_used[i]))
                + r * df_hat;
            c.base[i] = self.base.torques[i];
            c.correction[i] = dt;
            c.torques[i] = c.base[i] + dt;
            c.disturbance[i] = df_hat;
        }
        Ok(())
    }

    /// The rates of the controller state at position `q` (the measured angles),
    /// state `xc` and applied correction `correction` (the observer's input), into
    /// `out` (length [`DecentralizedController::n_states`]). Allocates nothing.
    ///
    /// # Errors
    /// The model's errors for a `q` outside the workspace; wrong lengths.
    pub fn state_rates_into(
        &self,
        q: &[f64],
        xc: &[f64],
        correction: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        self.model.check_configuration(q)?;
        let r = self.model.params.pulley_radius;
        let tendons = self.model.geometry.tendons(Vector2::new(q[0], q[1]));
        let l0 = &self.l0;
        self.rates(
            tendons.enumerate().map(|(i, t)| (l0[i] - t.length) / r),
            xc,
            correction,
            out,
        )
    }

    /// As [`DecentralizedController::state_rates_into`] with measured pulley angles
    /// `theta`.
    ///
    /// # Errors
    /// Wrong lengths.
    pub fn state_rates_with_angles_into(
        &self,
        theta: &[f64],
        xc: &[f64],
        correction: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        check_len("theta (pulley angles)", theta, self.n_motors())?;
        self.rates(theta.iter().copied(), xc, correction, out)
    }

    fn rates(
        &self,
        angles: impl Iterator<Item = f64>,
        xc: &[f64],
        correction: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        self.check_states(xc)?;
        let n = self.n_motors();
        if correction.len() != n || out.len() != xc.len() {
            return Err(SynthError::DimensionMismatch {
                what: "correction or state-rate buffer".into(),
                expected: format!("{n} and {}", xc.len()),
                got: format!("{} and {}", correction.len(), out.len()),
            });
        }
        let p = &self.model.params;
        let (r, j) = (p.pulley_radius, p.rotor_inertia);
        let [k1, k2, k3] = self.design.observer;
        for (i, theta) in angles.enumerate().take(n) {
            let innov = theta - xc[i];
            out[i] = xc[n + i] + k1 * innov;
            out[n + i] = (correction[i] - r * xc[2 * n + i]) / j + k2 * innov;
            out[2 * n + i] = k3 * innov;
            if let VelocitySource::Filter(f) = self.design.velocity {
                out[3 * n + i] = f.rate(theta, xc[3 * n + i]);
            }
        }
        Ok(())
    }

    /// The error coordinates `z` of motor `i` for [`MotorCertificate::value`], from
    /// the last command (computed at the same state), the state `xc` and the
    /// tendon's actual tension `f_i`: `z = (e, edot[, eps], e_1, e_2, e_3)` with
    /// `e = theta - theta_d`, `edot = thetad - thetad_d`, `eps = vhat - thetad_d`
    /// (filter only), and the observer errors `e_1 = theta - theta_hat`,
    /// `e_2 = thetad - thetad_hat`, `e_3 = Delta f - Delta f_hat` with
    /// `Delta f = f_i - T_base,i / r`.
    ///
    /// # Errors
    /// [`SynthError::DimensionMismatch`] for a motor index, state or output of the
    /// wrong size.
    pub fn motor_errors_into(
        &self,
        i: usize,
        tension: f64,
        xc: &[f64],
        z: &mut [f64],
    ) -> Result<()> {
        self.check_states(xc)?;
        let n = self.n_motors();
        let filtered = matches!(self.design.velocity, VelocitySource::Filter(_));
        let nz = if filtered { 6 } else { 5 };
        if i >= n || z.len() != nz {
            return Err(SynthError::DimensionMismatch {
                what: "motor index or error buffer".into(),
                expected: format!("index < {n}, length {nz}"),
                got: format!("index {i}, length {}", z.len()),
            });
        }
        let c = &self.command;
        let r = self.model.params.pulley_radius;
        z[0] = c.theta[i] - c.theta_d[i];
        z[1] = c.thetad[i] - c.thetad_d[i];
        let k = if filtered {
            z[2] = c.thetad_used[i] - c.thetad_d[i];
            3
        } else {
            2
        };
        z[k] = c.theta[i] - xc[i];
        z[k + 1] = c.thetad[i] - xc[n + i];
        z[k + 2] = (tension - c.base[i] / r) - xc[2 * n + i];
        Ok(())
    }
}

/// A Lyapunov function of one motor's error dynamics under the decentralized law, in
/// the coordinates of [`DecentralizedController::motor_errors_into`].
///
/// With the tension variation `Delta f_i` constant (the observer's model), motor `i`
/// alone is the cascade
///
/// ```text
/// edd  = -k_p e - k_v edot_used - (r/J) e_3,           ê' = (A - L C) ê,   ê = (e_1, e_2, e_3)
/// edot_used = edot (measured),  edot - e_2 (observer),  eps (filter: eps' = b edot - a eps)
/// ```
///
/// a linear system `z' = F z`. When `F` is Hurwitz, `P` solves `F^T P + P F = -I` and
///
/// ```text
/// V = z^T P z,       Vdot = -z^T z < 0   (z != 0)
/// ```
///
/// **What it does not cover.** The coupling through the tensions: `Delta f_i` is set by
/// the other motors and the workpiece (it moves with `q` and with every torque), so
/// `e_3' = Delta fdot_i != 0` and `Vdot` gains `2 z^T P (0, .., Delta fdot_i)`; the base
/// torque's null space turns with `W(q)`; pulley friction; and, for the filter, the
/// forcing `(b - a) thetad_d - thetadd_d` of `eps` on a moving reference (zero for a set
/// point with any `a`, `b`). A run checks the function along the true motion
/// (`agon_verify::decentralized_run`).
///
/// # References
/// [Y97] 3.2, eqs. (3.37)-(3.39); docs/models.md 4.5, 4.6.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorCertificate {
    /// `F` (5 x 5, or 6 x 6 with the filter).
    pub f: DMatrix<f64>,
    /// Eigenvalues of `F`, `(re, im)`.
    pub eigenvalues: Vec<(f64, f64)>,
    /// Whether every eigenvalue has a negative real part.
    pub hurwitz: bool,
    /// `P` of `F^T P + P F = -I` when `F` is Hurwitz.
    pub p: Option<DMatrix<f64>>,
    /// The Lyapunov equation's relative residual (NaN without `P`).
    pub residual: f64,
}

impl MotorCertificate {
    /// `V = z^T P z` and `Vdot = -z^T z` along the decoupled error dynamics, or
    /// `None` without `P` (or for a `z` of the wrong length).
    pub fn value(&self, z: &[f64]) -> Option<LyapunovValue> {
        let p = self.p.as_ref()?;
        if z.len() != p.nrows() {
            return None;
        }
        let (mut v, mut zz) = (0.0, 0.0);
        for a in 0..z.len() {
            zz += z[a] * z[a];
            for b in 0..z.len() {
                v += z[a] * p[(a, b)] * z[b];
            }
        }
        Some(LyapunovValue { v, vdot: -zz })
    }
}

/// The error matrix `F` of one motor and its Lyapunov function (see
/// [`MotorCertificate`]) for a rig with pulley radius `r` and rotor inertia `j`.
///
/// # Errors
/// As [`DecentralizedDesign::check`]; `r`, `j` not finite and positive; an eigenvalue
/// or Lyapunov solver failure.
///
/// # Examples
/// ```
/// use agon_synth::decentralized::{motor_certificate, DecentralizedDesign, VelocitySource};
/// // Y8's gains and the thesis observer (poles -20, -30, -50), r = 0.01, J = 1e-6.
/// let d = DecentralizedDesign { kp: 15775.36, kv: 177.6, bias_torque: 0.05,
///     observer: [100.0, 3100.0, -3.0], velocity: VelocitySource::Measured };
/// let c = motor_certificate(&d, 0.01, 1e-6).unwrap();
/// assert!(c.hurwitz && c.p.is_some());
/// ```
///
/// # References
/// [Y97] 3.2; docs/models.md 4.5.
pub fn motor_certificate(design: &DecentralizedDesign, r: f64, j: f64) -> Result<MotorCertificate> {
    design.check()?;
    check_positive("r", r)?;
    check_positive("J", j)?;
    let (kp, kv) = (design.kp, design.kv);
    let [k1, k2, k3] = design.observer;
    let rj = r / j;
    let filter = match design.velocity {
        VelocitySource::Filter(f) => Some(f),
        _ => None,
    };
    let nz = if filter.is_some() { 6 } else { 5 };
    let o = nz - 3; // first observer-error index
    let mut f = Mat::<f64>::zeros(nz, nz);
    f[(0, 1)] = 1.0;
    f[(1, 0)] = -kp;
    match (design.velocity, filter) {
        (_, Some(fl)) => {
            f[(1, 2)] = -kv;
            f[(2, 1)] = fl.b;
            f[(2, 2)] = -fl.a;
        }
        (VelocitySource::Observer, _) => {
            f[(1, 1)] = -kv;
            f[(1, o + 1)] = kv;
        }
        _ => f[(1, 1)] = -kv,
    }
    f[(1, o + 2)] = -rj;
    // A - L C on (e_1, e_2, e_3).
    f[(o, o)] = -k1;
    f[(o, o + 1)] = 1.0;
    f[(o + 1, o)] = -k2;
    f[(o + 1, o + 2)] = -rj;
    f[(o + 2, o)] = -k3;
    let eig = eigenvalues("decentralized motor error matrix", f.as_ref())?;
    let hurwitz = eig.iter().all(|z| z.re < 0.0);
    let (p, residual) = if hurwitz {
        let s = lyap_t(f.as_ref(), Mat::<f64>::identity(nz, nz).as_ref())?;
        if s.status == LyapunovStatus::Ok {
            (Some(to_nalgebra(s.x.as_ref())), s.residual)
        } else {
            (None, f64::NAN)
        }
    } else {
        (None, f64::NAN)
    };
    Ok(MotorCertificate {
        f: to_nalgebra(f.as_ref()),
        eigenvalues: eig.iter().map(|z| (z.re, z.im)).collect(),
        hurwitz,
        p,
        residual,
    })
}
