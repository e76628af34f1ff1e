//! Dense kernels shared by the linear synthesis: SVD and eigenvalues with explicit
//! sequential parallelism, norms, asymmetry and symmetrization.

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

/// Relative asymmetry `|M - M^T|_F / max(|M|_F, tiny)` of a square matrix.
pub(crate) fn asymmetry(m: MatRef<'_, f64>) -> f64 {
    let n = m.nrows();
    let mut d = 0.0;
    for j in 0..n {
        for i in 0..j {
            let e = m[(i, j)] - m[(j, i)];
            d += 2.0 * e * e;
        }
    }
    d.sqrt() / m.norm_l2().max(f64::MIN_POSITIVE)
}

/// `(M + M^T) / 2` in place.
pub(crate) fn symmetrize(m: &mut Mat<f64>) {
    let n = m.nrows();
    for j in 0..n {
        for i in 0..j {
            let v = 0.5 * (m[(i, j)] + m[(j, i)]);
            m[(i, j)] = v;
            m[(j, i)] = v;
        }
    }
}
