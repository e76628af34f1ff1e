//! The check that a regulator's cost, or an estimator's noise statistics, admit a
//! minimum: `Q >= 0`, `R > 0` and, with a cross term, `[[Q, S], [S^T, R]] >= 0`.

use faer::{Mat, MatRef};

use super::WEIGHT_TOL;
use crate::error::Result;

/// The cost of a regulator, as the weight errors describe it.
pub(super) const REGULATOR_COST: &str = "the regulator minimizes x^T Q x + 2 x^T S u + u^T R u";
/// The noise statistics of an estimator, as the weight errors describe them.
pub(super) const ESTIMATOR_COST: &str = "Q, R and the cross term N are noise covariances";

/// Checks what the optimal-control theory needs of the cost: `Q >= 0`, `R > 0` and,
/// with a cross term `S`, `[[Q, S], [S^T, R]] >= 0`, each to [`WEIGHT_TOL`] relative to
/// its Frobenius norm. Names are the user's keys (`q`, `r`, `s`). Shapes that do not fit
/// are left to the Riccati solver's own checks.
pub(super) fn check_weights(
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    s: Option<MatRef<'_, f64>>,
    names: [&str; 3],
    cost: &str,
) -> Result<()> {
    use crate::error::SynthError;
    use faer::Side;
    let (n, m) = (q.nrows(), r.nrows());
    if q.ncols() != n || r.ncols() != m {
        return Ok(());
    }
    if let Some(s) = s {
        if s.nrows() != n || s.ncols() != m {
            return Ok(());
        }
    }
    if !q.is_all_finite() || !r.is_all_finite() || s.is_some_and(|s| !s.is_all_finite()) {
        return Ok(());
    }
    let min_eig = |mat: &Mat<f64>| -> f64 {
        let sym = Mat::from_fn(mat.nrows(), mat.ncols(), |i, j| {
            0.5 * (mat[(i, j)] + mat[(j, i)])
        });
        sym.self_adjoint_eigenvalues(Side::Lower)
            .ok()
            .and_then(|v| v.first().copied())
            .unwrap_or(f64::NAN)
    };
    let fail = |what: &str, required: String, min_eigenvalue: f64| {
        Err(SynthError::NotPositiveDefinite {
            what: what.into(),
            required,
            min_eigenvalue,
        })
    };
    let qm = q.to_owned();
    let lq = min_eig(&qm);
    if lq < -WEIGHT_TOL * qm.norm_l2() {
        return fail(
            names[0],
            format!(
                "positive semidefinite ({cost}; tolerance {WEIGHT_TOL:e} |{}|_F)",
                names[0]
            ),
            lq,
        );
    }
    let rm = r.to_owned();
    let lr = min_eig(&rm);
    if lr.is_nan() || lr <= WEIGHT_TOL * rm.norm_l2() {
        return fail(
            names[1],
            format!(
                "positive definite ({cost}; tolerance {WEIGHT_TOL:e} |{}|_F)",
                names[1]
            ),
            lr,
        );
    }
    if let Some(s) = s {
        let big = Mat::from_fn(n + m, n + m, |i, j| match (i < n, j < n) {
            (true, true) => q[(i, j)],
            (true, false) => s[(i, j - n)],
            (false, true) => s[(j, i - n)],
            (false, false) => r[(i - n, j - n)],
        });
        let lb = min_eig(&big);
        if lb < -WEIGHT_TOL * big.norm_l2() {
            return fail(
                names[2],
                format!(
                    "such that [[{q}, {s}], [{s}^T, {r}]] is positive semidefinite ({cost}; \
                     tolerance {WEIGHT_TOL:e} of its |.|_F)",
                    q = names[0],
                    s = names[2],
                    r = names[1]
                ),
                lb,
            );
        }
    }
    Ok(())
}
