//! Real Schur decomposition `A = Z T Z^T`, single-threaded.
//!
//! Algorithm: reduction to upper Hessenberg form `A = Q H Q^T` by Householder
//! reflections (faer's public `hessenberg_in_place`, the orthogonal factor formed by
//! applying the block reflectors to `I`), then the Francis implicit double-shift QR
//! iteration on `H` with deflation and exceptional shifts, accumulating the rotations
//! into `Z` (Golub & Van Loan, *Matrix Computations*, 4th ed., sec. 7.5, Algorithms
//! 7.5.1 and 7.5.2; the deflation criterion, shift strategy and exceptional shifts of
//! LAPACK `dlahqr`, Ahues & Tisseur's small-subdiagonal test). Converged `2 x 2`
//! blocks are standardized as LAPACK `dlanv2` does: a block with real eigenvalues is
//! split into upper triangular form, one with complex eigenvalues gets equal diagonal
//! entries and off-diagonal entries of opposite signs. Cost `O(n^3)`: about
//! `10 n^3 / 3` for the Hessenberg form and its `Q`, and a few sweeps of `O(n^2)`
//! (with `Z`: `O(n^2)` each) per eigenvalue.
//!
//! faer 0.24's own real Schur (`real_schur::multishift_qr`) is in a crate-private
//! module; its public QZ on the pencil `(H, I)` was used before but stalls on some
//! matrices (seconds at `n = 100`), hence this implementation.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::evd::hessenberg::{hessenberg_in_place, hessenberg_in_place_scratch};
use faer::linalg::householder::{
    apply_block_householder_sequence_on_the_right_in_place_scratch,
    apply_block_householder_sequence_on_the_right_in_place_with_conj,
};
use faer::{Conj, Mat, MatRef, Par};

use super::francis::francis_qr;

/// A real Schur decomposition `A = Z T Z^T`: `T` upper quasi-triangular with `1 x 1`
/// and standardized `2 x 2` diagonal blocks (the latter only for complex conjugate
/// eigenvalue pairs), `Z` orthogonal.
#[derive(Debug, Clone)]
pub struct RealSchur {
    /// The quasi-triangular factor `T`; entries below its subdiagonal are zero, and a
    /// subdiagonal entry is nonzero exactly inside a `2 x 2` block.
    pub t: Mat<f64>,
    /// The orthogonal factor `Z`.
    pub z: Mat<f64>,
    /// The eigenvalues `(re, im)` in the order of `T`'s diagonal.
    pub eig: Vec<(f64, f64)>,
}

/// The real Schur form `A = Z T Z^T` of a square `a` (see [`RealSchur`]).
///
/// Hessenberg reduction, then the Francis double-shift QR iteration (Golub & Van Loan,
/// 4th ed., sec. 7.5; LAPACK `dlahqr` / `dlanv2`), single-threaded.
///
/// Returns `None` if `a` is not square or not finite, or if the QR iteration does
/// not converge within `30 max(10, n)` iterations per eigenvalue (as `dlahqr`).
///
/// # Examples
/// ```
/// use agon_synth::lyapunov::real_schur;
/// use faer::mat;
/// let a = mat![[0.0, 1.0], [-2.0, -3.0]];
/// let s = real_schur(a.as_ref()).unwrap();
/// let back = &s.z * &s.t * s.z.transpose();
/// assert!((&back - &a).norm_l2() < 1e-14);
/// ```
pub fn real_schur(a: MatRef<'_, f64>) -> Option<RealSchur> {
    let n = a.nrows();
    if a.ncols() != n {
        return None;
    }
    let par = Par::Seq;
    let mut h = a.to_owned();
    let mut z = Mat::<f64>::identity(n, n);
    if n == 0 {
        return Some(RealSchur {
            t: h,
            z,
            eig: Vec::new(),
        });
    }
    if !a.is_all_finite() {
        return None;
    }
    if n > 2 {
        let nm1 = n - 1;
        let bs = faer::linalg::qr::no_pivoting::factor::recommended_block_size::<f64>(nm1, nm1);
        let req = StackReq::any_of(&[
            hessenberg_in_place_scratch::<f64>(n, bs, par, Default::default()),
            apply_block_householder_sequence_on_the_right_in_place_scratch::<f64>(nm1, bs, nm1),
        ]);
        let mut buf = MemBuffer::new(req);
        let stack = MemStack::new(&mut buf);
        let mut hh = Mat::<f64>::zeros(bs, n - 1);
        hessenberg_in_place(h.as_mut(), hh.as_mut(), par, stack, Default::default());
        apply_block_householder_sequence_on_the_right_in_place_with_conj(
            h.as_ref().submatrix(1, 0, n - 1, n - 1),
            hh.as_ref(),
            Conj::No,
            z.as_mut().submatrix_mut(1, 1, n - 1, n - 1),
            par,
            stack,
        );
        zero_below_subdiagonal(&mut h);
    }
    let mut hv: Vec<f64> = (0..n * n).map(|k| h[(k % n, k / n)]).collect();
    let mut zv: Vec<f64> = (0..n * n).map(|k| z[(k % n, k / n)]).collect();
    let mut eig = vec![(0.0, 0.0); n];
    francis_qr(&mut hv, &mut zv, n, &mut eig)?;
    let t = Mat::from_fn(n, n, |i, j| if i > j + 1 { 0.0 } else { hv[i + j * n] });
    let z = Mat::from_fn(n, n, |i, j| zv[i + j * n]);
    if !t.is_all_finite() || !z.is_all_finite() {
        return None;
    }
    Some(RealSchur { t, z, eig })
}

/// Zeroes the entries below the subdiagonal.
fn zero_below_subdiagonal(t: &mut Mat<f64>) {
    let n = t.nrows();
    for j in 0..n {
        for i in j + 2..n {
            t[(i, j)] = 0.0;
        }
    }
}

/// The diagonal blocks `(start, size)` of an upper quasi-triangular matrix.
pub(crate) fn blocks(t: MatRef<'_, f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            out.push((i, 2));
            i += 2;
        } else {
            out.push((i, 1));
            i += 1;
        }
    }
    out
}
