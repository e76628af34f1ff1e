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

/// `sign(a) * |b|` as Fortran's `SIGN(A, B)` with the roles as in LAPACK: `|a|` with the
/// sign of `b`.
fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 {
        a.abs()
    } else {
        -a.abs()
    }
}

/// The Householder reflector `I - tau [1; v] [1; v]^T` mapping `[alpha; x]` to
/// `[beta; 0]` (LAPACK `dlarfg`): overwrites `alpha` with `beta` and `x` with `v`,
/// returns `tau`.
fn larfg(alpha: &mut f64, x: &mut [f64]) -> f64 {
    let mut xnorm = x.iter().fold(0.0f64, |acc, v| acc.hypot(*v));
    if xnorm == 0.0 {
        return 0.0;
    }
    let mut beta = -sign(alpha.hypot(xnorm), *alpha);
    let safmin = f64::MIN_POSITIVE / f64::EPSILON;
    let mut knt = 0;
    if beta.abs() < safmin {
        // beta may be inaccurate: scale x and recompute (as dlarfg).
        let rsafmn = 1.0 / safmin;
        while beta.abs() < safmin && knt < 20 {
            knt += 1;
            x.iter_mut().for_each(|v| *v *= rsafmn);
            beta *= rsafmn;
            *alpha *= rsafmn;
        }
        xnorm = x.iter().fold(0.0f64, |acc, v| acc.hypot(*v));
        beta = -sign(alpha.hypot(xnorm), *alpha);
    }
    let tau = (beta - *alpha) / beta;
    let scal = 1.0 / (*alpha - beta);
    x.iter_mut().for_each(|v| *v *= scal);
    for _ in 0..knt {
        beta *= safmin;
    }
    *alpha = beta;
    tau
}

/// The standardized Schur factorization of a real `2 x 2` block (LAPACK `dlanv2`):
/// `[a b; c d] = [cs -sn; sn cs] [aa bb; cc dd] [cs sn; -sn cs]` with either `cc = 0`
/// (real eigenvalues) or `aa = dd`, `bb cc < 0` (complex pair). Returns
/// `([aa, bb, cc, dd], (rt1r, rt1i), (rt2r, rt2i), cs, sn)`.
#[allow(clippy::many_single_char_names, clippy::type_complexity)]
fn lanv2(
    mut a: f64,
    mut b: f64,
    mut c: f64,
    mut d: f64,
) -> ([f64; 4], (f64, f64), (f64, f64), f64, f64) {
    let eps = f64::EPSILON;
    let multpl = 4.0;
    let (mut cs, mut sn);
    if c == 0.0 {
        cs = 1.0;
        sn = 0.0;
    } else if b == 0.0 {
        // swap rows and columns
        cs = 0.0;
        sn = 1.0;
        std::mem::swap(&mut a, &mut d);
        b = -c;
        c = 0.0;
    } else if a - d == 0.0 && sign(1.0, b) != sign(1.0, c) {
        cs = 1.0;
        sn = 0.0;
    } else {
        let mut temp = a - d;
        let mut p = 0.5 * temp;
        let bcmax = b.abs().max(c.abs());
        let bcmis = b.abs().min(c.abs()) * sign(1.0, b) * sign(1.0, c);
        let mut scale = p.abs().max(bcmax);
        let mut zz = (p / scale) * p + (bcmax / scale) * bcmis;
        if zz >= multpl * eps {
            // real eigenvalues: compute a and d
            zz = p + sign(scale.sqrt() * zz.sqrt(), p);
            a = d + zz;
            d -= (bcmax / zz) * bcmis;
            let tau = c.hypot(zz);
            cs = zz / tau;
            sn = c / tau;
            b -= c;
            c = 0.0;
        } else {
            // complex or nearly equal real eigenvalues: make the diagonal equal
            let safmn2 = 2f64.powi(-485);
            let safmx2 = 1.0 / safmn2;
            let mut sigma = b + c;
            for _ in 0..=20 {
                scale = temp.abs().max(sigma.abs());
                if scale >= safmx2 {
                    sigma *= safmn2;
                    temp *= safmn2;
                } else if scale <= safmn2 && scale > 0.0 {
                    sigma *= safmx2;
                    temp *= safmx2;
                } else {
                    break;
                }
            }
            p = 0.5 * temp;
            let mut tau = sigma.hypot(temp);
            cs = (0.5 * (1.0 + sigma.abs() / tau)).sqrt();
            sn = -(p / (tau * cs)) * sign(1.0, sigma);
            let aa = a * cs + b * sn;
            let bb = -a * sn + b * cs;
            let cc = c * cs + d * sn;
            let dd = -c * sn + d * cs;
            a = aa * cs + cc * sn;
            b = bb * cs + dd * sn;
            c = -aa * sn + cc * cs;
            d = -bb * sn + dd * cs;
            temp = 0.5 * (a + d);
            a = temp;
            d = temp;
            if c != 0.0 {
                if b != 0.0 {
                    if sign(1.0, b) == sign(1.0, c) {
                        // real eigenvalues: reduce to upper triangular form
                        let sab = b.abs().sqrt();
                        let sac = c.abs().sqrt();
                        p = sign(sab * sac, c);
                        tau = 1.0 / (b + c).abs().sqrt();
                        a = temp + p;
                        d = temp - p;
                        b -= c;
                        c = 0.0;
                        let cs1 = sab * tau;
                        let sn1 = sac * tau;
                        let t = cs * cs1 - sn * sn1;
                        sn = cs * sn1 + sn * cs1;
                        cs = t;
                    }
                } else {
                    b = -c;
                    c = 0.0;
                    let t = cs;
                    cs = -sn;
                    sn = t;
                }
            }
        }
    }
    let (rt1i, rt2i) = if c == 0.0 {
        (0.0, 0.0)
    } else {
        let im = b.abs().sqrt() * c.abs().sqrt();
        (im, -im)
    };
    ([a, b, c, d], (a, rt1i), (d, rt2i), cs, sn)
}

/// The Francis double-shift QR iteration on the upper Hessenberg `h` (`n x n`,
/// column-major), overwriting it with the quasi-triangular `T` and `z` with `z Q`
/// (LAPACK `dlahqr` with `WANTT = WANTZ = .TRUE.`; Golub & Van Loan 4th ed.,
/// Algorithm 7.5.1 for the sweep, 7.5.2 for the deflation loop). `None` if an
/// eigenvalue does not converge within `30 max(10, n)` iterations.
#[allow(clippy::many_single_char_names)]
fn francis_qr(h: &mut [f64], z: &mut [f64], n: usize, eig: &mut [(f64, f64)]) -> Option<()> {
    let ix = |i: usize, j: usize| i + j * n;
    if n == 1 {
        eig[0] = (h[0], 0.0);
        return Some(());
    }
    let ulp = f64::EPSILON;
    let safmin = f64::MIN_POSITIVE;
    let smlnum = safmin * (n as f64 / ulp);
    let itmax = 30 * n.max(10);
    // exceptional shifts every KEXSH iterations without deflation (dlahqr)
    const KEXSH: usize = 10;
    const DAT1: f64 = 0.75;
    const DAT2: f64 = -0.4375;
    let mut kdefl = 0usize;
    // active block is rows/columns l..=i
    let mut i = n - 1;
    loop {
        let mut l;
        let mut converged = false;
        let mut its = 0;
        loop {
            // look for a single small subdiagonal element
            let mut k = i;
            while k > 0 {
                let hkk1 = h[ix(k, k - 1)].abs();
                if hkk1 <= smlnum {
                    break;
                }
                let mut tst = h[ix(k - 1, k - 1)].abs() + h[ix(k, k)].abs();
                if tst == 0.0 {
                    if k >= 2 {
                        tst += h[ix(k - 1, k - 2)].abs();
                    }
                    if k + 1 < n {
                        tst += h[ix(k + 1, k)].abs();
                    }
                }
                if hkk1 <= ulp * tst {
                    // Ahues & Tisseur's conservative test (LAWN 122)
                    let ab = hkk1.max(h[ix(k - 1, k)].abs());
                    let ba = hkk1.min(h[ix(k - 1, k)].abs());
                    let diff = (h[ix(k - 1, k - 1)] - h[ix(k, k)]).abs();
                    let aa = h[ix(k, k)].abs().max(diff);
                    let bb = h[ix(k, k)].abs().min(diff);
                    let s = aa + ab;
                    if ba * (ab / s) <= smlnum.max(ulp * (bb * (aa / s))) {
                        break;
                    }
                }
                k -= 1;
            }
            l = k;
            if l > 0 {
                h[ix(l, l - 1)] = 0.0;
            }
            if l + 1 >= i {
                converged = true;
                break;
            }
            if its > itmax {
                break;
            }
            its += 1;
            kdefl += 1;
            // shifts
            let (h11, h12, h21, h22) = if kdefl.is_multiple_of(2 * KEXSH) {
                let s = h[ix(i, i - 1)].abs() + h[ix(i - 1, i - 2)].abs();
                let h11 = DAT1 * s + h[ix(i, i)];
                (h11, DAT2 * s, s, h11)
            } else if kdefl.is_multiple_of(KEXSH) {
                let s = h[ix(l + 1, l)].abs() + h[ix(l + 2, l + 1)].abs();
                let h11 = DAT1 * s + h[ix(l, l)];
                (h11, DAT2 * s, s, h11)
            } else {
                (
                    h[ix(i - 1, i - 1)],
                    h[ix(i - 1, i)],
                    h[ix(i, i - 1)],
                    h[ix(i, i)],
                )
            };
            let s = h11.abs() + h12.abs() + h21.abs() + h22.abs();
            let (rt1r, rt1i, rt2r, rt2i) = if s == 0.0 {
                (0.0, 0.0, 0.0, 0.0)
            } else {
                let (h11, h12, h21, h22) = (h11 / s, h12 / s, h21 / s, h22 / s);
                let tr = 0.5 * (h11 + h22);
                let det = (h11 - tr) * (h22 - tr) - h12 * h21;
                let rtdisc = det.abs().sqrt();
                if det >= 0.0 {
                    (tr * s, rtdisc * s, tr * s, -rtdisc * s)
                } else {
                    // real shifts: use the one closer to h22 twice
                    let r1 = tr + rtdisc;
                    let r2 = tr - rtdisc;
                    let r = if (r1 - h22).abs() <= (r2 - h22).abs() {
                        r1 * s
                    } else {
                        r2 * s
                    };
                    (r, 0.0, r, 0.0)
                }
            };
            // look for two consecutive small subdiagonal elements
            let mut v = [0.0f64; 3];
            let mut m = i - 2;
            loop {
                let h21s0 = h[ix(m + 1, m)];
                let hmm = h[ix(m, m)];
                let s = (hmm - rt2r).abs() + rt2i.abs() + h21s0.abs();
                let h21s = h21s0 / s;
                v[0] =
                    h21s * h[ix(m, m + 1)] + (hmm - rt1r) * ((hmm - rt2r) / s) - rt1i * (rt2i / s);
                v[1] = h21s * (hmm + h[ix(m + 1, m + 1)] - rt1r - rt2r);
                v[2] = h21s * h[ix(m + 2, m + 1)];
                let s = v[0].abs() + v[1].abs() + v[2].abs();
                if s > 0.0 {
                    v.iter_mut().for_each(|x| *x /= s);
                }
                if m == l {
                    break;
                }
                let h00 = h[ix(m, m - 1)].abs() * (v[1].abs() + v[2].abs());
                let h11 = v[0].abs()
                    * (h[ix(m - 1, m - 1)].abs() + hmm.abs() + h[ix(m + 1, m + 1)].abs());
                if h00 <= ulp * h11 {
                    break;
                }
                m -= 1;
            }
            // the double-shift sweep: chase the bulge from m to i
            for k in m..i {
                let nr = 3.min(i - k + 1);
                if k > m {
                    for (r, vr) in v.iter_mut().enumerate().take(nr) {
                        *vr = h[ix(k + r, k - 1)];
                    }
                }
                let (head, tail) = v.split_at_mut(1);
                let t1 = larfg(&mut head[0], &mut tail[..nr - 1]);
                if k > m {
                    h[ix(k, k - 1)] = v[0];
                    h[ix(k + 1, k - 1)] = 0.0;
                    if k + 1 < i {
                        h[ix(k + 2, k - 1)] = 0.0;
                    }
                } else if m > l {
                    // dlahqr: instead of H(k,k-1) = -H(k,k-1), to avoid a bug when
                    // v(2) and v(3) underflow
                    h[ix(k, k - 1)] *= 1.0 - t1;
                }
                let v2 = v[1];
                let t2 = t1 * v2;
                if nr == 3 {
                    let v3 = v[2];
                    let t3 = t1 * v3;
                    // rows k..k+2, columns k..n-1
                    for j in k..n {
                        let c = &mut h[ix(0, j)..ix(0, j) + n];
                        let sum = c[k] + v2 * c[k + 1] + v3 * c[k + 2];
                        c[k] -= sum * t1;
                        c[k + 1] -= sum * t2;
                        c[k + 2] -= sum * t3;
                    }
                    // columns k..k+2, rows 0..=min(k+3, i)
                    let rows = (k + 3).min(i) + 1;
                    apply3_cols(h, n, k, rows, v2, v3, t1, t2, t3);
                    apply3_cols(z, n, k, n, v2, v3, t1, t2, t3);
                } else if nr == 2 {
                    for j in k..n {
                        let c = &mut h[ix(0, j)..ix(0, j) + n];
                        let sum = c[k] + v2 * c[k + 1];
                        c[k] -= sum * t1;
                        c[k + 1] -= sum * t2;
                    }
                    apply2_cols(h, n, k, i + 1, v2, t1, t2);
                    apply2_cols(z, n, k, n, v2, t1, t2);
                }
            }
        }
        if !converged {
            return None;
        }
        if l == i {
            eig[i] = (h[ix(i, i)], 0.0);
        } else {
            // l == i - 1: standardize the 2 x 2 block and apply its rotation
            let (blk, e1, e2, cs, sn) = lanv2(
                h[ix(i - 1, i - 1)],
                h[ix(i - 1, i)],
                h[ix(i, i - 1)],
                h[ix(i, i)],
            );
            h[ix(i - 1, i - 1)] = blk[0];
            h[ix(i - 1, i)] = blk[1];
            h[ix(i, i - 1)] = blk[2];
            h[ix(i, i)] = blk[3];
            eig[i - 1] = e1;
            eig[i] = e2;
            // rows i-1, i of the columns right of the block
            for j in i + 1..n {
                let c = &mut h[ix(0, j)..ix(0, j) + n];
                let (x, y) = (c[i - 1], c[i]);
                c[i - 1] = cs * x + sn * y;
                c[i] = cs * y - sn * x;
            }
            rot_cols(h, n, i - 1, i - 1, cs, sn);
            rot_cols(z, n, i - 1, n, cs, sn);
        }
        kdefl = 0;
        if l == 0 {
            return Some(());
        }
        i = l - 1;
    }
}

/// Columns `k, k+1, k+2` (rows `0..rows`) of the column-major `a` times the reflector
/// `I - t1 [1; v2; v3] [1; v2; v3]^T` (`t2 = t1 v2`, `t3 = t1 v3`).
#[allow(clippy::too_many_arguments)]
fn apply3_cols(
    a: &mut [f64],
    n: usize,
    k: usize,
    rows: usize,
    v2: f64,
    v3: f64,
    t1: f64,
    t2: f64,
    t3: f64,
) {
    let (left, rest) = a.split_at_mut((k + 1) * n);
    let c0 = &mut left[k * n..k * n + rows];
    let (mid, right) = rest.split_at_mut(n);
    let c1 = &mut mid[..rows];
    let c2 = &mut right[..rows];
    for ((x, y), w) in c0.iter_mut().zip(c1.iter_mut()).zip(c2.iter_mut()) {
        let sum = *x + v2 * *y + v3 * *w;
        *x -= sum * t1;
        *y -= sum * t2;
        *w -= sum * t3;
    }
}

/// As [`apply3_cols`] with a reflector of order 2 on columns `k, k+1`.
fn apply2_cols(a: &mut [f64], n: usize, k: usize, rows: usize, v2: f64, t1: f64, t2: f64) {
    let (left, rest) = a.split_at_mut((k + 1) * n);
    let c0 = &mut left[k * n..k * n + rows];
    let c1 = &mut rest[..rows];
    for (x, y) in c0.iter_mut().zip(c1.iter_mut()) {
        let sum = *x + v2 * *y;
        *x -= sum * t1;
        *y -= sum * t2;
    }
}

/// Columns `k, k+1` (rows `0..rows`) of the column-major `a` times the rotation
/// `[cs -sn; sn cs]` (BLAS `drot` on the columns).
fn rot_cols(a: &mut [f64], n: usize, k: usize, rows: usize, cs: f64, sn: f64) {
    let (left, rest) = a.split_at_mut((k + 1) * n);
    let c0 = &mut left[k * n..k * n + rows];
    let c1 = &mut rest[..rows];
    for (x, y) in c0.iter_mut().zip(c1.iter_mut()) {
        let (p, q) = (*x, *y);
        *x = cs * p + sn * q;
        *y = cs * q - sn * p;
    }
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

/// A quasi-triangular kernel: solves `T_a W op T_b = F` in place (Sylvester or Stein
/// form); returns whether the equation was singular to working precision.
pub(crate) type QuasiKernel = fn(MatRef<'_, f64>, MatRef<'_, f64>, faer::MatMut<'_, f64>) -> bool;

/// The Bartels-Stewart frame shared by the Lyapunov and Stein solvers: with
/// `A = Z T Z^T`, transform `Q` to `F = Z^T Q Z`, solve the quasi-triangular equation
/// with `kernel` (the second factor `T^T` written as `P T^T P`, `P` the flip, so that
/// both factors are upper quasi-triangular), and transform back `X = Z Y Z^T`.
/// `transposed` selects the `A^T`-first form. Returns `X` and the singularity flag.
///
/// # References
/// Bartels, Stewart, "Solution of the matrix equation AX + XB = C", CACM 15, 1972.
pub(crate) fn bartels_stewart(
    schur: &RealSchur,
    q: MatRef<'_, f64>,
    transposed: bool,
    kernel: QuasiKernel,
) -> (Mat<f64>, bool) {
    let z = schur.z.as_ref();
    let f = z.transpose() * q * z;
    let ft = flip_transpose(schur.t.as_ref());
    let (y, singular) = if transposed {
        let mut w = flip_rows((-&f).as_ref());
        let s = kernel(ft.as_ref(), schur.t.as_ref(), w.as_mut());
        (flip_rows(w.as_ref()), s)
    } else {
        let mut w = flip_cols((-&f).as_ref());
        let s = kernel(schur.t.as_ref(), ft.as_ref(), w.as_mut());
        (flip_cols(w.as_ref()), s)
    };
    (z * y * z.transpose(), singular)
}
