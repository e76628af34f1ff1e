//! Pole placement by state feedback: `K` with `eig(A - B K) = {p_1, ..., p_n}`, and the
//! dual observer gain `L` with `eig(A - L C) = {p_i}`.
//!
//! - [`place`]: single input through the controller-Hessenberg form ([`siso`]), several
//!   inputs by Kautsky-Nichols-Van Dooren method 0 ([`knv`]), as SciPy `place_poles`.
//! - [`acker`]: Ackermann's textbook formula, python-control `acker` (reference only).
//! - [`place_observer`]: the dual of [`place`].
//!
//! Malformed input is an `Err`; an uncontrollable pair, a gain that does not place the
//! poles to [`PLACE_TOL`] ([`PlaceStatus::Inaccurate`]) or a pole multiplicity beyond
//! `rank B` that no single-input reduction reached is a [`PlaceStatus`] outcome.
//!
//! # What `Placed` guarantees
//! Every requested pole `p_i` is matched (minimum-cost assignment) to an eigenvalue
//! `lambda_i` of the computed `A - B K` with
//! `|lambda_i - p_i| / max(1, |p_i|) <= PLACE_TOL^(1/k_i)`, `k_i` the multiplicity with
//! which `p_i` was requested. `PLACE_TOL = 1e-6` is a relative backward error: a
//! perturbation of relative size `delta` moves a simple eigenvalue by about `delta`
//! times its condition number, and splits a `k`-fold eigenvalue in a Jordan block into
//! `k` eigenvalues at distance about `delta^(1/k)` (Lidskii; [GV13] Sec. 7.2.2). So a
//! `k`-fold pole is accepted within `1e-6^(1/k)` (`1e-3` for a double pole, `1e-2` for
//! a triple one): the closed loop is then within relative `1e-6` of one with exactly the
//! requested spectrum, up to the eigenvalues' own conditioning.
//!
//! [GV13] G. H. Golub, C. F. Van Loan, Matrix Computations, 4th ed., 2013.

pub mod acker;
pub mod knv;
mod matching;
mod poles;
pub(crate) mod refine;
pub mod siso;

use faer::{c64, Mat, MatRef};

pub use acker::acker;
pub(crate) use matching::{hungarian, matched_errors, matched_pole_error};
pub(crate) use poles::{expand, max_multiplicity, pair_tol, parse_poles, Pole};
pub use poles::{pole_tolerance, PLACE_TOL};

use crate::error::Result;
use crate::linalg::checks::{check_cols, check_rows, check_square};
use crate::linalg::kernels::{eigenvalues, fro, svd_full};

/// What became of a pole-placement request.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum PlaceStatus {
    /// `k` places every pole to its tolerance (see the module documentation):
    /// `max_pole_error` and `pole_tolerance` say how accurately.
    Placed,
    /// A gain was computed, but some eigenvalue of `A - B K` misses its requested pole
    /// by more than the tolerance: `k` is returned for inspection, not for use.
    Inaccurate {
        /// The matched relative error of the worst pole, `|lambda - p| / max(1, |p|)`.
        max_pole_error: f64,
        /// The tolerance that pole was held to, `PLACE_TOL^(1/k)` for a `k`-fold pole.
        tolerance: f64,
    },
    /// The pair is not controllable (for [`place_observer`]: not observable); these
    /// modes of `A` cannot be moved by any feedback. `k` is zero.
    Uncontrollable {
        /// The fixed modes, `(re, im)`.
        fixed_modes: Vec<(f64, f64)>,
        /// Dimension of the controllable (observable) subspace.
        controllable_dim: usize,
    },
    /// A pole repeats more often than `rank B` and no single-input reduction
    /// `(A - B F, B g)` (Heymann's lemma, random `F`, `g`) came out controllable to
    /// working precision within the tries, so no gain is proposed. `k` is zero. For a
    /// controllable `(A, B)` such a reduction exists in theory, so this outcome is a
    /// numerical failure, not a structural one.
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
    /// The tolerance of the pole with the largest error-to-tolerance ratio,
    /// `PLACE_TOL^(1/k)` for a pole requested `k` times.
    pub pole_tolerance: f64,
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
    /// As [`PlaceSolution::pole_tolerance`].
    pub pole_tolerance: f64,
    /// Which algorithm produced `l`.
    pub method: String,
    /// Whether the poles were placed; `Uncontrollable` here means unobservable.
    pub status: PlaceStatus,
    /// As [`PlaceSolution::iterations`].
    pub iterations: usize,
    /// As [`PlaceSolution::eigenvector_condition`].
    pub eigenvector_condition: Option<f64>,
}

/// Builds a [`PlaceSolution`] from a gain: computes `eig(A - B K)` and the matched error;
/// a `Placed` gain that misses a pole's tolerance becomes [`PlaceStatus::Inaccurate`].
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
    let targets = expand(poles);
    // Ackermann's formula stays the textbook reference: no polish.
    let k = if status == PlaceStatus::Placed && method != "Ackermann" {
        polish(a, b, k, &targets)
    } else {
        k
    };
    let acl = a - b * &k;
    let achieved = if acl.as_ref().is_all_finite() {
        eigenvalues("A - B K", acl.as_ref())?
    } else {
        vec![c64::new(f64::NAN, f64::NAN); a.nrows()]
    };
    let (max_pole_error, ratio, pole_tolerance) = matched_errors(&targets, &achieved);
    let status = match status {
        PlaceStatus::Placed if ratio.is_nan() || ratio > 1.0 => PlaceStatus::Inaccurate {
            max_pole_error,
            tolerance: pole_tolerance,
        },
        other => other,
    };
    Ok(PlaceSolution {
        k,
        achieved_poles: achieved.iter().map(|z| (z.re, z.im)).collect(),
        max_pole_error,
        pole_tolerance,
        method: method.to_string(),
        status,
        iterations,
        eigenvector_condition,
    })
}

/// Newton refinement ([`refine`]) of a gain whose poles miss their tolerance, when every
/// requested pole is simple: up to [`POLISH_STEPS`] steps, each kept only if it lowers
/// the matched error; returns the best gain seen.
fn polish(a: MatRef<'_, f64>, b: MatRef<'_, f64>, k: Mat<f64>, targets: &[c64]) -> Mat<f64> {
    let error_of = |k: &Mat<f64>| -> (f64, f64) {
        let acl = a - b * k;
        if !acl.as_ref().is_all_finite() {
            return (f64::INFINITY, f64::INFINITY);
        }
        match eigenvalues("A - B K", acl.as_ref()) {
            Ok(ev) => {
                let (e, ratio, _) = matched_errors(targets, &ev);
                (e, ratio)
            }
            Err(_) => (f64::INFINITY, f64::INFINITY),
        }
    };
    let simple = targets.iter().enumerate().all(|(i, t)| {
        targets
            .iter()
            .enumerate()
            .all(|(j, z)| i == j || (z - t).norm() > pair_tol(t.re, t.im))
    });
    let (mut best_err, ratio) = error_of(&k);
    if !simple || ratio <= 1.0 || targets.is_empty() {
        return k;
    }
    let mut best = k;
    for _ in 0..POLISH_STEPS {
        let Some(next) = refine::newton_step(a, b, best.as_ref(), targets) else {
            break;
        };
        let (e, ratio) = error_of(&next);
        if e.is_nan() || e >= best_err {
            break;
        }
        best = next;
        best_err = e;
        if ratio <= 1.0 && best_err <= 1e-3 * PLACE_TOL {
            break;
        }
    }
    best
}

/// Newton steps of [`polish`] at most.
const POLISH_STEPS: usize = 8;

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
/// which requires every pole's multiplicity to be at most `rank B`. Beyond that the
/// closed loop cannot be diagonalizable with those poles, and Heymann's single-input
/// reduction is used: `K = F + g k` with `F` such that `(A - B F, B g)` is controllable
/// (exists for every controllable `(A, B)` and `B g != 0`, [H68]), `k` the single-input
/// gain; every repeated pole then has one Jordan block (geometric multiplicity 1).
/// A gain that misses the tolerance while every requested pole is simple gets up to 8
/// Newton steps on the closed-loop eigenvalues (`refine.rs`), each kept only if it
/// lowers the error. Every computed gain is checked: status [`PlaceStatus::Placed`] means each pole was
/// placed to within [`pole_tolerance`] (`PLACE_TOL^(1/k)` for a `k`-fold pole, see the
/// module documentation), otherwise [`PlaceStatus::Inaccurate`] with the error.
/// An uncontrollable `(A, B)` is the outcome [`PlaceStatus::Uncontrollable`] with the
/// fixed modes, and a zero `K`.
///
/// # Errors
/// [`SynthError::NotSquare`](crate::SynthError::NotSquare) for a non-square `A`; [`SynthError::DimensionMismatch`](crate::SynthError::DimensionMismatch) if
/// `B` does not have `n` rows or there are not `n` poles; [`SynthError::NonFinite`](crate::SynthError::NonFinite) for
/// NaN or infinite entries; [`SynthError::OutOfRange`](crate::SynthError::OutOfRange) for a complex pole without its
/// conjugate; [`SynthError::Decomposition`](crate::SynthError::Decomposition) if an SVD or eigenvalue computation fails.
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
/// `scipy.signal.place_poles`; python-control `place`, `acker`. [H68] M. Heymann,
/// "Comments on 'On pole assignment in multi-input controllable linear systems'",
/// IEEE Trans. Automat. Control 13(6) (1968), 748-749 (the lemma).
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
    if r >= 2 && mult <= r {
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
    }
    // One effective input, or a multiplicity beyond rank B: the single-input reduction
    // K = F + g k with (A - B F, B g) controllable (Heymann's lemma), then the unique
    // single-input gain k of (A - B F, B g). Each repeated pole becomes one Jordan block.
    let directions = input_directions(sv.v.as_ref(), r);
    let scale = fro(a).max(1.0) / fro(b).max(f64::MIN_POSITIVE);
    let mut seed: u64 = 0xD1B5_4A32_D192_ED03;
    let mut best: Option<PlaceSolution> = None;
    let tries = if r == 1 { 1 } else { HEYMANN_TRIES };
    for attempt in 0..tries {
        // F = 0 first (the plain reduction (A, B g)), then random F of the size of A / B.
        let f = if attempt < 2 {
            Mat::<f64>::zeros(m, n)
        } else {
            Mat::from_fn(m, n, |_, _| scale * uniform(&mut seed))
        };
        let g = &directions[attempt % directions.len()];
        let af = a - b * &f;
        let bg: Vec<f64> = (0..n)
            .map(|i| (0..m).map(|j| b[(i, j)] * g[j]).sum())
            .collect();
        let Some(krow) = siso::hessenberg_place(af.as_ref(), &bg, &p) else {
            continue;
        };
        let k = Mat::from_fn(m, n, |i, j| f[(i, j)] + g[i] * krow[j]);
        let method = if r == 1 {
            "Hessenberg-Ackermann (single input)"
        } else {
            "Heymann reduction K = F + g k, Hessenberg-Ackermann on (A - B F, B g)"
        };
        let sol = finish(a, b, k, &p, method, PlaceStatus::Placed, 0, None)?;
        let done = sol.status == PlaceStatus::Placed;
        if best
            .as_ref()
            .is_none_or(|b0| sol.max_pole_error < b0.max_pole_error)
        {
            best = Some(sol);
        }
        if done {
            break;
        }
    }
    if let Some(sol) = best {
        return Ok(sol);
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

/// How many `(F, g)` pairs the single-input reduction tries before giving up.
const HEYMANN_TRIES: usize = 12;

/// A deterministic uniform number in `[-0.5, 0.5)` (64-bit LCG, Knuth's MMIX constants).
fn uniform(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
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
        pole_tolerance: s.pole_tolerance,
        method: s.method,
        status: s.status,
        iterations: s.iterations,
        eigenvector_condition: s.eigenvector_condition,
    })
}
