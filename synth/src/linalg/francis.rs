//! The Francis implicit double-shift QR iteration on an upper Hessenberg matrix, with
//! its Householder and Givens kernels (LAPACK `dlahqr`, `dlarfg`; Golub & Van Loan 4th
//! ed., Algorithms 7.5.1 and 7.5.2), for [`super::schur::real_schur`].

use super::lanv2::{lanv2, sign};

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

/// The Francis double-shift QR iteration on the upper Hessenberg `h` (`n x n`,
/// column-major), overwriting it with the quasi-triangular `T` and `z` with `z Q`
/// (LAPACK `dlahqr` with `WANTT = WANTZ = .TRUE.`; Golub & Van Loan 4th ed.,
/// Algorithm 7.5.1 for the sweep, 7.5.2 for the deflation loop). `None` if an
/// eigenvalue does not converge within `30 max(10, n)` iterations.
#[allow(clippy::many_single_char_names)]
pub(super) fn francis_qr(
    h: &mut [f64],
    z: &mut [f64],
    n: usize,
    eig: &mut [(f64, f64)],
) -> Option<()> {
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
