//! Rigorous bounds on the extreme eigenvalues of a symmetric interval matrix `[M]`:
//! `lambda_min(M) >= l` and `lambda_max(M) <= u` for every symmetric `M` in `[M]`.
//!
//! - Weyl's inequality: with `[M] = M_c + [-D, D]` (midpoint and radius),
//!   `|lambda_k(M_c + E) - lambda_k(M_c)| <= rho(E) <= rho(D) <= |D|_inf` for every
//!   `|E| <= D` elementwise (Weyl 1912; Horn and Johnson, *Matrix Analysis*, 2nd ed.,
//!   Thm 4.3.1, and Thm 8.1.18 for `rho(E) <= rho(|E|) <= rho(D)`).
//! - `lambda_min(M_c) > s` is certified by an interval Cholesky factorization of the
//!   point matrix `M_c - s I` that succeeds with positive pivots (Alefeld and Mayer,
//!   "The Cholesky method for interval data", Linear Algebra Appl. 194, 1993: success
//!   implies every symmetric member is positive definite); `s` is the floating-point
//!   `lambda_min(M_c)` shifted down a little, and `lambda_max` the same way on
//!   `t I - M_c`.
//! - For 2 x 2, also the closed form `lambda = (a + c) / 2 -+ sqrt(((a - c) / 2)^2 + b^2)`
//!   in interval arithmetic; the tighter of the two bounds is kept.
//!
//! Upper bounds on `lambda_min` and lower bounds on `lambda_max` (which a refutation
//! needs) come from Rayleigh quotients `x^T M x / x^T x` of the floating-point
//! eigenvectors, evaluated in interval arithmetic (Courant-Fischer).

use nalgebra::DMatrix;

use crate::interval::{next_down, next_up, Interval};

/// Enclosures `[lo, hi]` of `lambda_min` and `lambda_max` over the matrices of `m`
/// (row-major `n x n`, symmetric by construction: only `m[i][j]`, `i <= j`, is read).
/// `lambda_min.lo` and `lambda_max.hi` bound every member; `lambda_min.hi` and
/// `lambda_max.lo` are valid for a degenerate (point) `m`, and are Rayleigh bounds
/// of its midpoint matrix otherwise.
pub fn eigen_bounds(m: &[Interval], n: usize) -> [Interval; 2] {
    let at = |i: usize, j: usize| if i <= j { m[i * n + j] } else { m[j * n + i] };
    if m.iter().any(|e| !(e.lo.is_finite() && e.hi.is_finite())) {
        return [Interval::ENTIRE, Interval::ENTIRE];
    }
    let mc = DMatrix::from_fn(n, n, |i, j| at(i, j).mid());
    // rho(D) <= max row sum of the radii, rounded up.
    let mut rho = 0.0_f64;
    for i in 0..n {
        let mut s = Interval::point(0.0);
        for j in 0..n {
            let e = at(i, j);
            let c = mc[(i, j)];
            s = s + Interval::point(next_up((e.hi - c).max(c - e.lo)));
        }
        rho = rho.max(s.hi);
    }
    let eig = mc.clone().symmetric_eigen();
    let (mut kmin, mut kmax) = (0, 0);
    for k in 0..n {
        if eig.eigenvalues[k] < eig.eigenvalues[kmin] {
            kmin = k;
        }
        if eig.eigenvalues[k] > eig.eigenvalues[kmax] {
            kmax = k;
        }
    }
    let (l0, u0) = (eig.eigenvalues[kmin], eig.eigenvalues[kmax]);
    let scale = mc.amax().max(f64::MIN_POSITIVE);
    let mut lmin_lo = f64::NEG_INFINITY;
    for shift in [1e-13, 1e-10, 1e-7] {
        let s = next_down(l0 - shift * scale);
        if definite(&mc, s, 1.0) {
            lmin_lo = (Interval::point(s) - Interval::point(rho)).lo;
            break;
        }
    }
    let mut lmax_hi = f64::INFINITY;
    for shift in [1e-13, 1e-10, 1e-7] {
        let t = next_up(u0 + shift * scale);
        if definite(&mc, t, -1.0) {
            lmax_hi = (Interval::point(t) + Interval::point(rho)).hi;
            break;
        }
    }
    // Rayleigh quotients of the point members (valid for a point m).
    let rayleigh = |k: usize| {
        let v: Vec<Interval> = (0..n)
            .map(|i| Interval::point(eig.eigenvectors[(i, k)]))
            .collect();
        let mut num = Interval::point(0.0);
        let mut den = Interval::point(0.0);
        for i in 0..n {
            den = den + v[i].sqr();
            for j in 0..n {
                num = num + v[i] * at(i, j) * v[j];
            }
        }
        num / den
    };
    let (rmin, rmax) = (rayleigh(kmin), rayleigh(kmax));
    let mut lmin = Interval::new(lmin_lo, rmin.hi.max(lmin_lo));
    let mut lmax = Interval::new(rmax.lo.min(lmax_hi), lmax_hi);
    if n == 2 {
        let (a, b, c) = (at(0, 0), at(0, 1), at(1, 1));
        let half_tr = (a + c) * 0.5;
        let r = ((a - c) * 0.5).sqr() + b.sqr();
        let r = r.sqrt();
        let (cmin, cmax) = (half_tr - r, half_tr + r);
        lmin = meet(lmin, cmin);
        lmax = meet(lmax, cmax);
    }
    [lmin, lmax]
}

/// The intersection of two enclosures of one number (never empty: a rounding
/// disagreement keeps the larger lower end as a point).
fn meet(a: Interval, b: Interval) -> Interval {
    let lo = a.lo.max(b.lo);
    Interval::new(lo, a.hi.min(b.hi).max(lo))
}

/// Whether `sign (M_c - s I)` is positive definite (see [`interval_cholesky`]).
fn definite(mc: &DMatrix<f64>, s: f64, sign: f64) -> bool {
    let n = mc.nrows();
    let a: Vec<Interval> = (0..n * n)
        .map(|k| Interval::point(mc[(k / n, k % n)]) * sign)
        .collect();
    interval_cholesky(&a, n, Interval::point(s) * sign)
}

/// Whether every symmetric matrix of `[A] - s I` (row-major, upper triangle read) is
/// positive definite: a Cholesky factorization in interval arithmetic whose every
/// pivot has a positive lower bound (Alefeld and Mayer 1993, Thm 5.1).
pub fn interval_cholesky(a: &[Interval], n: usize, s: Interval) -> bool {
    let at = |i: usize, j: usize| {
        let e = if i <= j { a[i * n + j] } else { a[j * n + i] };
        if i == j {
            e - s
        } else {
            e
        }
    };
    let mut l = vec![Interval::point(0.0); n * n];
    for j in 0..n {
        let mut d = at(j, j);
        for k in 0..j {
            d = d - l[j * n + k].sqr();
        }
        if d.lo.is_nan() || d.lo <= 0.0 {
            return false;
        }
        let ljj = d.sqrt();
        l[j * n + j] = ljj;
        for i in j + 1..n {
            let mut e = at(i, j);
            for k in 0..j {
                e = e - l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = e / ljj;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_enclose_the_eigenvalues_of_a_point_and_a_box() {
        // [[2, 1], [1, 2]]: eigenvalues 1 and 3 exactly.
        let p = |x: f64| Interval::point(x);
        let m = [p(2.0), p(1.0), p(1.0), p(2.0)];
        let [l, u] = eigen_bounds(&m, 2);
        assert!(l.contains(1.0) && u.contains(3.0), "{l:?} {u:?}");
        assert!(l.width() < 1e-12 && u.width() < 1e-12);
        // A 3 x 3 box around diag(1, 2, 3): every member's eigenvalues lie in
        // [1 - 0.03, 3 + 0.03] (Gershgorin with radii 0.01 per entry).
        let w = |x: f64| Interval::new(x - 0.01, x + 0.01);
        let m = [
            w(1.0),
            w(0.0),
            w(0.0),
            w(0.0),
            w(2.0),
            w(0.0),
            w(0.0),
            w(0.0),
            w(3.0),
        ];
        let [l, u] = eigen_bounds(&m, 3);
        assert!(l.lo >= 0.97 - 1e-12 && l.lo <= 0.99, "{l:?}");
        assert!(u.hi <= 3.03 + 1e-12 && u.hi >= 3.01, "{u:?}");
        // An indefinite point matrix: lambda_min < 0 is certified from above.
        let m = [p(1.0), p(2.0), p(2.0), p(1.0)];
        let [l, _] = eigen_bounds(&m, 2);
        assert!(l.hi < 0.0 && l.contains(-1.0), "{l:?}");
    }
}
