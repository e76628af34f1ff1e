//! What every method shares: the input checks, the uncontrollable outcome, and the
//! verdict on a computed gain (its closed-loop poles, matched error and Newton polish).

use faer::{c64, Mat, MatRef};

use super::{
    expand, matched_errors, pair_tol, parse_poles, refine, PlaceSolution, PlaceStatus, Pole,
    PLACE_TOL,
};
use crate::error::Result;
use crate::linalg::checks::{check_rows, check_square};
use crate::linalg::kernels::eigenvalues;

/// Builds a [`PlaceSolution`] from a gain: computes `eig(A - B K)` and the matched error;
/// a `Placed` gain that misses a pole's tolerance becomes [`PlaceStatus::Inaccurate`].
/// (Internal; the arguments are the solution's fields.)
#[allow(clippy::too_many_arguments)]
pub(crate) fn finish(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    k: Mat<f64>,
    poles: &[Pole],
    method: &str,
    status: PlaceStatus,
    iterations: usize,
    eigenvector_condition: Option<f64>,
) -> Result<PlaceSolution> {
    let targets = expand(poles);
    // Ackermann's formula stays the textbook reference: no polish.
    let k = if status == PlaceStatus::Placed && method != "Ackermann" {
        polish(a, b, k, &targets)
    } else {
        k
    };
    let acl = a - b * &k;
    let achieved = if acl.as_ref().is_all_finite() {
        eigenvalues("A - B K", acl.as_ref())?
    } else {
        vec![c64::new(f64::NAN, f64::NAN); a.nrows()]
    };
    let (max_pole_error, ratio, pole_tolerance) = matched_errors(&targets, &achieved);
    let status = match status {
        PlaceStatus::Placed if ratio.is_nan() || ratio > 1.0 => PlaceStatus::Inaccurate {
            max_pole_error,
            tolerance: pole_tolerance,
        },
        other => other,
    };
    Ok(PlaceSolution {
        k,
        achieved_poles: achieved.iter().map(|z| (z.re, z.im)).collect(),
        max_pole_error,
        pole_tolerance,
        method: method.to_string(),
        status,
        iterations,
        eigenvector_condition,
    })
}

/// Newton refinement ([`refine`]) of a gain whose poles miss their tolerance, when every
/// requested pole is simple: up to [`POLISH_STEPS`] steps, each kept only if it lowers
/// the matched error; returns the best gain seen.
fn polish(a: MatRef<'_, f64>, b: MatRef<'_, f64>, k: Mat<f64>, targets: &[c64]) -> Mat<f64> {
    let error_of = |k: &Mat<f64>| -> (f64, f64) {
        let acl = a - b * k;
        if !acl.as_ref().is_all_finite() {
            return (f64::INFINITY, f64::INFINITY);
        }
        match eigenvalues("A - B K", acl.as_ref()) {
            Ok(ev) => {
                let (e, ratio, _) = matched_errors(targets, &ev);
                (e, ratio)
            }
            Err(_) => (f64::INFINITY, f64::INFINITY),
        }
    };
    let simple = targets.iter().enumerate().all(|(i, t)| {
        targets
            .iter()
            .enumerate()
            .all(|(j, z)| i == j || (z - t).norm() > pair_tol(t.re, t.im))
    });
    let (mut best_err, ratio) = error_of(&k);
    if !simple || ratio <= 1.0 || targets.is_empty() {
        return k;
    }
    let mut best = k;
    for _ in 0..POLISH_STEPS {
        let Some(next) = refine::newton_step(a, b, best.as_ref(), targets) else {
            break;
        };
        let (e, ratio) = error_of(&next);
        if e.is_nan() || e >= best_err {
            break;
        }
        best = next;
        best_err = e;
        if ratio <= 1.0 && best_err <= 1e-3 * PLACE_TOL {
            break;
        }
    }
    best
}

/// Newton steps of [`polish`] at most.
const POLISH_STEPS: usize = 8;

/// Validates `(A, B, poles)`; returns `(n, m, grouped poles)`.
pub(crate) fn check_inputs(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    poles: &[(f64, f64)],
) -> Result<(usize, usize, Vec<Pole>)> {
    let n = check_square("A", a)?;
    check_rows("B", b, n)?;
    let p = parse_poles(poles, n)?;
    Ok((n, b.ncols(), p))
}

/// The outcome for an uncontrollable pair, if `(A, B)` is one.
pub(crate) fn uncontrollable_outcome(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
) -> Result<Option<PlaceStatus>> {
    let n = a.nrows();
    let st = crate::structure::staircase(a, b, crate::structure::default_rank_tol(n))?;
    if st.controllable_dim == n {
        return Ok(None);
    }
    Ok(Some(PlaceStatus::Uncontrollable {
        fixed_modes: st
            .uncontrollable_modes
            .iter()
            .map(|z| (z.re, z.im))
            .collect(),
        controllable_dim: st.controllable_dim,
    }))
}
