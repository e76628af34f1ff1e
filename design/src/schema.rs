//! The raw contents of a design file, as serde reads them: one struct per TOML table,
//! every field optional, unknown keys rejected.

use serde::Deserialize;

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
    /// Chains: the output point on the last link, or for a URDF on the tip link (its
    /// frame, m), default its origin.
    pub tip: Option<Vec<f64>>,
    /// URDF chains: the link whose frame is the output (default: the leaf at the end of
    /// the path with the most moving joints).
    pub tip_link: Option<String>,
    /// URDF chains: values (rad or m) of moving joints off the path to the tip, e.g.
    /// `locked = { finger_joint1 = 0.02 }` (others are locked at 0 within their limits).
    pub locked: Option<std::collections::BTreeMap<String, f64>>,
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
    /// Stiff tendon rigs: the workpiece mass of the simulated plant (kg) when it differs
    /// from `mass`, the model the controller is designed with (docs/experiments.md Y2).
    pub true_mass: Option<f64>,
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
    /// `law = "composite"` (elastic rigs, docs/models.md 4.4): the slow (stiff-case) law,
    /// default `computed-torque`.
    pub slow_law: Option<String>,
    /// `law = "composite"`: the fast gains `[K1, K2]` of `T_f = -D^-1 (K1 eta + K2 eps etad)`
    /// (default the thesis's `[50, 15]`).
    pub fast_gains: Option<Vec<f64>>,
    /// `law = "composite"`: the sliding-mode term `-alpha sat(s / delta)` on
    /// `s = edot + lambda e` as `[lambda, alpha, delta]` [Y97 (3.26)-(3.29)]; absent: none.
    pub sliding: Option<Vec<f64>>,
    /// `law = "composite"`: how the fast variable's rate is obtained: `total` (the full
    /// rate of `eta = z - zbar`, the default) or `frozen` (`etad = zd`, `zbar` held).
    pub eta_rate: Option<String>,
    /// `law = "composite"`: the observer in the loop (docs/models.md 2.3, 4.6):
    /// `lqe-nominal` (the thesis's fallback, a Kalman gain at q = 0 for the LPV model) or
    /// `lmi` (one constant gain with a quadratic certificate over the region
    /// `|x| + |y| <= observer_region` at decay rate `observer_decay`, by the LMI route).
    pub observer: Option<String>,
    /// `observer = "lmi"`: the decay rate `alpha` (1/s) the gain must certify,
    /// `(F(q) - L H)^T P + P (F(q) - L H) <= -2 alpha P` (default 20 1/s).
    pub observer_decay: Option<f64>,
    /// `observer = "lmi"`: the region's size `R` (m) of `|x| + |y| <= R` the gain must
    /// serve (default 0.06 m, the thesis's region, as `agon observer --region-radius`).
    pub observer_region: Option<f64>,
    /// `law = "decentralized"` (docs/models.md 4.5): the per-motor disturbance observer's
    /// gains `[k1, k2, k3]` (default the thesis's `[100, 3100, -3]`, [Y97 (3.37)-(3.39)]).
    pub observer_gains: Option<Vec<f64>>,
    /// `law = "decentralized"`: the motor velocity the law uses: `measured` (default),
    /// `filter` (the filter `b s / (s + a)` of `filter`) or `observer` (the disturbance
    /// observer's own estimate).
    pub velocity: Option<String>,
    /// `velocity = "filter"`: `[a, b]` (rad/s) of `b s / (s + a)` [Y97 (4.9)-(4.13)].
    pub filter: Option<Vec<f64>>,
    /// Chains: the stiffness diagonal `K_p = diag(kp_diag)` of a law with matrix gains
    /// (task coordinates for the task-space laws; [TA81]'s `W`), in place of `kp`.
    pub kp_diag: Option<Vec<f64>>,
    /// Chains: the damping diagonal `K_d = diag(kd_diag)` ([TA81]'s `Q`), in place of `kv`.
    pub kd_diag: Option<Vec<f64>>,
}

/// `[task]`: a chain's task-space reference `y_d(t)` for the laws of docs/models.md
/// 4.1-4.2 (`y` in the coordinates of the chain's output map).
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TaskSpec {
    /// `set-point` (default) or `path` (from the start's `y` to the target).
    pub kind: Option<String>,
    /// The target `y`.
    pub target: Option<Vec<f64>>,
    /// Instead of `target`: the target as the start's `y(q0)` plus this offset.
    pub offset: Option<Vec<f64>>,
    /// `path`: its duration (s).
    pub duration: Option<f64>,
    /// `path`: `ramp` (constant speed, [TA81] 5) or `quintic` (rest to rest).
    pub profile: Option<String>,
    /// Settling band of the task error (default 1e-3, in `y`'s units).
    pub settle_band: Option<f64>,
    /// `crank` ([TA81] 4, with `law = "crank-pd"` on the `ta81-arm`): one turn per
    /// `period` (s, default 10).
    pub period: Option<f64>,
    /// `crank`: the coordinates of `(r, phi, z, phi_4)` fed back: `all` (default),
    /// `free` (`phi`, `phi_4`) or `crank-angle` (`phi` alone).
    pub feedback: Option<String>,
    /// `crank`: Baumgarte's `alpha = beta` (1/s, default 20) holding the constraint.
    pub baumgarte: Option<f64>,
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
    /// `sampled` (a digital controller with a zero-order hold, the default) or
    /// `continuous` (the law evaluated at every integrator stage).
    pub control: Option<String>,
    /// Control period of a sampled controller (s; default 1e-4); it divides
    /// `output_step`.
    pub control_period: Option<f64>,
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
    /// `[verify]`.
    #[serde(default)]
    pub verify: VerifySpec,
    /// `[task]` (chains).
    pub task: Option<TaskSpec>,
}

/// `[verify]`: what `agon verify DESIGN` checks and how (command-line flags override).
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VerifySpec {
    /// Properties to check (default: every one that applies).
    pub properties: Option<Vec<String>>,
    /// Points sampled per property.
    pub samples: Option<u64>,
    /// Seed of the uniform and Sobol samplers.
    pub seed: Option<u64>,
    /// `sobol`, `uniform` or `grid`.
    pub sampler: Option<String>,
    /// Largest sampled speed per coordinate (m/s or rad/s).
    pub qd_max: Option<f64>,
    /// The configuration region: `[xmin, xmax, ymin, ymax]` for a tendon rig, `lo, hi`
    /// per joint for a chain.
    pub region: Option<Vec<f64>>,
}
