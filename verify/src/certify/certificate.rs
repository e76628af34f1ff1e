//! The certificate of a certified run, and its independent check: every leaf box's
//! enclosure recomputed from the model and property recorded in the file, and the
//! leaves shown to cover the region.
//!
//! Cover: a box is covered when one leaf contains it; otherwise it is cut at a face
//! of a leaf meeting its interior (nearest its middle, along its widest coordinate)
//! and both halves are checked. Every cut is at a leaf face, so the recursion ends;
//! a box that no leaf meets is a gap.

use agon_plant::TendonGeometry;
use serde::{Deserialize, Serialize};

use super::properties::OUTSIDE;
use super::{
    BiasTorqueCertify, Certify, ChainSpec, FeasibilityCertify, ForceSet, Leaf, MassCertify, RigSpec,
};
use crate::interval::Interval;
use crate::Status;

/// The certificate format's name and version.
pub const FORMAT: &str = "agon-certificate/1";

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

/// A counterexample as recorded: the point and its margin's enclosed upper bound.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecordedCounterexample {
    /// The configuration.
    pub q: Vec<f64>,
    /// Upper bound of the margin there (`< 0`).
    pub margin_upper: f64,
}

/// A certified run's record (JSON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// [`FORMAT`].
    pub format: String,
    /// The property's name.
    pub property: String,
    /// What it states.
    pub statement: String,
    /// The verdict claimed.
    pub status: Status,
    /// The model.
    pub model: ModelSpec,
    /// The property's parameters.
    pub spec: PropertySpec,
    /// The region's lower corner.
    pub region_lo: Vec<f64>,
    /// The region's upper corner.
    pub region_hi: Vec<f64>,
    /// What the verdict assumes.
    pub assumptions: Vec<String>,
    /// Boxes enclosed by the search.
    pub boxes: usize,
    /// The closed boxes.
    pub leaves: Vec<Leaf>,
    /// Boxes left open (for `undecided`).
    #[serde(default)]
    pub unresolved: Vec<[Vec<f64>; 2]>,
    /// The counterexample (for `fails`).
    #[serde(default)]
    pub counterexample: Option<RecordedCounterexample>,
}

fn finite(what: &str, v: &[f64]) -> Result<(), String> {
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

/// What checking a certificate found.
#[derive(Debug, Clone, PartialEq)]
pub struct CertificateCheck {
    /// The claim holds: for `proved`, every leaf re-verified and the leaves cover the
    /// region; for `fails`, the counterexample re-verified.
    pub holds: bool,
    /// Leaves re-verified.
    pub leaves_checked: usize,
    /// What did not check (empty when it holds).
    pub problems: Vec<String>,
}

fn q_box(lo: &[f64], hi: &[f64]) -> Vec<Interval> {
    lo.iter()
        .zip(hi)
        .map(|(&l, &h)| Interval::new(l, h))
        .collect()
}

/// Re-verifies `cert` independently of the run that wrote it.
///
/// # Errors
/// A malformed certificate (format, dimensions, an invalid model or property).
pub fn check_certificate(cert: &Certificate) -> Result<CertificateCheck, String> {
    if cert.format != FORMAT {
        return Err(format!(
            "format: expected \"{FORMAT}\", got \"{}\"",
            cert.format
        ));
    }
    let n = cert.model.nq();
    if cert.region_lo.len() != n || cert.region_hi.len() != n {
        return Err(format!("region_lo/region_hi: expected {n} numbers each"));
    }
    finite("region_lo", &cert.region_lo)?;
    finite("region_hi", &cert.region_hi)?;
    for (k, l) in cert.leaves.iter().enumerate() {
        if l.lo.len() != n || l.hi.len() != n {
            return Err(format!("leaves[{k}]: expected {n} numbers in lo and hi"));
        }
    }
    with_certify(&cert.model, &cert.spec, |p| {
        let mut problems = Vec::new();
        if p.name() != cert.property {
            problems.push(format!(
                "property \"{}\" but the spec is {}",
                cert.property,
                p.name()
            ));
        }
        match cert.status {
            Status::Fails => {
                match &cert.counterexample {
                    None => problems.push("status fails without a counterexample".into()),
                    Some(c) if c.q.len() != n => {
                        problems.push(format!("counterexample: expected {n} coordinates"))
                    }
                    Some(c) => {
                        let m = p.enclose(&q_box(&c.q, &c.q)).margin;
                        let inside =
                            c.q.iter()
                                .zip(cert.region_lo.iter().zip(&cert.region_hi))
                                .all(|(x, (l, h))| l <= x && x <= h);
                        if !(m.hi < 0.0 && inside) {
                            problems.push(format!(
                                "counterexample at {:?}: margin enclosed in [{}, {}], not below 0 inside the region",
                                c.q, m.lo, m.hi
                            ));
                        }
                    }
                }
                return CertificateCheck {
                    holds: problems.is_empty(),
                    leaves_checked: 0,
                    problems,
                };
            }
            Status::Proved => {}
            other => problems.push(format!(
                "status {}: the certificate does not prove the property",
                other.key()
            )),
        }
        for (k, l) in cert.leaves.iter().enumerate() {
            let within = (0..n).all(|i| {
                cert.region_lo[i] <= l.lo[i] && l.lo[i] <= l.hi[i] && l.hi[i] <= cert.region_hi[i]
            });
            if !within {
                problems.push(format!("leaves[{k}]: not a box inside the region"));
                continue;
            }
            let e = p.enclose(&q_box(&l.lo, &l.hi));
            let ok = if l.test == OUTSIDE {
                e.test == OUTSIDE
            } else {
                e.test != OUTSIDE
                    && e.margin.lo >= 0.0
                    && l.margin_lower.is_some_and(|v| v >= 0.0 && v <= e.margin.lo)
            };
            if !ok {
                problems.push(format!(
                    "leaves[{k}]: recomputed {} with margin >= {}, the certificate claims {} with margin >= {:?}",
                    e.test, e.margin.lo, l.test, l.margin_lower
                ));
            }
        }
        if !covers(&cert.region_lo, &cert.region_hi, &cert.leaves) {
            problems.push("the leaves do not cover the region".into());
        }
        CertificateCheck {
            holds: problems.is_empty(),
            leaves_checked: cert.leaves.len(),
            problems,
        }
    })
}

/// Whether the leaf boxes cover the box `[lo, hi]` (see the module docs).
pub fn covers(lo: &[f64], hi: &[f64], leaves: &[Leaf]) -> bool {
    let n = lo.len();
    let meets = |l: &Leaf, a: &[f64], b: &[f64]| {
        (0..n).all(|k| {
            if b[k] > a[k] {
                l.lo[k] < b[k] && l.hi[k] > a[k]
            } else {
                l.lo[k] <= a[k] && a[k] <= l.hi[k]
            }
        })
    };
    let contains =
        |l: &Leaf, a: &[f64], b: &[f64]| (0..n).all(|k| l.lo[k] <= a[k] && b[k] <= l.hi[k]);
    let mut stack = vec![(
        lo.to_vec(),
        hi.to_vec(),
        (0..leaves.len()).collect::<Vec<_>>(),
    )];
    while let Some((a, b, ids)) = stack.pop() {
        let ids: Vec<usize> = ids
            .into_iter()
            .filter(|&i| meets(&leaves[i], &a, &b))
            .collect();
        if ids.is_empty() {
            return false;
        }
        if ids.iter().any(|&i| contains(&leaves[i], &a, &b)) {
            continue;
        }
        // A face strictly inside, nearest the middle of the widest coordinate.
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&x, &y| (b[y] - a[y]).total_cmp(&(b[x] - a[x])));
        let cut = order.iter().find_map(|&k| {
            let mid = a[k] + 0.5 * (b[k] - a[k]);
            ids.iter()
                .flat_map(|&i| [leaves[i].lo[k], leaves[i].hi[k]])
                .filter(|&v| a[k] < v && v < b[k])
                .min_by(|x, y| (x - mid).abs().total_cmp(&(y - mid).abs()))
                .map(|v| (k, v))
        });
        let Some((k, v)) = cut else {
            // Leaves meet the box but none contains it and none has a face inside
            // it: impossible for boxes; treat as a gap.
            return false;
        };
        let (mut b1, mut a2) = (b.clone(), a.clone());
        b1[k] = v;
        a2[k] = v;
        stack.push((a, b1, ids.clone()));
        stack.push((a2, b, ids));
    }
    true
}
