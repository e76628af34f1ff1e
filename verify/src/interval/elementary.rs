//! `sin` and `cos` of an interval: the platform libm at the ends, widened by
//! [`LIBM_ULPS`] ulps, and the extrema `+-1` wherever a critical point
//! `phase + k pi` may lie inside the interval.
//!
//! Why [`LIBM_ULPS`] = 4: Rust's `f64::sin` and `f64::cos` call the platform libm,
//! which IEEE 754 does not require to be correctly rounded. The glibc manual
//! ("Known Maximum Errors in Math Functions") lists at most 1 ulp for double `sin`
//! and `cos` on x86_64 (its range reduction is exact), and Zimmermann et al.'s
//! "Accuracy of Mathematical Functions" measurements put glibc, musl and the BSD and
//! macOS libms below 1 ulp for these two. We widen by 4 ulps, four times that bound
//! (room for a less careful libm), plus the one ulp of the result's own rounding; the
//! tests check the enclosures against 50-digit values computed with mpmath.
//! Arguments of magnitude above [`MAX_ARG`] (where the tables are not measured and
//! the spacing of doubles exceeds 1e-8) give `[-1, 1]`.
//!
//! The critical points are located with the enclosure `[PI, next_up(PI)]` of pi
//! (`PI` = 3.141592653589793116 < pi < its successor, [Moore 2009, 5.1]): a `k` whose
//! enclosure of `phase + k pi` meets the interval contributes its extremum, so an
//! uncertain case errs towards the wider result.
//!
//! # References
//! R. E. Moore, R. B. Kearfott, M. J. Cloud, *Introduction to Interval Analysis*,
//! SIAM 2009, 5.1 (standard functions); the GNU C Library manual, 19.7 "Known
//! Maximum Errors in Math Functions"; P. Zimmermann et al., "Accuracy of Mathematical
//! Functions in Single, Double, Double Extended, and Quadruple Precision" (2024).

use super::{next_up, Interval};
use std::f64::consts::{FRAC_PI_2, PI};

/// Ulps by which a libm `sin` / `cos` result is widened each way.
pub const LIBM_ULPS: u32 = 4;

/// Largest `|x|` handled by the libm path; beyond it the result is `[-1, 1]`.
pub const MAX_ARG: f64 = 1.0e6;

/// `pi` enclosed: `[PI, next_up(PI)]`.
fn pi() -> Interval {
    Interval::new(PI, next_up(PI))
}

/// `pi / 2` enclosed.
fn half_pi() -> Interval {
    Interval::new(FRAC_PI_2, next_up(FRAC_PI_2))
}

/// A libm value widened by [`LIBM_ULPS`] (plus one for the result's own rounding),
/// clipped to `[-1, 1]`.
fn libm(v: f64) -> Interval {
    let r = Interval::point(v).widened_ulps(LIBM_ULPS + 1);
    Interval::new(r.lo.max(-1.0), r.hi.min(1.0))
}

/// The range of `f` (sin or cos) over `x`, whose critical points are
/// `phase + k pi` with value `(-1)^k` times `sign0`.
fn trig(x: Interval, f: fn(f64) -> f64, phase: Interval, sign0: f64) -> Interval {
    let full = Interval::new(-1.0, 1.0);
    if !(x.lo.is_finite() && x.hi.is_finite())
        || x.lo.abs() > MAX_ARG
        || x.hi.abs() > MAX_ARG
        || x.hi - x.lo >= 6.0
    {
        return full;
    }
    let mut out = libm(f(x.lo)).hull(libm(f(x.hi)));
    // k ranges over the integers with phase + k pi possibly in [lo, hi].
    let k_lo = ((x.lo - FRAC_PI_2) / PI).floor() - 1.0;
    let k_hi = ((x.hi - FRAC_PI_2) / PI).ceil() + 1.0;
    let p = pi();
    let mut k = k_lo;
    while k <= k_hi {
        let c = phase + p * k;
        if c.hi >= x.lo && c.lo <= x.hi {
            let even = (k.rem_euclid(2.0)) == 0.0;
            let v = if even { sign0 } else { -sign0 };
            out = out.hull(Interval::point(v));
        }
        k += 1.0;
    }
    out
}

/// `sin x` over an interval.
pub fn sin(x: Interval) -> Interval {
    trig(x, f64::sin, half_pi(), 1.0)
}

/// `cos x` over an interval.
pub fn cos(x: Interval) -> Interval {
    trig(x, f64::cos, Interval::point(0.0), 1.0)
}
