//! The certificate of a certified run, and its independent check: every leaf box's
//! enclosure recomputed from the model and property recorded in the file, and the
//! leaves shown to cover the region.
//!
//! The cover check is in [`super::cover`]; the model and property records in
//! [`super::spec`].

use serde::{Deserialize, Serialize};

use super::cover::covers;
use super::properties::OUTSIDE;
use super::spec::{finite, with_certify, ModelSpec, PropertySpec};
use super::Leaf;
use crate::interval::Interval;
use crate::Status;

/// The certificate format's name and version.
pub const FORMAT: &str = "agon-certificate/1";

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
