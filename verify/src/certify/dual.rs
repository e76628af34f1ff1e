//! Interval forward-mode derivatives for mean-value forms: `Dual<N> = v + sum_k d_k
//! eps_k` with interval parts. Evaluated on a box with `eps_k` seeded on coordinate
//! `k`, `d_k` encloses `df/dq_k` over the box, and the mean-value form
//!
//! ```text
//! f([q]) ⊆ f(q_c) + sum_k df/dq_k([q]) ([q_k] - q_c,k)
//! ```
//!
//! overestimates by `O(w^2)` instead of the natural form's `O(w)` (Moore, Kearfott,
//! Cloud 2009, 6.4; Griewank and Walther, *Evaluating Derivatives*, 2008, ch. 3).

use std::ops::{Add, Div, Mul, Sub};

use crate::interval::Interval;

/// A scalar the interval kernels run on: [`Interval`] or [`Dual`].
pub trait Scalar:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// A constant.
    fn lift(v: Interval) -> Self;
    /// `sin`.
    fn sin(self) -> Self;
    /// `cos`.
    fn cos(self) -> Self;
}

impl Scalar for Interval {
    fn lift(v: Interval) -> Self {
        v
    }
    fn sin(self) -> Self {
        Interval::sin(self)
    }
    fn cos(self) -> Self {
        Interval::cos(self)
    }
}

/// An interval value with `N` interval partials.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const N: usize> {
    /// Value.
    pub v: Interval,
    /// Partials.
    pub d: [Interval; N],
}

impl<const N: usize> Dual<N> {
    /// The variable `v + eps_k`.
    pub fn var(v: Interval, k: usize) -> Self {
        let mut d = [Interval::point(0.0); N];
        if let Some(e) = d.get_mut(k) {
            *e = Interval::point(1.0);
        }
        Self { v, d }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        let mut d = self.d;
        for (a, b) in d.iter_mut().zip(o.d) {
            *a = *a + b;
        }
        Self { v: self.v + o.v, d }
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        let mut d = self.d;
        for (a, b) in d.iter_mut().zip(o.d) {
            *a = *a - b;
        }
        Self { v: self.v - o.v, d }
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let mut d = self.d;
        for (a, b) in d.iter_mut().zip(o.d) {
            *a = *a * o.v + self.v * b;
        }
        Self { v: self.v * o.v, d }
    }
}

impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let q = self.v / o.v;
        let mut d = self.d;
        for (a, b) in d.iter_mut().zip(o.d) {
            *a = (*a - q * b) / o.v;
        }
        Self { v: q, d }
    }
}

impl<const N: usize> Scalar for Dual<N> {
    fn lift(v: Interval) -> Self {
        Self {
            v,
            d: [Interval::point(0.0); N],
        }
    }
    fn sin(self) -> Self {
        let c = self.v.cos();
        Self {
            v: self.v.sin(),
            d: self.d.map(|x| x * c),
        }
    }
    fn cos(self) -> Self {
        let s = -self.v.sin();
        Self {
            v: self.v.cos(),
            d: self.d.map(|x| x * s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partials_enclose_the_derivative_over_the_box() {
        // f(x) = x sin x / (1 + x^2), f'(x) = (sin x + x cos x) / (1 + x^2)
        //   - 2 x^2 sin x / (1 + x^2)^2, sampled on [0.2, 0.9].
        let x = Dual::<1>::var(Interval::new(0.2, 0.9), 0);
        let one = Dual::lift(Interval::point(1.0));
        let f = x * x.sin() / (one + x * x);
        for k in 0..=20 {
            let t = 0.2 + 0.7 * k as f64 / 20.0;
            let d = (t.sin() + t * t.cos()) / (1.0 + t * t)
                - 2.0 * t * t * t.sin() / (1.0 + t * t).powi(2);
            assert!(f.d[0].contains(d), "{t}: {d} not in {:?}", f.d[0]);
            assert!(f.v.contains(t * t.sin() / (1.0 + t * t)));
        }
    }
}
