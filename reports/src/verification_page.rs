//! The verification section of a design report, and the margin heat maps that
//! `agon verify --heatmaps` writes: every property's verdict as `agon verify` gives it,
//! each sampled property's margin over the configuration plane with its zero contour,
//! and the counterexample of each property that fails.

use agon_verify::{PropertyReport, Status, SuiteOptions};
use serde_json::Value;

use crate::error::ReportError;
use crate::heatmap::{ColorMap, HeatMap};
use crate::index::Section;
use crate::output::ReportDir;
use crate::table::{Cell, Table};

/// Size (pixels) of a margin heat map.
pub const MARGIN_MAP_SIZE: (u32, u32) = (900, 800);

/// The report's tags in `agon verify`'s order: its allocation, its mode (static or
/// along the design's run), and `baseline, not gating` for the thesis's baseline.
pub fn property_tags(r: &PropertyReport) -> Vec<String> {
    let mut tags = Vec::new();
    for k in ["allocation", "mode"] {
        if let Some(Value::String(v)) = r.details.get(k) {
            tags.push(v.clone());
        }
    }
    if is_baseline(r) {
        tags.push("baseline, not gating".into());
    }
    tags
}

/// Whether the report is the thesis's baseline (shown, never a gate of `agon verify`).
pub fn is_baseline(r: &PropertyReport) -> bool {
    r.details.get("baseline") == Some(&Value::Bool(true))
}

/// The property with its tags, e.g. `torque-bounds [clarabel, static]`.
pub fn property_label(r: &PropertyReport) -> String {
    let tags = property_tags(r);
    if tags.is_empty() {
        r.property.clone()
    } else {
        format!("{} [{}]", r.property, tags.join(", "))
    }
}

/// The file name of a report's margin map: the property, then its allocation and mode
/// (`torque-bounds-clarabel-static.png`).
pub fn margin_map_name(r: &PropertyReport) -> String {
    let mut name = r.property.clone();
    for k in ["allocation", "mode"] {
        if let Some(Value::String(v)) = r.details.get(k) {
            name.push('-');
            name.push_str(&v.replace(' ', "_"));
        }
    }
    format!("{name}.png")
}

/// The heat map of a report's margin over the configuration plane (diverging colours
/// about 0, the zero contour drawn): `None` when it has no map
/// ([`SuiteOptions::map`] off, or a property not sampled over a plane) or no finite
/// value on it. The one drawing of `agon verify --heatmaps` and `agon report`.
pub fn margin_heat_map(r: &PropertyReport) -> Option<HeatMap> {
    let m = r.map.as_ref()?;
    if !m.margin.iter().any(|v| v.is_finite()) {
        return None;
    }
    let (w, h) = MARGIN_MAP_SIZE;
    // The counterexample's position in the map's plane (the first two coordinates of
    // its block `q`), marked: a coarse grid can miss a narrow failing band.
    let at = r
        .counterexample
        .as_ref()
        .filter(|_| r.fails())
        .and_then(|c| c.point.get("q"))
        .and_then(|q| q.as_array())
        .and_then(|q| Some((q.first()?.as_f64()?, q.get(1)?.as_f64()?)));
    let heat = HeatMap::new(
        format!(
            "{}: margin (> 0 holds), verdict {}",
            property_label(r),
            r.status.key()
        ),
        m.x.clone(),
        m.y.clone(),
        m.margin.clone(),
    )
    .x_label(m.axes[0].clone())
    .y_label(m.axes[1].clone())
    .colorbar_label(format!(
        "margin: the smallest over {} draws of the other coordinates",
        m.inner
    ))
    .colormap(ColorMap::Diverging)
    .contour_zero("margin 0")
    .size(w, h);
    Some(match at {
        Some((x, y)) => heat.marker(x, y, "counterexample"),
        None => heat,
    })
}

/// Writes every report's margin map ([`margin_heat_map`]) into `dir` under `prefix`
/// (e.g. `verification/`, or `""`) as [`margin_map_name`]; returns, per report, the
/// file written (`None` for a report without a map).
///
/// # Errors
/// Drawing and I/O failures.
pub fn write_margin_maps(
    dir: &ReportDir,
    prefix: &str,
    reports: &[PropertyReport],
) -> Result<Vec<Option<String>>, ReportError> {
    let mut out = Vec::with_capacity(reports.len());
    for r in reports {
        match margin_heat_map(r) {
            Some(heat) => {
                let name = format!("{prefix}{}", margin_map_name(r));
                dir.write_png_with(&name, |p| heat.write_png(p))?;
                out.push(Some(name));
            }
            None => out.push(None),
        }
    }
    Ok(out)
}

/// Title of the verdict table (its files: `tables/verification-verdicts.csv|json`).
pub const VERDICT_TABLE: &str = "Verification verdicts (agon verify)";

/// Columns of the verdict table, in order.
pub const VERDICT_COLUMNS: [&str; 11] = [
    "property",
    "allocation",
    "mode",
    "baseline",
    "status",
    "samples",
    "worst_value",
    "margin",
    "bounds",
    "reason",
    "margin_map",
];

/// One row per report: its name, allocation and mode (empty when it has none),
/// baseline flag (`yes`/`no`), verdict (`holds`, `proved`, `fails`, `undecided`),
/// points evaluated, worst value and margin (full precision in CSV/JSON), bounds
/// (`name value`, comma-separated), the reason of an undecided verdict, and the file
/// of its margin map (`maps[k]`, empty for none).
///
/// # Errors
/// [`ReportError::InvalidInput`] when `maps` is not one entry per report.
pub fn verdict_table(
    reports: &[PropertyReport],
    maps: &[Option<String>],
) -> Result<Table, ReportError> {
    if maps.len() != reports.len() {
        return Err(ReportError::invalid(
            "verdict table",
            format!(
                "expected one map entry per report ({}), got {}",
                reports.len(),
                maps.len()
            ),
        ));
    }
    let detail = |r: &PropertyReport, k: &str| match r.details.get(k) {
        Some(Value::String(v)) => v.clone(),
        _ => String::new(),
    };
    let rows = reports
        .iter()
        .zip(maps)
        .map(|(r, map)| {
            let bounds: Vec<String> = r.bounds.iter().map(|(k, v)| format!("{k} {v}")).collect();
            vec![
                Cell::from(r.property.as_str()),
                Cell::Text(detail(r, "allocation")),
                Cell::Text(detail(r, "mode")),
                Cell::from(if is_baseline(r) { "yes" } else { "no" }),
                Cell::from(r.status.key()),
                Cell::Integer(i64::try_from(r.samples).unwrap_or(i64::MAX)),
                Cell::Number(r.worst_value),
                Cell::Number(r.margin),
                Cell::Text(bounds.join(", ")),
                Cell::Text(r.reason.clone().unwrap_or_default()),
                Cell::Text(map.clone().unwrap_or_default()),
            ]
        })
        .collect();
    Table::from_rows(VERDICT_TABLE, VERDICT_COLUMNS, rows)
}

/// The counterexample of a failing report as a table of `name, value` rows: each
/// coordinate of the point (`q[1]`, `force[2]`, `t`, ...), the component (motor,
/// tendon, identity) or its index, the value there and its margin. `None` when the
/// report does not fail or has no counterexample.
///
/// # Errors
/// Only a table construction failure (none for these fixed columns).
pub fn counterexample_table(r: &PropertyReport) -> Result<Option<Table>, ReportError> {
    let Some(c) = r
        .counterexample
        .as_ref()
        .filter(|_| r.status == Status::Fails)
    else {
        return Ok(None);
    };
    let mut t = Table::new(
        format!("Counterexample: {}", property_label(r)),
        ["name", "value"],
    )?;
    for (block, v) in &c.point {
        match v {
            Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    t.push_row(vec![
                        Cell::Text(format!("{block}[{}]", i + 1)),
                        json_cell(x),
                    ])?;
                }
            }
            other => t.push_row(vec![Cell::Text(block.clone()), json_cell(other)])?,
        }
    }
    if let Some(what) = &c.component {
        t.push_row(vec![Cell::from("component"), Cell::Text(what.clone())])?;
    }
    if let Some(i) = c.index {
        // 1-based, as agon verify prints it (`#2`).
        t.push_row(vec![Cell::from("index"), Cell::from(i + 1)])?;
    }
    t.push_row(vec![Cell::from("worst value"), Cell::Number(c.value)])?;
    t.push_row(vec![Cell::from("margin"), Cell::Number(c.margin)])?;
    t.push_row(vec![
        Cell::from("rechecked"),
        Cell::from(if c.rechecked { "yes" } else { "no" }),
    ])?;
    Ok(Some(t))
}

fn json_cell(v: &Value) -> Cell {
    match v {
        Value::Number(n) => n
            .as_f64()
            .map_or_else(|| Cell::Text(n.to_string()), Cell::Number),
        Value::String(s) => Cell::Text(s.clone()),
        // null: a NaN serialized by serde_json.
        Value::Null => Cell::Number(f64::NAN),
        other => Cell::Text(other.to_string()),
    }
}

/// What the verification section says about the run that made `reports`.
#[derive(Debug, Clone)]
pub struct VerificationRun<'a> {
    /// The options the reports were made with (samples, seed, sampler, region, map grid).
    pub options: &'a SuiteOptions,
    /// The command that gives the same verdicts, e.g. `agon verify designs/y8.toml`.
    pub command: String,
}

/// The report's verification sections: "Verification" (how the properties were
/// checked, that `command` gives the same verdicts and is the CI gate, and the verdict
/// table, [`verdict_table`]), "Verification: margin maps" (each map as a figure under
/// `verification/`, captioned with its grid and inner draws; left out when no report
/// has one) and "Verification: counterexamples" (a table per failing property; left
/// out when none fails).
///
/// # Errors
/// Drawing and I/O failures.
pub fn verification_sections(
    dir: &ReportDir,
    reports: &[PropertyReport],
    run: &VerificationRun<'_>,
) -> Result<Vec<Section>, ReportError> {
    let o = run.options;
    let maps = write_margin_maps(dir, "verification/", reports)?;
    let count = |s: Status| reports.iter().filter(|r| r.status == s).count();
    let gating_fails = reports
        .iter()
        .filter(|r| r.fails() && !is_baseline(r))
        .count();
    let region = match &o.region {
        Some(r) => format!(
            "the region [{}]",
            r.iter().map(f64::to_string).collect::<Vec<_>>().join(", ")
        ),
        None => {
            "the plant's whole configuration box (a tendon rig's workspace, a chain's joint limits)"
                .into()
        }
    };
    let mut head = Section::new("Verification")
        .paragraph(format!(
            "Every property agon verify checks for this design, with its [verify] options: {} points drawn per sampled property ({} sampler, seed {}; the samples column counts those inside the domain), over {region}, speeds up to {} m/s or rad/s per coordinate. `{}` gives the same verdicts (this table is its output) and is the CI gate: it exits 1 when a property that is not a baseline fails. agon report does not gate on them: its exit code follows the design's own run and the stages (see the README's exit codes); this section states the verdicts.",
            o.sample.samples,
            o.sample.sampler.key(),
            o.sample.seed,
            o.qd_max,
            run.command
        ))
        .paragraph(format!(
            "{} properties: {} hold, {} proved, {} fail ({gating_fails} of them gating), {} undecided.",
            reports.len(),
            count(Status::Holds),
            count(Status::Proved),
            count(Status::Fails),
            count(Status::Undecided)
        ));
    let is_static = |r: &PropertyReport| r.details.get("mode") == Some(&Value::from("static"));
    if reports.iter().any(|r| is_static(r) && r.fails()) {
        head = head.paragraph("A static bound (mode static) is checked for every sampled force of the [workspace] set at every sampled position, so it fails wherever some force of the set cannot be produced within the torque bounds (its worst value is then the force shortfall in N); the design's own run (mode along the design's run) is what the simulation shows.");
    }
    let mut out = vec![head.table(verdict_table(reports, &maps)?)];
    let mut figures = Section::new("Verification: margin maps");
    for (r, map) in reports.iter().zip(&maps) {
        let (Some(file), Some(m)) = (map, &r.map) else {
            continue;
        };
        figures = figures.figure(
            file.clone(),
            format!(
                "{}: its margin (> 0 holds) on a {} x {} grid over ({}, {}), each cell the smallest over {} seeded draws of the other coordinates; the contour line (legend \"margin 0\") is where it crosses 0. The map is coarser than the verdict's sample, so a failing band can fall between its cells: the counterexample the verdict found is marked with a cross.",
                property_label(r),
                m.x.len(),
                m.y.len(),
                m.axes[0],
                m.axes[1],
                m.inner
            ),
        );
    }
    if !figures.figures.is_empty() {
        out.push(figures);
    }
    let mut cx = Section::new("Verification: counterexamples").paragraph(
        "The worst point of each failing property, as agon verify prints it: its coordinates block by block (1-based), the component the value belongs to, the value and its margin.",
    );
    for r in reports {
        if let Some(t) = counterexample_table(r)? {
            cx = cx.table(t);
        }
    }
    if !cx.tables.is_empty() {
        out.push(cx);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A report as `agon verify` gives one for a static bound that fails at a force
    /// the torques cannot produce (the shape of verify/src/suite.rs's reports).
    fn failing() -> PropertyReport {
        let mut point = serde_json::Map::new();
        point.insert("force".into(), serde_json::json!([-5.0, 5.0]));
        point.insert("q".into(), serde_json::json!([0.01, -0.02]));
        let mut details = serde_json::Map::new();
        details.insert("mode".into(), "static".into());
        details.insert("allocation".into(), "bias".into());
        details.insert("baseline".into(), true.into());
        PropertyReport {
            property: "torque-bounds".into(),
            statement: String::new(),
            status: Status::Fails,
            samples: 5001,
            skipped: 0,
            worst_value: -0.053,
            margin: -0.058,
            counterexample: Some(agon_verify::property::Counterexample {
                point,
                margin: -0.058,
                value: -0.053,
                index: Some(2),
                component: Some("motor 3".into()),
                rechecked: true,
            }),
            bounds: serde_json::Map::new(),
            seed: 1,
            sampler: agon_verify::Sampler::Sobol,
            throughput_states_per_s: f64::NAN,
            worst_index: None,
            sample_margin: None,
            drawn: 10_000,
            shard: (0, 1),
            reason: None,
            details,
            map: None,
        }
    }

    #[test]
    fn the_verdict_row_carries_the_reports_fields() {
        let r = failing();
        assert_eq!(
            property_label(&r),
            "torque-bounds [bias, static, baseline, not gating]"
        );
        assert_eq!(margin_map_name(&r), "torque-bounds-bias-static.png");
        let t = verdict_table(std::slice::from_ref(&r), &[None]).unwrap();
        assert_eq!(
            t.to_csv(),
            "property,allocation,mode,baseline,status,samples,worst_value,margin,bounds,reason,margin_map\r\n\
             torque-bounds,bias,static,yes,fails,5001,-0.053,-0.058,,,\r\n"
        );
        // One map entry per report, or an error (not a silent misalignment).
        assert!(verdict_table(std::slice::from_ref(&r), &[]).is_err());
        // No map on the report: nothing to draw.
        assert!(margin_heat_map(&r).is_none());
    }

    #[test]
    fn the_counterexample_lists_the_point_component_and_value() {
        let r = failing();
        let t = counterexample_table(&r).unwrap().unwrap();
        assert_eq!(
            t.to_csv(),
            "name,value\r\nforce[1],-5\r\nforce[2],5\r\nq[1],0.01\r\nq[2],-0.02\r\n\
             component,motor 3\r\nindex,3\r\nworst value,-0.053\r\nmargin,-0.058\r\nrechecked,yes\r\n"
        );
        let mut holds = r;
        holds.status = Status::Holds;
        assert!(counterexample_table(&holds).unwrap().is_none());
    }
}
