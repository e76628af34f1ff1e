//! CARE by the matrix sign function of the Hamiltonian [R80], [B87], [GL86].

use faer::linalg::solvers::{DenseSolveCore, SolveLstsq};
use faer::{Mat, MatRef};

use crate::linalg::kernels::asymmetry;

/// What the sign-function stage produced.
pub(crate) struct SignStage {
    /// `X0`, if the iteration converged and `[W12; W22 + I]` has full rank.
    pub(crate) x: Option<Mat<f64>>,
    pub(crate) iterations: usize,
    pub(crate) condition: f64,
    pub(crate) asymmetry: f64,
    pub(crate) converged: bool,
}

/// Newton's iteration `Z <- (Z / c + c Z^-1) / 2` on `H = [[A, -G], [-Q, -A^T]]` with the
/// determinantal scaling `c = |det Z|^(1/2n)` of [B87] section 3, then `X` from
/// `[W12; W22 + I] X = -[W11 + I; W21]`, `W = sign(H)` ([GL86] eq. (9)), by
/// column-pivoted QR least squares.
pub(crate) fn sign_care(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    max_iterations: usize,
) -> SignStage {
    let n = a.nrows();
    let nn = 2 * n;
    let mut z = super::diagnostics::hamiltonian(a, g, q);
    let mut stage = SignStage {
        x: None,
        iterations: 0,
        condition: f64::INFINITY,
        asymmetry: f64::NAN,
        converged: false,
    };
    let mut scale = true;
    let mut finishing = false;
    for it in 0..max_iterations {
        stage.iterations = it + 1;
        let lu = z.partial_piv_lu();
        let u = lu.U();
        let mut logdet = 0.0;
        for i in 0..nn {
            let d = u[(i, i)].abs();
            if d == 0.0 || !d.is_finite() {
                return stage;
            }
            logdet += d.ln();
        }
        let c = if scale {
            (logdet / nn as f64).exp()
        } else {
            1.0
        };
        let zinv = lu.inverse();
        let znew = Mat::from_fn(nn, nn, |i, j| 0.5 * (z[(i, j)] / c + c * zinv[(i, j)]));
        let change = (&znew - &z).norm_l2() / znew.norm_l2().max(f64::MIN_POSITIVE);
        z = znew;
        if !change.is_finite() {
            return stage;
        }
        if finishing {
            stage.converged = true;
            break;
        }
        if change < 1e-2 {
            scale = false;
        }
        if change < 1e-8 {
            // quadratic convergence: one more step reaches working precision
            finishing = true;
        }
    }
    if !stage.converged {
        return stage;
    }
    let m2 = Mat::from_fn(nn, n, |i, j| {
        z[(i, n + j)] + f64::from(u8::from(i == n + j))
    });
    let rhs = Mat::from_fn(nn, n, |i, j| -(z[(i, j)] + f64::from(u8::from(i == j))));
    let qr = m2.col_piv_qr();
    let r = qr.R();
    let (r11, rnn) = if n == 0 {
        (1.0, 1.0)
    } else {
        (r[(0, 0)].abs(), r[(n - 1, n - 1)].abs())
    };
    stage.condition = if rnn > 0.0 { r11 / rnn } else { f64::INFINITY };
    if stage.condition.is_nan() || stage.condition >= 1.0 / (f64::EPSILON * nn as f64) {
        return stage;
    }
    let x = qr.solve_lstsq(&rhs);
    if !x.is_all_finite() {
        return stage;
    }
    stage.asymmetry = asymmetry(x.as_ref());
    stage.x = Some(x);
    stage
}
