//! Conversions between the crate's matrix types, in one place: nalgebra (small
//! per-sample algebra), faer (dense synthesis) and row-major nested vectors (JSON).

use faer::Mat;
use nalgebra::DMatrix;

use crate::error::{Result, SynthError};

/// A faer matrix from a nalgebra one.
pub fn to_faer(m: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// A nalgebra matrix from a faer one.
pub fn to_nalgebra(m: faer::MatRef<'_, f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// A faer matrix from row-major nested rows (the JSON form); `what` names it in errors.
///
/// # Errors
/// [`SynthError::DimensionMismatch`] for ragged rows, [`SynthError::NonFinite`]
/// for NaN or infinite entries.
pub fn from_rows(what: &str, rows: &[Vec<f64>]) -> Result<Mat<f64>> {
    let nr = rows.len();
    let nc = rows.first().map_or(0, Vec::len);
    for (i, r) in rows.iter().enumerate() {
        if r.len() != nc {
            return Err(SynthError::DimensionMismatch {
                what: format!("{what} row {i}"),
                expected: format!("{nc} columns (as row 0)"),
                got: format!("{} columns", r.len()),
            });
        }
        if let Some(&value) = r.iter().find(|x| !x.is_finite()) {
            return Err(SynthError::NonFinite {
                what: format!("{what}[{i}]"),
                value,
            });
        }
    }
    Ok(Mat::from_fn(nr, nc, |i, j| rows[i][j]))
}

/// Row-major nested rows from a faer matrix (the JSON form).
pub fn to_rows(m: faer::MatRef<'_, f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}
