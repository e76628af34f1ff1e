//! A checked design: the file read, every value validated, and wired into the typed
//! [`Setup`] the libraries take.

use std::path::{Path, PathBuf};

use agon_plant::PlantModel;
use agon_synth::Reference;
use agon_verify::Setup;

use crate::check::{checked_vec, toml_error, Ctx};
use crate::error::{DesignError, Location};
use crate::plant::{build_plant, elastic_at};
use crate::schema::DesignFile;
use crate::setup::{
    build_controller, build_motor, build_simulation, build_trajectory, build_verify,
    build_workspace, VerifyDesign, WorkspaceDesign,
};
use crate::spans::KeyIndex;

/// A checked design: every value validated for shape, finiteness and physical sense.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Where it came from (a path or `<built-in>`).
    pub source: String,
    /// Name.
    pub name: String,
    /// Description.
    pub description: String,
    /// The closed loop it describes: plant, motors, controller, reference, initial
    /// state and simulation.
    pub setup: Setup,
    /// Which closed loop it runs (the stiff rig's law and allocation as in `setup`,
    /// decentralized control, or the elastic rig's composite law).
    pub plan: crate::plan::Plan,
    /// The wrench-feasible workspace request.
    pub workspace: WorkspaceDesign,
    /// What `agon verify` checks.
    pub verify: VerifyDesign,
    /// The raw file, for reference in reports.
    pub raw: DesignFile,
    /// Directory that relative paths in the file are resolved against.
    pub base_dir: PathBuf,
    /// What the URDF loader accepted with a caveat (locked joints, inertias within
    /// tolerance); the CLI prints them as `agon: warning: FILE:LINE: ...`.
    pub warnings: Vec<agon_plant::chain::UrdfWarning>,
}

/// The built-in default design: `designs/thesis-rig.toml`, compiled in.
pub const THESIS_RIG_TOML: &str = include_str!("../../designs/thesis-rig.toml");

impl Design {
    /// The built-in default: the thesis rig, stiff tendons, computed torque with
    /// the thesis's gains tracking the 4 cm circle at 5 rad/s (docs/experiments.md Y1).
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
        let text = std::fs::read_to_string(path).map_err(|e| DesignError::Read {
            at: Location {
                file: path.display().to_string(),
                line: None,
                key: "(file)".into(),
            },
            source: e.into(),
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
        self.setup.n_motors()
    }
}

fn build(raw: DesignFile, ctx: &Ctx<'_>, base_dir: &Path) -> Result<Design, DesignError> {
    let (plant, warnings) = build_plant(&raw, ctx, base_dir)?;
    let motor = build_motor(&raw.motor, ctx)?;
    let controller =
        build_controller(&crate::plan::stiff_spec(&raw.controller, &plant, ctx)?, ctx)?;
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
                ctx.plant_at("initial", "q", e)
            } else {
                // q0 was not written: it is the reference at t = 0.
                let key = match trajectory {
                    Reference::SetPoint { .. } => "target",
                    _ => "radius",
                };
                ctx.plant_ctx(
                    "trajectory",
                    key,
                    "the start (the reference at t = 0, as [initial] q is not given): ",
                    e,
                )
            }
        })?;
    }
    // A set point is checked for reachability before anything runs: on a tendon rig it
    // must lie inside the workspace, and the error gives its distance to it.
    if let (Some(geometry), Reference::SetPoint { q }) = (plant.tendon_geometry(), &trajectory) {
        geometry.check_configuration(q).map_err(|e| {
            ctx.plant_ctx(
                "trajectory",
                "target",
                "the set point is not reachable: ",
                e,
            )
        })?;
    }
    // Elastic rigs are built at rest in equilibrium at q0 with the pretension.
    let plant = match plant {
        PlantModel::TendonElastic(p) => {
            PlantModel::TendonElastic(elastic_at(&raw.plant, p, &q0, controller.bias_torque, ctx)?)
        }
        other => other,
    };
    let truth = match (&plant, raw.plant.true_mass) {
        (_, None) => None,
        (PlantModel::TendonStiff(p), Some(m)) => {
            let m = crate::check::positive(ctx, "plant", "true_mass", m)?;
            let params = agon_plant::TendonParams { mass: m, ..p.params };
            let truth = agon_plant::StiffTendonPositioner::new(p.geometry.clone(), params)
                .map_err(|e| ctx.plant_at("plant", "true_mass", e))?;
            Some(PlantModel::TendonStiff(truth))
        }
        (_, Some(_)) => {
            return Err(ctx.err(
                "plant",
                "true_mass",
                "does not apply here: a simulated mass apart from the model's is for kind = \"tendon-stiff\"",
            ))
        }
    };
    let simulation = build_simulation(&raw.simulation, plant.n_actuators(), ctx)?;
    let workspace = build_workspace(&raw.workspace, &plant, &trajectory, ctx)?;
    let verify = build_verify(&raw.verify, &plant, ctx)?;
    let setup = Setup {
        plant,
        truth,
        motor,
        controller,
        reference: trajectory,
        q0,
        qd0,
        simulation,
    };
    let plan = match crate::plan::build_arm_plan(&raw, &setup, ctx)? {
        Some(arm) => crate::plan::Plan::Arm(Box::new(arm)),
        None => {
            crate::plan::build_plan(&raw.controller, &setup, raw.plant.pretension.is_some(), ctx)?
        }
    };
    crate::setup::check_verify_applies(&verify, &plan, &setup.plant, ctx)?;
    Ok(Design {
        plan,
        source: ctx.file.to_string(),
        name: raw.name.clone().unwrap_or_else(|| "design".into()),
        description: raw.description.clone().unwrap_or_default(),
        setup,
        workspace,
        verify,
        raw,
        base_dir: base_dir.to_path_buf(),
        warnings,
    })
}

impl Design {
    /// The design's wrench-feasible workspace map (docs/models.md 6), when its plant is
    /// a stiff tendon rig and its torque bounds are finite: the `[workspace]` request
    /// wired to [`agon_synth::wrench_feasible_map`].
    ///
    /// # Errors
    /// The map's [`agon_synth::SynthError`] for a request it rejects.
    pub fn workspace_map(
        &self,
    ) -> Result<Option<agon_synth::WrenchFeasibleMap>, agon_synth::SynthError> {
        let PlantModel::TendonStiff(p) = &self.setup.plant else {
            return Ok(None);
        };
        let [t_min, t_max] = self.setup.controller.torque_bounds;
        if !t_max.is_finite() {
            return Ok(None);
        }
        let bounds = agon_synth::TorqueBounds::uniform(p.n_tendons(), t_min, t_max)?;
        let g = self.workspace.grid;
        agon_synth::wrench_feasible_map(
            &p.geometry,
            p.params.pulley_radius,
            &bounds,
            &self.workspace.wrench,
            g,
            g,
        )
        .map(Some)
    }
}
