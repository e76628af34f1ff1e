//! Forward-mode automatic differentiation: a scalar trait, a dual number with a
//! const-generic number of tangent directions, and the small 3-vector / 3x3 types
//! the generic kinematics kernel is written in.
//!
//! `Dual<N> = a + sum_k b_k eps_k` with `eps_j eps_k = 0`: evaluating a function
//! `f` on `q + sum_k e_k eps_k` gives `f(q)` and the `N` exact partials
//! `df/dq_k` in one pass (Griewank and Walther, *Evaluating Derivatives*, 2nd ed.,
//! 2008, ch. 3). The kernel in `kinematics.rs` is generic over [`Real`] and runs
//! with `f64` (values only) or `Dual<N>` (values and partials).
//!
//! The model's own algebra (placements, inertias, RNEA) uses nalgebra's fixed-size
//! types; [`V3`] and [`M3`] exist only because nalgebra's generic matrices need
//! `num_traits` bounds that this crate does not depend on directly.

use std::ops::{Add, AddAssign, Mul, Neg, Sub};

use nalgebra::{Matrix3, Vector3};

/// A real scalar the generic kernel can run on: `f64` or [`Dual`].
pub(crate) trait Real:
    Copy
    + Default
    + std::fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
    + AddAssign
{
    /// A constant (all tangents zero).
    fn cst(v: f64) -> Self;
    /// `self * c` for a constant `c` (cheaper than a full product).
    fn scale(self, c: f64) -> Self;
    /// `(sin self, cos self)`.
    fn sin_cos(self) -> (Self, Self);
    /// The value part.
    fn re(self) -> f64;
}

impl Real for f64 {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn scale(self, c: f64) -> Self {
        self * c
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self
    }
}

/// A dual number with `N` tangent directions: value `re`, partials `eps`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Dual<const N: usize> {
    /// Value.
    pub re: f64,
    /// Partial derivatives along the `N` seeded directions.
    pub eps: [f64; N],
}

impl<const N: usize> Default for Dual<N> {
    #[inline(always)]
    fn default() -> Self {
        Self {
            re: 0.0,
            eps: [0.0; N],
        }
    }
}

impl<const N: usize> Dual<N> {
    /// The independent variable `v + eps_k` (`k >= N` gives a constant).
    #[inline(always)]
    pub fn var(v: f64, k: usize) -> Self {
        let mut eps = [0.0; N];
        if let Some(e) = eps.get_mut(k) {
            *e = 1.0;
        }
        Self { re: v, eps }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn add(mut self, o: Self) -> Self {
        self.re += o.re;
        for (a, b) in self.eps.iter_mut().zip(&o.eps) {
            *a += b;
        }
        self
    }
}

impl<const N: usize> AddAssign for Dual<N> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(mut self, o: Self) -> Self {
        self.re -= o.re;
        for (a, b) in self.eps.iter_mut().zip(&o.eps) {
            *a -= b;
        }
        self
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(mut self) -> Self {
        self.re = -self.re;
        for a in self.eps.iter_mut() {
            *a = -*a;
        }
        self
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let mut eps = [0.0; N];
        for ((e, a), b) in eps.iter_mut().zip(&self.eps).zip(&o.eps) {
            *e = self.re * b + a * o.re;
        }
        Self {
            re: self.re * o.re,
            eps,
        }
    }
}

impl<const N: usize> Real for Dual<N> {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        Self {
            re: v,
            eps: [0.0; N],
        }
    }
    #[inline(always)]
    fn scale(mut self, c: f64) -> Self {
        self.re *= c;
        for a in self.eps.iter_mut() {
            *a *= c;
        }
        self
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        let mut ds = [0.0; N];
        let mut dc = [0.0; N];
        for ((a, b), e) in ds.iter_mut().zip(dc.iter_mut()).zip(&self.eps) {
            *a = c * e;
            *b = -s * e;
        }
        (Self { re: s, eps: ds }, Self { re: c, eps: dc })
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self.re
    }
}

/// A 3-vector over a [`Real`] scalar.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct V3<S>(pub [S; 3]);

/// A 3x3 matrix over a [`Real`] scalar, row major.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct M3<S>(pub [[S; 3]; 3]);

impl<S: Real> V3<S> {
    /// A constant vector.
    #[inline(always)]
    pub fn cst(v: &Vector3<f64>) -> Self {
        Self([S::cst(v[0]), S::cst(v[1]), S::cst(v[2])])
    }
    /// `a . b`.
    #[inline(always)]
    pub fn dot(&self, o: &Self) -> S {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }
    /// `a x b`.
    #[inline(always)]
    pub fn cross(&self, o: &Self) -> Self {
        let [a0, a1, a2] = self.0;
        let [b0, b1, b2] = o.0;
        Self([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])
    }
    /// `a + b`.
    #[inline(always)]
    pub fn add(&self, o: &Self) -> Self {
        Self([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
    /// `a - b`.
    #[inline(always)]
    pub fn sub(&self, o: &Self) -> Self {
        Self([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
    /// `c a` for a constant `c`.
    #[inline(always)]
    pub fn scale(&self, c: f64) -> Self {
        Self([self.0[0].scale(c), self.0[1].scale(c), self.0[2].scale(c)])
    }
    /// `s a` for a scalar `s`.
    #[inline(always)]
    pub fn mul_s(&self, s: S) -> Self {
        Self([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }
    /// The value part as an nalgebra vector.
    #[inline(always)]
    pub fn re(&self) -> Vector3<f64> {
        Vector3::new(self.0[0].re(), self.0[1].re(), self.0[2].re())
    }
}

impl<S: Real> M3<S> {
    /// The identity.
    #[inline(always)]
    pub fn identity() -> Self {
        let (o, z) = (S::cst(1.0), S::cst(0.0));
        Self([[o, z, z], [z, o, z], [z, z, o]])
    }
    /// `A v`.
    #[inline(always)]
    pub fn mul_v(&self, v: &V3<S>) -> V3<S> {
        let r = |i: usize| self.0[i][0] * v.0[0] + self.0[i][1] * v.0[1] + self.0[i][2] * v.0[2];
        V3([r(0), r(1), r(2)])
    }
    /// `A c` for a constant vector `c`.
    #[inline(always)]
    pub fn mul_vc(&self, c: &Vector3<f64>) -> V3<S> {
        // Model constants are often sparse (axes, offsets along one axis): skip zeros.
        let mut out = V3::<S>::default();
        for j in 0..3 {
            let cj = c[j];
            if cj != 0.0 {
                for i in 0..3 {
                    out.0[i] += self.0[i][j].scale(cj);
                }
            }
        }
        out
    }
    /// Column `a` of `A`.
    #[inline(always)]
    pub fn column(&self, a: usize) -> V3<S> {
        V3([self.0[0][a], self.0[1][a], self.0[2][a]])
    }
    /// `A B`.
    #[inline(always)]
    pub fn mul_m(&self, b: &Self) -> Self {
        let mut out = Self::default();
        for i in 0..3 {
            for j in 0..3 {
                out.0[i][j] =
                    self.0[i][0] * b.0[0][j] + self.0[i][1] * b.0[1][j] + self.0[i][2] * b.0[2][j];
            }
        }
        out
    }
    /// `A C` for a constant matrix `C`.
    #[inline(always)]
    pub fn mul_mc(&self, c: &Matrix3<f64>) -> Self {
        let mut out = Self::default();
        for i in 0..3 {
            for j in 0..3 {
                out.0[i][j] = self.0[i][0].scale(c[(0, j)])
                    + self.0[i][1].scale(c[(1, j)])
                    + self.0[i][2].scale(c[(2, j)]);
            }
        }
        out
    }
    /// `A + B`.
    #[inline(always)]
    pub fn add(&self, b: &Self) -> Self {
        let mut out = *self;
        for i in 0..3 {
            for j in 0..3 {
                out.0[i][j] += b.0[i][j];
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dual_product_rule_and_trig() {
        let x = Dual::<2>::var(0.7, 0);
        let y = Dual::<2>::var(-1.3, 1);
        let f = x * y * y + x.sin_cos().0;
        // d/dx = y^2 + cos x, d/dy = 2 x y (hand calculus).
        assert!((f.re - (0.7 * 1.69 + 0.7f64.sin())).abs() < 1e-15);
        assert!((f.eps[0] - (1.69 + 0.7f64.cos())).abs() < 1e-15);
        assert!((f.eps[1] - (2.0 * 0.7 * -1.3)).abs() < 1e-15);
    }
}
