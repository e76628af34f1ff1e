//! `[plant]`: tendon rigs (stiff, elastic), presets, URDF and `[[plant.links]]` chains.

use agon_plant::error::Num;
use std::path::{Path, PathBuf};

use agon_plant::chain::{self, FramePointMap, Joint, Link, UrdfOptions, UrdfWarning};
use agon_plant::{
    ElasticTendonPositioner, SerialChain, StiffTendonPositioner, TendonGeometry, TendonParams,
};
use nalgebra::{Matrix3, Rotation3, Vector3};

use agon_plant::{ChainOutput, PlantModel};
use agon_synth::bias_allocation;

use crate::check::{checked_arr, checked_vec, opt_arr, positive, Ctx};
use crate::error::DesignError;
use crate::schema::{DesignFile, LinkSpec, PlantSpec};

/// The plant presets that a design's `preset` (and `agon plant eval --model`) accepts.
pub const PRESETS: &[&str] = &[
    "thesis-rig",
    "thesis-rig-elastic",
    "ta81-arm",
    "planar-2link",
];

/// A chain preset with its output map, gravity as built in: `ta81-arm` (task map
/// `(x, y, z, phi_4)`, docs/models.md 3) or `planar-2link` (output `(x, y)` of the point
/// 1 m along the second link). `None` for a name that is not a chain preset.
///
/// # Errors
/// The plant's error if a preset fails to build (it does not for the shipped ones).
pub fn chain_preset(
    name: &str,
) -> Result<Option<(SerialChain, ChainOutput)>, agon_plant::PlantError> {
    match name {
        "ta81-arm" => {
            let c = chain::ta81_arm_with_task_map()?;
            Ok(Some((c.chain, ChainOutput::Ta81(c.output))))
        }
        "planar-2link" => {
            let c = chain::planar_2link()?;
            let out = FramePointMap::with_rows(&c, Vector3::new(1.0, 0.0, 0.0), &[0, 1])?;
            Ok(Some((c, ChainOutput::Point(out))))
        }
        _ => Ok(None),
    }
}

/// The plant of a design, with the URDF loader's warnings (none for other plants).
pub(crate) fn build_plant(
    raw: &DesignFile,
    ctx: &Ctx<'_>,
    base_dir: &Path,
) -> Result<(PlantModel, Vec<UrdfWarning>), DesignError> {
    let mut warnings = Vec::new();
    let plant = plant_model(raw, ctx, base_dir, &mut warnings)?;
    Ok((plant, warnings))
}

fn plant_model(
    raw: &DesignFile,
    ctx: &Ctx<'_>,
    base_dir: &Path,
    warnings: &mut Vec<UrdfWarning>,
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
                    PRESETS.join(", ")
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
        return build_chain(p, ctx, base_dir, warnings);
    }
    for (key, present) in [
        ("urdf", p.urdf.is_some()),
        ("gravity", p.gravity.is_some()),
        ("tip", p.tip.is_some()),
        ("tip_link", p.tip_link.is_some()),
        ("locked", p.locked.is_some()),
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
                format!("expected a finite number {want}, got {}", Num(v)),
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
                .map_err(|e| match e.location() {
                    Some(at) => DesignError::Value {
                        at: at.clone(),
                        message: format!("a passage point is [x, y] (m): {}", e.message()),
                    },
                    None => e,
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
                    format!("expected a finite number >= 0, got {}", Num(c)),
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

fn build_chain(
    p: &PlantSpec,
    ctx: &Ctx<'_>,
    base_dir: &Path,
    warnings: &mut Vec<UrdfWarning>,
) -> Result<PlantModel, DesignError> {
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
    if p.urdf.is_none() {
        for (key, present) in [
            ("tip_link", p.tip_link.is_some()),
            ("locked", p.locked.is_some()),
        ] {
            if present {
                return Err(ctx.err(
                    "plant",
                    key,
                    "only for a chain loaded from urdf = \"file.urdf\" (presets and [[plant.links]] end at their last link)",
                ));
            }
        }
    }
    if let Some(name) = p.preset.as_deref() {
        if p.tip.is_some() {
            return Err(ctx.err(
                "plant",
                "tip",
                "presets fix their output map; use urdf or [[plant.links]] to choose a tip",
            ));
        }
        let Some((c, output)) = chain_preset(name).map_err(|e| ctx.plant_err("preset", e))? else {
            return Err(ctx.err(
                "plant",
                "preset",
                format!("\"{name}\" is not a chain preset (ta81-arm, planar-2link)"),
            ));
        };
        // The output map depends on the kinematics only, not on gravity.
        return Ok(PlantModel::Chain {
            chain: with_gravity(c, "gravity")?,
            output,
        });
    }
    let tip = Vector3::from(opt_arr::<3>(ctx, "plant", "tip", p.tip.as_ref(), [0.0; 3])?);
    let (chain, point) = if let Some(file) = &p.urdf {
        let path = if base_dir == Path::new(".") || Path::new(file).is_absolute() {
            PathBuf::from(file)
        } else {
            base_dir.join(file)
        };
        let options = UrdfOptions {
            tip_link: p.tip_link.clone(),
            locked: p
                .locked
                .iter()
                .flatten()
                .map(|(k, v)| (k.clone(), *v))
                .collect(),
        };
        // The URDF's own file and line, then the design file's key.
        let m = SerialChain::from_urdf_file_with(&path, &options).map_err(|e| match e {
            agon_plant::PlantError::InvalidOptions { ref what, .. } if what == "locked" => {
                ctx.plant_err("locked", e)
            }
            // Leaves that tie for the default tip: blamed on the urdf key when
            // tip_link is not written.
            agon_plant::PlantError::InvalidOptions { .. } if p.tip_link.is_none() => {
                ctx.plant_ctx("plant", "urdf", "", e)
            }
            agon_plant::PlantError::InvalidOptions { .. } => ctx.plant_err("tip_link", e),
            e => DesignError::at_urdf_line(e, Some(ctx.at("plant", "urdf")))
                .unwrap_or_else(|other| ctx.plant_err("urdf", other)),
        })?;
        warnings.extend(m.warnings.iter().cloned());
        let point = m.tip_point(tip);
        (with_gravity(m.chain, "urdf")?, point)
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
        let c =
            SerialChain::with_gravity(joints, links, g).map_err(|e| ctx.plant_err("links", e))?;
        (c, tip)
    };
    let output = FramePointMap::new(&chain, point).map_err(|e| ctx.plant_err("tip", e))?;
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
        .map_err(|e| ctx.plant_at("plant", &key("inertia"), e))?;
    Ok((joint, link))
}

/// The elastic rig at rest in equilibrium at `q0` with its pretension: the user's
/// `pretension`, or for a preset the bias allocation [Y97 (3.6)] of zero wrench
/// (the gravity-free rig at rest), `T = (I - B^+ B) N` with `B = r W(q0)` and `N`
/// the design's `bias_torque` for every motor, as tensions `f = T / r`.
pub(crate) fn elastic_at(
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
                .map_err(|e| ctx.plant_at("initial", "q", e))?
                * r;
            let a = bias_allocation(&b, &[0.0, 0.0], &vec![bias_torque; n], None)
                .map_err(|e| ctx.synth_at("controller", "bias_torque", e))?;
            let f: Vec<f64> = a.torques.iter().map(|t| t / r).collect();
            if f.iter().any(|fi| fi.is_nan() || *fi <= 0.0) {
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
