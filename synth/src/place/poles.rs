//! Requested poles: the [`Pole`] type, their validation and grouping, expansion to
//! complex numbers, multiplicities, and the placement tolerance [`PLACE_TOL`].

use faer::c64;

use crate::error::{Result, SynthError};

/// A requested pole: real, or a complex pair `sigma +- i omega` with `omega > 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Pole {
    /// A real pole.
    Real(f64),
    /// A conjugate pair `(sigma, omega)`, `omega > 0`.
    Pair(f64, f64),
}

impl Pole {
    pub(crate) fn complex(self) -> c64 {
        match self {
            Pole::Real(s) => c64::new(s, 0.0),
            Pole::Pair(s, w) => c64::new(s, w),
        }
    }
}

/// Relative backward tolerance of pole placement: a simple pole counts as placed when
/// `|lambda - p| / max(1, |p|) <= PLACE_TOL`, a `k`-fold one within `PLACE_TOL^(1/k)`
/// (see the module documentation for why).
pub const PLACE_TOL: f64 = 1e-6;

/// The tolerance of a pole requested `multiplicity` times: `PLACE_TOL^(1/multiplicity)`.
#[must_use]
pub fn pole_tolerance(multiplicity: usize) -> f64 {
    PLACE_TOL.powf(1.0 / multiplicity.max(1) as f64)
}

/// The distance within which two poles count as the same (for multiplicities).
pub(crate) fn pair_tol(re: f64, im: f64) -> f64 {
    1e-9 * re.hypot(im).max(1.0)
}

/// Validates `n` poles `(re, im)` and groups them: real poles first (sorted), then
/// conjugate pairs (sorted by real part).
pub(crate) fn parse_poles(poles: &[(f64, f64)], n: usize) -> Result<Vec<Pole>> {
    if poles.len() != n {
        return Err(SynthError::DimensionMismatch {
            what: "poles".into(),
            expected: format!("{n} poles (one per state)"),
            got: format!("{} poles", poles.len()),
        });
    }
    for (i, &(re, im)) in poles.iter().enumerate() {
        for value in [re, im] {
            if !value.is_finite() {
                return Err(SynthError::NonFinite {
                    what: format!("poles[{i}]"),
                    value,
                });
            }
        }
    }
    let mut used = vec![false; n];
    let mut reals = Vec::new();
    let mut pairs = Vec::new();
    for i in 0..n {
        if used[i] {
            continue;
        }
        let (re, im) = poles[i];
        used[i] = true;
        if im == 0.0 {
            reals.push(Pole::Real(re));
            continue;
        }
        let tol = pair_tol(re, im);
        let partner = (0..n).find(|&j| {
            !used[j] && (poles[j].0 - re).abs() <= tol && (poles[j].1 + im).abs() <= tol
        });
        match partner {
            Some(j) => {
                used[j] = true;
                let sigma = 0.5 * (re + poles[j].0);
                let omega = 0.5 * (im.abs() + poles[j].1.abs());
                pairs.push(Pole::Pair(sigma, omega));
            }
            None => {
                return Err(SynthError::OutOfRange {
                    what: format!("poles[{i}] imaginary part"),
                    expected: format!("a conjugate partner ({re}, {}) in the list", -im),
                    got: im,
                })
            }
        }
    }
    let key = |p: &Pole| match *p {
        Pole::Real(s) => (s, 0.0),
        Pole::Pair(s, w) => (s, w),
    };
    reals.sort_by(|x, y| {
        key(x)
            .partial_cmp(&key(y))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    pairs.sort_by(|x, y| {
        key(x)
            .partial_cmp(&key(y))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    reals.extend(pairs);
    Ok(reals)
}

/// The poles as `n` complex numbers, pairs expanded to `sigma + i omega, sigma - i omega`.
pub(crate) fn expand(poles: &[Pole]) -> Vec<c64> {
    let mut out = Vec::new();
    for p in poles {
        let z = p.complex();
        out.push(z);
        if let Pole::Pair(..) = p {
            out.push(z.conj());
        }
    }
    out
}

/// The largest multiplicity among the poles, with the pole.
pub(crate) fn max_multiplicity(poles: &[Pole]) -> (usize, Pole) {
    let mut best = (0, Pole::Real(0.0));
    for p in poles {
        let z = p.complex();
        let count = poles
            .iter()
            .filter(|q| (q.complex() - z).norm() <= pair_tol(z.re, z.im))
            .count();
        if count > best.0 {
            best = (count, *p);
        }
    }
    best
}
