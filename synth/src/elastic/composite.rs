//! The composite (slow + fast) control of the elastic-tendon rig with the optional
//! sliding-mode term [Y97 3.1.2, (3.26)-(3.29)], docs/models.md 4.4.

use agon_plant::{ElasticTendonPositioner, NaturalSystem, PlantError, StiffTendonPositioner};
use nalgebra::{DMatrix, Matrix2, Vector2};

use crate::allocation::{Allocator, Method as AllocMethod, Objective, TorqueBounds};
use crate::controller::{AllocationKind, ControllerDesign, StiffTendonController};
use crate::error::{check_positive, Result, SynthError};
use crate::gains::pd_gains;
use crate::laws::{LawInput, LawKind, LawWorkspace};
use crate::reference::{Reference, ReferencePoint};

use super::observer::ElasticObserver;

/// Gains of the fast (boundary-layer) part `T_f = -D^-1 (K_1 eta + K_2 eps etad)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FastGains {
    /// `K_1` (1/kg, the units of `A(q)`), > 0.
    pub k1: f64,
    /// `K_2` (1/sqrt(kg)), > 0.
    pub k2: f64,
}

impl FastGains {
    /// The thesis's fast gains `K_1 = 50`, `K_2 = 15` (docs/experiments.md Y5).
    pub const THESIS: Self = Self { k1: 50.0, k2: 15.0 };
}

/// The sliding-mode term `-alpha sat(s / delta)` on `s = edot + lambda e`, added to
/// the slow law's outer-loop acceleration [Y97 (3.26)-(3.29)].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SlidingMode {
    /// `lambda` (1/s), > 0.
    pub lambda: f64,
    /// `alpha` (m/s^2), > 0.
    pub alpha: f64,
    /// Boundary-layer width `delta` (m/s), > 0.
    pub delta: f64,
}

impl SlidingMode {
    /// The thesis's `lambda = 8`, `alpha = 10`, `delta = 0.05` (docs/experiments.md Y6).
    pub const THESIS: Self = Self {
        lambda: 8.0,
        alpha: 10.0,
        delta: 0.05,
    };
}

/// How the composite law obtains the fast variable's rate `etad = zd - zbard`
/// (the thesis leaves it open; docs/models.md 4.4, docs/experiments.md Y5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum EtaRate {
    /// `etad = zd - d zbar / dt`, the literal derivative of `eta = z - zbar`. `zbar` is a
    /// function of `(t, q, qd)` only (the slow law and allocation at that state), so
    /// along the motion `d zbar / dt = d_t zbar + d_q zbar qd + d_qd zbar qdd` with
    /// `qdd = W(q) z / m` from the measured tensions (docs/models.md 2.2); the code takes
    /// it as a central difference of `zbar` along that direction with a step of
    /// `1e-6` s (truncation and rounding both below 1e-9 N/s on the thesis rig). Three
    /// evaluations of the slow law per call. The default.
    Total,
    /// `etad = zd`: the boundary-layer rate with the slow variables frozen, the
    /// assumption under which 4.4's `eps^2 etadd + A eta = D T_f` is written. The
    /// neglected `zbard` then drives a steady `eta ~ -(A + K_1)^-1 K_2 eps zbard` while
    /// the tensions change along a circle.
    Frozen,
}

/// A composite controller for the elastic rig: the stiff-case law and allocation
/// (`slow`, run on the stiff limit of the rig), the fast gains and the optional
/// sliding-mode term.
#[derive(Debug, Clone, PartialEq)]
pub struct CompositeDesign {
    /// The slow (stiff-case) controller: law, gains, allocation, bounds.
    pub slow: ControllerDesign,
    /// The fast gains.
    pub fast: FastGains,
    /// The sliding-mode term, or `None` (Y5).
    pub sliding: Option<SlidingMode>,
    /// How `etad` is obtained.
    pub eta_rate: EtaRate,
}

impl CompositeDesign {
    /// The thesis's composite design (docs/experiments.md Y5, Y6): computed torque with
    /// `wn = 125.6` rad/s, `zeta = 0.707`, the bias allocation with `N = 0.05` N m
    /// (bounds `[0.005, 1.13]` N m only report violations: the bias method never
    /// clips), `K_1 = 50`, `K_2 = 15`, and with `sliding` the term
    /// `lambda = 8`, `alpha = 10`, `delta = 0.05`; `etad` by [`EtaRate::Total`].
    ///
    /// # Errors
    /// None in practice (the gains are fixed and valid); the type is that of [`pd_gains`].
    pub fn thesis(sliding: bool) -> Result<Self> {
        let law = LawKind::from_key("computed-torque").ok_or_else(|| SynthError::OutOfRange {
            what: "controller.law".into(),
            expected: "the registered law \"computed-torque\"".into(),
            got: f64::NAN,
        })?;
        Ok(Self {
            slow: ControllerDesign {
                law,
                gains: pd_gains(125.6, 0.707)?,
                allocation: AllocationKind::Bias { bias_torque: 0.05 },
                torque_bounds: [0.005, 1.13],
                bias_torque: 0.05,
            },
            fast: FastGains::THESIS,
            sliding: sliding.then_some(SlidingMode::THESIS),
            eta_rate: EtaRate::Total,
        })
    }

    /// Checks the fast gains and the sliding term (finite and positive), and that a
    /// sliding term comes with the computed-torque slow law (its Lyapunov function,
    /// [`CompositeController::lyapunov`], is written for that law's unit-mass error
    /// dynamics).
    ///
    /// # Errors
    /// [`SynthError::OutOfRange`] naming the offending gain.
    pub fn check(&self) -> Result<()> {
        check_positive("controller.fast.k1", self.fast.k1)?;
        check_positive("controller.fast.k2", self.fast.k2)?;
        if let Some(s) = &self.sliding {
            check_positive("controller.sliding.lambda", s.lambda)?;
            check_positive("controller.sliding.alpha", s.alpha)?;
            check_positive("controller.sliding.delta", s.delta)?;
            if self.slow.law.key() != "computed-torque" {
                return Err(SynthError::OutOfRange {
                    what: "controller.law".into(),
                    expected: "\"computed-torque\" with a sliding-mode term".into(),
                    got: f64::NAN,
                });
            }
        }
        Ok(())
    }
}

/// The poles of the fast (boundary-layer) loop frozen at `q`: with `T_f` of
/// [`FastGains`] the boundary layer `eps^2 etadd + A(q) eta = D T_f` becomes
///
/// ```text
/// eps^2 etadd + K_2 eps etad + (A(q) + K_1 I) eta = 0,   A(q) = W(q)^T W(q) / m + (r^2 / J) I
/// ```
///
/// ([Y97 3.1.2], docs/models.md 2.2 and 4.4), whose poles are the eigenvalues of
/// `[[0, I], [-(A + K_1 I) / eps^2, -(K_2 / eps) I]]` (`2 n`, `eps = 1 / sqrt(k)`): for each
/// eigenvalue `a_i` of `A(q)`, the roots of `eps^2 s^2 + K_2 eps s + a_i + K_1`.
/// Sorted as [`crate::linearize::poles`].
///
/// # Errors
/// A `q` outside the workspace; non-positive gains.
pub fn boundary_layer_poles(
    model: &ElasticTendonPositioner,
    fast: &FastGains,
    q: [f64; 2],
) -> Result<Vec<(f64, f64)>> {
    check_positive("controller.fast.k1", fast.k1)?;
    check_positive("controller.fast.k2", fast.k2)?;
    let w = model.geometry.structure_matrix(&q)?;
    let n = model.n_tendons();
    let p = &model.params;
    let eps = 1.0 / model.stiffness.sqrt();
    let mut a = w.transpose() * &w / p.mass;
    for i in 0..n {
        a[(i, i)] += p.pulley_radius * p.pulley_radius / p.rotor_inertia;
    }
    let mut f = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        f[(i, n + i)] = 1.0;
        f[(n + i, n + i)] = -fast.k2 / eps;
        for j in 0..n {
            let kron = if i == j { fast.k1 } else { 0.0 };
            f[(n + i, j)] = -(a[(i, j)] + kron) / (eps * eps);
        }
    }
    crate::linearize::poles("fast loop", &f)
}

/// The tensions the slow design's allocation holds the rig at, at rest at `q0`:
/// `f = T_0 / r` with `T_0` the allocation of the zero wrench at `q0`
/// (`T_0 = (I - B^+ B) N` for the bias method [Y97 (3.6)], the QP's own answer
/// otherwise). At rest `J thetadd = 0`, so these are the static tensions
/// (docs/models.md 2.1), and [`ElasticTendonPositioner::with_pretension`] with them
/// makes the elastic rig start at rest in equilibrium at `q0`.
///
/// # Errors
/// `q0` outside the workspace; the allocator's errors; [`SynthError::OutOfRange`]
/// when the zero wrench cannot be allocated within the bounds (the QP) or a
/// tension is not positive.
///
/// # Examples
/// ```
/// use agon_plant::ElasticTendonPositioner;
/// use agon_synth::{rest_pretension, CompositeDesign};
/// let stiff = ElasticTendonPositioner::thesis_rig().stiff_limit();
/// let slow = CompositeDesign::thesis(false).unwrap().slow;
/// // At the origin the bias N = 0.05 N m lies in the null space: f = N / r = 5 N each.
/// let f = rest_pretension(&stiff, &slow, &[0.0, 0.0]).unwrap();
/// assert!(f.iter().all(|fi| (fi - 5.0).abs() < 1e-12));
/// ```
///
/// # References
/// [Y97] eq. (3.6); docs/models.md 2.2, 6.4.
pub fn rest_pretension(
    stiff: &StiffTendonPositioner,
    slow: &ControllerDesign,
    q0: &[f64],
) -> Result<Vec<f64>> {
    let n = stiff.n_tendons();
    let r = stiff.params.pulley_radius;
    let [t_min, t_max] = slow.torque_bounds;
    let (method, objective) = match slow.allocation {
        AllocationKind::Bias { bias_torque } => (AllocMethod::Bias { n: bias_torque }, None),
        AllocationKind::Qp { fast, torque_ref } => (
            if fast {
                AllocMethod::Fast
            } else {
                AllocMethod::Clarabel
            },
            Some(torque_ref),
        ),
    };
    let objective = match objective.flatten() {
        Some(t) => Objective::Reference(vec![t; n]),
        None => Objective::MinNorm,
    };
    let mut alloc = Allocator::new(r, TorqueBounds::uniform(n, t_min, t_max)?, objective)?;
    let w = stiff.geometry.structure_matrix(q0)?;
    let a = alloc.allocate_with(method, &w, &[0.0, 0.0])?;
    if !matches!(method, AllocMethod::Bias { .. }) && !a.is_feasible() {
        return Err(SynthError::OutOfRange {
            what: "pretension (allocation of the zero wrench at q0)".into(),
            expected: "a feasible allocation".into(),
            got: f64::NAN,
        });
    }
    let f: Vec<f64> = a.torques.iter().map(|t| t / r).collect();
    if let Some(&bad) = f.iter().find(|v| !v.is_finite() || **v <= 0.0) {
        return Err(SynthError::OutOfRange {
            what: "pretension (allocation of the zero wrench at q0)".into(),
            expected: "positive tensions".into(),
            got: bad,
        });
    }
    Ok(f)
}

/// The composite control of the elastic rig (docs/models.md 4.4, [Y97 3.1.2]):
///
/// ```text
/// T   = T_s + T_f
/// T_s = the stiff-case law and allocation at (t, q, qd)    (docs/models.md 4.3)
///       with, optionally, -alpha sat(s / delta) added to its outer-loop acceleration:
///       w = M(q) (qdd_d - k_p e - k_v edot - alpha sat(s / delta)) + C qd,
///       s = edot + lambda e, sat componentwise               [Y97 (3.26)-(3.29)]
/// zbar: A(q) zbar = E(q, qd) qd + D T_s
///       A = W^T W / m + (r^2 / J) I,  E qd = -Wdot^T qd,  D = (r / J) I
/// eta  = z - zbar,   etad = zd - d zbar / dt  (EtaRate::Total) or zd (EtaRate::Frozen)
/// T_f  = -D^-1 (K_1 eta + K_2 eps etad),   eps = 1 / sqrt(k)
/// ```
///
/// **How `zbar` and `etad` are obtained** (the thesis leaves it open). `zbar` is the
/// quasi-steady tension of docs/models.md 2.2 for the slow torque, solved exactly at
/// every sample: by the push-through identity
/// `A^-1 y = (J / r^2) (y - W^T (m r^2 / J I_2 + W W^T)^-1 W y)`, a 2 x 2 solve for any
/// tendon count. It is the stiff model's own tension for `T_s` (docs/models.md 2.1:
/// `A f = D T + E qd` is `f = (T - J thetadd) / r` with `m qdd = W f`). `etad` is the
/// literal rate of `eta` by default ([`EtaRate::Total`]: `zbar` is a function of
/// `(t, q, qd)`, differentiated along the motion with `qdd = W z / m`), or the
/// boundary-layer rate with the slow variables frozen ([`EtaRate::Frozen`]). The tension
/// rate `zd = k edot_i`, `edot_i = -b_i^T qd + r thetad_i`, is measured from the state
/// (or, with the observer, estimated as `k (v_hat - W^T qd_hat)`, docs/models.md 2.3);
/// a slack tendon has `z_i = zd_i = 0`. docs/experiments.md Y5 gives what each choice
/// costs in orbit error.
///
/// With the law applied, the boundary layer (q frozen) is
/// `eps^2 etadd + K_2 eps etad + (A(q) + K_1) eta = 0`, a damped oscillator.
///
/// Per call nothing is allocated (the bias allocation on a four-tendon rig; see
/// [`StiffTendonController::torques_with_into`]).
///
/// # References
/// [Y97] 3.1.2, eqs. (3.26)-(3.29); docs/models.md 2.2, 4.4.
#[derive(Debug)]
pub struct CompositeController<'a> {
    model: &'a ElasticTendonPositioner,
    stiff: &'a StiffTendonPositioner,
    slow: StiffTendonController<'a>,
    reference: &'a Reference,
    point: ReferencePoint,
    design: CompositeDesign,
    eps: f64,
    ts: Vec<f64>,
    z: Vec<f64>,
    zd: Vec<f64>,
    zbar: Vec<f64>,
    eta: Vec<f64>,
    etad: Vec<f64>,
    rhs: Vec<f64>,
    tbuf: Vec<f64>,
    zbar_ahead: Vec<f64>,
    zbard: Vec<f64>,
    y: Vec<f64>,
    m: DMatrix<f64>,
    ws: LawWorkspace,
    observer: Option<ElasticObserver>,
    /// Controller calls.
    pub calls: usize,
    /// Calls whose slow wrench the allocation could not produce within the bounds
    /// (counted, never clipped silently; the bias method's violations).
    pub bound_violations: usize,
    failure: Option<SynthError>,
}

/// The composite law's Lyapunov function at one state (see
/// [`CompositeController::lyapunov`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CompositeLyapunov {
    /// Slow part `V_s`.
    pub v_slow: f64,
    /// `Vdot_s` along the reduced (stiff) closed loop.
    pub vdot_slow: f64,
    /// Boundary-layer energy `V_f`.
    pub v_fast: f64,
    /// `Vdot_f = -K_2 eps |etad|^2` along the boundary layer (`q` frozen).
    pub vdot_fast: f64,
    /// `V = V_s + V_f`.
    pub v: f64,
    /// `Vdot_s + Vdot_f`: the certified decrease of the two subsystems.
    pub vdot: f64,
    /// The term the full loop adds to `Vdot_f` that the certificate does not bound:
    /// `1/2 eta^T Adot eta = (W eta)^T (Wdot eta) / m`.
    pub vdot_fast_coupling: f64,
    /// Whether `Vdot_s <= 0` is certified here: always without a sliding term; with
    /// one, inside the boundary layer `|s_i| <= delta` for every coordinate.
    pub slow_certified: bool,
}

impl<'a> CompositeController<'a> {
    /// The composite controller for `model`, whose stiff limit is `stiff`
    /// ([`ElasticTendonPositioner::stiff_limit`], built by the caller so that the
    /// stiff-case controller can borrow it), tracking `reference`.
    ///
    /// # Errors
    /// [`SynthError::DimensionMismatch`] when `stiff` is not `model`'s stiff limit;
    /// [`CompositeDesign::check`]; [`StiffTendonController::new`]'s errors.
    pub fn new(
        model: &'a ElasticTendonPositioner,
        stiff: &'a StiffTendonPositioner,
        design: &CompositeDesign,
        reference: &'a Reference,
    ) -> Result<Self> {
        if stiff.geometry != model.geometry || stiff.params != model.params {
            return Err(SynthError::DimensionMismatch {
                what: "stiff model of the composite law".into(),
                expected: "the elastic rig's stiff limit (same geometry and parameters)".into(),
                got: "another rig".into(),
            });
        }
        design.check()?;
        let slow = StiffTendonController::new(stiff, &design.slow, reference)?;
        let n = model.n_tendons();
        Ok(Self {
            model,
            stiff,
            slow,
            reference,
            point: reference.at(0.0),
            design: design.clone(),
            eps: 1.0 / model.stiffness.sqrt(),
            ts: vec![0.0; n],
            z: vec![0.0; n],
            zd: vec![0.0; n],
            zbar: vec![0.0; n],
            eta: vec![0.0; n],
            etad: vec![0.0; n],
            rhs: vec![0.0; n],
            tbuf: vec![0.0; n],
            zbar_ahead: vec![0.0; n],
            zbard: vec![0.0; n],
            y: vec![0.0; 2 + n],
            m: DMatrix::zeros(2, 2),
            ws: LawWorkspace::for_system(stiff),
            observer: None,
            calls: 0,
            bound_violations: 0,
            failure: None,
        })
    }

    /// The same controller fed by `observer` (docs/models.md 4.6, elastic case): the law
    /// then uses the measured `q` and `z` and the estimated `qd` and `zd`. It must run
    /// as a digital controller ([`agon_plant::sim::ControlMode::Sampled`]), since the
    /// observer advances between calls.
    pub fn with_observer(mut self, observer: ElasticObserver) -> Self {
        self.observer = Some(observer);
        self
    }

    /// The observer, if any.
    pub fn observer(&self) -> Option<&ElasticObserver> {
        self.observer.as_ref()
    }

    /// The design.
    pub fn design(&self) -> &CompositeDesign {
        &self.design
    }

    /// `eps = 1 / sqrt(k)`.
    pub fn eps(&self) -> f64 {
        self.eps
    }

    /// `eta = z - zbar` (N) of the last evaluation.
    pub fn fast_variable(&self) -> &[f64] {
        &self.eta
    }

    /// `T_s` (N m) of the last evaluation.
    pub fn slow_torques(&self) -> &[f64] {
        &self.ts
    }

    /// `zbar` (N) of the last evaluation.
    pub fn quasi_steady_tensions(&self) -> &[f64] {
        &self.zbar
    }

    /// The law's or allocation's error that stopped a simulation, taken once.
    pub fn take_failure(&mut self) -> Option<SynthError> {
        self.failure.take()
    }

    /// The tensions `z` and their rates `zd` of a plant state
    /// `x = (q, theta, qd, thetad)` into the buffers: `z_i = max(0, k e_i + c edot_i)`
    /// while taut (docs/models.md 2.2), `zd_i = k edot_i` while taut, else 0.
    fn measure(&mut self, x: &[f64]) -> Result<()> {
        let n = self.model.n_tendons();
        let nq = 2 + n;
        if x.len() != 2 * nq {
            return Err(SynthError::DimensionMismatch {
                what: "elastic rig state (q, theta, qd, thetad)".into(),
                expected: format!("length {}", 2 * nq),
                got: format!("length {}", x.len()),
            });
        }
        self.model.extensions_into(&x[..nq], &mut self.z)?;
        let (k, c) = (self.model.stiffness, self.model.damping);
        let r = self.model.params.pulley_radius;
        let qd = Vector2::new(x[nq], x[nq + 1]);
        for (i, t) in self
            .model
            .geometry
            .tendons(Vector2::new(x[0], x[1]))
            .enumerate()
        {
            let e = self.z[i];
            let ed = -t.direction.dot(&qd) + r * x[nq + 2 + i];
            if e > 0.0 {
                self.z[i] = (k * e + c * ed).max(0.0);
                self.zd[i] = k * ed;
            } else {
                self.z[i] = 0.0;
                self.zd[i] = 0.0;
            }
        }
        Ok(())
    }

    /// The composite torques at time `t` for the workpiece state `(q, qd)`, tensions
    /// `z` and tension rates `zd` (measured or estimated), into `out`; returns whether
    /// the slow allocation produced its wrench within the bounds.
    ///
    /// # Errors
    /// The model's errors for a bad state; wrong lengths.
    pub fn torques_at(
        &mut self,
        t: f64,
        q: [f64; 2],
        qd: [f64; 2],
        z: &[f64],
        zd: &[f64],
        out: &mut [f64],
    ) -> Result<bool> {
        let n = self.model.n_tendons();
        for (what, v) in [
            ("z (tensions)", z),
            ("zd (tension rates)", zd),
            ("T", &*out),
        ] {
            if v.len() != n {
                return Err(SynthError::DimensionMismatch {
                    what: what.into(),
                    expected: format!("length {n}"),
                    got: format!("length {}", v.len()),
                });
            }
        }
        match self.design.eta_rate {
            EtaRate::Frozen => self.zbard.fill(0.0),
            EtaRate::Total => self.zbar_rate(t, q, qd, z)?,
        }
        let ok = self.slow_torques_at(t, q, qd)?;
        let r = self.model.params.pulley_radius;
        let d = r / self.model.params.rotor_inertia;
        let (k1, k2) = (self.design.fast.k1, self.design.fast.k2);
        for i in 0..n {
            self.eta[i] = z[i] - self.zbar[i];
            self.etad[i] = zd[i] - self.zbard[i];
            out[i] = self.ts[i] - (k1 * self.eta[i] + k2 * self.eps * self.etad[i]) / d;
        }
        Ok(ok)
    }

    /// `T_s` (with the sliding term) and `zbar` at `(t, q, qd)` into the buffers.
    fn slow_torques_at(&mut self, t: f64, q: [f64; 2], qd: [f64; 2]) -> Result<bool> {
        let mut extra = [0.0; 2];
        if let Some(sm) = self.design.sliding {
            self.reference.at_into(t, &mut self.point);
            self.stiff.mass_matrix(&q, &mut self.m)?;
            let mut a = [0.0; 2];
            for (i, ai) in a.iter_mut().enumerate() {
                let s = qd[i] - self.point.qd[i] + sm.lambda * (q[i] - self.point.q[i]);
                *ai = -sm.alpha * (s / sm.delta).clamp(-1.0, 1.0);
            }
            for (i, ei) in extra.iter_mut().enumerate() {
                *ei = self.m[(i, 0)] * a[0] + self.m[(i, 1)] * a[1];
            }
        }
        let ok = self
            .slow
            .torques_with_into(t, &q, &qd, &extra, &mut self.ts)?;
        self.quasi_steady(q, qd)?;
        Ok(ok)
    }

    /// `d zbar / dt` along `(1, qd, qdd)`, `qdd = W(q) z / m`, by a central difference
    /// with step `H = 1e-6` s, into `self.zbard` ([`EtaRate::Total`]).
    fn zbar_rate(&mut self, t: f64, q: [f64; 2], qd: [f64; 2], z: &[f64]) -> Result<()> {
        const H: f64 = 1e-6;
        let mut qdd = Vector2::zeros();
        for (tendon, zi) in self.model.geometry.tendons(Vector2::new(q[0], q[1])).zip(z) {
            qdd += tendon.direction * *zi;
        }
        qdd /= self.model.params.mass;
        let along = |h: f64| {
            (
                [q[0] + h * qd[0], q[1] + h * qd[1]],
                [qd[0] + h * qdd.x, qd[1] + h * qdd.y],
            )
        };
        let (qa, qda) = along(H);
        self.slow_torques_at(t + H, qa, qda)?;
        self.zbar_ahead.copy_from_slice(&self.zbar);
        let (qb, qdb) = along(-H);
        self.slow_torques_at(t - H, qb, qdb)?;
        for i in 0..self.zbard.len() {
            self.zbard[i] = (self.zbar_ahead[i] - self.zbar[i]) / (2.0 * H);
        }
        Ok(())
    }

    /// `zbar = A^-1 (E qd + D T_s)` by `A^-1 y = (1/c) (y - W^T (c m I + W W^T)^-1 W y)`,
    /// `c = r^2 / J`.
    fn quasi_steady(&mut self, q: [f64; 2], qd: [f64; 2]) -> Result<()> {
        let p = &self.model.params;
        let (r, j, m) = (p.pulley_radius, p.rotor_inertia, p.mass);
        let c = r * r / j;
        let (qv, qdv) = (Vector2::new(q[0], q[1]), Vector2::new(qd[0], qd[1]));
        let mut s = Matrix2::identity() * (c * m);
        let mut wy = Vector2::zeros();
        for (i, t) in self.model.geometry.tendons(qv).enumerate() {
            let b = t.direction;
            self.rhs[i] = -t.direction_rate(qdv).dot(&qdv) + (r / j) * self.ts[i];
            s += b * b.transpose();
            wy += b * self.rhs[i];
        }
        let sol = s.lu().solve(&wy).ok_or_else(|| {
            SynthError::Plant(PlantError::Numerical {
                what: "quasi-steady tensions".into(),
                reason: "c m I + W W^T is singular".into(),
            })
        })?;
        for (i, t) in self.model.geometry.tendons(qv).enumerate() {
            self.zbar[i] = (self.rhs[i] - t.direction.dot(&sol)) / c;
        }
        Ok(())
    }

    /// The composite torques at the plant state `x = (q, theta, qd, thetad)` by
    /// full-state feedback (no observer), into `out`.
    ///
    /// # Errors
    /// As [`CompositeController::torques_at`].
    pub fn torques_of_state(&mut self, t: f64, x: &[f64], out: &mut [f64]) -> Result<bool> {
        self.measure(x)?;
        let nq = 2 + self.model.n_tendons();
        let (z, zd) = (std::mem::take(&mut self.z), std::mem::take(&mut self.zd));
        let res = self.torques_at(t, [x[0], x[1]], [x[nq], x[nq + 1]], &z, &zd, out);
        (self.z, self.zd) = (z, zd);
        res
    }

    /// The composite law's Lyapunov function at the plant state `x` and time `t`,
    /// with the analytic derivatives of its two parts:
    ///
    /// ```text
    /// V_s = 1/2 |edot|^2 + 1/2 k_p' |e|^2,         k_p' = k_p + alpha lambda / delta
    /// Vdot_s = edot^T edd + k_p' e^T edot,   edd = -k_p e - k_v edot - alpha sat(s / delta)
    ///        = -(k_v + alpha / delta) |edot|^2     inside the layer |s_i| <= delta
    /// V_f = 1/2 eps^2 |etad|^2 + 1/2 eta^T (A(q) + K_1 I) eta
    /// Vdot_f = -K_2 eps |etad|^2                     (boundary layer, q frozen)
    /// ```
    ///
    /// (without a sliding term `alpha = 0`: `V_s` is the computed-torque energy and
    /// `Vdot_s = -k_v |edot|^2`). `V_s` decreases along the reduced (stiff) closed
    /// loop, certified everywhere without a sliding term and inside the boundary layer
    /// with one (outside it `Vdot_s` is returned as computed, and may be positive);
    /// `V_f` decreases along the boundary layer with `q` frozen. What is **not**
    /// certified: the full elastic loop, whose interconnection terms (`W eta` acting
    /// on the slow motion, the neglected `zbard`, and `1/2 eta^T Adot eta`, returned as
    /// [`CompositeLyapunov::vdot_fast_coupling`]) are not bounded here; Tikhonov /
    /// Saberi-Khalil arguments give stability of `V_s + V_f` only for `eps` below a
    /// bound this code does not compute.
    ///
    /// # Errors
    /// As [`CompositeController::torques_of_state`].
    ///
    /// # References
    /// [Y97] 3.1.2; docs/models.md 4.3, 4.4; A. Saberi, H. Khalil, "Quadratic-type
    /// Lyapunov functions for singularly perturbed systems", IEEE TAC 29(6), 1984.
    pub fn lyapunov(&mut self, t: f64, x: &[f64]) -> Result<CompositeLyapunov> {
        let n = self.model.n_tendons();
        let nq = 2 + n;
        let mut torques = std::mem::take(&mut self.tbuf);
        let res = self.torques_of_state(t, x, &mut torques);
        self.tbuf = torques;
        res?;
        let (q, qd) = ([x[0], x[1]], [x[nq], x[nq + 1]]);
        self.reference.at_into(t, &mut self.point);
        let at = LawInput {
            sys: self.stiff,
            q: &q,
            qd: &qd,
            r: &self.point,
        };
        let law = self.slow.law().lyapunov(&at, &mut self.ws)?;
        let (mut v_slow, mut vdot_slow, mut certified) = (law.v, law.vdot, true);
        if let Some(sm) = self.design.sliding {
            let extra_kp = sm.alpha * sm.lambda / sm.delta;
            let mut ee = 0.0;
            for i in 0..2 {
                let e = q[i] - self.point.q[i];
                let ed = qd[i] - self.point.qd[i];
                let s = ed + sm.lambda * e;
                certified &= s.abs() <= sm.delta;
                let sat = (s / sm.delta).clamp(-1.0, 1.0);
                ee += e * e;
                // edot^T (-alpha sat) + (k_p' - k_p) e^T edot on top of the law's Vdot.
                vdot_slow += -sm.alpha * ed * sat + extra_kp * e * ed;
            }
            v_slow += 0.5 * extra_kp * ee;
        }
        let p = &self.model.params;
        let c = p.pulley_radius * p.pulley_radius / p.rotor_inertia;
        let (qv, qdv) = (Vector2::new(q[0], q[1]), Vector2::new(qd[0], qd[1]));
        let (mut w_eta, mut wdot_eta) = (Vector2::zeros(), Vector2::zeros());
        let (mut eta2, mut etad2) = (0.0, 0.0);
        for (i, tnd) in self.model.geometry.tendons(qv).enumerate() {
            w_eta += tnd.direction * self.eta[i];
            wdot_eta += tnd.direction_rate(qdv) * self.eta[i];
            eta2 += self.eta[i] * self.eta[i];
            etad2 += self.etad[i] * self.etad[i];
        }
        let k1 = self.design.fast.k1;
        let v_fast = 0.5 * self.eps * self.eps * etad2
            + 0.5 * (w_eta.norm_squared() / p.mass + (c + k1) * eta2);
        let vdot_fast = -self.design.fast.k2 * self.eps * etad2;
        Ok(CompositeLyapunov {
            v_slow,
            vdot_slow,
            v_fast,
            vdot_fast,
            v: v_slow + v_fast,
            vdot: vdot_slow + vdot_fast,
            vdot_fast_coupling: w_eta.dot(&wdot_eta) / p.mass,
            slow_certified: certified,
        })
    }

    fn control_inner(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> Result<bool> {
        let Some(mut obs) = self.observer.take() else {
            return self.torques_of_state(t, x, u);
        };
        let res = (|| {
            self.measure(x)?;
            let n = self.model.n_tendons();
            obs.advance_to(t)?;
            let (q, qd_hat) = ([x[0], x[1]], obs.velocity());
            obs.tension_rates_into(q, &mut self.zd)?;
            let (z, zd) = (std::mem::take(&mut self.z), std::mem::take(&mut self.zd));
            let res = self.torques_at(t, q, qd_hat, &z, &zd, u);
            self.y[..2].copy_from_slice(&q);
            self.y[2..2 + n].copy_from_slice(&z);
            (self.z, self.zd) = (z, zd);
            let ok = res?;
            obs.hold(t, &self.y, q, u)?;
            Ok(ok)
        })();
        self.observer = Some(obs);
        res
    }
}

impl agon_plant::sim::Controller for CompositeController<'_> {
    fn nu(&self) -> usize {
        self.model.n_tendons()
    }

    /// `x = (q, theta, qd, thetad)`, the state of
    /// [`agon_plant::tendon::ElasticTendonDynamics`].
    fn control(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> agon_plant::Result<()> {
        match self.control_inner(t, x, u) {
            Ok(ok) => {
                self.calls += 1;
                if !ok && u.iter().all(|v| v.is_finite()) {
                    self.bound_violations += 1;
                }
                Ok(())
            }
            Err(e) => crate::controller::command_failure(
                e,
                u,
                &mut self.failure,
                "the composite law, its allocation or its observer",
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At the centre of the thesis rig (k = 1000 N/m, m = 0.01 kg, r = 0.01 m,
    /// J = 1e-6 kg m^2 [Y97 5.1]) the tendons run along +-x and +-y, so `W W^T = 2 I`
    /// and `A = W^T W / m + (r^2 / J) I` has eigenvalues 300 (twice) and 100 (twice);
    /// with the thesis's `K_1 = 50`, `K_2 = 15` each gives the roots of
    /// `eps^2 s^2 + 15 eps s + a + 50` (docs/models.md 4.4).
    #[test]
    fn boundary_layer_poles_at_the_centre() {
        let rig = ElasticTendonPositioner::thesis_rig();
        let p = boundary_layer_poles(&rig, &FastGains::THESIS, [0.0, 0.0]).unwrap();
        assert_eq!(p.len(), 8);
        let eps = 1.0 / 1000f64.sqrt();
        let mut want = Vec::new();
        for a in [300.0, 300.0, 100.0, 100.0] {
            let c: f64 = a + 50.0;
            let disc = 15.0f64 * 15.0 - 4.0 * c;
            assert!(disc < 0.0);
            let (re, im) = (-15.0 / (2.0 * eps), (-disc).sqrt() / (2.0 * eps));
            want.push((re, -im));
            want.push((re, im));
        }
        // Equal real parts: compare in the order of the imaginary parts.
        let by_im = |a: &(f64, f64), b: &(f64, f64)| a.1.total_cmp(&b.1);
        want.sort_by(by_im);
        let mut p = p;
        p.sort_by(by_im);
        for (got, w) in p.iter().zip(&want) {
            assert!((got.0 - w.0).abs() < 1e-8 * w.0.abs(), "{p:?} vs {want:?}");
            assert!((got.1 - w.1).abs() < 1e-8 * w.1.abs(), "{p:?} vs {want:?}");
        }
        assert!(boundary_layer_poles(&rig, &FastGains { k1: 0.0, k2: 1.0 }, [0.0, 0.0]).is_err());
    }
}
