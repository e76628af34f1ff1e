//! A batch of `agon allocate`: the checks of every case before the first byte of
//! output, then each case's result streamed through a buffered writer as it is
//! computed, the tally and, with `--repeat`, the timing.

use std::io::Write;
use std::time::Instant;

use agon_plant::TendonGeometry;
use agon_synth::allocation::{Allocation, Allocator};

use super::input::{Batch, Case};
use super::output::{case_out, Tally};
use super::AllocateArgs;
use crate::commands::input::JsonFile;
use crate::Outcome;

/// Most solves `--repeat` may time (their durations are kept for the percentiles).
const MAX_TIMED_SOLVES: usize = 100_000_000;

/// Checks the batch before the first byte of output: at least one case, every `q`
/// inside the workspace, and at most [`MAX_TIMED_SOLVES`] timed solves.
pub(super) fn check(
    b: &Batch,
    input: &JsonFile,
    geometry: &TendonGeometry,
    repeat: Option<usize>,
) -> anyhow::Result<()> {
    if b.cases.is_empty() {
        return Err(input.error(
            "cases",
            "is empty: expected at least one {\"q\": [x, y], \"force\": [fx, fy]}",
        ));
    }
    for (i, c) in b.cases.iter().enumerate() {
        if let Err(e) = geometry.check_configuration(&c.q) {
            return Err(input.error_nth("q", i, &format!("cases[{i}].q"), e));
        }
    }
    if let Some(reps) = repeat {
        if reps.saturating_mul(b.cases.len()) > MAX_TIMED_SOLVES {
            anyhow::bail!(
                "--repeat: {reps} x {} cases is more than {MAX_TIMED_SOLVES} timed solves",
                b.cases.len()
            );
        }
    }
    Ok(())
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let k = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[k.min(sorted.len() - 1)]
}

/// The batch: each case's output written as it is computed (JSON: one line per
/// case inside `"results": [...]`), then the tally and the timing.
pub(super) fn run_batch(
    args: &AllocateArgs,
    cases: &[Case],
    repeat: Option<usize>,
    allocator: &mut Allocator,
    solve: &impl Fn(&mut Allocator, &[f64], [f64; 2], &mut Allocation) -> agon_synth::Result<()>,
    r: f64,
) -> anyhow::Result<Outcome> {
    let stdout = std::io::stdout();
    let mut w = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
    let method_name = format!("{:?}", args.method).to_lowercase();
    let mut tally = Tally::default();
    let mut a = Allocation::empty();
    let write = |w: &mut std::io::BufWriter<_>, s: &[u8]| -> anyhow::Result<bool> {
        match w.write_all(s) {
            Ok(()) => Ok(true),
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(false),
            Err(e) => Err(crate::commands::stdout_failed(&e)),
        }
    };
    // `open`: stdout still takes output (false after a closed pipe).
    let mut open = true;
    if args.json {
        let head = format!("{{\n  \"method\": \"{method_name}\",\n  \"results\": [\n");
        open = write(&mut w, head.as_bytes())?;
    }
    let mut line = Vec::with_capacity(512);
    for (i, c) in cases.iter().enumerate() {
        solve(allocator, &c.q, c.force, &mut a)
            .map_err(|e| anyhow::anyhow!("--batch: cases[{i}]: {e}"))?;
        tally.add(i, &a);
        if args.json && open {
            line.clear();
            line.extend_from_slice(b"    ");
            serde_json::to_writer(&mut line, &case_out(&a, r, Some(i)))?;
            line.extend_from_slice(if i + 1 < cases.len() { b",\n" } else { b"\n" });
            open = write(&mut w, &line)?;
        }
    }
    let timing = match repeat {
        Some(reps) => {
            let mut per = Vec::with_capacity(reps * cases.len());
            for _ in 0..reps {
                for c in cases {
                    let t0 = Instant::now();
                    solve(allocator, &c.q, c.force, &mut a)?;
                    per.push(t0.elapsed().as_secs_f64());
                }
            }
            per.sort_by(f64::total_cmp);
            Some(serde_json::json!({
                "median_s_per_instance": percentile(&per, 0.5),
                "p90_s_per_instance": percentile(&per, 0.9),
                "min_s_per_instance": per[0],
                "instances": per.len(),
            }))
        }
        None => None,
    };
    if open {
        let text = if args.json {
            let mut tail = serde_json::to_value(&tally)?;
            tail["cases"] = cases.len().into();
            if let Some(t) = &timing {
                tail["timing"] = t.clone();
            }
            let body = serde_json::to_string_pretty(&tail)?;
            // `{ ...keys... }` continues the object after "results".
            let keys = body
                .trim()
                .trim_start_matches('{')
                .trim_end_matches('}')
                .trim_end();
            format!("  ],{keys}\n}}\n")
        } else {
            let list = |v: &[usize]| {
                let shown: Vec<String> = v.iter().take(20).map(ToString::to_string).collect();
                let more = if v.len() > 20 { ", ..." } else { "" };
                format!("{}{more}", shown.join(", "))
            };
            let mut s = format!(
                "method: {method_name}\ncases: {}\nok: {}\n",
                cases.len(),
                tally.ok
            );
            for (word, v) in [
                ("infeasible", &tally.infeasible_cases),
                ("unpolished", &tally.unpolished_cases),
                ("not solved", &tally.not_solved_cases),
                ("bounds violated", &tally.bounds_violated_cases),
            ] {
                if !v.is_empty() {
                    s.push_str(&format!("{word}: {} (cases {})\n", v.len(), list(v)));
                }
            }
            if let Some(t) = &timing {
                s.push_str(&format!(
                    "timing: median {:.3e} s, p90 {:.3e} s, min {:.3e} s per instance ({} instances)\n",
                    t["median_s_per_instance"].as_f64().unwrap_or(f64::NAN),
                    t["p90_s_per_instance"].as_f64().unwrap_or(f64::NAN),
                    t["min_s_per_instance"].as_f64().unwrap_or(f64::NAN),
                    t["instances"]
                ));
            }
            s
        };
        if write(&mut w, text.as_bytes())? {
            match w.flush() {
                Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                    return Err(crate::commands::stdout_failed(&e))
                }
                _ => {}
            }
        }
    }
    Ok(if tally.all_ok(cases.len()) {
        Outcome::Ok
    } else {
        Outcome::PropertyFails
    })
}
