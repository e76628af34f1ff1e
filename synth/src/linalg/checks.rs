//! The shared input checks of the dense solvers (shape, finiteness, symmetry,
//! semidefiniteness), one definition each, with the tolerances they use.

use faer::MatRef;

use super::kernels::asymmetry;
use crate::error::{Result, SynthError};

/// Errors unless `m` is square with finite entries; returns its order.
pub(crate) fn check_square(what: &str, m: MatRef<'_, f64>) -> Result<usize> {
    let n = square_order(what, m)?;
    check_finite(what, m)?;
    Ok(n)
}

/// Errors unless `m` is square (its entries are not looked at); returns its order.
pub(crate) fn square_order(what: &str, m: MatRef<'_, f64>) -> Result<usize> {
    if m.nrows() != m.ncols() {
        return Err(SynthError::NotSquare {
            what: what.to_string(),
            rows: m.nrows(),
            cols: m.ncols(),
        });
    }
    Ok(m.nrows())
}

/// Errors unless `m` is `rows x cols` with finite entries.
pub(crate) fn check_shape(what: &str, m: MatRef<'_, f64>, rows: usize, cols: usize) -> Result<()> {
    check_dims(what, m, rows, cols)?;
    check_finite(what, m)
}

/// Errors unless `m` is `rows x cols` (its entries are not looked at).
pub(crate) fn check_dims(what: &str, m: MatRef<'_, f64>, rows: usize, cols: usize) -> Result<()> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(SynthError::DimensionMismatch {
            what: what.to_string(),
            expected: format!("{rows}x{cols}"),
            got: format!("{}x{}", m.nrows(), m.ncols()),
        });
    }
    Ok(())
}

/// Errors on the first NaN or infinite entry of `m`.
pub(crate) fn check_finite(what: &str, m: MatRef<'_, f64>) -> Result<()> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let value = m[(i, j)];
            if !value.is_finite() {
                return Err(SynthError::NonFinite {
                    what: format!("{what}[{i},{j}]"),
                    value,
                });
            }
        }
    }
    Ok(())
}

/// Relative tolerance for symmetry checks of inputs.
pub(crate) const SYMMETRY_TOL: f64 = 1e-10;

/// Errors unless the square matrix `m` is symmetric to [`SYMMETRY_TOL`].
pub(crate) fn check_symmetric(what: &str, m: MatRef<'_, f64>) -> Result<()> {
    let asym = asymmetry(m);
    if asym > SYMMETRY_TOL {
        return Err(SynthError::NotSymmetric {
            what: what.to_string(),
            asymmetry: asym,
        });
    }
    Ok(())
}

/// Checks that `b` has `n` rows (and finite entries).
pub(crate) fn check_rows(what: &str, b: MatRef<'_, f64>, n: usize) -> Result<()> {
    if b.nrows() != n {
        return Err(SynthError::DimensionMismatch {
            what: what.to_string(),
            expected: format!("{n} rows"),
            got: format!("{}x{}", b.nrows(), b.ncols()),
        });
    }
    check_finite(what, b)
}

/// Checks that `c` has `n` columns (and finite entries).
pub(crate) fn check_cols(what: &str, c: MatRef<'_, f64>, n: usize) -> Result<()> {
    if c.ncols() != n {
        return Err(SynthError::DimensionMismatch {
            what: what.to_string(),
            expected: format!("{n} columns"),
            got: format!("{}x{}", c.nrows(), c.ncols()),
        });
    }
    check_finite(what, c)
}

/// Relative tolerance of the weight checks of the regulators and estimators: a weight
/// `M` counts as positive semidefinite when `lambda_min(M) >= -WEIGHT_TOL |M|_F` (a few
/// hundred roundings of the entries, enough for a `C^T C` formed in floating point).
pub const WEIGHT_TOL: f64 = 1e-12;

/// Whether the symmetric `m` is positive semidefinite to `1e-12 |m|_F` (the tolerance
/// of the weight checks, [`WEIGHT_TOL`]).
pub(crate) fn is_psd(m: MatRef<'_, f64>) -> bool {
    let tol = WEIGHT_TOL * m.norm_l2();
    m.self_adjoint_eigenvalues(faer::Side::Lower)
        .ok()
        .and_then(|v| v.first().copied())
        .is_some_and(|l| l >= -tol)
}
