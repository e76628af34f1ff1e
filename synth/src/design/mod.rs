//! The TOML design-file format: the plant, the motor, the controller, the
//! reference and the simulation of one design.
//!
//! Every table rejects unknown keys; type errors and non-physical values name
//! the file, the key and its line. See the README for a complete example; the
//! thesis rig is `designs/thesis-rig.toml` and [`Design::thesis_rig`].

use std::path::{Path, PathBuf};

use agon_plant::chain::{self, FramePointMap, Joint, Link, Ta81TaskMap};
use agon_plant::{
    DcMotor, ElasticTendonPositioner, NaturalSystem, OutputMap, PlantError, SerialChain,
    StiffTendonPositioner, TendonGeometry, TendonParams,
};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};
use serde::Deserialize;
use thiserror::Error;

use crate::bias_allocation::bias_allocation;
use crate::gains::{pd_gains, PdGains};

mod spans;
use crate::trajectory::Trajectory;
use spans::{line_of, KeyIndex};

/// A design file that could not be used: the file, the key, its line and why.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{file}{}: {key}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct DesignError {
    /// The design file (or `<built-in>`).
    pub file: String,
    /// 1-based line of the offending key, when known.
    pub line: Option<usize>,
    /// Dotted key path, e.g. `plant.mass`.
    pub key: String,
    /// What is wrong and what was expected.
    pub message: String,
}

/// `[[plant.links]]`: one joint of a serial chain and the link it carries.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LinkSpec {
    /// Joint name (default `joint<k>`).
    pub name: Option<String>,
    /// `revolute` or `prismatic`.
    pub joint: String,
    /// Joint axis in the parent link's frame (3 numbers, not zero).
    pub axis: Vec<f64>,
    /// Joint placement: translation from the parent link's frame (m), default zero.
    pub origin: Option<Vec<f64>>,
    /// Joint placement: rotation roll, pitch, yaw (rad), as in URDF, default zero.
    pub rpy: Option<Vec<f64>>,
    /// Link mass (kg, >= 0).
    pub mass: f64,
    /// Centre of mass in the link frame (m), default the link origin.
    pub com: Option<Vec<f64>>,
    /// Inertia about the COM in the link frame: `[ixx, iyy, izz, ixy, ixz, iyz]`
    /// (kg m^2), default zero.
    pub inertia: Option<Vec<f64>>,
}

/// `[plant]`: a preset, optionally with parameters overridden, or explicit parameters.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// Base preset: `thesis-rig`, `thesis-rig-elastic`, `ta81-arm`, `planar-2link`.
    pub preset: Option<String>,
    /// `tendon-stiff`, `tendon-elastic` or `chain` (implied by a preset or `urdf`).
    pub kind: Option<String>,
    /// Chains: a URDF file, relative to the design file.
    pub urdf: Option<String>,
    /// Chains: gravity (m/s^2, world frame), default `(0, 0, -9.8)`.
    pub gravity: Option<Vec<f64>>,
    /// Chains: the output point on the last link (its frame, m), default its origin.
    pub tip: Option<Vec<f64>>,
    /// Chains: explicit joints and links, base first.
    pub links: Option<Vec<LinkSpec>>,
    /// Passage points `[[x, y], ...]` (m), at least 3, enclosing the workspace.
    pub passage_points: Option<Vec<Vec<f64>>>,
    /// Workpiece mass (kg).
    pub mass: Option<f64>,
    /// Pulley radius (m).
    pub pulley_radius: Option<f64>,
    /// Rotor inertia (kg m^2).
    pub rotor_inertia: Option<f64>,
    /// Coulomb friction at each pulley rim (N).
    pub coulomb_friction: Option<f64>,
    /// Elastic tendons: stiffness k (N/m).
    pub tendon_stiffness: Option<f64>,
    /// Elastic tendons: damping while taut (N s/m).
    pub tendon_damping: Option<f64>,
    /// Elastic tendons: tensions (N) at the initial state, at rest; the free
    /// lengths are chosen so that `e_i = f_i / k` there (MODELS.md 2.2).
    pub pretension: Option<Vec<f64>>,
}

/// `[motor]`: DC motor constants (MODELS.md 2.4).
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    /// Armature resistance (ohm).
    pub resistance: Option<f64>,
    /// Torque constant (N m/A).
    pub torque_constant: Option<f64>,
    /// Back-EMF constant (V s/rad).
    pub back_emf_constant: Option<f64>,
    /// Supply voltage limit (V).
    pub voltage_limit: Option<f64>,
}

/// `[controller]`.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// `computed-torque` or `pd-plus`.
    pub law: Option<String>,
    /// Natural frequency (rad/s) of the error dynamics.
    pub wn: Option<f64>,
    /// Damping ratio.
    pub zeta: Option<f64>,
    /// Position gain (1/s^2), instead of `wn`/`zeta`.
    pub kp: Option<f64>,
    /// Velocity gain (1/s), instead of `wn`/`zeta`.
    pub kv: Option<f64>,
    /// Torque allocation: `clarabel` (the bounded minimum-norm QP, MODELS.md 4.3),
    /// `fast` (the same QP solved exactly for 4 tendons) or `bias` (the thesis's
    /// closed form [Y97 (3.6)]).
    pub allocation: Option<String>,
    /// Bias torque N (N m) of the `bias` allocation; also the baseline the report
    /// compares a QP allocation with.
    pub bias_torque: Option<f64>,
    /// QP allocations: minimize `|T - T_ref|^2` with this `T_ref` (N m) for every
    /// motor; absent: minimize `|T|^2`.
    pub torque_ref: Option<f64>,
    /// Smallest torque a motor may give (N m): tendons must stay taut.
    pub torque_min: Option<f64>,
    /// Largest torque a motor may give (N m).
    pub torque_max: Option<f64>,
}

/// `[trajectory]`.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySpec {
    /// `circle` or `set-point`.
    pub kind: Option<String>,
    /// Circle centre (m).
    pub center: Option<Vec<f64>>,
    /// Circle radius (m).
    pub radius: Option<f64>,
    /// Angular rate (rad/s).
    pub omega: Option<f64>,
    /// Phase at t = 0 (rad).
    pub phase: Option<f64>,
    /// Set-point target.
    pub target: Option<Vec<f64>>,
}

/// `[initial]`: the initial state of the plant.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Initial position (defaults to the reference at t = 0).
    pub q: Option<Vec<f64>>,
    /// Initial velocity (defaults to rest).
    pub qd: Option<Vec<f64>>,
}

/// `[simulation]`.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Simulated time (s).
    pub duration: Option<f64>,
    /// `rk4` or `dopri5`.
    pub method: Option<String>,
    /// RK4 step (s).
    pub step: Option<f64>,
    /// Output sample interval (s).
    pub output_step: Option<f64>,
    /// DOPRI5 relative tolerance.
    pub rtol: Option<f64>,
    /// DOPRI5 absolute tolerance.
    pub atol: Option<f64>,
}

/// `[workspace]`: the wrench set of the wrench-feasible workspace map.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceSpec {
    /// `box`, `disk` or `trajectory` (the forces `m qdd_d(t)` the reference needs).
    pub wrench: Option<String>,
    /// Box: `[fx_min, fx_max]` (N).
    pub fx: Option<Vec<f64>>,
    /// Box: `[fy_min, fy_max]` (N).
    pub fy: Option<Vec<f64>>,
    /// Disk: centre (N).
    pub center: Option<Vec<f64>>,
    /// Disk: radius (N).
    pub radius: Option<f64>,
    /// Grid points per axis over the workspace's bounding box.
    pub grid: Option<usize>,
}

/// The raw contents of a design file.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DesignFile {
    /// Short name, used in report titles.
    pub name: Option<String>,
    /// One-paragraph description.
    pub description: Option<String>,
    /// `[plant]`.
    #[serde(default)]
    pub plant: PlantSpec,
    /// `[motor]`.
    #[serde(default)]
    pub motor: MotorSpec,
    /// `[controller]`.
    #[serde(default)]
    pub controller: ControllerSpec,
    /// `[trajectory]`.
    #[serde(default)]
    pub trajectory: TrajectorySpec,
    /// `[initial]`.
    #[serde(default)]
    pub initial: InitialSpec,
    /// `[simulation]`.
    #[serde(default)]
    pub simulation: SimulationSpec,
    /// `[workspace]`.
    #[serde(default)]
    pub workspace: WorkspaceSpec,
}

/// A checked wrench-feasible-workspace request.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceDesign {
    /// The net forces every grid point must be able to produce.
    pub wrench: crate::workspace_map::WrenchSet,
    /// Grid points per axis.
    pub grid: usize,
}

/// The plant a design describes.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum PlantModel {
    /// Inextensible tendons (MODELS.md 2.1).
    TendonStiff(StiffTendonPositioner),
    /// Elastic tendons with slack (MODELS.md 2.2).
    TendonElastic(ElasticTendonPositioner),
    /// A serial chain with its output map (MODELS.md 3).
    Chain {
        /// The chain.
        chain: SerialChain,
        /// Its output map.
        output: ChainOutput,
    },
}

/// The output map of a chain plant.
#[derive(Debug, Clone, PartialEq)]
pub enum ChainOutput {
    /// `(x, y, z, phi_4)` of the [TA81] arm (MODELS.md 3).
    Ta81(Ta81TaskMap),
    /// Position of a point on the last link.
    Point(FramePointMap),
}

impl OutputMap for ChainOutput {
    fn ny(&self) -> usize {
        match self {
            Self::Ta81(h) => h.ny(),
            Self::Point(h) => h.ny(),
        }
    }
    fn nq_out(&self) -> usize {
        match self {
            Self::Ta81(h) => h.nq_out(),
            Self::Point(h) => h.nq_out(),
        }
    }
    fn output(&self, q: &[f64], y: &mut DVector<f64>) -> agon_plant::Result<()> {
        match self {
            Self::Ta81(h) => h.output(q, y),
            Self::Point(h) => h.output(q, y),
        }
    }
    fn jacobian(&self, q: &[f64], j: &mut DMatrix<f64>) -> agon_plant::Result<()> {
        match self {
            Self::Ta81(h) => h.jacobian(q, j),
            Self::Point(h) => h.jacobian(q, j),
        }
    }
    fn jacobian_dot_qd(
        &self,
        q: &[f64],
        qd: &[f64],
        out: &mut DVector<f64>,
    ) -> agon_plant::Result<()> {
        match self {
            Self::Ta81(h) => h.jacobian_dot_qd(q, qd, out),
            Self::Point(h) => h.jacobian_dot_qd(q, qd, out),
        }
    }
}

impl PlantModel {
    /// The passage points and workspace of a tendon rig.
    pub fn tendon_geometry(&self) -> Option<&TendonGeometry> {
        match self {
            Self::TendonStiff(p) => Some(&p.geometry),
            Self::TendonElastic(p) => Some(&p.geometry),
            Self::Chain { .. } => None,
        }
    }

    /// The dynamics.
    pub fn system(&self) -> &dyn NaturalSystem {
        match self {
            Self::TendonStiff(p) => p,
            Self::TendonElastic(p) => p,
            Self::Chain { chain, .. } => chain,
        }
    }

    /// The output map.
    pub fn output(&self) -> &dyn OutputMap {
        match self {
            Self::TendonStiff(p) => p,
            Self::TendonElastic(p) => p,
            Self::Chain { output, .. } => output,
        }
    }

    /// Number of actuators: motors of a tendon rig, joints of a chain.
    pub fn n_actuators(&self) -> usize {
        match self {
            Self::TendonStiff(p) => p.n_tendons(),
            Self::TendonElastic(p) => p.n_tendons(),
            Self::Chain { chain, .. } => chain.nq(),
        }
    }
}

/// Control law of a design.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LawKind {
    /// [`crate::computed_torque`].
    ComputedTorque,
    /// [`crate::pd_plus`] with `K = M(q0) k`.
    PdPlus,
}

/// Torque allocation of a design.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum AllocationKind {
    /// [`crate::bias_allocation`] with the bias torque N (N m) for every motor.
    Bias {
        /// N (N m).
        bias_torque: f64,
    },
    /// The bounded QP [`crate::Allocator`] (MODELS.md 4.3), solved by Clarabel
    /// (`fast = false`) or by the exact 4-tendon active-set method (`fast = true`).
    Qp {
        /// Use the 4-tendon fast path.
        fast: bool,
        /// `T_ref` of `|T - T_ref|^2`, or `None` for `|T|^2`.
        torque_ref: Option<f64>,
    },
}

/// A checked controller.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerDesign {
    /// The law.
    pub law: LawKind,
    /// Its gains.
    pub gains: PdGains,
    /// The allocation.
    pub allocation: AllocationKind,
    /// Torque bounds `[T_min, T_max]` (N m) the allocation must respect.
    pub torque_bounds: [f64; 2],
    /// The bias torque N of the thesis's method, the baseline a report compares with.
    pub bias_torque: f64,
}

/// Integrator of a design's simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegratorKind {
    /// Fixed-step RK4 with step `h` (s).
    Rk4 {
        /// Step (s).
        step: f64,
    },
    /// Adaptive Dormand-Prince 5(4).
    Dopri5 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
}

/// A checked simulation setup.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationDesign {
    /// Simulated time (s).
    pub duration: f64,
    /// Output sample interval (s).
    pub output_step: f64,
    /// Integrator.
    pub integrator: IntegratorKind,
}

/// A checked design: every value validated for shape, finiteness and physical sense.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Where it came from (a path or `<built-in>`).
    pub source: String,
    /// Name.
    pub name: String,
    /// Description.
    pub description: String,
    /// The plant.
    pub plant: PlantModel,
    /// The motors (one per tendon).
    pub motor: DcMotor,
    /// The controller.
    pub controller: ControllerDesign,
    /// The reference.
    pub trajectory: Trajectory,
    /// Initial position.
    pub q0: Vec<f64>,
    /// Initial velocity.
    pub qd0: Vec<f64>,
    /// Simulation.
    pub simulation: SimulationDesign,
    /// The wrench-feasible workspace request.
    pub workspace: WorkspaceDesign,
    /// The raw file, for reference in reports.
    pub raw: DesignFile,
    /// Directory that relative paths in the file are resolved against.
    pub base_dir: PathBuf,
}

/// The built-in default design: `designs/thesis-rig.toml`, compiled in.
pub const THESIS_RIG_TOML: &str = include_str!("../../../designs/thesis-rig.toml");

impl Design {
    /// The built-in default: the thesis rig, stiff tendons, computed torque with
    /// the thesis's gains tracking the 4 cm circle at 5 rad/s (EXPERIMENTS.md Y1).
    ///
    /// # Errors
    /// Never in practice (the file is tested); a [`DesignError`] if it were broken.
    pub fn thesis_rig() -> Result<Self, DesignError> {
        Self::from_toml_str(THESIS_RIG_TOML, "<built-in thesis-rig>", Path::new("."))
    }

    /// Reads and checks a design file.
    ///
    /// # Errors
    /// A [`DesignError`] naming the file, key, line and what was expected.
    pub fn from_file(path: &Path) -> Result<Self, DesignError> {
        let text = std::fs::read_to_string(path).map_err(|e| DesignError {
            file: path.display().to_string(),
            line: None,
            key: "(file)".into(),
            message: format!("cannot read: {}", io_cause(&e)),
        })?;
        let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        Self::from_toml_str(&text, &path.display().to_string(), &base)
    }

    /// Parses and checks design-file text; `file` names it in errors. A leading
    /// UTF-8 byte-order mark is skipped.
    ///
    /// # Errors
    /// A [`DesignError`] naming the file, key, line and what was expected.
    pub fn from_toml_str(text: &str, file: &str, base_dir: &Path) -> Result<Self, DesignError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let keys = KeyIndex::new(text);
        let raw: DesignFile =
            toml::from_str(text).map_err(|e| toml_error(text, file, &keys, &e))?;
        let ctx = Ctx { file, keys };
        build(raw, &ctx, base_dir)
    }

    /// Number of actuators (motors of a tendon rig, joints of a chain).
    pub fn n_motors(&self) -> usize {
        self.plant.n_actuators()
    }
}

/// An I/O error's cause once, without the "(os error N)" suffix.
pub(crate) fn io_cause(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.find(" (os error") {
        Some(i) => s[..i].to_string(),
        None => s,
    }
}

/// A TOML syntax or type error as a [`DesignError`]. Type errors are placed at the
/// innermost key whose value holds the error's position. A syntax error is placed
/// at the parser's position, except for an array that is never closed, which the
/// parser notices only at the next key: that is blamed on the line where the
/// array opened.
fn toml_error(text: &str, file: &str, keys: &KeyIndex, e: &toml::de::Error) -> DesignError {
    let start = e.span().map(|s| s.start);
    if let Some((key, line)) = start.and_then(|at| keys.key_at(at)) {
        return DesignError {
            file: file.to_string(),
            line: Some(line),
            key: key.to_string(),
            message: e.message().trim().to_string(),
        };
    }
    if let Some((line, key)) = start.and_then(|at| unclosed_array(text, at)) {
        return DesignError {
            file: file.to_string(),
            line: Some(line),
            key,
            message: "array opened here is not closed: expected `]`".into(),
        };
    }
    DesignError {
        file: file.to_string(),
        line: start.map(|s| line_of(text, s)),
        key: key_at(text, start),
        message: e.message().trim().to_string(),
    }
}

/// If a `key = [` before byte `at` opens an array that no `]` closes before `at`,
/// its line and dotted key.
fn unclosed_array(text: &str, at: usize) -> Option<(usize, String)> {
    let before = &text[..at.min(text.len())];
    let mut depth = 0i32;
    let mut opened: Option<usize> = None;
    let mut in_str = false;
    let mut in_comment = false;
    let mut line_start = true;
    let bytes = before.as_bytes();
    for (i, &c) in bytes.iter().enumerate() {
        if in_comment {
            if c == b'\n' {
                in_comment = false;
                line_start = true;
            }
            continue;
        }
        if in_str {
            if c == b'"' {
                in_str = false;
            }
            continue;
        }
        match c {
            b'#' => in_comment = true,
            b'"' => in_str = true,
            // A table header at the start of a line is not an array.
            b'[' if line_start && depth == 0 => {}
            b'[' => {
                if depth == 0 {
                    opened = Some(i);
                }
                depth += 1;
            }
            b']' if depth > 0 => depth -= 1,
            _ => {}
        }
        if c == b'\n' {
            line_start = true;
        } else if !c.is_ascii_whitespace() {
            line_start = false;
        }
    }
    let o = opened.filter(|_| depth > 0)?;
    Some((line_of(text, o), key_at(text, Some(o))))
}

struct Ctx<'a> {
    file: &'a str,
    keys: KeyIndex,
}

impl Ctx<'_> {
    /// An error at `table.key`: at the key's own line when it is written, else at
    /// the nearest written enclosing key or table.
    fn err(&self, table: &str, key: &str, message: impl Into<String>) -> DesignError {
        let path = if table.is_empty() {
            key.to_string()
        } else {
            format!("{table}.{key}")
        };
        DesignError {
            file: self.file.to_string(),
            line: self.line_near(&path),
            key: path,
            message: message.into(),
        }
    }

    fn line_near(&self, path: &str) -> Option<usize> {
        let mut p = path;
        loop {
            if let Some(l) = self.keys.line(p) {
                return Some(l);
            }
            let cut = p.rfind(['.', '['])?;
            p = &p[..cut];
        }
    }

    fn plant_err(&self, key: &str, e: PlantError) -> DesignError {
        self.err("plant", key, e.to_string())
    }

    /// Refuses each of `keys` that is present in `table`: `why` says for what it is.
    fn refuse(&self, table: &str, keys: &[(&str, bool)], why: &str) -> Result<(), DesignError> {
        match keys.iter().find(|(_, present)| *present) {
            Some((k, _)) => Err(self.err(table, k, format!("does not apply here: {why}"))),
            None => Ok(()),
        }
    }
}

/// The dotted key at a byte offset, from the table header above it and the key on
/// its line (for text the TOML parser rejected, so no key index exists).
fn key_at(text: &str, byte: Option<usize>) -> String {
    let Some(byte) = byte else {
        return "(file)".into();
    };
    let line_no = line_of(text, byte);
    let mut table = String::new();
    let mut key = String::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.starts_with('[') && i + 1 <= line_no && !t.contains('=') {
            table = t.trim_matches(|c| c == '[' || c == ']').trim().to_string();
        }
        if i + 1 == line_no {
            if let Some((k, _)) = t.split_once('=') {
                key = k.trim().to_string();
            }
            break;
        }
    }
    match (table.is_empty(), key.is_empty()) {
        (true, true) => "(file)".into(),
        (true, false) => key,
        (false, true) => table,
        (false, false) => format!("{table}.{key}"),
    }
}

/// Most RK4 steps a design's simulation may take, for a 4-motor rig (a plant with
/// more actuators is allowed proportionally fewer): a step of the thesis rig with
/// the Clarabel allocation costs about 0.1 ms in a release build, so this is a
/// couple of minutes per run.
pub const MAX_SIM_STEPS: f64 = 1e6;

/// Most output samples a design's simulation may record (each is kept in memory).
pub const MAX_SIM_SAMPLES: f64 = 1e6;

fn build(raw: DesignFile, ctx: &Ctx<'_>, base_dir: &Path) -> Result<Design, DesignError> {
    let plant = build_plant(&raw, ctx, base_dir)?;
    let motor = build_motor(&raw.motor, ctx)?;
    let controller = build_controller(&raw.controller, ctx)?;
    let trajectory = build_trajectory(&raw.trajectory, ctx)?;
    let is_chain = matches!(plant, PlantModel::Chain { .. });
    let nq = if is_chain { plant.system().nq() } else { 2 };
    let r0 = trajectory.at(0.0);
    let q0 = match &raw.initial.q {
        Some(q) => checked_vec(ctx, "initial", "q", q, nq)?,
        None if is_chain => vec![0.0; nq],
        None => r0.q.clone(),
    };
    let qd0 = match &raw.initial.qd {
        Some(v) => checked_vec(ctx, "initial", "qd", v, nq)?,
        None => vec![0.0; nq],
    };
    if let Some(geometry) = plant.tendon_geometry() {
        geometry.check_configuration(&q0).map_err(|e| {
            if raw.initial.q.is_some() {
                ctx.err("initial", "q", e.to_string())
            } else {
                // q0 was not written: it is the reference at t = 0.
                let key = match trajectory {
                    Trajectory::SetPoint { .. } => "target",
                    _ => "radius",
                };
                ctx.err(
                    "trajectory",
                    key,
                    format!("the start (the reference at t = 0, as [initial] q is not given): {e}"),
                )
            }
        })?;
    }
    // Elastic rigs are built at rest in equilibrium at q0 with the pretension.
    let plant = match plant {
        PlantModel::TendonElastic(p) => {
            PlantModel::TendonElastic(elastic_at(&raw.plant, p, &q0, controller.bias_torque, ctx)?)
        }
        other => other,
    };
    let simulation = build_simulation(&raw.simulation, plant.n_actuators(), ctx)?;
    let workspace = build_workspace(&raw.workspace, &plant, &trajectory, ctx)?;
    Ok(Design {
        source: ctx.file.to_string(),
        name: raw.name.clone().unwrap_or_else(|| "design".into()),
        description: raw.description.clone().unwrap_or_default(),
        plant,
        motor,
        controller,
        trajectory,
        q0,
        qd0,
        simulation,
        workspace,
        raw,
        base_dir: base_dir.to_path_buf(),
    })
}

fn checked_vec(
    ctx: &Ctx<'_>,
    table: &str,
    key: &str,
    v: &[f64],
    n: usize,
) -> Result<Vec<f64>, DesignError> {
    if v.len() != n {
        return Err(ctx.err(table, key, format!("expected {n} numbers, got {}", v.len())));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(ctx.err(table, key, format!("expected finite numbers, got {x}")));
    }
    Ok(v.to_vec())
}

/// As [`checked_vec`], as a fixed-size array.
fn checked_arr<const N: usize>(
    ctx: &Ctx<'_>,
    table: &str,
    key: &str,
    v: &[f64],
) -> Result<[f64; N], DesignError> {
    let v = checked_vec(ctx, table, key, v, N)?;
    let mut out = [0.0; N];
    out.copy_from_slice(&v);
    Ok(out)
}

/// An optional fixed-size array, `default` when absent.
fn opt_arr<const N: usize>(
    ctx: &Ctx<'_>,
    table: &str,
    key: &str,
    v: Option<&Vec<f64>>,
    default: [f64; N],
) -> Result<[f64; N], DesignError> {
    match v {
        Some(v) => checked_arr(ctx, table, key, v),
        None => Ok(default),
    }
}

fn finite(ctx: &Ctx<'_>, table: &str, key: &str, v: f64) -> Result<f64, DesignError> {
    if !v.is_finite() {
        return Err(ctx.err(table, key, format!("expected a finite number, got {v}")));
    }
    Ok(v)
}

fn positive(ctx: &Ctx<'_>, table: &str, key: &str, v: f64) -> Result<f64, DesignError> {
    if !v.is_finite() || v <= 0.0 {
        return Err(ctx.err(table, key, format!("expected a finite number > 0, got {v}")));
    }
    Ok(v)
}

fn build_plant(
    raw: &DesignFile,
    ctx: &Ctx<'_>,
    base_dir: &Path,
) -> Result<PlantModel, DesignError> {
    let p = &raw.plant;
    let preset_kind = match p.preset.as_deref() {
        None if p.urdf.is_some() || p.links.is_some() => Some("chain"),
        None => None,
        Some("thesis-rig") => Some("tendon-stiff"),
        Some("thesis-rig-elastic") => Some("tendon-elastic"),
        Some("ta81-arm") | Some("planar-2link") => Some("chain"),
        Some(other) => {
            return Err(ctx.err(
                "plant",
                "preset",
                format!(
                    "unknown preset \"{other}\": expected one of {}",
                    crate::models::PRESETS.join(", ")
                ),
            ))
        }
    };
    let kind = match (p.kind.as_deref(), preset_kind) {
        (Some(k), Some(pk)) if k != pk => {
            return Err(ctx.err(
                "plant",
                "kind",
                format!(
                    "preset \"{}\" is a {pk} plant, not \"{k}\"",
                    p.preset.as_deref().unwrap_or("")
                ),
            ))
        }
        (Some(k), _) => k,
        (None, Some(pk)) => pk,
        (None, None) => {
            return Err(ctx.err(
                "plant",
                "kind",
                "missing: expected kind = \"tendon-stiff\", \"tendon-elastic\" or \"chain\", or a preset",
            ))
        }
    };
    if kind == "chain" {
        return build_chain(p, ctx, base_dir);
    }
    for (key, present) in [
        ("urdf", p.urdf.is_some()),
        ("gravity", p.gravity.is_some()),
        ("tip", p.tip.is_some()),
        ("links", p.links.is_some()),
    ] {
        if present {
            return Err(ctx.err(
                "plant",
                key,
                format!("only for kind = \"chain\", not \"{kind}\""),
            ));
        }
    }
    let base = TendonParams::thesis();
    let from_preset = p.preset.is_some();
    let param = |key: &str, v: Option<f64>, default: f64| -> Result<f64, DesignError> {
        match v {
            Some(x) => Ok(x),
            None if from_preset => Ok(default),
            None => Err(ctx.err("plant", key, "missing: expected a number (SI units)")),
        }
    };
    let params = TendonParams {
        mass: param("mass", p.mass, base.mass)?,
        pulley_radius: param("pulley_radius", p.pulley_radius, base.pulley_radius)?,
        rotor_inertia: param("rotor_inertia", p.rotor_inertia, base.rotor_inertia)?,
        coulomb_friction: p.coulomb_friction.unwrap_or(0.0),
    };
    for (key, v, nonneg) in [
        ("mass", params.mass, false),
        ("pulley_radius", params.pulley_radius, false),
        ("rotor_inertia", params.rotor_inertia, false),
        ("coulomb_friction", params.coulomb_friction, true),
    ] {
        if !v.is_finite() || v < 0.0 || (!nonneg && v == 0.0) {
            let want = if nonneg { ">= 0" } else { "> 0" };
            return Err(ctx.err(
                "plant",
                key,
                format!("expected a finite number {want}, got {v}"),
            ));
        }
    }
    let geometry = match &p.passage_points {
        Some(points) => {
            let pts = points
                .iter()
                .enumerate()
                .map(|(i, pt)| checked_arr::<2>(ctx, "plant", &format!("passage_points[{i}]"), pt))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| DesignError {
                    message: format!("a passage point is [x, y] (m): {}", e.message),
                    ..e
                })?;
            TendonGeometry::new(&pts).map_err(|e| ctx.plant_err("passage_points", e))?
        }
        None if from_preset => TendonGeometry::square(agon_plant::tendon::THESIS_A)
            .map_err(|e| ctx.plant_err("passage_points", e))?,
        None => {
            return Err(ctx.err(
                "plant",
                "passage_points",
                "missing: expected [[x, y], ...] with at least 3 points (m)",
            ))
        }
    };
    match kind {
        "tendon-stiff" => {
            for (key, present) in [
                ("tendon_stiffness", p.tendon_stiffness.is_some()),
                ("tendon_damping", p.tendon_damping.is_some()),
                ("pretension", p.pretension.is_some()),
            ] {
                if present {
                    return Err(ctx.err(
                        "plant",
                        key,
                        "only for kind = \"tendon-elastic\" (stiff tendons do not stretch)",
                    ));
                }
            }
            StiffTendonPositioner::new(geometry, params)
                .map(PlantModel::TendonStiff)
                .map_err(|e| ctx.plant_err("mass", e))
        }
        "tendon-elastic" => {
            let k = param(
                "tendon_stiffness",
                p.tendon_stiffness,
                agon_plant::tendon::THESIS_STIFFNESS,
            )?;
            positive(ctx, "plant", "tendon_stiffness", k)?;
            let c = p.tendon_damping.unwrap_or(0.0);
            if !c.is_finite() || c < 0.0 {
                return Err(ctx.err(
                    "plant",
                    "tendon_damping",
                    format!("expected a finite number >= 0, got {c}"),
                ));
            }
            // Free lengths are set from q0 and the pretension once q0 is known;
            // start from the preset's.
            let n = geometry.n_tendons();
            let l0 = vec![1.0; n];
            ElasticTendonPositioner::new(geometry, params, k, c, l0)
                .map(PlantModel::TendonElastic)
                .map_err(|e| ctx.plant_err("tendon_stiffness", e))
        }
        other => Err(ctx.err(
            "plant",
            "kind",
            format!("unknown kind \"{other}\": expected \"tendon-stiff\", \"tendon-elastic\" or \"chain\""),
        )),
    }
}

fn build_chain(p: &PlantSpec, ctx: &Ctx<'_>, base_dir: &Path) -> Result<PlantModel, DesignError> {
    for (key, present) in [
        ("passage_points", p.passage_points.is_some()),
        ("mass", p.mass.is_some()),
        ("pulley_radius", p.pulley_radius.is_some()),
        ("rotor_inertia", p.rotor_inertia.is_some()),
        ("coulomb_friction", p.coulomb_friction.is_some()),
        ("tendon_stiffness", p.tendon_stiffness.is_some()),
        ("tendon_damping", p.tendon_damping.is_some()),
        ("pretension", p.pretension.is_some()),
    ] {
        if present {
            return Err(ctx.err("plant", key, "only for tendon rigs, not kind = \"chain\""));
        }
    }
    let sources = [p.preset.is_some(), p.urdf.is_some(), p.links.is_some()];
    if sources.iter().filter(|&&b| b).count() != 1 {
        return Err(ctx.err(
            "plant",
            "kind",
            "a chain needs exactly one of preset = \"ta81-arm\" | \"planar-2link\", urdf = \"file.urdf\", or [[plant.links]]",
        ));
    }
    let gravity = match &p.gravity {
        Some(g) => Some(Vector3::from(checked_arr::<3>(ctx, "plant", "gravity", g)?)),
        None => None,
    };
    let with_gravity = |c: SerialChain, key: &str| -> Result<SerialChain, DesignError> {
        match gravity {
            None => Ok(c),
            Some(g) => SerialChain::with_gravity(c.joints().to_vec(), c.links().to_vec(), g)
                .map_err(|e| ctx.plant_err(key, e)),
        }
    };
    if let Some(name) = p.preset.as_deref() {
        if p.tip.is_some() {
            return Err(ctx.err(
                "plant",
                "tip",
                "presets fix their output map; use urdf or [[plant.links]] to choose a tip",
            ));
        }
        return match name {
            "ta81-arm" => {
                let c = chain::ta81_arm_with_task_map().map_err(|e| ctx.plant_err("preset", e))?;
                Ok(PlantModel::Chain {
                    chain: with_gravity(c.chain, "gravity")?,
                    output: ChainOutput::Ta81(c.output),
                })
            }
            _ => {
                let c = chain::planar_2link().map_err(|e| ctx.plant_err("preset", e))?;
                let c = with_gravity(c, "gravity")?;
                let out = FramePointMap::with_rows(&c, Vector3::new(1.0, 0.0, 0.0), &[0, 1])
                    .map_err(|e| ctx.plant_err("preset", e))?;
                Ok(PlantModel::Chain {
                    chain: c,
                    output: ChainOutput::Point(out),
                })
            }
        };
    }
    let tip = Vector3::from(opt_arr::<3>(ctx, "plant", "tip", p.tip.as_ref(), [0.0; 3])?);
    let chain = if let Some(file) = &p.urdf {
        let path = if base_dir == Path::new(".") || Path::new(file).is_absolute() {
            PathBuf::from(file)
        } else {
            base_dir.join(file)
        };
        let c = SerialChain::from_urdf_file(&path).map_err(|e| match e {
            // The URDF's own file and line, not the design file's.
            PlantError::Urdf {
                file,
                line,
                what,
                reason,
            } => DesignError {
                file,
                line,
                key: what,
                message: reason,
            },
            other => ctx.plant_err("urdf", other),
        })?;
        with_gravity(c, "urdf")?
    } else {
        let specs = p.links.as_deref().unwrap_or_default();
        let g = gravity.unwrap_or(Vector3::new(0.0, 0.0, -9.8));
        let mut joints = Vec::with_capacity(specs.len());
        let mut links = Vec::with_capacity(specs.len());
        for (k, l) in specs.iter().enumerate() {
            let (joint, link) = link_spec(ctx, k, l, g)?;
            joints.push(joint);
            links.push(link);
        }
        SerialChain::with_gravity(joints, links, g).map_err(|e| ctx.plant_err("links", e))?
    };
    let output = FramePointMap::new(&chain, tip).map_err(|e| ctx.plant_err("tip", e))?;
    Ok(PlantModel::Chain {
        chain,
        output: ChainOutput::Point(output),
    })
}

/// One `[[plant.links]]` entry as a joint and its link, each field checked and
/// named `plant.links[k].field` at its own line.
fn link_spec(
    ctx: &Ctx<'_>,
    k: usize,
    l: &LinkSpec,
    g: Vector3<f64>,
) -> Result<(Joint, Link), DesignError> {
    let key = |f: &str| format!("links[{k}].{f}");
    let name = l.name.clone().unwrap_or_else(|| format!("joint{}", k + 1));
    let axis = Vector3::from(checked_arr::<3>(ctx, "plant", &key("axis"), &l.axis)?);
    if axis.norm() == 0.0 {
        return Err(ctx.err("plant", &key("axis"), "expected a non-zero axis [x, y, z]"));
    }
    let joint = match l.joint.as_str() {
        "revolute" => Joint::revolute(&name, axis),
        "prismatic" => Joint::prismatic(&name, axis),
        other => {
            return Err(ctx.err(
                "plant",
                &key("joint"),
                format!("unknown joint \"{other}\": expected \"revolute\" or \"prismatic\""),
            ))
        }
    };
    let origin = opt_arr::<3>(ctx, "plant", &key("origin"), l.origin.as_ref(), [0.0; 3])?;
    let rpy = opt_arr::<3>(ctx, "plant", &key("rpy"), l.rpy.as_ref(), [0.0; 3])?;
    let com = opt_arr::<3>(ctx, "plant", &key("com"), l.com.as_ref(), [0.0; 3])?;
    let [ixx, iyy, izz, ixy, ixz, iyz] =
        opt_arr::<6>(ctx, "plant", &key("inertia"), l.inertia.as_ref(), [0.0; 6])?;
    if !l.mass.is_finite() || l.mass < 0.0 {
        return Err(ctx.err(
            "plant",
            &key("mass"),
            format!("expected a finite number >= 0 (kg), got {}", l.mass),
        ));
    }
    let rot = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
    let joint = joint.with_placement(rot, Vector3::from(origin));
    let inertia = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    let link = Link::new(
        &format!("link{}", k + 1),
        l.mass,
        Vector3::from(com),
        inertia,
    );
    // The link's own checks (inertia), on a one-link chain, so that the error
    // names this entry.
    SerialChain::with_gravity(vec![joint.clone()], vec![link.clone()], g)
        .map_err(|e| ctx.err("plant", &key("inertia"), e.to_string()))?;
    Ok((joint, link))
}

/// The elastic rig at rest in equilibrium at `q0` with its pretension: the user's
/// `pretension`, or for a preset the bias allocation [Y97 (3.6)] of zero wrench
/// (the gravity-free rig at rest), `T = (I - B^+ B) N` with `B = r W(q0)` and `N`
/// the design's `bias_torque` for every motor, as tensions `f = T / r`.
fn elastic_at(
    spec: &PlantSpec,
    p: ElasticTendonPositioner,
    q0: &[f64],
    bias_torque: f64,
    ctx: &Ctx<'_>,
) -> Result<ElasticTendonPositioner, DesignError> {
    let n = p.n_tendons();
    let r = p.params.pulley_radius;
    let pretension = match &spec.pretension {
        Some(f) => checked_vec(ctx, "plant", "pretension", f, n)?,
        None if spec.preset.is_some() => {
            let b = p
                .geometry
                .structure_matrix(q0)
                .map_err(|e| ctx.err("initial", "q", e.to_string()))?
                * r;
            let a = bias_allocation(&b, &[0.0, 0.0], &vec![bias_torque; n], 0.0, f64::INFINITY)
                .map_err(|e| ctx.err("controller", "bias_torque", e.to_string()))?;
            let f: Vec<f64> = a.torques.iter().map(|t| t / r).collect();
            if f.iter().any(|&fi| !(fi > 0.0)) {
                return Err(ctx.err(
                    "plant",
                    "pretension",
                    format!("the preset's pretension (the bias allocation of zero wrench at q0) leaves a tendon slack, {f:?} N: give pretension explicitly"),
                ));
            }
            f
        }
        None => {
            return Err(ctx.err(
                "plant",
                "pretension",
                format!("missing: expected {n} tensions (N) that balance at the initial position"),
            ))
        }
    };
    ElasticTendonPositioner::with_pretension(
        p.geometry.clone(),
        p.params,
        p.stiffness,
        p.damping,
        q0,
        &pretension,
    )
    .map_err(|e| ctx.plant_err("pretension", e))
}

fn build_motor(m: &MotorSpec, ctx: &Ctx<'_>) -> Result<DcMotor, DesignError> {
    let base = DcMotor::clifton_jdth_2250();
    let r = positive(
        ctx,
        "motor",
        "resistance",
        m.resistance.unwrap_or(base.resistance),
    )?;
    let kt = positive(
        ctx,
        "motor",
        "torque_constant",
        m.torque_constant.unwrap_or(base.torque_constant),
    )?;
    let ke = positive(
        ctx,
        "motor",
        "back_emf_constant",
        m.back_emf_constant.unwrap_or(base.back_emf_constant),
    )?;
    let u = positive(
        ctx,
        "motor",
        "voltage_limit",
        m.voltage_limit.unwrap_or(base.voltage_limit),
    )?;
    DcMotor::new(r, kt, ke, u).map_err(|e| ctx.err("motor", "resistance", e.to_string()))
}

fn build_controller(c: &ControllerSpec, ctx: &Ctx<'_>) -> Result<ControllerDesign, DesignError> {
    let law = match c.law.as_deref().unwrap_or("computed-torque") {
        "computed-torque" => LawKind::ComputedTorque,
        "pd-plus" => LawKind::PdPlus,
        other => {
            return Err(ctx.err(
                "controller",
                "law",
                format!("unknown law \"{other}\": expected \"computed-torque\" or \"pd-plus\""),
            ))
        }
    };
    let gains = match (c.wn, c.zeta, c.kp, c.kv) {
        (Some(wn), Some(zeta), None, None) => {
            positive(ctx, "controller", "wn", wn)?;
            positive(ctx, "controller", "zeta", zeta)?;
            pd_gains(wn, zeta).map_err(|e| ctx.err("controller", "wn", e.to_string()))?
        }
        (None, None, Some(kp), Some(kv)) => {
            positive(ctx, "controller", "kp", kp)?;
            positive(ctx, "controller", "kv", kv)?;
            let wn = kp.sqrt();
            PdGains {
                kp,
                kv,
                wn,
                zeta: kv / (2.0 * wn),
            }
        }
        (None, None, None, None) => {
            pd_gains(125.6, 0.707).map_err(|e| ctx.err("controller", "wn", e.to_string()))?
        }
        _ => {
            return Err(ctx.err(
                "controller",
                if c.kp.is_some() || c.kv.is_some() {
                    "kp"
                } else {
                    "wn"
                },
                "expected either both wn and zeta, or both kp and kv",
            ))
        }
    };
    let bias_torque = c.bias_torque.unwrap_or(0.055);
    if !bias_torque.is_finite() || bias_torque < 0.0 {
        return Err(ctx.err(
            "controller",
            "bias_torque",
            format!("expected a finite number >= 0 (N m), got {bias_torque}"),
        ));
    }
    if let Some(t) = c.torque_ref {
        if !t.is_finite() {
            return Err(ctx.err(
                "controller",
                "torque_ref",
                format!("expected a finite number (N m), got {t}"),
            ));
        }
    }
    let allocation = match c.allocation.as_deref().unwrap_or("bias") {
        "bias" => {
            if c.torque_ref.is_some() {
                return Err(ctx.err(
                    "controller",
                    "torque_ref",
                    "only for allocation = \"clarabel\" or \"fast\"",
                ));
            }
            AllocationKind::Bias { bias_torque }
        }
        kind @ ("clarabel" | "fast") => AllocationKind::Qp {
            fast: kind == "fast",
            torque_ref: c.torque_ref,
        },
        other => {
            return Err(ctx.err(
                "controller",
                "allocation",
                format!(
                    "unknown allocation \"{other}\": expected \"clarabel\", \"fast\" or \"bias\""
                ),
            ))
        }
    };
    let t_min = c.torque_min.unwrap_or(0.0);
    // Absent: unbounded; written: a finite number (TOML's `inf` is refused).
    let t_max = match c.torque_max {
        Some(t) => finite(ctx, "controller", "torque_max", t)?,
        None => f64::INFINITY,
    };
    if !t_min.is_finite() || t_min < 0.0 {
        return Err(ctx.err(
            "controller",
            "torque_min",
            format!("expected a finite number >= 0 (N m; tendons only pull), got {t_min}"),
        ));
    }
    if t_max.is_nan() || t_max <= t_min {
        return Err(ctx.err(
            "controller",
            "torque_max",
            format!("expected a number > torque_min = {t_min}, got {t_max}"),
        ));
    }
    Ok(ControllerDesign {
        law,
        gains,
        allocation,
        torque_bounds: [t_min, t_max],
        bias_torque,
    })
}

fn build_trajectory(t: &TrajectorySpec, ctx: &Ctx<'_>) -> Result<Trajectory, DesignError> {
    match t.kind.as_deref().unwrap_or("circle") {
        "circle" => {
            ctx.refuse(
                "trajectory",
                &[("target", t.target.is_some())],
                "target is for kind = \"set-point\", not \"circle\"",
            )?;
            let center = opt_arr::<2>(ctx, "trajectory", "center", t.center.as_ref(), [0.0; 2])?;
            let radius = positive(ctx, "trajectory", "radius", t.radius.unwrap_or(0.04))?;
            let omega = finite(ctx, "trajectory", "omega", t.omega.unwrap_or(5.0))?;
            let phase = finite(ctx, "trajectory", "phase", t.phase.unwrap_or(0.0))?;
            Trajectory::circle(center, radius, omega, phase)
                .map_err(|e| ctx.err("trajectory", "radius", e.to_string()))
        }
        "set-point" => {
            ctx.refuse(
                "trajectory",
                &[
                    ("center", t.center.is_some()),
                    ("radius", t.radius.is_some()),
                    ("omega", t.omega.is_some()),
                    ("phase", t.phase.is_some()),
                ],
                "center, radius, omega and phase are for kind = \"circle\", not \"set-point\"",
            )?;
            let target = t
                .target
                .as_ref()
                .ok_or_else(|| ctx.err("trajectory", "target", "missing: expected [x, y] (m)"))?;
            let q = checked_vec(ctx, "trajectory", "target", target, 2)?;
            Ok(Trajectory::SetPoint { q })
        }
        other => Err(ctx.err(
            "trajectory",
            "kind",
            format!("unknown kind \"{other}\": expected \"circle\" or \"set-point\""),
        )),
    }
}

/// The simulation setup, with the work estimated up front: an RK4 run takes
/// `duration / step` steps, each costing about `n_actuators / 4` times a step of
/// the 4-motor thesis rig; more than [`MAX_SIM_STEPS`] such steps, or more than
/// [`MAX_SIM_SAMPLES`] output samples, is refused.
fn build_simulation(
    s: &SimulationSpec,
    n_actuators: usize,
    ctx: &Ctx<'_>,
) -> Result<SimulationDesign, DesignError> {
    let duration = positive(ctx, "simulation", "duration", s.duration.unwrap_or(1.26))?;
    let output_step = positive(
        ctx,
        "simulation",
        "output_step",
        s.output_step.unwrap_or(1e-3),
    )?;
    if output_step > duration {
        return Err(ctx.err(
            "simulation",
            "output_step",
            format!("expected at most duration = {duration} s, got {output_step}"),
        ));
    }
    let samples = duration / output_step;
    if samples > MAX_SIM_SAMPLES {
        return Err(ctx.err(
            "simulation",
            "output_step",
            format!(
                "{output_step:e} s over duration = {duration} s is {samples:.1e} output samples; at most {MAX_SIM_SAMPLES:.1e} allowed"
            ),
        ));
    }
    let integrator = match s.method.as_deref().unwrap_or("rk4") {
        "rk4" => {
            ctx.refuse(
                "simulation",
                &[("rtol", s.rtol.is_some()), ("atol", s.atol.is_some())],
                "rtol and atol are for method = \"dopri5\"; rk4 takes a fixed step",
            )?;
            let step = positive(ctx, "simulation", "step", s.step.unwrap_or(1e-4))?;
            let ratio = output_step / step;
            if step > output_step || (ratio - ratio.round()).abs() > 1e-9 * ratio {
                return Err(ctx.err(
                    "simulation",
                    "step",
                    format!(
                        "expected a step that divides output_step = {output_step} s, got {step}"
                    ),
                ));
            }
            let scale = (n_actuators as f64 / 4.0).max(1.0);
            let steps = duration / step;
            let limit = MAX_SIM_STEPS / scale;
            if steps > limit {
                return Err(ctx.err(
                    "simulation",
                    "step",
                    format!(
                        "{step:e} s over duration = {duration} s is {steps:.1e} steps; at most {limit:.1e} allowed for this plant"
                    ),
                ));
            }
            IntegratorKind::Rk4 { step }
        }
        "dopri5" => {
            ctx.refuse(
                "simulation",
                &[("step", s.step.is_some())],
                "dopri5 chooses its own steps from rtol and atol",
            )?;
            IntegratorKind::Dopri5 {
                rtol: positive(ctx, "simulation", "rtol", s.rtol.unwrap_or(1e-8))?,
                atol: positive(ctx, "simulation", "atol", s.atol.unwrap_or(1e-10))?,
            }
        }
        other => {
            return Err(ctx.err(
                "simulation",
                "method",
                format!("unknown method \"{other}\": expected \"rk4\" or \"dopri5\""),
            ))
        }
    };
    Ok(SimulationDesign {
        duration,
        output_step,
        integrator,
    })
}

/// The wrench set: `box` needs `fx` and `fy`, `disk` needs `center` and `radius`
/// (no defaults), `trajectory` takes neither. A `[workspace]` without `wrench`
/// is a box, by default `fx = fy = [-1, 1]` N.
fn build_workspace(
    w: &WorkspaceSpec,
    plant: &PlantModel,
    trajectory: &Trajectory,
    ctx: &Ctx<'_>,
) -> Result<WorkspaceDesign, DesignError> {
    use crate::workspace_map::WrenchSet;
    let grid = w.grid.unwrap_or(81);
    if !(2..=2001).contains(&grid) {
        return Err(ctx.err(
            "workspace",
            "grid",
            format!("expected 2..=2001 points per axis, got {grid}"),
        ));
    }
    let written = w.wrench.is_some();
    let range = |key: &str, r: Option<&Vec<f64>>| -> Result<[f64; 2], DesignError> {
        let r = match r {
            Some(r) => checked_arr::<2>(ctx, "workspace", key, r)?,
            None if written => {
                return Err(ctx.err(
                    "workspace",
                    key,
                    format!("missing: wrench = \"box\" needs {key} = [min, max] (N)"),
                ))
            }
            None => [-1.0, 1.0],
        };
        if r[0] > r[1] {
            return Err(ctx.err(
                "workspace",
                key,
                format!("expected [min, max] with min <= max, got {r:?}"),
            ));
        }
        Ok(r)
    };
    let wrench = match w.wrench.as_deref().unwrap_or("box") {
        "box" => {
            ctx.refuse(
                "workspace",
                &[
                    ("center", w.center.is_some()),
                    ("radius", w.radius.is_some()),
                ],
                "center and radius are for wrench = \"disk\", not \"box\"",
            )?;
            WrenchSet::Box {
                fx: range("fx", w.fx.as_ref())?,
                fy: range("fy", w.fy.as_ref())?,
            }
        }
        "disk" => {
            ctx.refuse(
                "workspace",
                &[("fx", w.fx.is_some()), ("fy", w.fy.is_some())],
                "fx and fy are for wrench = \"box\", not \"disk\"",
            )?;
            let center = match &w.center {
                Some(c) => checked_arr::<2>(ctx, "workspace", "center", c)?,
                None => {
                    return Err(ctx.err(
                        "workspace",
                        "center",
                        "missing: wrench = \"disk\" needs center = [fx, fy] (N)",
                    ))
                }
            };
            let radius = w.radius.ok_or_else(|| {
                ctx.err(
                    "workspace",
                    "radius",
                    "missing: wrench = \"disk\" needs radius (N)",
                )
            })?;
            if !radius.is_finite() || radius < 0.0 {
                return Err(ctx.err(
                    "workspace",
                    "radius",
                    format!("expected a finite number >= 0 (N), got {radius}"),
                ));
            }
            WrenchSet::Disk { center, radius }
        }
        "trajectory" => {
            ctx.refuse(
                "workspace",
                &[
                    ("fx", w.fx.is_some()),
                    ("fy", w.fy.is_some()),
                    ("center", w.center.is_some()),
                    ("radius", w.radius.is_some()),
                ],
                "wrench = \"trajectory\" takes its forces from the reference",
            )?;
            let mass = match plant {
                PlantModel::TendonStiff(p) => p.params.mass,
                PlantModel::TendonElastic(p) => p.params.mass,
                PlantModel::Chain { .. } => {
                    return Err(ctx.err("workspace", "wrench", "\"trajectory\" needs a tendon rig"))
                }
            };
            // The net force the workpiece needs along the reference: m qdd_d(t),
            // sampled over one period (a circle) or at the set point.
            let period = match trajectory {
                Trajectory::Circle { omega, .. } if *omega != 0.0 => {
                    2.0 * std::f64::consts::PI / omega.abs()
                }
                _ => 0.0,
            };
            let list = (0..64)
                .map(|k| {
                    let a = trajectory.at(period * k as f64 / 64.0).qdd;
                    [mass * a[0], mass * a[1]]
                })
                .collect();
            WrenchSet::List(list)
        }
        other => {
            return Err(ctx.err(
                "workspace",
                "wrench",
                format!(
                    "unknown wrench set \"{other}\": expected \"box\", \"disk\" or \"trajectory\""
                ),
            ))
        }
    };
    Ok(WorkspaceDesign { wrench, grid })
}
