//! The problem file of the linear solvers: JSON with the keys [`KEYS`], each matrix a
//! non-empty list of equally long rows of finite numbers, read into [`Matrices`].

use faer::Mat;
use serde_json::Value;

use super::placed::{error_at, synth_error};
use super::LinearArgs;
use crate::commands::input::JsonFile;

/// The keys a problem file may have.
pub(super) const KEYS: [&str; 10] = ["A", "B", "C", "Q", "R", "S", "N", "G", "E", "poles"];

pub(super) struct Matrices {
    pub(super) a: Mat<f64>,
    pub(super) b: Option<Mat<f64>>,
    pub(super) c: Option<Mat<f64>>,
    pub(super) q: Option<Mat<f64>>,
    pub(super) r: Option<Mat<f64>>,
    pub(super) s: Option<Mat<f64>>,
    pub(super) g: Option<Mat<f64>>,
    pub(super) e: Option<Mat<f64>>,
    pub(super) poles: Vec<(f64, f64)>,
    /// The user's name of the cross term, "S" or "N".
    pub(super) cross_key: &'static str,
}

/// A matrix key: a non-empty list of equally long rows of finite numbers.
pub(super) fn matrix(input: &JsonFile, key: &str, v: &Value) -> anyhow::Result<Mat<f64>> {
    let expected =
        "expected a matrix as a row-major nested array of numbers, e.g. [[1, 0], [0, 1]]";
    let Some(rows) = v.as_array() else {
        return Err(input.error(key, format!("{expected}, got {}", kind(v))));
    };
    if rows.is_empty() {
        return Err(input.error(key, format!("{expected}, got an empty array")));
    }
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        let Some(cells) = row.as_array() else {
            return Err(error_at(
                input,
                key,
                &format!("{key}[{i}]"),
                format!("{expected}: row {i} is {}, not an array", kind(row)),
            ));
        };
        let mut r = Vec::with_capacity(cells.len());
        for (j, x) in cells.iter().enumerate() {
            match x.as_f64() {
                Some(f) => r.push(f),
                None => {
                    return Err(error_at(
                        input,
                        key,
                        &format!("{key}[{i}][{j}]"),
                        format!("expected a number, got {}", kind(x)),
                    ))
                }
            }
        }
        out.push(r);
    }
    agon_synth::dense::from_rows(key, &out).map_err(|e| synth_error(input, key, &e))
}

/// What a JSON value is, for messages.
pub(super) fn kind(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => format!("{b}"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(t) => format!("the string {t:?}"),
        Value::Array(a) => format!("an array of {}", a.len()),
        Value::Object(_) => "an object".into(),
    }
}

/// The poles: numbers (real poles) or `[re, im]` pairs.
pub(super) fn poles(input: &JsonFile, v: &Value) -> anyhow::Result<Vec<(f64, f64)>> {
    let Some(list) = v.as_array() else {
        return Err(input.error(
            "poles",
            format!(
                "expected a list of poles, numbers or [re, im] pairs, got {}",
                kind(v)
            ),
        ));
    };
    let mut out = Vec::with_capacity(list.len());
    for (i, p) in list.iter().enumerate() {
        let pair = p
            .as_array()
            .filter(|a| a.len() == 2)
            .and_then(|a| Some((a[0].as_f64()?, a[1].as_f64()?)));
        match (p.as_f64(), pair) {
            (Some(re), _) => out.push((re, 0.0)),
            (None, Some(z)) => out.push(z),
            _ => {
                return Err(error_at(
                    input,
                    "poles",
                    &format!("poles[{i}]"),
                    format!("expected a number or a [re, im] pair, got {}", kind(p)),
                ))
            }
        }
    }
    Ok(out)
}

pub(super) fn load(args: &LinearArgs) -> anyhow::Result<(Matrices, JsonFile)> {
    let input = JsonFile::read(&args.input)?;
    let file = input.name.clone();
    let root: Value = input.parse()?;
    let Some(obj) = root.as_object() else {
        anyhow::bail!(
            "{file}: expected a JSON object with keys among {}, got {}",
            KEYS.join(", "),
            kind(&root)
        );
    };
    for k in obj.keys() {
        if !KEYS.contains(&k.as_str()) {
            return Err(input.error(
                k,
                format!("unknown key: expected one of {}", KEYS.join(", ")),
            ));
        }
    }
    let get = |key: &str| -> anyhow::Result<Option<Mat<f64>>> {
        obj.get(key).map(|v| matrix(&input, key, v)).transpose()
    };
    let Some(a) = get("A")? else {
        anyhow::bail!(
            "{file}: key \"A\" missing: expected the state matrix A (n x n) as a row-major nested array"
        );
    };
    let (s, n) = (get("S")?, get("N")?);
    if s.is_some() && n.is_some() {
        return Err(input.error("N", "give the cross term as \"S\" or \"N\", not both"));
    }
    let cross_key = if n.is_some() { "N" } else { "S" };
    let m = Matrices {
        a,
        b: get("B")?,
        c: get("C")?,
        q: get("Q")?,
        r: get("R")?,
        s: s.or(n),
        g: get("G")?,
        e: get("E")?,
        poles: obj
            .get("poles")
            .map(|v| poles(&input, v))
            .transpose()?
            .unwrap_or_default(),
        cross_key,
    };
    if obj.get("poles").is_some() && m.poles.is_empty() {
        return Err(input.error("poles", "expected n poles, got an empty list"));
    }
    Ok((m, input))
}
