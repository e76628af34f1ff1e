//! Newton refinement of a pole-placement gain on the closed-loop eigenvalues.
//!
//! For simple eigenvalues, with `A - B K = X diag(lambda) X^-1` and `W = X^-1 B`, the
//! first-order change of `lambda_i` under `K -> K + dK` is
//!
//! `d lambda_i = -(X^-1 B dK X)_ii = -sum_{r, c} W_ir dK_rc X_ci`
//!
//! ([GV13] Sec. 7.2.2, the eigenvalue derivative `y^H dA x / y^H x` with `y^H` the
//! rows of `X^-1`). Matching each computed eigenvalue to its requested pole (minimum
//! cost) and taking real and imaginary parts (one equation pair per conjugate pair, so
//! that `dK` stays real) gives `n` real equations in the `m n` entries of `dK`; the step
//! is their minimum-norm least-squares solution, by SVD. Used only when every requested
//! pole is simple; the caller keeps a step only if it lowers the matched error.
//!
//! [GV13] G. H. Golub, C. F. Van Loan, Matrix Computations, 4th ed., 2013.

use faer::{c64, Mat, MatRef};

use crate::linalg::kernels::svd_full;

/// One Newton step from `k` towards `targets` (the `n` requested poles, expanded);
/// `None` when the eigenvectors are not available or the step is not finite.
pub(crate) fn newton_step(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    k: MatRef<'_, f64>,
    targets: &[c64],
) -> Option<Mat<f64>> {
    let (n, m) = (a.nrows(), b.ncols());
    let acl = a - b * k;
    let evd = acl.eigen().ok()?;
    let s = evd.S();
    let x = evd.U().to_owned();
    let lambda: Vec<c64> = (0..n).map(|i| s[i]).collect();
    let bc = Mat::<c64>::from_fn(n, m, |i, j| c64::new(b[(i, j)], 0.0));
    let w = faer::linalg::solvers::Solve::solve(&x.partial_piv_lu(), bc.as_ref());
    // match computed eigenvalues to targets
    let cost: Vec<Vec<f64>> = lambda
        .iter()
        .map(|l| targets.iter().map(|t| (l - t).norm()).collect())
        .collect();
    let assign = super::hungarian(&cost);
    // equations: for a real target one (Re), for a target with Im > 0 two (Re, Im);
    // targets with Im < 0 are the conjugates and skipped.
    let mut rows: Vec<Vec<f64>> = Vec::with_capacity(n);
    let mut rhs: Vec<f64> = Vec::with_capacity(n);
    for i in 0..n {
        let t = targets[assign[i]];
        if t.im < 0.0 {
            continue;
        }
        let diff = t - lambda[i];
        let coef = |part: fn(c64) -> f64| -> Vec<f64> {
            let mut row = vec![0.0; m * n];
            for r in 0..m {
                for c in 0..n {
                    row[r * n + c] = part(-(w[(i, r)] * x[(c, i)]));
                }
            }
            row
        };
        rows.push(coef(|z| z.re));
        rhs.push(diff.re);
        if t.im > 0.0 {
            rows.push(coef(|z| z.im));
            rhs.push(diff.im);
        }
    }
    let neq = rows.len();
    let j = Mat::<f64>::from_fn(neq, m * n, |e, u| rows[e][u]);
    let sv = svd_full("Newton step of place", j.as_ref()).ok()?;
    let smax = sv.s.first().copied().unwrap_or(0.0);
    let mut dk = vec![0.0; m * n];
    for (l, &sl) in sv.s.iter().enumerate() {
        if sl <= 1e-14 * smax || sl == 0.0 {
            continue;
        }
        let coeff: f64 = (0..neq).map(|e| sv.u[(e, l)] * rhs[e]).sum::<f64>() / sl;
        for (u, d) in dk.iter_mut().enumerate() {
            *d += sv.v[(u, l)] * coeff;
        }
    }
    let knew = Mat::from_fn(m, n, |r, c| k[(r, c)] + dk[r * n + c]);
    knew.as_ref().is_all_finite().then_some(knew)
}
