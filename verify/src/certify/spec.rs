//! The model and property a certificate records, their validation, and the
//! certified property built from them ([`with_certify`]).

use agon_plant::TendonGeometry;
use serde::{Deserialize, Serialize};

use super::{
    BiasTorqueCertify, Certify, ChainSpec, FeasibilityCertify, ForceSet, MassCertify, RigSpec,
};

/// The model a certificate assumed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ModelSpec {
    /// A planar tendon rig.
    TendonRig(RigSpec),
    /// A serial chain.
    Chain(ChainSpec),
}

/// The property a certificate proves, with its parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum PropertySpec {
    /// `lambda_min >= max(ratio lambda_max, floor)`.
    MassMatrix {
        /// Smallest `lambda_min / lambda_max`.
        ratio: f64,
        /// Smallest `lambda_min` (kg m^2).
        floor: f64,
    },
    /// The force set producible with tensions in `[t_min, t_max] / r`.
    Feasibility {
        /// `tension-positivity` or `feasibility`.
        name: String,
        /// Lower torque bounds (N m).
        t_min: Vec<f64>,
        /// Upper torque bounds (N m).
        t_max: Vec<f64>,
        /// The forces (N).
        forces: ForceSet,
    },
    /// The bias allocation's torques within `[t_min, t_max]`.
    BiasTorques {
        /// Lower torque bounds (N m).
        t_min: Vec<f64>,
        /// Upper torque bounds (N m).
        t_max: Vec<f64>,
        /// Bias torque `N` (N m).
        bias: f64,
        /// The forces (N).
        forces: ForceSet,
    },
}

pub(crate) fn finite(what: &str, v: &[f64]) -> Result<(), String> {
    match v.iter().find(|x| !x.is_finite()) {
        Some(x) => Err(format!("{what}: expected finite numbers, got {x}")),
        None => Ok(()),
    }
}

impl ModelSpec {
    /// Coordinates of its configuration.
    pub fn nq(&self) -> usize {
        match self {
            Self::TendonRig(_) => 2,
            Self::Chain(c) => c.nq(),
        }
    }

    fn check(&self) -> Result<(), String> {
        match self {
            Self::TendonRig(r) => {
                for p in &r.passage_points {
                    finite("model.passage_points", p)?;
                }
                for (k, v) in [
                    ("mass", r.mass),
                    ("pulley_radius", r.pulley_radius),
                    ("rotor_inertia", r.rotor_inertia),
                ] {
                    if !(v.is_finite() && v > 0.0) {
                        return Err(format!("model.{k}: expected a number > 0, got {v}"));
                    }
                }
                Ok(())
            }
            Self::Chain(c) => {
                if c.joints.is_empty() {
                    return Err("model.joints: expected at least one joint".into());
                }
                for j in &c.joints {
                    if j.kind != "revolute" && j.kind != "prismatic" {
                        return Err(format!(
                            "model.joints.kind: expected revolute or prismatic, got \"{}\"",
                            j.kind
                        ));
                    }
                    finite("model.joints.axis", &j.axis)?;
                    finite("model.joints.translation", &j.translation)?;
                    finite("model.joints.com", &j.com)?;
                    finite("model.joints.mass", &[j.mass])?;
                    for r in j.rotation.iter().chain(&j.inertia) {
                        finite("model.joints.rotation/inertia", r)?;
                    }
                    if j.axis.iter().all(|a| *a == 0.0) {
                        return Err("model.joints.axis: expected a nonzero vector".into());
                    }
                }
                Ok(())
            }
        }
    }

    /// The workspace polygon of a rig (counter-clockwise).
    fn hull(&self) -> Result<Vec<[f64; 2]>, String> {
        let Self::TendonRig(r) = self else {
            return Err("model: this property needs a tendon rig".into());
        };
        let g = TendonGeometry::new(&r.passage_points).map_err(|e| format!("model: {e}"))?;
        Ok(g.workspace_polygon().iter().map(|v| [v[0], v[1]]).collect())
    }
}

fn check_bounds(n: usize, t_min: &[f64], t_max: &[f64]) -> Result<(), String> {
    if t_min.len() != n || t_max.len() != n {
        return Err(format!(
            "spec.t_min/t_max: expected {n} bounds each (one per tendon), got {} and {}",
            t_min.len(),
            t_max.len()
        ));
    }
    finite("spec.t_min", t_min)?;
    finite("spec.t_max", t_max)?;
    if t_min.iter().zip(t_max).any(|(a, b)| a >= b) {
        return Err("spec.t_min/t_max: expected t_min < t_max for every motor".into());
    }
    Ok(())
}

fn check_forces(f: &ForceSet) -> Result<(), String> {
    match f {
        ForceSet::Disk { center, radius } => {
            finite("spec.forces.disk.center", center)?;
            if !(radius.is_finite() && *radius >= 0.0) {
                return Err(format!(
                    "spec.forces.disk.radius: expected >= 0, got {radius}"
                ));
            }
            Ok(())
        }
        ForceSet::Box { fx, fy } => {
            finite("spec.forces.box", &[fx[0], fx[1], fy[0], fy[1]])?;
            if fx[0] > fx[1] || fy[0] > fy[1] {
                return Err("spec.forces.box: expected min <= max".into());
            }
            Ok(())
        }
        ForceSet::List(l) if l.is_empty() => Err("spec.forces.list: expected a force".into()),
        ForceSet::List(l) => l.iter().try_for_each(|f| finite("spec.forces.list", f)),
    }
}

/// Builds the property of `spec` on `model` and runs `f` on it.
///
/// # Errors
/// A description of what in the model or the parameters is not valid.
pub fn with_certify<R>(
    model: &ModelSpec,
    spec: &PropertySpec,
    f: impl FnOnce(&dyn Certify) -> R,
) -> Result<R, String> {
    model.check()?;
    match spec {
        PropertySpec::MassMatrix { ratio, floor } => {
            finite("spec.ratio/floor", &[*ratio, *floor])?;
            Ok(match model {
                ModelSpec::TendonRig(r) => f(&MassCertify::new(r, *ratio, *floor)),
                ModelSpec::Chain(c) => f(&MassCertify::new(c, *ratio, *floor)),
            })
        }
        PropertySpec::Feasibility {
            name,
            t_min,
            t_max,
            forces,
        } => {
            let hull = model.hull()?;
            let ModelSpec::TendonRig(r) = model else {
                return Err("model: feasibility needs a tendon rig".into());
            };
            check_bounds(r.passage_points.len(), t_min, t_max)?;
            check_forces(forces)?;
            let name = match name.as_str() {
                "tension-positivity" => "tension-positivity",
                "feasibility" => "feasibility",
                other => {
                    return Err(format!(
                        "spec.name: expected tension-positivity or feasibility, got \"{other}\""
                    ))
                }
            };
            let p = FeasibilityCertify::new(
                r,
                hull,
                t_min.clone(),
                t_max.clone(),
                forces.clone(),
                name,
            );
            Ok(f(&p))
        }
        PropertySpec::BiasTorques {
            t_min,
            t_max,
            bias,
            forces,
        } => {
            let hull = model.hull()?;
            let ModelSpec::TendonRig(r) = model else {
                return Err("model: torque-bounds needs a tendon rig".into());
            };
            check_bounds(r.passage_points.len(), t_min, t_max)?;
            check_forces(forces)?;
            finite("spec.bias", &[*bias])?;
            let p = BiasTorqueCertify::new(
                r,
                hull,
                t_min.clone(),
                t_max.clone(),
                *bias,
                forces.clone(),
            );
            Ok(f(&p))
        }
    }
}
