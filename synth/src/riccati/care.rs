//! The continuous-time algebraic Riccati equation.

use faer::{Mat, MatRef, Side};

use super::balance::Balanced;
use super::diagnostics::fail_status;
use super::driver::riccati_fns;
use super::newton::refine_care;
use super::sign::sign_care;
use super::{CareOptions, RiccatiSolution};
use crate::error::Result;
use crate::linalg::kernels::symmetrize;
use crate::structure::Domain;

riccati_fns! {
    /// Solves `A^T X + X A - (X B + S) R^-1 (B^T X + S^T) + Q = 0` for the stabilizing `X`
    /// (`A - B K` Hurwitz, `K = R^-1 (B^T X + S^T)`); `S = 0` unless given in `opts`.
    ///
    /// With `S`, the equation is solved in the equivalent form with `A - B R^-1 S^T` and
    /// `Q - S R^-1 S^T`, and the relative residual reported is that of the G form
    /// (`G = B R^-1 B^T`, the transformed `A` and `Q`) after symplectic balancing
    /// (`D^-1 A D`, `D^-1 G D^-1`, `D Q D`, all times a time scale `c`, see
    /// [`crate::riccati`]):
    /// `|A^T X + X A - X G X + Q|_F / max(1, |Q|_F + 2 |A^T X|_F + |X G X|_F)`.
    ///
    /// `Ok` means: that residual is at most `opts.accept_residual` and `A - B K` is
    /// Hurwitz. The verdicts are taken on the balanced problem, so they do not depend on
    /// the units of the states or a common scale of `Q` against `R`; a problem whose
    /// solution is known to exist (`Q >= 0`, no evidence against stabilizability, no
    /// Hamiltonian eigenvalue within `1e-8 |H|_F` of the axis) but could not be computed
    /// accurately is [`RiccatiStatus::IllConditioned`](super::RiccatiStatus::IllConditioned), not "no solution".
    ///
    /// Method: balancing [B01], matrix sign function of the Hamiltonian with determinantal
    /// scaling, then Newton-Kleinman refinement with exact line search; if that does not
    /// reach an acceptable `X`, Newton again from the stable eigenvectors of the
    /// Hamiltonian [L79] (see [`crate::riccati`]).
    /// Allocates only its working matrices; all inputs are borrowed, so solving the same
    /// problem `N` times is `N` calls.
    ///
    /// # Errors
    /// [`SynthError::NotSquare`](crate::SynthError::NotSquare) for `A`; [`SynthError::DimensionMismatch`](crate::SynthError::DimensionMismatch) for `B`, `Q`,
    /// `R` or `S`; [`SynthError::NotSymmetric`](crate::SynthError::NotSymmetric) for `Q` or `R` (relative tolerance 1e-10);
    /// [`SynthError::NotPositiveDefinite`](crate::SynthError::NotPositiveDefinite) for `R`; [`SynthError::NonFinite`](crate::SynthError::NonFinite).
    /// No stabilizing solution is not an error but a [`RiccatiStatus`](super::RiccatiStatus) with evidence.
    ///
    /// # Examples
    /// ```
    /// use agon_synth::riccati::{care, CareOptions, RiccatiStatus};
    /// use faer::{mat, Mat};
    /// // double integrator, Q = I, R = 1: X = [[sqrt 3, 1], [1, sqrt 3]], K = [1, sqrt 3]
    /// let a = mat![[0.0, 1.0], [0.0, 0.0]];
    /// let b = mat![[0.0], [1.0]];
    /// let q = Mat::<f64>::identity(2, 2);
    /// let r = mat![[1.0]];
    /// let sol = care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), &CareOptions::default()).unwrap();
    /// assert_eq!(sol.status, RiccatiStatus::Ok);
    /// assert!((sol.x[(0, 0)] - 3f64.sqrt()).abs() < 1e-12);
    /// assert!((sol.k[(0, 1)] - 3f64.sqrt()).abs() < 1e-12);
    /// ```
    ///
    /// # References
    /// [R80]; [B87] section 3 (scaling); [GL86] eq. (9); [K68]; [BB98]; [B01] (see
    /// [`crate::riccati`]); [L79] A. J. Laub, "A Schur method for solving algebraic Riccati
    /// equations", IEEE Trans. Automat. Control 24(6), 913-921, 1979, eq. (7).
    care,
    /// Solves `A^T X + X A - X G X + Q = 0` for the stabilizing `X` (`A - G X` Hurwitz), with
    /// `G` symmetric positive semidefinite (possibly singular) given directly.
    ///
    /// Relative residual `|A^T X + X A - X G X + Q|_F / max(1, |Q|_F + 2 |A^T X|_F + |X G X|_F)`.
    /// `k` of the result is `0 x n`. `opts.s` must be `None`.
    ///
    /// # Errors
    /// [`SynthError::NotSquare`](crate::SynthError::NotSquare) for `A`; [`SynthError::DimensionMismatch`](crate::SynthError::DimensionMismatch) for `G`, `Q`
    /// or a given `S`; [`SynthError::NotSymmetric`](crate::SynthError::NotSymmetric) for `G` or `Q`; [`SynthError::NonFinite`](crate::SynthError::NonFinite).
    ///
    /// # Examples
    /// ```
    /// use agon_synth::riccati::{care_g, CareOptions};
    /// use faer::mat;
    /// // 2 a x - g x^2 + q = 0 with a = 1, g = 1, q = 3: x = 3
    /// let sol = care_g(mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[3.0]].as_ref(), &CareOptions::default()).unwrap();
    /// assert!((sol.x[(0, 0)] - 3.0).abs() < 1e-13);
    /// ```
    ///
    /// # References
    /// As [`care`].
    care_g,
    Domain::Continuous,
    CareOptions
}

/// A refined candidate: the Newton result, its closed-loop poles, their spectral
/// abscissa and whether it counts as stabilizing.
type Candidate = (super::newton::Refined, Vec<(f64, f64)>, f64, bool);

/// The solver proper, on a balanced problem.
pub(super) fn solve_balanced(bal: &Balanced, opts: &CareOptions<'_>) -> RiccatiSolution {
    let (a, g, q) = bal.parts();
    let n = a.nrows();
    let stage = sign_care(a, g, q, opts.max_iterations);
    let mut sol = RiccatiSolution::unsolved(n, stage.asymmetry, stage.condition, stage.iterations);
    let converged = stage.converged;
    // Candidates for Newton's start: the sign function's X0, then (if that does not
    // give an acceptable X) the stable eigenvectors of H, which stay usable when
    // eigenvalues near the axis slow the sign function down or spoil its accuracy.
    let mut best: Option<Candidate> = None;
    // From the eigenvector start, which picks eigenvalues by the sign of their computed
    // real part, stable means left of the axis by more than the tolerance with which
    // `classify_care` calls a Hamiltonian eigenvalue "on the axis", 1e-8 |H|_F (so that
    // a boundary case such as CAREX 2.5 at eps = 0 is not taken for stable); the sign
    // function's candidate only needs `max Re < 0` (CAREX 2.8 has a pole 1e-13 from it).
    let h_norm = (2.0 * a.norm_l2().powi(2) + g.norm_l2().powi(2) + q.norm_l2().powi(2)).sqrt();
    let margin = 1e-8 * h_norm;
    let mut first = stage.x;
    for attempt in 0..2 {
        let x0 = if attempt == 0 {
            first.take()
        } else {
            eigenvector_start(a, g, q)
        };
        let Some(mut x0) = x0 else {
            continue;
        };
        symmetrize(&mut x0);
        let refined = refine_care(a, g, q, x0, opts.max_refinement_steps);
        let ac = a - g * &refined.x;
        let poles: Vec<(f64, f64)> = match ac.eigenvalues() {
            Ok(ev) => ev.iter().map(|c| (c.re, c.im)).collect(),
            Err(_) => Vec::new(),
        };
        let abscissa = poles.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        let hurwitz = poles.len() == n && abscissa < if attempt == 0 { 0.0 } else { -margin };
        let accepted = hurwitz && refined.residual <= opts.accept_residual;
        let better = best.as_ref().is_none_or(|(r0, _, _, h0)| {
            (hurwitz && !h0) || (hurwitz == *h0 && refined.residual < r0.residual)
        });
        if better {
            best = Some((refined, poles, abscissa, hurwitz));
        }
        if accepted {
            break;
        }
    }
    let Some((refined, poles, abscissa, hurwitz)) = best else {
        sol.status = fail_status(
            Domain::Continuous,
            a,
            g,
            q,
            f64::NAN,
            converged,
            stage.condition,
        );
        return sol;
    };
    sol.refinement_steps = refined.steps;
    sol.residual = refined.residual;
    let accepted = hurwitz && refined.residual <= opts.accept_residual;
    let condition = sol.condition_estimate;
    sol.accept(accepted, refined.x, poles, abscissa, || {
        fail_status(
            Domain::Continuous,
            a,
            g,
            q,
            refined.residual,
            hurwitz,
            condition,
        )
    });
    sol
}

/// `X = Re(U2 U1^-1)` from the eigenvectors `[U1; U2]` of the `n` eigenvalues of
/// `H = [[A, -G], [-Q, -A^T]]` with negative real part (the stable invariant subspace,
/// [L79] eq. (7), with eigenvectors in place of Schur vectors); `None` if there are not
/// exactly `n` of them or `U1` is singular.
///
/// [L79] A. J. Laub, "A Schur method for solving algebraic Riccati equations", IEEE
/// Trans. Automat. Control 24(6), 913-921, 1979.
fn eigenvector_start(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
) -> Option<Mat<f64>> {
    use faer::c64;
    let n = a.nrows();
    let h = super::diagnostics::hamiltonian(a, g, q);
    let evd = h.eigen().ok()?;
    let s = evd.S();
    let u = evd.U();
    let stable: Vec<usize> = (0..2 * n).filter(|&k| s[k].re < 0.0).collect();
    if stable.len() != n {
        return None;
    }
    let u1t = Mat::<c64>::from_fn(n, n, |i, j| u[(j, stable[i])]);
    let u2t = Mat::<c64>::from_fn(n, n, |i, j| u[(n + j, stable[i])]);
    let lu = u1t.partial_piv_lu();
    let xt = faer::linalg::solvers::Solve::solve(&lu, u2t.as_ref());
    let x = Mat::from_fn(n, n, |i, j| xt[(j, i)].re);
    x.as_ref().is_all_finite().then_some(x)
}

/// The CARE gain `K = R^-1 (B^T X + S^T)` of a stabilizing `X`.
pub(super) fn gain(
    b: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    s: Option<MatRef<'_, f64>>,
    x: MatRef<'_, f64>,
) -> Mat<f64> {
    let mut k = b.transpose() * x;
    if let Some(s) = s {
        k += s.transpose();
    }
    if let Ok(llt) = r.llt(Side::Lower) {
        faer::linalg::solvers::Solve::solve_in_place(&llt, k.as_mut());
    }
    k
}
