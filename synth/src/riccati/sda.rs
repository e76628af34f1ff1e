//! DARE by the structure-preserving doubling algorithm [CFL05].

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef};

use crate::linalg::kernels::{asymmetry, symmetrize};

/// What the doubling stage produced.
pub(crate) struct SdaStage {
    pub(crate) x: Option<Mat<f64>>,
    pub(crate) iterations: usize,
    pub(crate) asymmetry: f64,
}

/// The doubling iteration for `X = A^T X (I + G X)^-1 A + Q` (SDA-1 of [CFL05]):
/// with `W = I + G_k H_k`,
/// `A_{k+1} = A_k W^-1 A_k`, `G_{k+1} = G_k + A_k W^-1 G_k A_k^T`,
/// `H_{k+1} = H_k + A_k^T H_k W^-1 A_k`, from `(A, G, Q)`; `H_k -> X` quadratically when
/// the symplectic pencil has no eigenvalues on the unit circle.
pub(crate) fn sda_dare(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    max_iterations: usize,
) -> SdaStage {
    let n = a.nrows();
    let mut ak = a.to_owned();
    let mut gk = g.to_owned();
    let mut hk = q.to_owned();
    let mut stage = SdaStage {
        x: None,
        iterations: 0,
        asymmetry: f64::NAN,
    };
    for it in 0..max_iterations {
        stage.iterations = it + 1;
        let w = Mat::<f64>::identity(n, n) + &gk * &hk;
        let lu = w.partial_piv_lu();
        let u = lu.U();
        if (0..n).any(|i| u[(i, i)] == 0.0 || !u[(i, i)].is_finite()) {
            return stage;
        }
        // W^-1 [A_k, G_k]
        let mut rhs = Mat::<f64>::zeros(n, 2 * n);
        rhs.as_mut().subcols_mut(0, n).copy_from(&ak);
        rhs.as_mut().subcols_mut(n, n).copy_from(&gk);
        lu.solve_in_place(rhs.as_mut());
        let wa = rhs.as_ref().subcols(0, n);
        let wg = rhs.as_ref().subcols(n, n);
        let an = &ak * wa;
        let mut gn = &gk + &ak * wg * ak.transpose();
        let mut hn = &hk + ak.transpose() * &hk * wa;
        if it == 0 {
            stage.asymmetry = asymmetry(hn.as_ref());
        }
        symmetrize(&mut gn);
        symmetrize(&mut hn);
        let change = (&hn - &hk).norm_l2() / hn.norm_l2().max(f64::MIN_POSITIVE);
        ak = an;
        gk = gn;
        hk = hn;
        if !change.is_finite() || !hk.is_all_finite() {
            return stage;
        }
        if change <= 1e-15 || ak.norm_l2() <= 1e-300 {
            stage.x = Some(hk);
            return stage;
        }
    }
    // not converged to 1e-15: accept if stagnated near working precision; Newton and the
    // final checks decide.
    stage.x = Some(hk);
    stage
}
