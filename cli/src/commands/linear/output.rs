//! The results of the linear solvers as JSON values (matrices as rows, poles as
//! `[re, im]` pairs) and as the plain-text report.

use faer::Mat;
use serde_json::{json, Value};

pub(super) fn poles_json(p: &[(f64, f64)]) -> Value {
    json!(p.iter().map(|&(re, im)| [re, im]).collect::<Vec<_>>())
}

pub(super) fn rows(m: &Mat<f64>) -> Value {
    json!(agon_synth::dense::to_rows(m.as_ref()))
}

pub(super) fn text_report(v: &Value) -> String {
    let mut s = String::new();
    if let Some(obj) = v.as_object() {
        for (k, x) in obj {
            match x {
                Value::Array(rows) if rows.iter().all(Value::is_array) && !rows.is_empty() => {
                    s.push_str(&format!("{k} =\n"));
                    for r in rows {
                        let cells: Vec<String> = r
                            .as_array()
                            .map(|c| {
                                c.iter()
                                    .map(|x| match x.as_f64() {
                                        Some(f) => format!("{f:>14.6e}"),
                                        None => format!("{x:>14}"),
                                    })
                                    .collect()
                            })
                            .unwrap_or_default();
                        s.push_str(&format!("  [{}]\n", cells.join(" ")));
                    }
                }
                other => s.push_str(&format!("{k} = {other}\n")),
            }
        }
    }
    s
}
