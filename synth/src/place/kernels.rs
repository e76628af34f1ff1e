//! Small dense kernels shared by the pole-placement and structure routines: SVD and
//! eigenvalues with explicit sequential parallelism, input checks, norms.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::linalg::svd::{self, ComputeSvdVectors};
use faer::traits::{math_utils, ComplexField};
use faer::{c64, Mat, MatRef, Par};

use crate::error::{Result, SynthError};

/// A full singular value decomposition `A = U diag(s) V^H`, `s` nonincreasing.
#[derive(Debug, Clone)]
pub(crate) struct SvdOut<T> {
    /// Left singular vectors, `m x m`.
    pub u: Mat<T>,
    /// Singular values, `min(m, n)` of them, nonincreasing.
    pub s: Vec<f64>,
    /// Right singular vectors, `n x n`.
    pub v: Mat<T>,
}

/// Full SVD of `a` (real or complex), computed sequentially.
pub(crate) fn svd_full<T: ComplexField<Real = f64>>(
    what: &str,
    a: MatRef<'_, T>,
) -> Result<SvdOut<T>> {
    let (m, n) = a.shape();
    if m == 0 || n == 0 {
        return Ok(SvdOut {
            u: Mat::identity(m, m),
            s: Vec::new(),
            v: Mat::identity(n, n),
        });
    }
    let par = Par::Seq;
    let mut s = Diag::<T>::zeros(m.min(n));
    let mut u = Mat::<T>::zeros(m, m);
    let mut v = Mat::<T>::zeros(n, n);
    let mut buf = MemBuffer::new(svd::svd_scratch::<T>(
        m,
        n,
        ComputeSvdVectors::Full,
        ComputeSvdVectors::Full,
        par,
        Default::default(),
    ));
    svd::svd(
        a,
        s.as_mut(),
        Some(u.as_mut()),
        Some(v.as_mut()),
        par,
        MemStack::new(&mut buf),
        Default::default(),
    )
    .map_err(|_| SynthError::Decomposition {
        what: what.to_string(),
        routine: "SVD".into(),
    })?;
    let s = s
        .column_vector()
        .iter()
        .map(|x| math_utils::real(x))
        .collect();
    Ok(SvdOut { u, s, v })
}

/// Eigenvalues of the real square matrix `a`, computed sequentially.
pub(crate) fn eigenvalues(what: &str, a: MatRef<'_, f64>) -> Result<Vec<c64>> {
    let n = a.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    let par = Par::Seq;
    let mut re = Diag::<f64>::zeros(n);
    let mut im = Diag::<f64>::zeros(n);
    let mut buf = MemBuffer::new(evd::evd_scratch::<f64>(
        n,
        ComputeEigenvectors::No,
        ComputeEigenvectors::No,
        par,
        Default::default(),
    ));
    evd::evd_real(
        a,
        re.as_mut(),
        im.as_mut(),
        None,
        None,
        par,
        MemStack::new(&mut buf),
        Default::default(),
    )
    .map_err(|_| SynthError::Decomposition {
        what: what.to_string(),
        routine: "eigenvalues".into(),
    })?;
    Ok(re
        .column_vector()
        .iter()
        .zip(im.column_vector().iter())
        .map(|(&r, &i)| c64::new(r, i))
        .collect())
}

/// Frobenius norm of a real matrix.
pub(crate) fn fro(a: MatRef<'_, f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            s += a[(i, j)] * a[(i, j)];
        }
    }
    s.sqrt()
}

// The shared input checks of the dense solvers (one definition, in `lyapunov`).
pub(crate) use crate::lyapunov::{check_finite, check_square};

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
