//! The TOML design-file format: the plant, the motor, the controller, the
//! reference and the simulation of one design.
//!
//! Every table rejects unknown keys; type errors and non-physical values name
//! the file, the key and its line. See the README for a complete example; the
//! thesis rig is `designs/thesis-rig.toml` and [`Design::thesis_rig`].

use std::path::{Path, PathBuf};

use agon_plant::chain::{FramePointMap, Ta81TaskMap};
use agon_plant::{
    DcMotor, ElasticTendonPositioner, NaturalSystem, OutputMap, SerialChain, StiffTendonPositioner,
    TendonGeometry,
};
use nalgebra::{DMatrix, DVector};
use serde::Deserialize;
use thiserror::Error;

use crate::gains::PdGains;
pub use crate::laws::LawKind;
use crate::reference::Reference;

mod check;
mod plant;
pub(crate) use plant::chain_preset;
pub use plant::PRESETS;
mod setup;
mod spans;

use check::{checked_vec, io_cause, toml_error, Ctx};
use plant::{build_plant, elastic_at};
use setup::{build_controller, build_motor, build_simulation, build_trajectory, build_workspace};
use spans::KeyIndex;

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

impl DesignError {
    /// A URDF error located in the URDF file itself ([`PlantError::Urdf`]: its file,
    /// element and line) as a design error; any other plant error is given back.
    ///
    /// # Errors
    /// The error itself when it carries no URDF location.
    pub(crate) fn at_urdf_line(e: agon_plant::PlantError) -> Result<Self, agon_plant::PlantError> {
        match e {
            agon_plant::PlantError::Urdf {
                file,
                line,
                what,
                reason,
            } => Ok(Self {
                file,
                line,
                key: what,
                message: reason,
            }),
            other => Err(other),
        }
    }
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
    /// lengths are chosen so that `e_i = f_i / k` there (docs/models.md 2.2).
    pub pretension: Option<Vec<f64>>,
}

/// `[motor]`: DC motor constants (docs/models.md 2.4).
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
    /// Torque allocation: `clarabel` (the bounded minimum-norm QP, docs/models.md 4.3),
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
    /// Inextensible tendons (docs/models.md 2.1).
    TendonStiff(StiffTendonPositioner),
    /// Elastic tendons with slack (docs/models.md 2.2).
    TendonElastic(ElasticTendonPositioner),
    /// A serial chain with its output map (docs/models.md 3).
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
    /// `(x, y, z, phi_4)` of the [TA81] arm (docs/models.md 3).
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

/// Torque allocation of a design.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum AllocationKind {
    /// [`crate::bias_allocation`] with the bias torque N (N m) for every motor.
    Bias {
        /// N (N m).
        bias_torque: f64,
    },
    /// The bounded QP [`crate::Allocator`] (docs/models.md 4.3), solved by Clarabel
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
    /// Torque bounds `[T_min, T_max]` (N m) the allocation must respect, the same
    /// on every motor: checked by the rule of [`crate::allocation::TorqueBounds`]
    /// (and `T_max > T_min`) when the design is read; the closed loop turns them
    /// into a `TorqueBounds` once the tendon count is known.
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
    pub trajectory: Reference,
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
                    Reference::SetPoint { .. } => "target",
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
