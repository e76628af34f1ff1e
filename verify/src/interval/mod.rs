//! Intervals with outward rounding: `[lo, hi]` enclosures of real quantities, sound in
//! IEEE double arithmetic without touching the FPU rounding mode.
//!
//! Every result of `+ - * /` and `sqrt` is computed in round-to-nearest and then
//! widened by one ulp each way ([`next_down`], [`next_up`], written on the bit
//! pattern). IEEE 754 makes each of those operations correctly rounded, so the exact
//! real result lies within half an ulp of the computed one: one ulp each way encloses
//! it. `sin` and `cos` come from the platform's libm, which is not correctly rounded;
//! their results are widened by [`LIBM_ULPS`] ulps (see [`elementary`]).
//!
//! Inclusion isotonicity (`x in X, y in Y => x op y in X op Y`) makes every expression
//! evaluated in this type an enclosure of the real expression over the boxes it is
//! evaluated on (the fundamental theorem of interval arithmetic).
//!
//! # References
//! R. E. Moore, R. B. Kearfott, M. J. Cloud, *Introduction to Interval Analysis*,
//! SIAM 2009, ch. 2-5 (operations, inclusion isotonicity, the fundamental theorem);
//! R. B. Kearfott, *Rigorous Global Search*, Kluwer 1996, 1.2-1.3 (outward rounding
//! by directed ulps when the rounding mode is not switched).

use std::ops::{Add, Div, Mul, Neg, Sub};

pub mod elementary;
#[cfg(test)]
mod reference_values;
#[cfg(test)]
mod tests;

pub use elementary::LIBM_ULPS;

/// The next double above `x` (`+inf` and NaN stay), on the bit pattern: for `x > 0`
/// the pattern plus one, for `x < 0` minus one, `0 -> ` the smallest subnormal.
#[inline]
pub fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        return x;
    }
    if x == 0.0 {
        return f64::from_bits(1);
    }
    let bits = x.to_bits();
    if x > 0.0 {
        f64::from_bits(bits + 1)
    } else {
        f64::from_bits(bits - 1)
    }
}

/// The next double below `x`: `-next_up(-x)`.
#[inline]
pub fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

#[cfg(test)]
thread_local! {
    /// Test switch: `false` turns the widening off, to show that a test then fails.
    pub(crate) static WIDEN: std::cell::Cell<bool> = const { std::cell::Cell::new(true) };
}

#[inline]
fn widening() -> bool {
    #[cfg(test)]
    {
        WIDEN.with(|w| w.get())
    }
    #[cfg(not(test))]
    {
        true
    }
}

/// A closed interval `[lo, hi]` of reals (`lo <= hi`; `[-inf, inf]` is the whole line
/// and stands for "unknown", e.g. after a division by an interval containing 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl Default for Interval {
    fn default() -> Self {
        Self::point(0.0)
    }
}

impl Interval {
    /// The whole real line.
    pub const ENTIRE: Self = Self {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// `[lo, hi]`; NaN ends or `lo > hi` give [`Interval::ENTIRE`].
    pub fn new(lo: f64, hi: f64) -> Self {
        if lo.is_nan() || hi.is_nan() || lo > hi {
            Self::ENTIRE
        } else {
            Self { lo, hi }
        }
    }

    /// The degenerate interval `[x, x]` (exact: `x` is a double).
    pub fn point(x: f64) -> Self {
        Self::new(x, x)
    }

    /// `[lo, hi]` widened by one ulp each way: the enclosure of a correctly rounded
    /// result.
    #[inline]
    pub(crate) fn rounded(lo: f64, hi: f64) -> Self {
        if widening() {
            Self::new(next_down(lo), next_up(hi))
        } else {
            Self::new(lo, hi)
        }
    }

    /// Widened by `k` ulps each way.
    pub(crate) fn widened_ulps(self, k: u32) -> Self {
        if !widening() {
            return self;
        }
        let (mut lo, mut hi) = (self.lo, self.hi);
        for _ in 0..k {
            lo = next_down(lo);
            hi = next_up(hi);
        }
        Self::new(lo, hi)
    }

    /// `hi - lo` rounded up.
    pub fn width(self) -> f64 {
        next_up(self.hi - self.lo)
    }

    /// A double in the interval near its middle (0 for the whole line).
    pub fn mid(self) -> f64 {
        if self.lo == f64::NEG_INFINITY || self.hi == f64::INFINITY {
            return if self.lo > 0.0 {
                self.lo
            } else if self.hi < 0.0 {
                self.hi
            } else {
                0.0
            };
        }
        (self.lo + 0.5 * (self.hi - self.lo)).clamp(self.lo, self.hi)
    }

    /// Whether `x` lies in it.
    pub fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// Whether 0 lies in it.
    pub fn contains_zero(self) -> bool {
        self.contains(0.0)
    }

    /// `x^2`, tight: `[0, max(lo^2, hi^2)]` when 0 is inside.
    pub fn sqr(self) -> Self {
        let (a, b) = (self.lo.abs(), self.hi.abs());
        let (l, h) = if self.contains_zero() {
            (0.0, a.max(b))
        } else {
            (a.min(b), a.max(b))
        };
        let r = Self::rounded(l * l, h * h);
        Self::new(r.lo.max(0.0), r.hi)
    }

    /// `|x|`.
    pub fn abs(self) -> Self {
        if self.lo >= 0.0 {
            self
        } else if self.hi <= 0.0 {
            -self
        } else {
            Self::new(0.0, (-self.lo).max(self.hi))
        }
    }

    /// `sqrt(x)` on `x >= 0` (the negative part of the interval is outside the
    /// domain and ignored; an interval below 0 gives [`Interval::ENTIRE`]).
    pub fn sqrt(self) -> Self {
        if self.hi < 0.0 || self.hi.is_nan() {
            return Self::ENTIRE;
        }
        let r = Self::rounded(self.lo.max(0.0).sqrt(), self.hi.sqrt());
        Self::new(r.lo.max(0.0), r.hi)
    }

    /// `{min(x, y)}` over both intervals.
    pub fn min(self, o: Self) -> Self {
        Self::new(self.lo.min(o.lo), self.hi.min(o.hi))
    }

    /// `{max(x, y)}` over both intervals.
    pub fn max(self, o: Self) -> Self {
        Self::new(self.lo.max(o.lo), self.hi.max(o.hi))
    }

    /// The smallest interval holding both.
    pub fn hull(self, o: Self) -> Self {
        Self::new(self.lo.min(o.lo), self.hi.max(o.hi))
    }

    /// `sin x` (see [`elementary::sin`]).
    pub fn sin(self) -> Self {
        elementary::sin(self)
    }

    /// `cos x` (see [`elementary::cos`]).
    pub fn cos(self) -> Self {
        elementary::cos(self)
    }
}

impl From<f64> for Interval {
    fn from(x: f64) -> Self {
        Self::point(x)
    }
}

impl Neg for Interval {
    type Output = Self;
    fn neg(self) -> Self {
        Self::new(-self.hi, -self.lo)
    }
}

impl Add for Interval {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::rounded(self.lo + o.lo, self.hi + o.hi)
    }
}

impl Sub for Interval {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::rounded(self.lo - o.hi, self.hi - o.lo)
    }
}

impl Mul for Interval {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let p = [
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        ];
        if p.iter().any(|v| v.is_nan()) {
            // 0 * inf: the whole line (an unbounded factor).
            return Self::ENTIRE;
        }
        let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Self::rounded(lo, hi)
    }
}

impl Div for Interval {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        if o.contains_zero() {
            return Self::ENTIRE;
        }
        let p = [
            self.lo / o.lo,
            self.lo / o.hi,
            self.hi / o.lo,
            self.hi / o.hi,
        ];
        if p.iter().any(|v| v.is_nan()) {
            return Self::ENTIRE;
        }
        let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Self::rounded(lo, hi)
    }
}

impl Add<f64> for Interval {
    type Output = Self;
    fn add(self, o: f64) -> Self {
        self + Self::point(o)
    }
}

impl Sub<f64> for Interval {
    type Output = Self;
    fn sub(self, o: f64) -> Self {
        self - Self::point(o)
    }
}

impl Mul<f64> for Interval {
    type Output = Self;
    fn mul(self, o: f64) -> Self {
        self * Self::point(o)
    }
}

impl Div<f64> for Interval {
    type Output = Self;
    fn div(self, o: f64) -> Self {
        self / Self::point(o)
    }
}

impl std::iter::Sum for Interval {
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::point(0.0), |a, b| a + b)
    }
}
