//! Control laws behind one trait: [`ControlLaw`], its workspace, and the registry
//! that maps a design's `controller.law` to a law.
//!
//! Every law is a file in this folder implementing [`ControlLaw`]: the generalized
//! force `w(q, qd, q_d(t))` it asks of the plant, written into a caller buffer with
//! an explicit [`LawWorkspace`] (no allocation per call, as Pinocchio's model/data
//! split), its equation reference, the rows it shows in a report, and its Lyapunov
//! function with the analytic derivative along its own closed loop.
//!
//! Adding a law: a new file with a `pub(crate) const ENTRY: LawEntry`, and one line
//! in [`REGISTRY`]. Nothing else (the design parser, the closed loop and the report)
//! names a law.
//!
//! # References
//! docs/models.md 4.1-4.3; [Y97] 3.1.1; [K87]; [PP88] B. Paden, R. Panja,
//! "Globally asymptotically stable 'PD+' controller for robot manipulators",
//! *Int. J. Control* 47(6), 1697-1712, 1988.

use agon_plant::{ChainOutput, Data, NaturalSystem, Terms};
use nalgebra::{DMatrix, DVector};

use crate::error::{check_len, Result, SynthError};
use crate::gains::PdGains;
use crate::reference::{Reference, ReferencePoint};

pub mod computed_torque;
pub mod crank;
pub mod exact_linearization;
pub mod joint_pd_gravity;
pub mod pd_plus;
pub(crate) mod task;
pub mod task_pd;

pub use computed_torque::{computed_torque, ComputedTorque};
pub use crank::{crank_pd, CrankFeedback, CrankTaskMap};
pub use exact_linearization::{operational_space_torque, ExactLinearization, Resolution};
pub use joint_pd_gravity::JointPdGravity;
pub use pd_plus::{pd_plus, PdPlus};
pub use task_pd::{TaskDamping, TaskPd};

/// The laws a design can name, by their design-file value. The one registration
/// point: a new law is a new file and one line here.
pub(crate) const REGISTRY: &[LawEntry] = &[
    computed_torque::ENTRY,
    pd_plus::ENTRY,
    joint_pd_gravity::ENTRY,
    task_pd::ENTRY,
    task_pd::ENTRY_JOINT_DAMPING,
    exact_linearization::ENTRY,
    exact_linearization::ENTRY_MASS_WEIGHTED,
];

/// What a law is built from: the model it controls, the design's scalar gains and
/// the reference it will track (a law may read `q_d(0)`, as PD+ does for its
/// `M(q0)` scaling).
#[derive(Debug, Clone, Copy)]
pub struct LawSetup<'a> {
    /// The model.
    pub sys: &'a dyn NaturalSystem,
    /// Scalar gains of the error dynamics (docs/models.md 4.3).
    pub gains: &'a PdGains,
    /// The reference.
    pub reference: &'a Reference,
    /// The output map `y = h(q)` of a chain plant, for the task-space laws of
    /// [TA81] and [K87] (`None` for a plant without one; those laws then refuse).
    pub output: Option<&'a ChainOutput>,
    /// Diagonal matrix gains `K_p = diag(kp)`, `K_d = diag(kd)` in place of the scalar
    /// ones, for the laws with matrix gains ([TA81]'s `W` and `Q`, docs/experiments.md T1).
    pub diagonal: Option<&'a DiagonalGains>,
}

/// Diagonal gains of a law with matrix gains: `K_p = diag(kp)`, `K_d = diag(kd)`, each
/// in the coordinates the law feeds back (task or joint).
#[derive(Debug, Clone, PartialEq)]
pub struct DiagonalGains {
    /// The stiffness diagonal.
    pub kp: Vec<f64>,
    /// The damping diagonal.
    pub kd: Vec<f64>,
}

/// One registered law: its design-file value and how to build it.
#[derive(Clone, Copy)]
pub struct LawEntry {
    /// The value of `controller.law` in a design file, e.g. `"computed-torque"`.
    pub key: &'static str,
    /// Builds the law for a model, gains and reference.
    pub build: fn(&LawSetup<'_>) -> Result<Box<dyn ControlLaw>>,
}

impl std::fmt::Debug for LawEntry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LawEntry")
            .field("key", &self.key)
            .finish_non_exhaustive()
    }
}

/// The control law a design names (`controller.law`): a handle on a registered
/// law, parsed once by [`LawKind::from_key`] and built by [`LawKind::build`].
#[derive(Clone, Copy)]
pub struct LawKind(&'static LawEntry);

impl LawKind {
    /// The registered law with design-file value `key`, if there is one.
    pub fn from_key(key: &str) -> Option<Self> {
        REGISTRY.iter().find(|e| e.key == key).map(LawKind)
    }

    /// Its design-file value, e.g. `"computed-torque"`.
    pub fn key(&self) -> &'static str {
        self.0.key
    }

    /// The registered values in words, for an error message:
    /// `"computed-torque" or "pd-plus"`.
    pub fn expected() -> String {
        let keys: Vec<String> = REGISTRY.iter().map(|e| format!("\"{}\"", e.key)).collect();
        match keys.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
            Some((last, _)) => last.clone(),
            None => String::new(),
        }
    }

    /// Builds the law for `sys`, `gains` and `reference`.
    ///
    /// # Errors
    /// The law's own (e.g. the model's errors at `q_d(0)` for PD+).
    pub fn build(
        &self,
        sys: &dyn NaturalSystem,
        gains: &PdGains,
        reference: &Reference,
    ) -> Result<Box<dyn ControlLaw>> {
        self.build_with(sys, None, gains, None, reference)
    }

    /// As [`LawKind::build`] for a chain plant with the output map `output`, which
    /// the task-space laws ([`TaskPd`], [`ExactLinearization`]) track `y_d(t)` in.
    ///
    /// # Errors
    /// As [`LawKind::build`].
    pub fn build_for_output(
        &self,
        sys: &dyn NaturalSystem,
        output: &ChainOutput,
        gains: &PdGains,
        reference: &Reference,
    ) -> Result<Box<dyn ControlLaw>> {
        self.build_with(sys, Some(output), gains, None, reference)
    }

    fn build_with(
        &self,
        sys: &dyn NaturalSystem,
        output: Option<&ChainOutput>,
        gains: &PdGains,
        diagonal: Option<&DiagonalGains>,
        reference: &Reference,
    ) -> Result<Box<dyn ControlLaw>> {
        (self.0.build)(&LawSetup {
            sys,
            gains,
            reference,
            output,
            diagonal,
        })
    }

    /// As [`LawKind::build_for_output`] with diagonal matrix gains.
    ///
    /// # Errors
    /// As [`LawKind::build`]; a diagonal of the wrong length.
    pub fn build_for_output_diagonal(
        &self,
        sys: &dyn NaturalSystem,
        output: &ChainOutput,
        gains: &PdGains,
        diagonal: &DiagonalGains,
        reference: &Reference,
    ) -> Result<Box<dyn ControlLaw>> {
        self.build_with(sys, Some(output), gains, Some(diagonal), reference)
    }
}

impl PartialEq for LawKind {
    fn eq(&self, other: &Self) -> bool {
        self.key() == other.key()
    }
}

impl Eq for LawKind {}

impl std::fmt::Debug for LawKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("LawKind").field(&self.key()).finish()
    }
}

/// A Lyapunov function of a law's closed loop at one state: its value and its
/// time derivative along the closed loop `M qdd + C qd + g = w` (the law's `w`
/// applied exactly), from the law's analytic formula.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovValue {
    /// `V(t, q, qd) >= 0`.
    pub v: f64,
    /// `Vdot` along the closed loop (`<= 0`).
    pub vdot: f64,
}

/// A control law for a natural system (docs/models.md 1): the generalized force
/// `w` that makes the plant track a reference.
pub trait ControlLaw: std::fmt::Debug + Send + Sync {
    /// Short name, e.g. `"computed torque"`.
    fn name(&self) -> &'static str;

    /// Where its equation comes from, e.g. `"[Y97 (3.3)]"`.
    fn equation(&self) -> &'static str;

    /// Its Lyapunov function [`ControlLaw::lyapunov`] evaluates, as one line with the
    /// equation it comes from, e.g. `"V = 1/2 edot^T edot + 1/2 k_p e^T e [TA81 sec. 2]"`
    /// (a report's caption of `V` along a run).
    fn lyapunov_function(&self) -> &'static str;

    /// One line for a report: the name, anything that qualifies it, and the
    /// equation reference.
    fn label(&self) -> String {
        format!("{} {}", self.name(), self.equation())
    }

    /// Its gains as `(item, value)` rows of a report's design table.
    fn gain_rows(&self) -> Vec<(String, String)>;

    /// Number of coordinates it was built for.
    fn nq(&self) -> usize;

    /// The coordinates its reference is written in: the generalized coordinates
    /// (the default: computed torque and PD+ track `q_d(t)`) or a task space `y = h(q)`
    /// (the task-space laws of [TA81] and [K87] track `y_d(t)`). A closed loop checks
    /// the reference's dimension against it.
    fn reference_space(&self) -> crate::reference::Space {
        crate::reference::Space::Configuration
    }

    /// A workspace sized for this law (build once, reuse for every sample); the
    /// plant's part of it is made on first use. [`LawWorkspace::for_system`]
    /// builds it for a model up front.
    fn workspace(&self) -> LawWorkspace {
        LawWorkspace::new(self.nq())
    }

    /// The generalized force `w` at the state and reference point of `at`, into
    /// `w` (length `nq`).
    ///
    /// # Errors
    /// The model's errors for a bad state; wrong reference, workspace or output
    /// lengths.
    fn wrench(&self, at: &LawInput<'_>, ws: &mut LawWorkspace, w: &mut [f64]) -> Result<()>;

    /// Its Lyapunov function and that function's analytic derivative along the
    /// closed loop, at the state and reference point of `at`.
    ///
    /// # Errors
    /// As [`ControlLaw::wrench`].
    fn lyapunov(&self, at: &LawInput<'_>, ws: &mut LawWorkspace) -> Result<LyapunovValue>;
}

/// Where a law is evaluated: the model, the state `(q, qd)` and the reference
/// point `r = (q_d, qd_d, qdd_d)` at the same instant.
#[derive(Debug, Clone, Copy)]
pub struct LawInput<'a> {
    /// The model.
    pub sys: &'a dyn NaturalSystem,
    /// Generalized coordinates.
    pub q: &'a [f64],
    /// Their rates.
    pub qd: &'a [f64],
    /// The reference point.
    pub r: &'a ReferencePoint,
}

impl LawInput<'_> {
    /// Checks the workspace and the reference point against the model's `nq`
    /// (the state is checked by the model itself), and returns `nq`.
    pub(crate) fn check(&self, ws: &LawWorkspace) -> Result<usize> {
        let n = self.sys.nq();
        check_ws(n, ws)?;
        check_reference(n, self.r)?;
        Ok(n)
    }

    /// The position and velocity errors `e = q - q_d`, `edot = qd - qd_d` into
    /// `e` and `ed` (length `nq`).
    pub(crate) fn errors_into(&self, e: &mut DVector<f64>, ed: &mut DVector<f64>) {
        for i in 0..self.q.len() {
            e[i] = self.q[i] - self.r.q[i];
            ed[i] = self.qd[i] - self.r.qd[i];
        }
    }
}

/// Scratch memory for the control laws, built once per model (no allocation per
/// call): the law's own vectors and the plant's [`Data`] for `M`, `C` and `g`.
#[derive(Debug, Clone)]
pub struct LawWorkspace {
    pub(crate) terms: Terms,
    /// The model's workspace.
    pub(crate) data: Data,
    /// A copy of a state or reference vector, for a matrix product.
    pub(crate) x: DVector<f64>,
    /// The outer-loop acceleration or an error vector.
    pub(crate) v: DVector<f64>,
    /// A second error vector.
    pub(crate) u: DVector<f64>,
    /// Products, kept apart so that sums are formed in the order of the equation.
    pub(crate) p: [DVector<f64>; 4],
    /// The task-space laws' buffers (`J`, `y`, the factorizations), made on their
    /// first call for the law's `(ny, nq)` and reused after.
    pub(crate) task: Option<task::TaskBuffers>,
}

impl LawWorkspace {
    /// Buffers for a system with `nq` coordinates (a model that needs more
    /// scratch, as a serial chain, makes it on the first call).
    pub fn new(nq: usize) -> Self {
        Self::with_data(Data::new(nq))
    }

    /// Buffers for `sys`, with its [`NaturalSystem::data`].
    pub fn for_system(sys: &dyn NaturalSystem) -> Self {
        Self::with_data(sys.data())
    }

    fn with_data(data: Data) -> Self {
        let nq = data.nq();
        Self {
            data,
            terms: Terms::new(nq),
            x: DVector::zeros(nq),
            v: DVector::zeros(nq),
            u: DVector::zeros(nq),
            p: std::array::from_fn(|_| DVector::zeros(nq)),
            task: None,
        }
    }

    /// `M(q)`, `C(q, qd)` and `g(q)` into the buffers.
    pub(crate) fn eval(&mut self, at: &LawInput<'_>) -> Result<()> {
        let d = &mut self.data;
        at.sys.mass_matrix_with(d, at.q, &mut self.terms.m)?;
        at.sys
            .coriolis_matrix_with(d, at.q, at.qd, &mut self.terms.c)?;
        at.sys.gravity_with(d, at.q, &mut self.terms.g)?;
        Ok(())
    }

    /// `M(q)` alone into the buffers.
    pub(crate) fn eval_mass(&mut self, at: &LawInput<'_>) -> Result<()> {
        at.sys
            .mass_matrix_with(&mut self.data, at.q, &mut self.terms.m)?;
        Ok(())
    }
}

/// Checks a reference point's lengths and finiteness against `nq`.
pub(crate) fn check_reference(nq: usize, r: &ReferencePoint) -> Result<()> {
    check_len("reference q_d", &r.q, nq)?;
    check_len("reference qd_d", &r.qd, nq)?;
    check_len("reference qdd_d", &r.qdd, nq)
}

/// Checks that a workspace was built for `nq` coordinates.
pub(crate) fn check_ws(nq: usize, ws: &LawWorkspace) -> Result<()> {
    if ws.v.len() != nq {
        return Err(SynthError::DimensionMismatch {
            what: "LawWorkspace".into(),
            expected: format!("built for nq = {nq}"),
            got: format!("nq = {}", ws.v.len()),
        });
    }
    Ok(())
}

/// Checks an output buffer's length.
pub(crate) fn check_out(nq: usize, w: &[f64]) -> Result<()> {
    if w.len() != nq {
        return Err(SynthError::DimensionMismatch {
            what: "law output w".into(),
            expected: format!("length {nq}"),
            got: format!("length {}", w.len()),
        });
    }
    Ok(())
}

/// The design table's gains row shared by the laws with scalar PD gains.
pub(crate) fn pd_gain_row(g: &PdGains) -> (String, String) {
    (
        "gains".into(),
        format!(
            "kp = {:.6} 1/s^2, kv = {:.6} 1/s (wn = {:.4} rad/s, zeta = {:.4})",
            g.kp, g.kv, g.wn, g.zeta
        ),
    )
}

/// `M(q0)`, for gain scaling.
///
/// # Errors
/// The model's errors for a bad `q0`.
pub fn mass_matrix_at(sys: &dyn NaturalSystem, q0: &[f64]) -> Result<DMatrix<f64>> {
    let n = sys.nq();
    let mut m = DMatrix::zeros(n, n);
    sys.mass_matrix(q0, &mut m)?;
    Ok(m)
}
