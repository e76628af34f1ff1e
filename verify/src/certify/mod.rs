//! `--certify`: a branch-and-bound over a box of configurations with rigorous
//! interval enclosures of a property's margin, giving `proved` (every point of the
//! box, in the stated model, with all rounding and libm error enclosed), `fails`
//! (a counterexample whose margin is enclosed below 0 at its exact coordinates) or
//! `undecided` (the unresolved boxes and their share of the box's volume).
//!
//! The driver ([`certify`]) keeps a frontier of boxes, level by level (in parallel):
//! a box whose enclosed margin has a lower bound `>= 0` is closed (a leaf of the
//! certificate); otherwise the margin is evaluated at its midpoint, and a negative
//! value is re-checked by the enclosure of the degenerate box at that point (upper
//! bound `< 0`: a counterexample); otherwise the box is bisected along the coordinate
//! whose fixing at its midpoint tightens the enclosure most (ties: the largest width
//! relative to the region's). The search stops at a box budget.
//! Interval enclosures overestimate by `O(width)` (Moore, Kearfott, Cloud 2009, 6.1),
//! so every box with a positive margin is closed after finitely many bisections.
//!
//! # References
//! R. B. Kearfott, *Rigorous Global Search*, Kluwer 1996, ch. 5 (branch and bound
//! with interval enclosures); Moore, Kearfott, Cloud, *Introduction to Interval
//! Analysis*, SIAM 2009, 6.1 and ch. 8.

use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::interval::Interval;

pub mod certificate;
pub mod chain;
pub mod cover;
pub mod dual;
pub mod eigen;
pub mod properties;
pub mod report;
pub mod rig;
pub mod spec;

pub use certificate::{check_certificate, Certificate, CertificateCheck};
pub use chain::ChainSpec;
pub use properties::{BiasTorqueCertify, FeasibilityCertify, IntervalMass, MassCertify};
pub use report::{assumptions, certify_spec, CertifiedRun};
pub use rig::RigSpec;
pub use spec::{with_certify, ModelSpec, PropertySpec};

/// A force set (N), as the certificate records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ForceSet {
    /// The disk of radius `radius` about `center`.
    Disk {
        /// Centre (N).
        center: [f64; 2],
        /// Radius (N).
        radius: f64,
    },
    /// `[fx_min, fx_max] x [fy_min, fy_max]`.
    Box {
        /// `[fx_min, fx_max]`.
        fx: [f64; 2],
        /// `[fy_min, fy_max]`.
        fy: [f64; 2],
    },
    /// Explicit forces.
    List(Vec<[f64; 2]>),
}

impl From<&agon_synth::WrenchSet> for ForceSet {
    fn from(w: &agon_synth::WrenchSet) -> Self {
        match w {
            agon_synth::WrenchSet::Disk { center, radius } => Self::Disk {
                center: *center,
                radius: *radius,
            },
            agon_synth::WrenchSet::Box { fx, fy } => Self::Box { fx: *fx, fy: *fy },
            agon_synth::WrenchSet::List(l) => Self::List(l.clone()),
        }
    }
}

/// A property's margin enclosed over a box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Enclosure {
    /// Encloses the margin at every point of the box (`>= 0` where it holds).
    pub margin: Interval,
    /// The test that decided it, e.g. `weyl-cholesky`, `zonotope-facets`.
    pub test: &'static str,
    /// Enclosures of the reported quantities' ends (e.g. `lambda_min`,
    /// `lambda_max`): the lower end of the first and the upper of the second bound them.
    pub range: Option<[Interval; 2]>,
}

/// A property that can be enclosed over boxes of configurations (one type per
/// property in [`properties`]).
pub trait Certify: Sync {
    /// The command-line and JSON name, e.g. `mass-matrix`.
    fn name(&self) -> &'static str;
    /// The property in words, with its equation reference.
    fn statement(&self) -> String;
    /// Coordinates of a box (the configuration `q`).
    fn dim(&self) -> usize;
    /// Names of [`Enclosure::range`]'s ends.
    fn range_names(&self) -> Option<[&'static str; 2]> {
        None
    }
    /// The margin enclosed over the box `q`.
    fn enclose(&self, q: &[Interval]) -> Enclosure;
    /// The margin at a point (the middle of the point's enclosure by default).
    fn evaluate(&self, x: &[f64]) -> f64 {
        let q: Vec<Interval> = x.iter().map(|&v| Interval::point(v)).collect();
        self.enclose(&q).margin.mid()
    }
}

/// How far the search goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CertifyOptions {
    /// Most boxes enclosed before the search stops `undecided`.
    pub max_boxes: usize,
}

impl Default for CertifyOptions {
    fn default() -> Self {
        Self { max_boxes: 200_000 }
    }
}

/// A closed box of the certificate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Leaf {
    /// Lower corner.
    pub lo: Vec<f64>,
    /// Upper corner.
    pub hi: Vec<f64>,
    /// The test that closed it.
    pub test: String,
    /// Its margin's lower bound (`>= 0`; `None` for a box outside the region's
    /// workspace, which the property does not cover).
    pub margin_lower: Option<f64>,
}

/// What the search found.
#[derive(Debug, Clone, PartialEq)]
pub struct CertifyOutcome {
    /// `proved`, `fails` or `undecided`.
    pub status: crate::Status,
    /// The closed boxes.
    pub leaves: Vec<Leaf>,
    /// Boxes left open when the budget ran out (or too thin to bisect).
    pub unresolved: Vec<(Vec<f64>, Vec<f64>)>,
    /// Their share of the region's volume.
    pub unresolved_volume_share: f64,
    /// A counterexample and its margin's enclosure there (upper bound `< 0`).
    pub counterexample: Option<(Vec<f64>, Interval)>,
    /// Boxes enclosed.
    pub boxes: usize,
    /// Lower bound of the first reported quantity, upper bound of the second, over
    /// the closed boxes.
    pub range: Option<[f64; 2]>,
    /// The smallest margin lower bound over the closed boxes.
    pub margin_lower: f64,
    /// Wall time (s).
    pub seconds: f64,
}

enum Step {
    Closed(Leaf, Option<[Interval; 2]>),
    Fails(Vec<f64>, Interval),
    Split(Box<[Vec<f64>; 4]>),
    Stuck,
}

/// One box: close it, refute it at its midpoint, or bisect it.
fn step(p: &dyn Certify, lo: &[f64], hi: &[f64], scale: &[f64]) -> Step {
    let q: Vec<Interval> = lo
        .iter()
        .zip(hi)
        .map(|(&l, &h)| Interval::new(l, h))
        .collect();
    let e = p.enclose(&q);
    if e.margin.lo >= 0.0 || e.test == properties::OUTSIDE {
        let inside = e.test != properties::OUTSIDE;
        return Step::Closed(
            Leaf {
                lo: lo.to_vec(),
                hi: hi.to_vec(),
                test: e.test.into(),
                margin_lower: inside.then_some(e.margin.lo),
            },
            e.range.filter(|_| inside),
        );
    }
    let x: Vec<f64> = q.iter().map(|i| i.mid()).collect();
    if p.evaluate(&x) < 0.0 {
        let at: Vec<Interval> = x.iter().map(|&v| Interval::point(v)).collect();
        let m = p.enclose(&at).margin;
        if m.hi < 0.0 {
            return Step::Fails(x, m);
        }
    }
    // Bisect the coordinate that costs the enclosure most: the one whose fixing at
    // its midpoint raises the margin's lower bound most (a derivative-free stand-in
    // for Kearfott's smear, |dm/dq_k| w_k), ties to the largest relative width.
    let mut best: Option<(usize, f64, f64)> = None;
    for k in 0..lo.len() {
        let mid = x[k];
        if !(lo[k] < mid && mid < hi[k]) || scale[k] <= 0.0 {
            continue;
        }
        let w = (hi[k] - lo[k]) / scale[k];
        let mut fixed = q.clone();
        fixed[k] = Interval::point(mid);
        let gain = p.enclose(&fixed).margin.lo;
        let gain = if gain.is_nan() {
            f64::NEG_INFINITY
        } else {
            gain
        };
        let better = match best {
            None => true,
            Some((_, g, bw)) => gain > g || (gain == g && w > bw),
        };
        if better {
            best = Some((k, gain, w));
        }
    }
    let Some((k, _, _)) = best else {
        return Step::Stuck;
    };
    let (mut hi_a, mut lo_b) = (hi.to_vec(), lo.to_vec());
    hi_a[k] = x[k];
    lo_b[k] = x[k];
    Step::Split(Box::new([lo.to_vec(), hi_a, lo_b, hi.to_vec()]))
}

/// The volume share of `[lo, hi]` in a region of widths `scale` (degenerate
/// coordinates ignored).
pub(crate) fn volume_share(lo: &[f64], hi: &[f64], scale: &[f64]) -> f64 {
    lo.iter()
        .zip(hi)
        .zip(scale)
        .filter(|(_, s)| **s > 0.0)
        .map(|((l, h), s)| (h - l) / s)
        .product()
}

/// Branch and bound of `p` over the box `[lo, hi]` (see the module docs).
pub fn certify(p: &dyn Certify, lo: &[f64], hi: &[f64], opts: &CertifyOptions) -> CertifyOutcome {
    let start = Instant::now();
    let scale: Vec<f64> = lo.iter().zip(hi).map(|(l, h)| h - l).collect();
    let mut frontier = vec![(lo.to_vec(), hi.to_vec())];
    let mut leaves = Vec::new();
    let mut unresolved = Vec::new();
    let mut counterexample: Option<(Vec<f64>, Interval)> = None;
    let mut range: Option<[f64; 2]> = None;
    let mut boxes = 0;
    while !frontier.is_empty() && counterexample.is_none() {
        if boxes + frontier.len() > opts.max_boxes {
            break;
        }
        boxes += frontier.len();
        let steps: Vec<Step> = frontier
            .par_iter()
            .map(|(l, h)| step(p, l, h, &scale))
            .collect();
        let mut next = Vec::with_capacity(frontier.len() * 2);
        for (s, b) in steps.into_iter().zip(frontier) {
            match s {
                Step::Closed(leaf, r) => {
                    if let Some([a, b]) = r {
                        range = Some(match range {
                            None => [a.lo, b.hi],
                            Some([x, y]) => [x.min(a.lo), y.max(b.hi)],
                        });
                    }
                    leaves.push(leaf);
                }
                Step::Fails(x, m) => {
                    let worse = match &counterexample {
                        None => true,
                        Some((_, c)) => m.hi < c.hi,
                    };
                    if worse {
                        counterexample = Some((x, m));
                    }
                }
                Step::Split(s) => {
                    let [la, ha, lb, hb] = *s;
                    next.push((la, ha));
                    next.push((lb, hb));
                }
                Step::Stuck => unresolved.push(b),
            }
        }
        frontier = next;
    }
    unresolved.extend(frontier);
    let share: f64 = unresolved
        .iter()
        .map(|(l, h)| volume_share(l, h, &scale))
        .sum();
    let status = if counterexample.is_some() {
        crate::Status::Fails
    } else if unresolved.is_empty() {
        crate::Status::Proved
    } else {
        crate::Status::Undecided
    };
    let margin_lower = leaves
        .iter()
        .filter_map(|l| l.margin_lower)
        .fold(f64::INFINITY, f64::min);
    CertifyOutcome {
        status,
        leaves,
        unresolved_volume_share: if status == crate::Status::Undecided {
            share
        } else {
            0.0
        },
        unresolved,
        counterexample,
        boxes,
        range,
        margin_lower,
        seconds: start.elapsed().as_secs_f64(),
    }
}
