//! Merging the reports of a sharded sweep (`agon verify --shard i/n`, one run per shard)
//! into the verdict of the unsharded run.

use std::collections::BTreeMap;

use crate::error::{Result, VerifyError};
use crate::property::PropertyReport;

/// The key that identifies one property row across shards: its name and details.
fn key(r: &PropertyReport) -> String {
    format!(
        "{}|{}",
        r.property,
        serde_json::Value::Object(r.details.clone())
    )
}

/// Merges the property reports of every shard of one sweep into one list, in the
/// first shard's order. Sampled rows combine their counts and bounds and keep the
/// worst sampled point by `(sample_margin, worst_index)`, the rule an unsharded run
/// uses, so the merged verdict, worst point and counterexample are the unsharded
/// run's (timings aside). Rows that are not sharded (checks along a run) must agree
/// and are kept once.
///
/// # Errors
/// [`VerifyError::InvalidOption`] when the shards do not form one sweep: different
/// shard counts, a shard missing or given twice, different seeds, samplers or sample
/// counts, or different property rows.
pub fn merge(shards: &[Vec<PropertyReport>]) -> Result<Vec<PropertyReport>> {
    let bad = |reason: String| VerifyError::InvalidOption {
        what: "merge".into(),
        reason,
    };
    let Some(first) = shards.first() else {
        return Err(bad("no shard reports to merge".into()));
    };
    let mut order = Vec::new();
    let mut rows: BTreeMap<String, Vec<&PropertyReport>> = BTreeMap::new();
    for (s, reports) in shards.iter().enumerate() {
        for r in reports {
            let k = key(r);
            if s == 0 {
                order.push(k.clone());
            } else if !rows.contains_key(&k) {
                return Err(bad(format!(
                    "shard file {} has a row ({}) the first one lacks",
                    s + 1,
                    r.property
                )));
            }
            rows.entry(k).or_default().push(r);
        }
    }
    let mut out = Vec::with_capacity(order.len());
    for k in &order {
        let group = &rows[k];
        if group.len() != shards.len() {
            return Err(bad(format!(
                "property {} is in {} of the {} shard files",
                group[0].property,
                group.len(),
                shards.len()
            )));
        }
        out.push(merge_row(group).map_err(bad)?);
    }
    let _ = first;
    Ok(out)
}

fn merge_row(group: &[&PropertyReport]) -> std::result::Result<PropertyReport, String> {
    let r0 = group[0];
    let n = r0.shard.1;
    if n == 1 {
        // Not sharded: every shard ran it whole.
        if group
            .iter()
            .any(|r| r.status != r0.status || r.samples != r0.samples)
        {
            return Err(format!(
                "the unsharded row {} differs between files",
                r0.property
            ));
        }
        return Ok(r0.clone());
    }
    let mut seen = vec![false; n as usize];
    for r in group {
        if r.shard.1 != n || r.seed != r0.seed || r.sampler != r0.sampler || r.drawn != r0.drawn {
            return Err(format!(
                "{}: the files are not shards of one sweep (shard counts, seeds, samplers or sample counts differ)",
                r0.property
            ));
        }
        let i = r.shard.0 as usize;
        if i >= seen.len() || seen[i] {
            return Err(format!(
                "{}: shard {i}/{n} is missing or given twice",
                r0.property
            ));
        }
        seen[i] = true;
    }
    if let Some(i) = seen.iter().position(|s| !s) {
        return Err(format!("{}: shard {i}/{n} is missing", r0.property));
    }
    let best = group
        .iter()
        .filter(|r| r.sample_margin.is_some())
        .min_by(|a, b| {
            let (ma, mb) = (
                a.sample_margin.unwrap_or(f64::NAN),
                b.sample_margin.unwrap_or(f64::NAN),
            );
            ma.total_cmp(&mb).then(a.worst_index.cmp(&b.worst_index))
        })
        .copied()
        .unwrap_or(r0);
    let mut m = best.clone();
    m.samples = group.iter().map(|r| r.samples).sum();
    m.skipped = group.iter().map(|r| r.skipped).sum();
    m.shard = (0, 1);
    let seconds: f64 = group
        .iter()
        .map(|r| r.samples as f64 / r.throughput_states_per_s)
        .filter(|s| s.is_finite())
        .sum();
    m.throughput_states_per_s = if seconds > 0.0 {
        m.samples as f64 / seconds
    } else {
        f64::NAN
    };
    m.bounds = serde_json::Map::new();
    for r in group {
        for (name, v) in &r.bounds {
            let Some(v) = v.as_f64() else { continue };
            let merged = match m.bounds.get(name).and_then(serde_json::Value::as_f64) {
                None => v,
                Some(old) if name.ends_with("_max") => old.max(v),
                Some(old) => old.min(v),
            };
            m.bounds.insert(name.clone(), merged.into());
        }
    }
    if best.sample_margin.is_none() {
        // No shard evaluated a point: undecided, with the counts of all.
        m.reason = Some(format!(
            "no point of the domain could be evaluated ({} drawn, {} outside the domain or refused by the model)",
            m.drawn, m.skipped
        ));
    }
    Ok(m)
}
