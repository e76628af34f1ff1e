//! The entry points [`place`] (SISO Hessenberg, KNV method 0, or Heymann's
//! single-input reduction) and its dual [`place_observer`].

use faer::{Mat, MatRef};

use super::verdict::{check_inputs, finish, uncontrollable_outcome};
use super::{knv, max_multiplicity, siso, PlaceObserverSolution, PlaceSolution, PlaceStatus};
use crate::error::Result;
use crate::linalg::checks::{check_cols, check_square};
use crate::linalg::kernels::{fro, svd_full};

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
/// form ([`siso`](super::siso)), any multiplicities allowed. With `rank B >= 2` the closed-loop
/// eigenvectors are chosen by KNV method 0 ([`knv`](super::knv)) to be as orthogonal as possible,
/// which requires every pole's multiplicity to be at most `rank B`. Beyond that the
/// closed loop cannot be diagonalizable with those poles, and Heymann's single-input
/// reduction is used: `K = F + g k` with `F` such that `(A - B F, B g)` is controllable
/// (exists for every controllable `(A, B)` and `B g != 0`, [H68]), `k` the single-input
/// gain; every repeated pole then has one Jordan block (geometric multiplicity 1).
/// A gain that misses the tolerance while every requested pole is simple gets up to 8
/// Newton steps on the closed-loop eigenvalues (`refine.rs`), each kept only if it
/// lowers the error. Every computed gain is checked: status [`PlaceStatus::Placed`] means each pole was
/// placed to within [`pole_tolerance`](super::pole_tolerance) (`PLACE_TOL^(1/k)` for a `k`-fold pole, see the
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
