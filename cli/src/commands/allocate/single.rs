//! One case of `agon allocate` (`--q x,y --force fx,fy`): parsed, checked, solved and
//! printed as text or JSON.

use agon_plant::TendonGeometry;
use agon_synth::allocation::{Allocation, AllocationStatus, Allocator};

use super::output::{activity_word, case_out, status_word};
use super::AllocateArgs;
use crate::commands::{out, parse_list};
use crate::Outcome;

/// Runs the single case with `solve`. Exit 1 when its status is not `ok`.
pub(super) fn run_single(
    args: &AllocateArgs,
    allocator: &mut Allocator,
    solve: &impl Fn(&mut Allocator, &[f64], [f64; 2], &mut Allocation) -> agon_synth::Result<()>,
    geometry: &TendonGeometry,
    r: f64,
) -> anyhow::Result<Outcome> {
    let n = geometry.n_tendons();
    let (Some(q), Some(f)) = (&args.q, &args.force) else {
        let missing = if args.q.is_none() {
            "--q x,y"
        } else {
            "--force fx,fy"
        };
        anyhow::bail!(
            "allocate: expected {missing} (both --q x,y and --force fx,fy, or --batch cases.json)"
        );
    };
    let q = parse_list("--q", q)?;
    if q.len() != 2 {
        anyhow::bail!("--q: expected 2 numbers x,y (m), got {}", q.len());
    }
    let f = parse_list("--force", f)?;
    let f: [f64; 2] = f
        .as_slice()
        .try_into()
        .map_err(|_| anyhow::anyhow!("--force: expected 2 numbers fx,fy (N), got {}", f.len()))?;
    geometry
        .check_configuration(&q)
        .map_err(|e| anyhow::anyhow!("--q: {e}"))?;
    let mut a = Allocation::empty();
    solve(allocator, &q, f, &mut a)?;
    if args.json {
        let v = case_out(&a, r, None);
        out(&format!("{}\n", serde_json::to_string_pretty(&v)?))?;
    } else {
        let mut s = format!("status: {}", status_word(&a));
        match &a.status {
            AllocationStatus::Unpolished { kkt_residual } => {
                s.push_str(&format!(" (KKT residual {kkt_residual:.3e} N m)"));
            }
            AllocationStatus::NotSolved { solver_status } => {
                s.push_str(&format!(" (Clarabel: {solver_status})"));
            }
            _ => {}
        }
        s.push('\n');
        for i in 0..n {
            s.push_str(&format!(
                "  motor {}: T = {:.6} N m, tension {:.4} N, {}\n",
                i + 1,
                a.torques[i],
                a.tensions[i],
                activity_word(a.active[i])
            ));
        }
        for b in &a.bound_violations {
            s.push_str(&format!(
                "  motor {} violates its bound: T = {:.6} N m beyond {:.6} N m\n",
                b.motor + 1,
                b.torque,
                b.bound
            ));
        }
        if let Some(nf) = case_out(&a, r, None).nearest_force {
            s.push_str(&format!(
                "  nearest producible force: [{}, {}] N\n",
                nf[0], nf[1]
            ));
        }
        out(&s)?;
    }
    Ok(if status_word(&a) == "ok" {
        Outcome::Ok
    } else {
        Outcome::PropertyFails
    })
}
