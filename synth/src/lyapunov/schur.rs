//! Real Schur decomposition `A = Z T Z^T`, single-threaded.
//!
//! faer 0.24 keeps its real multishift QR (`real_schur::multishift_qr`) in a private
//! module, so this reduces `A` to Hessenberg form with faer's public
//! `hessenberg_in_place` and then runs faer's public real QZ (`hessenberg_to_qz`) on
//! the pencil `(H, I)`. From `H = Q S W^T`, `I = Q R W^T` (`R` upper triangular and
//! orthogonal, so diagonal `+-1` up to rounding) follows `H = W (R^T S) W^T`: the
//! Schur factor is `R^T S`, quasi-triangular with the block pattern of `S`.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::evd::hessenberg::{hessenberg_in_place, hessenberg_in_place_scratch};
use faer::linalg::evd::ComputeEigenvectors;
use faer::linalg::gevd::qz_real::{hessenberg_to_qz, hessenberg_to_qz_scratch};
use faer::linalg::householder::{
    apply_block_householder_sequence_on_the_right_in_place_scratch,
    apply_block_householder_sequence_on_the_right_in_place_with_conj,
};
use faer::{Auto, Col, Conj, Mat, MatRef, Par};

/// `A = Z T Z^T` with `T` upper quasi-triangular (1x1 and 2x2 diagonal blocks) and
/// `Z` orthogonal; `eig` holds the eigenvalues `(re, im)` in the order of `T`'s diagonal.
#[derive(Debug, Clone)]
pub(crate) struct RealSchur {
    pub(crate) t: Mat<f64>,
    pub(crate) z: Mat<f64>,
    pub(crate) eig: Vec<(f64, f64)>,
}

/// The real Schur form of `a`, or `None` if `a` or the result is not finite.
pub(crate) fn real_schur(a: MatRef<'_, f64>) -> Option<RealSchur> {
    let n = a.nrows();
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
    let nm1 = n.saturating_sub(1).max(1);
    let bs = faer::linalg::qr::no_pivoting::factor::recommended_block_size::<f64>(nm1, nm1);
    let qz_params = <faer::linalg::gevd::GeneralizedSchurParams as Auto<f64>>::auto();
    let req = StackReq::any_of(&[
        hessenberg_in_place_scratch::<f64>(n, bs, par, Default::default()),
        apply_block_householder_sequence_on_the_right_in_place_scratch::<f64>(nm1, bs, nm1),
        hessenberg_to_qz_scratch::<f64>(n, par, qz_params),
    ]);
    let mut buf = MemBuffer::new(req);
    let stack = MemStack::new(&mut buf);
    if n > 1 {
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
    let mut r = Mat::<f64>::identity(n, n);
    let mut q = z.clone();
    let mut ar = Col::<f64>::zeros(n);
    let mut ai = Col::<f64>::zeros(n);
    let mut beta = Col::<f64>::zeros(n);
    hessenberg_to_qz(
        h.as_mut(),
        r.as_mut(),
        Some(q.as_mut()),
        Some(z.as_mut()),
        ar.as_mut(),
        ai.as_mut(),
        beta.as_mut(),
        ComputeEigenvectors::Yes,
        par,
        qz_params,
        stack,
    );
    zero_below_subdiagonal(&mut h);
    let mut t = r.transpose() * &h;
    // Keep only the quasi-triangular pattern of S (R^T is diagonal up to rounding).
    for j in 0..n {
        for i in j + 1..n {
            if i > j + 1 || h[(i, j)] == 0.0 {
                t[(i, j)] = 0.0;
            }
        }
    }
    if !t.is_all_finite() || !z.is_all_finite() {
        return None;
    }
    let eig = block_eigenvalues(t.as_ref());
    Some(RealSchur { t, z, eig })
}

/// Eigenvalues of a quasi-triangular matrix from its diagonal blocks.
pub(crate) fn block_eigenvalues(t: MatRef<'_, f64>) -> Vec<(f64, f64)> {
    let mut eig = Vec::with_capacity(t.nrows());
    for (i, k) in blocks(t) {
        if k == 1 {
            eig.push((t[(i, i)], 0.0));
        } else {
            let (a, b, c, d) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
            let m = 0.5 * (a + d);
            let disc = 0.25 * (a - d) * (a - d) + b * c;
            if disc >= 0.0 {
                let s = disc.sqrt();
                eig.push((m + s, 0.0));
                eig.push((m - s, 0.0));
            } else {
                let s = (-disc).sqrt();
                eig.push((m, s));
                eig.push((m, -s));
            }
        }
    }
    eig
}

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

/// `P T^T P` with `P` the reversal permutation: upper quasi-triangular when `T` is.
pub(crate) fn flip_transpose(t: MatRef<'_, f64>) -> Mat<f64> {
    let n = t.nrows();
    Mat::from_fn(n, n, |i, j| t[(n - 1 - j, n - 1 - i)])
}

/// `P M` (rows reversed).
pub(crate) fn flip_rows(m: MatRef<'_, f64>) -> Mat<f64> {
    let r = m.nrows();
    Mat::from_fn(r, m.ncols(), |i, j| m[(r - 1 - i, j)])
}

/// `M P` (columns reversed).
pub(crate) fn flip_cols(m: MatRef<'_, f64>) -> Mat<f64> {
    let c = m.ncols();
    Mat::from_fn(m.nrows(), c, |i, j| m[(i, c - 1 - j)])
}
