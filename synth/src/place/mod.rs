//! Pole placement by state feedback: `K` with `eig(A - B K) = {p_1, ..., p_n}`, and the
//! dual observer gain `L` with `eig(A - L C) = {p_i}`.
//!
//! - [`place`]: single input through the controller-Hessenberg form ([`siso`]), several
//!   inputs by Kautsky-Nichols-Van Dooren method 0 ([`knv`]), as SciPy `place_poles`.
//! - [`acker`]: Ackermann's textbook formula, python-control `acker` (reference only).
//! - [`place_observer`]: the dual of [`place`].
//!
//! Malformed input is an `Err`; an uncontrollable pair or a pole multiplicity beyond
//! `rank B` that no single-input reduction can reach is a [`PlaceStatus`] outcome.

pub mod acker;
pub(crate) mod kernels;
pub mod knv;
pub mod siso;

use faer::{c64, Mat, MatRef};

pub use acker::acker;

use crate::error::{Result, SynthError};
use kernels::{check_cols, check_rows, check_square, eigenvalues, svd_full};

/// What became of a pole-placement request.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum PlaceStatus {
    /// `k` places the poles; see `max_pole_error` for how accurately.
    Placed,
    /// The pair is not controllable (for [`place_observer`]: not observable); these
    /// modes of `A` cannot be moved by any feedback. `k` is zero.
    Uncontrollable {
        /// The fixed modes, `(re, im)`.
        fixed_modes: Vec<(f64, f64)>,
        /// Dimension of the controllable (observable) subspace.
        controllable_dim: usize,
    },
    /// A pole repeats more often than `rank B` and no single-input reduction
    /// `(A, B g)` is controllable, so no gain is proposed. `k` is zero.
    MultiplicityExceedsRank {
        /// The repeated pole, `(re, im)`.
        pole: (f64, f64),
        /// How often it was requested.
        multiplicity: usize,
        /// `rank B`.
        rank_b: usize,
    },
    /// KNV's eigenvector matrix `X` came out numerically singular. `k` is zero.
    SingularEigenvectors {
        /// `sigma_min(X) / sigma_max(X)` with unit columns.
        reciprocal_condition: f64,
    },
}

/// A state-feedback gain and the evidence that it places the poles.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaceSolution {
    /// `m x n` gain with `eig(A - B K) = poles` (zero unless `status` is `Placed`).
    pub k: Mat<f64>,
    /// The eigenvalues of `A - B K`, `(re, im)`.
    pub achieved_poles: Vec<(f64, f64)>,
    /// `max_i |achieved_i - target_i| / max(|target_i|, 1)` after a minimum-cost matching
    /// of achieved to requested poles.
    pub max_pole_error: f64,
    /// Which algorithm produced `k`.
    pub method: String,
    /// Whether the poles were placed.
    pub status: PlaceStatus,
    /// KNV sweeps performed (0 for the direct methods).
    pub iterations: usize,
    /// Condition number of the closed-loop eigenvector matrix with unit columns (the
    /// robustness measure KNV minimises); `None` when the method does not compute it.
    pub eigenvector_condition: Option<f64>,
}

/// An observer gain `L` with `eig(A - L C) = poles`, the dual of [`PlaceSolution`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlaceObserverSolution {
    /// `n x p` observer gain.
    pub l: Mat<f64>,
    /// The eigenvalues of `A - L C`, `(re, im)`.
    pub achieved_poles: Vec<(f64, f64)>,
    /// As [`PlaceSolution::max_pole_error`].
    pub max_pole_error: f64,
    /// Which algorithm produced `l`.
    pub method: String,
    /// Whether the poles were placed; `Uncontrollable` here means unobservable.
    pub status: PlaceStatus,
    /// As [`PlaceSolution::iterations`].
    pub iterations: usize,
    /// As [`PlaceSolution::eigenvector_condition`].
    pub eigenvector_condition: Option<f64>,
}

/// A requested pole: real, or a complex pair `sigma +- i omega` with `omega > 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Pole {
    /// A real pole.
    Real(f64),
    /// A conjugate pair `(sigma, omega)`, `omega > 0`.
    Pair(f64, f64),
}

impl Pole {
    fn complex(self) -> c64 {
        match self {
            Pole::Real(s) => c64::new(s, 0.0),
            Pole::Pair(s, w) => c64::new(s, w),
        }
    }
}

fn pair_tol(re: f64, im: f64) -> f64 {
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

/// Minimum-cost assignment (Hungarian algorithm, O(n^3)) of the rows of a square cost
/// matrix to its columns; returns `col_of_row`.
fn hungarian(cost: &[Vec<f64>]) -> Vec<usize> {
    let n = cost.len();
    let inf = f64::INFINITY;
    let mut u = vec![0.0; n + 1];
    let mut v = vec![0.0; n + 1];
    let mut p = vec![0usize; n + 1];
    let mut way = vec![0usize; n + 1];
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        let mut minv = vec![inf; n + 1];
        let mut used = vec![false; n + 1];
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = inf;
            let mut j1 = 0;
            for j in 1..=n {
                if !used[j] {
                    let cur = cost[i0 - 1][j - 1] - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=n {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut col_of_row = vec![0; n];
    for j in 1..=n {
        if p[j] > 0 {
            col_of_row[p[j] - 1] = j - 1;
        }
    }
    col_of_row
}

/// `max_i |achieved - target| / max(|target|, 1)` under the minimum-cost matching.
pub(crate) fn matched_pole_error(targets: &[c64], achieved: &[c64]) -> f64 {
    if targets.len() != achieved.len() || targets.is_empty() {
        return if targets.len() == achieved.len() {
            0.0
        } else {
            f64::INFINITY
        };
    }
    let cost: Vec<Vec<f64>> = targets
        .iter()
        .map(|t| {
            achieved
                .iter()
                .map(|a| (a - t).norm() / t.norm().max(1.0))
                .collect()
        })
        .collect();
    let assign = hungarian(&cost);
    assign
        .iter()
        .enumerate()
        .map(|(i, &j)| cost[i][j])
        .fold(0.0, f64::max)
}

/// Builds a [`PlaceSolution`] from a gain: computes `eig(A - B K)` and the matched error.
/// (Internal; the arguments are the solution's fields.)
#[allow(clippy::too_many_arguments)]
pub(crate) fn finish(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    k: Mat<f64>,
    poles: &[Pole],
    method: &str,
    status: PlaceStatus,
    iterations: usize,
    eigenvector_condition: Option<f64>,
) -> Result<PlaceSolution> {
    let acl = a - b * &k;
    let achieved = eigenvalues("A - B K", acl.as_ref())?;
    let max_pole_error = matched_pole_error(&expand(poles), &achieved);
    Ok(PlaceSolution {
        k,
        achieved_poles: achieved.iter().map(|z| (z.re, z.im)).collect(),
        max_pole_error,
        method: method.to_string(),
        status,
        iterations,
        eigenvector_condition,
    })
}

/// Validates `(A, B, poles)`; returns `(n, m, grouped poles)`.
pub(crate) fn check_inputs(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    poles: &[(f64, f64)],
) -> Result<(usize, usize, Vec<Pole>)> {
    let n = check_square("A", a)?;
    check_rows("B", b, n)?;
    let p = parse_poles(poles, n)?;
    Ok((n, b.ncols(), p))
}

/// The outcome for an uncontrollable pair, if `(A, B)` is one.
pub(crate) fn uncontrollable_outcome(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
) -> Result<Option<PlaceStatus>> {
    let n = a.nrows();
    let st = crate::structure::staircase(a, b, crate::structure::default_rank_tol(n))?;
    if st.controllable_dim == n {
        return Ok(None);
    }
    Ok(Some(PlaceStatus::Uncontrollable {
        fixed_modes: st
            .uncontrollable_modes
            .iter()
            .map(|z| (z.re, z.im))
            .collect(),
        controllable_dim: st.controllable_dim,
    }))
}

/// Deterministic input directions `g` for the single-input reduction `(A, B g)`.
fn input_directions(v: MatRef<'_, f64>, r: usize) -> Vec<Vec<f64>> {
    let m = v.nrows();
    let mut out = vec![(0..m).map(|i| v[(i, 0)]).collect::<Vec<f64>>()];
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    for _ in 0..8 {
        let w: Vec<f64> = (0..r)
            .map(|_| {
                seed = seed
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
            })
            .collect();
        out.push(
            (0..m)
                .map(|i| (0..r).map(|l| v[(i, l)] * w[l]).sum())
                .collect(),
        );
    }
    out
}

/// Pole placement: the gain `K` (`m x n`) with `eig(A - B K) = poles`.
///
/// Poles are `(re, im)`; complex poles must come in conjugate pairs. With one effective
/// input (`rank B = 1`) the gain is unique and computed through the controller-Hessenberg
/// form ([`siso`]), any multiplicities allowed. With `rank B >= 2` the closed-loop
/// eigenvectors are chosen by KNV method 0 ([`knv`]) to be as orthogonal as possible,
/// which requires every pole's multiplicity to be at most `rank B`; beyond that a
/// single-input reduction `(A, B g)` is tried, else the outcome is
/// [`PlaceStatus::MultiplicityExceedsRank`]. An uncontrollable `(A, B)` is the outcome
/// [`PlaceStatus::Uncontrollable`] with the fixed modes, and a zero `K`.
///
/// # Errors
/// [`SynthError::NotSquare`] for a non-square `A`; [`SynthError::DimensionMismatch`] if
/// `B` does not have `n` rows or there are not `n` poles; [`SynthError::NonFinite`] for
/// NaN or infinite entries; [`SynthError::OutOfRange`] for a complex pole without its
/// conjugate; [`SynthError::Decomposition`] if an SVD or eigenvalue computation fails.
///
/// # Examples
/// ```
/// use agon_synth::place::{place, PlaceStatus};
/// // Ogata, Modern Control Engineering, Example 10-1
/// let a = faer::mat![[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -5.0, -6.0]];
/// let b = faer::mat![[0.0], [0.0], [1.0]];
/// let s = place(a.as_ref(), b.as_ref(), &[(-2.0, 4.0), (-2.0, -4.0), (-10.0, 0.0)]).unwrap();
/// assert_eq!(s.status, PlaceStatus::Placed);
/// assert!((s.k[(0, 0)] - 199.0).abs() < 1e-9);
/// assert!(s.max_pole_error < 1e-12);
/// ```
///
/// # References
/// [KNV85] J. Kautsky, N. K. Nichols, P. Van Dooren, "Robust pole assignment in linear
/// state feedback", Int. J. Control 41(5) (1985), method 0 (Sec. 5); SciPy
/// `scipy.signal.place_poles`; python-control `place`, `acker`.
pub fn place(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    poles: &[(f64, f64)],
) -> Result<PlaceSolution> {
    let (n, m, p) = check_inputs(a, b, poles)?;
    if n == 0 {
        return finish(
            a,
            b,
            Mat::zeros(m, 0),
            &p,
            "none (n = 0)",
            PlaceStatus::Placed,
            0,
            None,
        );
    }
    if let Some(status) = uncontrollable_outcome(a, b)? {
        return finish(a, b, Mat::zeros(m, n), &p, "none", status, 0, None);
    }
    let sv = svd_full("B", b)?;
    let tol = crate::structure::default_rank_tol(n) * sv.s.first().copied().unwrap_or(0.0);
    let r = sv.s.iter().filter(|&&s| s > tol).count();
    let (mult, pole) = max_multiplicity(&p);
    let directions: Vec<Vec<f64>> = if r == 1 {
        input_directions(sv.v.as_ref(), 1)
            .into_iter()
            .take(1)
            .collect()
    } else if mult > r {
        input_directions(sv.v.as_ref(), r)
    } else {
        let out = knv::knv0(a, b, r, &p)?;
        return match out {
            knv::KnvOutcome::Gain {
                k,
                iterations,
                condition,
            } => finish(
                a,
                b,
                k,
                &p,
                "KNV0",
                PlaceStatus::Placed,
                iterations,
                Some(condition),
            ),
            knv::KnvOutcome::Singular {
                reciprocal_condition,
            } => finish(
                a,
                b,
                Mat::zeros(m, n),
                &p,
                "KNV0",
                PlaceStatus::SingularEigenvectors {
                    reciprocal_condition,
                },
                0,
                None,
            ),
        };
    };
    for g in &directions {
        let bg: Vec<f64> = (0..n)
            .map(|i| (0..m).map(|j| b[(i, j)] * g[j]).sum())
            .collect();
        if let Some(krow) = siso::hessenberg_place(a, &bg, &p) {
            let k = Mat::from_fn(m, n, |i, j| g[i] * krow[j]);
            let method = if r == 1 {
                "Hessenberg-Ackermann (single input)"
            } else {
                "Hessenberg-Ackermann on B g (multiplicity > rank B)"
            };
            return finish(a, b, k, &p, method, PlaceStatus::Placed, 0, None);
        }
    }
    let z = pole.complex();
    finish(
        a,
        b,
        Mat::zeros(m, n),
        &p,
        "none",
        PlaceStatus::MultiplicityExceedsRank {
            pole: (z.re, z.im),
            multiplicity: mult,
            rank_b: r,
        },
        0,
        None,
    )
}

/// Observer pole placement, the dual of [`place`]: the gain `L` (`n x p`) with
/// `eig(A - L C) = poles`, computed as `L = K^T` for `K = place(A^T, C^T, poles)`.
///
/// # Errors
/// As [`place`], with `C` required to have `n` columns.
///
/// # Examples
/// ```
/// use agon_synth::place::place_observer;
/// let a = faer::mat![[0.0, 1.0], [0.0, 0.0]];
/// let c = faer::mat![[1.0, 0.0]];
/// let s = place_observer(a.as_ref(), c.as_ref(), &[(-1.0, 0.0), (-2.0, 0.0)]).unwrap();
/// // s^2 + l1 s + l2 = (s + 1)(s + 2)
/// assert!((s.l[(0, 0)] - 3.0).abs() < 1e-12 && (s.l[(1, 0)] - 2.0).abs() < 1e-12);
/// ```
///
/// # References
/// Duality [O10] 10-5; python-control `place(A.T, C.T, p).T`.
pub fn place_observer(
    a: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    poles: &[(f64, f64)],
) -> Result<PlaceObserverSolution> {
    let n = check_square("A", a)?;
    check_cols("C", c, n)?;
    let s = place(a.transpose(), c.transpose(), poles)?;
    Ok(PlaceObserverSolution {
        l: s.k.transpose().to_owned(),
        achieved_poles: s.achieved_poles,
        max_pole_error: s.max_pole_error,
        method: s.method,
        status: s.status,
        iterations: s.iterations,
        eigenvector_condition: s.eigenvector_condition,
    })
}
