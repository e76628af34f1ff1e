//! The standardized real Schur form of a `2 x 2` block (LAPACK `dlanv2`) and Fortran's
//! `SIGN`, for the Francis QR iteration.

/// `sign(a) * |b|` as Fortran's `SIGN(A, B)` with the roles as in LAPACK: `|a|` with the
/// sign of `b`.
pub(super) fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 {
        a.abs()
    } else {
        -a.abs()
    }
}

/// The standardized Schur factorization of a real `2 x 2` block (LAPACK `dlanv2`):
/// `[a b; c d] = [cs -sn; sn cs] [aa bb; cc dd] [cs sn; -sn cs]` with either `cc = 0`
/// (real eigenvalues) or `aa = dd`, `bb cc < 0` (complex pair). Returns
/// `([aa, bb, cc, dd], (rt1r, rt1i), (rt2r, rt2i), cs, sn)`.
#[allow(clippy::many_single_char_names, clippy::type_complexity)]
pub(super) fn lanv2(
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
