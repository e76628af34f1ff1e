//! A certified run as a [`PropertyReport`] row (status `proved`, `fails` or
//! `undecided`, with the search's figures in `details`) and as a [`Certificate`].

use serde_json::{json, Map, Value};

use super::certificate::{RecordedCounterexample, FORMAT};
use super::spec::with_certify;
use super::{
    certify, Certificate, Certify, CertifyOptions, CertifyOutcome, ModelSpec, PropertySpec,
};
use crate::interval::LIBM_ULPS;
use crate::property::{Counterexample, PropertyReport};
use crate::sampling::Sampler;
use crate::Status;

/// What a certified verdict assumes, in words (printed with `proved`).
pub fn assumptions(model: &str) -> Vec<String> {
    vec![
        format!("the model as stated ({model}), in exact real arithmetic: nothing outside it (friction, compliance, parameter error) is covered"),
        "IEEE 754 binary64 arithmetic in round-to-nearest (the rounding mode is never changed): every + - * / sqrt result is widened outward by one ulp".into(),
        format!("the platform libm's sin and cos within {LIBM_ULPS} ulps (results widened by {} ulps; glibc documents at most 1 ulp) for arguments up to 1e6 in magnitude", LIBM_ULPS + 1),
        "the region is the closed box of configurations (for a tendon rig's force properties: its part inside the workspace polygon)".into(),
    ]
}

/// The report row of a search of `p` over `[lo, hi]`.
pub fn report(
    p: &dyn Certify,
    o: &CertifyOutcome,
    lo: &[f64],
    hi: &[f64],
    model: &str,
) -> PropertyReport {
    let mut details = Map::new();
    details.insert("mode".into(), "certified".into());
    details.insert("boxes".into(), o.boxes.into());
    details.insert("leaves".into(), o.leaves.len().into());
    details.insert("unresolved_boxes".into(), o.unresolved.len().into());
    details.insert(
        "unresolved_volume_share".into(),
        o.unresolved_volume_share.into(),
    );
    details.insert("region".into(), json!({ "lo": lo, "hi": hi }));
    details.insert("seconds".into(), o.seconds.into());
    if o.status == Status::Proved {
        details.insert("assumptions".into(), Value::from(assumptions(model)));
    }
    let mut bounds = Map::new();
    if let (Some(names), Some([a, b]), Status::Proved) = (p.range_names(), o.range, o.status) {
        bounds.insert(format!("{}_lower", names[0]), a.into());
        bounds.insert(format!("{}_upper", names[1]), b.into());
    }
    let counterexample = o.counterexample.as_ref().map(|(x, m)| {
        let mut point = Map::new();
        point.insert("q".into(), Value::from(x.clone()));
        Counterexample {
            point,
            margin: m.hi,
            value: m.hi,
            index: None,
            component: None,
            rechecked: true,
        }
    });
    let (margin, worst) = match &o.counterexample {
        Some((_, m)) => (m.hi, m.hi),
        None if o.status == Status::Proved => {
            (o.margin_lower, o.range.map_or(o.margin_lower, |r| r[0]))
        }
        None => (f64::NAN, f64::NAN),
    };
    let reason = (o.status == Status::Undecided).then(|| {
        format!(
            "{} boxes unresolved after {} enclosures ({:.3e} of the region's volume); raise --max-boxes or narrow --region",
            o.unresolved.len(),
            o.boxes,
            o.unresolved_volume_share
        )
    });
    PropertyReport {
        property: p.name().into(),
        statement: p.statement(),
        status: o.status,
        samples: o.boxes as u64,
        skipped: 0,
        worst_value: worst,
        margin,
        counterexample,
        bounds,
        seed: 0,
        sampler: Sampler::Grid,
        throughput_states_per_s: if o.seconds > 0.0 {
            o.boxes as f64 / o.seconds
        } else {
            f64::INFINITY
        },
        worst_index: None,
        sample_margin: None,
        drawn: o.boxes as u64,
        shard: (0, 1),
        reason,
        details,
        map: None,
    }
}

/// A certified run: the report row and the certificate.
#[derive(Debug, Clone, PartialEq)]
pub struct CertifiedRun {
    /// The row of `agon verify --json`.
    pub report: PropertyReport,
    /// The certificate.
    pub certificate: Certificate,
}

/// Certifies `spec` on `model` over `[lo, hi]`.
///
/// # Errors
/// An invalid model or property, or a region of the wrong dimension or not a box.
pub fn certify_spec(
    model: &ModelSpec,
    spec: &PropertySpec,
    lo: &[f64],
    hi: &[f64],
    opts: &CertifyOptions,
) -> Result<CertifiedRun, String> {
    let n = model.nq();
    if lo.len() != n || hi.len() != n {
        return Err(format!(
            "--region: expected {n} coordinate ranges, got {}",
            lo.len()
        ));
    }
    if lo.iter().chain(hi).any(|v| !v.is_finite()) || lo.iter().zip(hi).any(|(l, h)| l > h) {
        return Err(format!(
            "--region: expected finite pairs lo <= hi, got lo {lo:?}, hi {hi:?}"
        ));
    }
    let what = match model {
        ModelSpec::TendonRig(r) => format!(
            "planar tendon rig, {} passage points",
            r.passage_points.len()
        ),
        ModelSpec::Chain(c) => format!("serial chain, {} joints", c.nq()),
    };
    with_certify(model, spec, |p| {
        let o = certify(p, lo, hi, opts);
        let report = report(p, &o, lo, hi, &what);
        let certificate = Certificate {
            format: FORMAT.into(),
            property: p.name().into(),
            statement: p.statement(),
            status: o.status,
            model: model.clone(),
            spec: spec.clone(),
            region_lo: lo.to_vec(),
            region_hi: hi.to_vec(),
            assumptions: assumptions(&what),
            boxes: o.boxes,
            leaves: o.leaves.clone(),
            unresolved: o
                .unresolved
                .iter()
                .map(|(l, h)| [l.clone(), h.clone()])
                .collect(),
            counterexample: o
                .counterexample
                .as_ref()
                .map(|(x, m)| RecordedCounterexample {
                    q: x.clone(),
                    margin_upper: m.hi,
                }),
        };
        CertifiedRun {
            report,
            certificate,
        }
    })
}
