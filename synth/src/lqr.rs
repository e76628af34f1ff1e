//! Optimal regulators and estimators on top of the Riccati solvers: `lqr`, `dlqr`,
//! `lqe` / `kalman`, `dlqe` (python-control's names and conventions).

use faer::{Mat, MatRef};

use crate::error::Result;
use crate::riccati::{care, dare, RiccatiOptions, RiccatiSolution, RiccatiStatus};

/// A linear-quadratic regulator: `u = -K x`.
#[derive(Debug, Clone)]
pub struct LqrSolution {
    /// The gain `K` (`m x n`).
    pub k: Mat<f64>,
    /// The Riccati solution `X`.
    pub x: Mat<f64>,
    /// Closed-loop poles `(re, im)`, eigenvalues of `A - B K`.
    pub poles: Vec<(f64, f64)>,
    /// Relative residual of the Riccati equation.
    pub residual: f64,
    /// `Ok`, or why there is no stabilizing solution.
    pub status: RiccatiStatus,
}

/// A linear-quadratic estimator: `xhat' = A xhat + B u + L (y - C xhat)`.
#[derive(Debug, Clone)]
pub struct LqeSolution {
    /// The gain `L` (`n x p`).
    pub l: Mat<f64>,
    /// The steady-state error covariance `P`.
    pub p: Mat<f64>,
    /// Estimator poles `(re, im)`, eigenvalues of `A - L C`.
    pub poles: Vec<(f64, f64)>,
    /// Relative residual of the (dual) Riccati equation.
    pub residual: f64,
    /// `Ok`, or why there is no stabilizing solution.
    pub status: RiccatiStatus,
}

pub use crate::linalg::checks::WEIGHT_TOL;

/// Checks what the optimal-control theory needs of the cost: `Q >= 0`, `R > 0` and,
/// with a cross term `S`, `[[Q, S], [S^T, R]] >= 0`, each to [`WEIGHT_TOL`] relative to
/// its Frobenius norm. Names are the user's keys (`q`, `r`, `s`). Shapes that do not fit
/// are left to the Riccati solver's own checks.
fn check_weights(
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    s: Option<MatRef<'_, f64>>,
    names: [&str; 3],
    cost: &str,
) -> Result<()> {
    use crate::error::SynthError;
    use faer::Side;
    let (n, m) = (q.nrows(), r.nrows());
    if q.ncols() != n || r.ncols() != m {
        return Ok(());
    }
    if let Some(s) = s {
        if s.nrows() != n || s.ncols() != m {
            return Ok(());
        }
    }
    if !q.is_all_finite() || !r.is_all_finite() || s.is_some_and(|s| !s.is_all_finite()) {
        return Ok(());
    }
    let min_eig = |mat: &Mat<f64>| -> f64 {
        let sym = Mat::from_fn(mat.nrows(), mat.ncols(), |i, j| {
            0.5 * (mat[(i, j)] + mat[(j, i)])
        });
        sym.self_adjoint_eigenvalues(Side::Lower)
            .ok()
            .and_then(|v| v.first().copied())
            .unwrap_or(f64::NAN)
    };
    let fail = |what: &str, required: String, min_eigenvalue: f64| {
        Err(SynthError::NotPositiveDefinite {
            what: what.into(),
            required,
            min_eigenvalue,
        })
    };
    let qm = q.to_owned();
    let lq = min_eig(&qm);
    if lq < -WEIGHT_TOL * qm.norm_l2() {
        return fail(
            names[0],
            format!(
                "positive semidefinite ({cost}; tolerance {WEIGHT_TOL:e} |{}|_F)",
                names[0]
            ),
            lq,
        );
    }
    let rm = r.to_owned();
    let lr = min_eig(&rm);
    if lr.is_nan() || lr <= WEIGHT_TOL * rm.norm_l2() {
        return fail(
            names[1],
            format!(
                "positive definite ({cost}; tolerance {WEIGHT_TOL:e} |{}|_F)",
                names[1]
            ),
            lr,
        );
    }
    if let Some(s) = s {
        let big = Mat::from_fn(n + m, n + m, |i, j| match (i < n, j < n) {
            (true, true) => q[(i, j)],
            (true, false) => s[(i, j - n)],
            (false, true) => s[(j, i - n)],
            (false, false) => r[(i - n, j - n)],
        });
        let lb = min_eig(&big);
        if lb < -WEIGHT_TOL * big.norm_l2() {
            return fail(
                names[2],
                format!(
                    "such that [[{q}, {s}], [{s}^T, {r}]] is positive semidefinite ({cost}; \
                     tolerance {WEIGHT_TOL:e} of its |.|_F)",
                    q = names[0],
                    s = names[2],
                    r = names[1]
                ),
                lb,
            );
        }
    }
    Ok(())
}

fn regulator(sol: RiccatiSolution) -> LqrSolution {
    LqrSolution {
        k: sol.k,
        x: sol.x,
        poles: sol.closed_loop_poles,
        residual: sol.residual,
        status: sol.status,
    }
}

fn estimator(sol: RiccatiSolution) -> LqeSolution {
    LqeSolution {
        l: sol.k.transpose().to_owned(),
        p: sol.x,
        poles: sol.closed_loop_poles,
        residual: sol.residual,
        status: sol.status,
    }
}

/// Continuous-time LQR: minimizes `integral x^T Q x + 2 x^T S u + u^T R u` for
/// `xd = A x + B u` with `K = R^-1 (B^T X + S^T)`, `X` the stabilizing solution of
/// `A^T X + X A - (X B + S) R^-1 (B^T X + S^T) + Q = 0`.
///
/// The cost must be one a minimum exists for: `Q >= 0`, `R > 0` and, with `S`,
/// `[[Q, S], [S^T, R]] >= 0`, each to [`WEIGHT_TOL`] relative to its Frobenius norm
/// ([`care`] itself accepts an indefinite `Q`, as H-infinity problems need).
///
/// # Errors
/// As [`care`], and [`SynthError::NotPositiveDefinite`](crate::SynthError) naming `Q`,
/// `R` or `S` when the weights fail that check.
///
/// # Examples
/// ```
/// use faer::mat;
/// // xd = u, Q = 1, R = 1: K = 1, pole -1.
/// let s = agon_synth::lqr(mat![[0.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), None).unwrap();
/// assert!((s.k[(0, 0)] - 1.0).abs() < 1e-12);
/// ```
///
/// # References
/// Kalman 1960, "Contributions to the theory of optimal control"; python-control `lqr`.
pub fn lqr(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    s: Option<MatRef<'_, f64>>,
) -> Result<LqrSolution> {
    check_weights(q, r, s, ["Q", "R", "S"], REGULATOR_COST)?;
    Ok(regulator(care(a, b, q, r, &with_cross(s))?))
}

/// Discrete-time LQR for `x+ = A x + B u`: `K = (R + B^T X B)^-1 (B^T X A + S^T)`
/// with `X` the stabilizing solution of
/// `A^T X A - X - (A^T X B + S)(R + B^T X B)^-1 (B^T X A + S^T) + Q = 0`.
///
/// The weights are checked as for [`lqr`].
///
/// # Errors
/// As [`dare`], and [`SynthError::NotPositiveDefinite`](crate::SynthError) as for [`lqr`].
///
/// # Examples
/// ```
/// use faer::mat;
/// // x+ = x + u, Q = R = 1: X = (1 + sqrt 5) / 2, K = X / (1 + X).
/// let s = agon_synth::dlqr(mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), None).unwrap();
/// let x = (1.0 + 5f64.sqrt()) / 2.0;
/// assert!((s.k[(0, 0)] - x / (1.0 + x)).abs() < 1e-12);
/// ```
///
/// # References
/// python-control `dlqr`.
pub fn dlqr(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    s: Option<MatRef<'_, f64>>,
) -> Result<LqrSolution> {
    check_weights(q, r, s, ["Q", "R", "S"], REGULATOR_COST)?;
    Ok(regulator(dare(a, b, q, r, &with_cross(s))?))
}

/// Continuous-time Kalman-Bucy estimator for `xd = A x + B u + G w`, `y = C x + v`
/// with `E[w w^T] = Q_N`, `E[v v^T] = R_N`, `E[w v^T] = N_N`: `L = (P C^T + G N_N) R_N^-1`
/// with `P` the stabilizing solution of the dual CARE
/// `A P + P A^T - (P C^T + G N_N) R_N^-1 (C P + N_N^T G^T) + G Q_N G^T = 0`,
/// i.e. [`care`] on `(A^T, C^T, G Q_N G^T, R_N, S = G N_N)`.
///
/// The noise statistics must be covariances: `Q_N >= 0`, `R_N > 0` and, with `N_N`,
/// `[[Q_N, N_N], [N_N^T, R_N]] >= 0`, to [`WEIGHT_TOL`] as for [`lqr`].
///
/// # Errors
/// As [`care`]; shape errors name the dual problem's matrices;
/// [`SynthError::NotPositiveDefinite`](crate::SynthError) naming `Q`, `R` or `N` when
/// the covariances fail that check.
///
/// # Examples
/// ```
/// use faer::mat;
/// // xd = w, y = x + v, Q_N = R_N = 1: P = 1, L = 1.
/// let s = agon_synth::lqe(mat![[0.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), None).unwrap();
/// assert!((s.l[(0, 0)] - 1.0).abs() < 1e-12);
/// ```
///
/// # References
/// Kalman, Bucy 1961; python-control `lqe`.
pub fn lqe(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    qn: MatRef<'_, f64>,
    rn: MatRef<'_, f64>,
    nn: Option<MatRef<'_, f64>>,
) -> Result<LqeSolution> {
    estimate(care, a, g, c, qn, rn, nn)
}

/// [`lqe`] under its other name.
///
/// # Errors
/// As [`lqe`].
pub fn kalman(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    qn: MatRef<'_, f64>,
    rn: MatRef<'_, f64>,
    nn: Option<MatRef<'_, f64>>,
) -> Result<LqeSolution> {
    lqe(a, g, c, qn, rn, nn)
}

/// Discrete-time steady-state Kalman predictor for `x+ = A x + B u + G w`,
/// `y = C x + v`: `L = (A P C^T + G N_N)(C P C^T + R_N)^-1` with `P` the stabilizing
/// solution of the dual DARE (the predictor form: `xhat+ = A xhat + B u + L (y - C xhat)`).
///
/// The covariances are checked as for [`lqe`].
///
/// # Errors
/// As [`dare`], and [`SynthError::NotPositiveDefinite`](crate::SynthError) as for [`lqe`].
///
/// # References
/// Anderson, Moore, "Optimal Filtering", 1979, ch. 4; python-control `dlqe`.
pub fn dlqe(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    qn: MatRef<'_, f64>,
    rn: MatRef<'_, f64>,
    nn: Option<MatRef<'_, f64>>,
) -> Result<LqeSolution> {
    estimate(dare, a, g, c, qn, rn, nn)
}

const REGULATOR_COST: &str = "the regulator minimizes x^T Q x + 2 x^T S u + u^T R u";
const ESTIMATOR_COST: &str = "Q, R and the cross term N are noise covariances";

type Dual = (Mat<f64>, Mat<f64>, Mat<f64>, Option<Mat<f64>>);

/// A continuous or discrete Riccati solver ([`care`] or [`dare`]).
type Riccati = fn(
    MatRef<'_, f64>,
    MatRef<'_, f64>,
    MatRef<'_, f64>,
    MatRef<'_, f64>,
    &RiccatiOptions<'_>,
) -> Result<RiccatiSolution>;

fn with_cross(s: Option<MatRef<'_, f64>>) -> RiccatiOptions<'_> {
    RiccatiOptions {
        s,
        ..RiccatiOptions::default()
    }
}

/// The estimator as the regulator of the dual problem, solved by `solver`.
fn estimate(
    solver: Riccati,
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    qn: MatRef<'_, f64>,
    rn: MatRef<'_, f64>,
    nn: Option<MatRef<'_, f64>>,
) -> Result<LqeSolution> {
    let (at, ct, gq, s) = dual(a, g, c, qn, nn)?;
    check_weights(qn, rn, nn, ["Q", "R", "N"], ESTIMATOR_COST)?;
    let opts = with_cross(s.as_ref().map(|s| s.as_ref()));
    Ok(estimator(solver(
        at.as_ref(),
        ct.as_ref(),
        gq.as_ref(),
        rn,
        &opts,
    )?))
}

fn dual(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    qn: MatRef<'_, f64>,
    nn: Option<MatRef<'_, f64>>,
) -> Result<Dual> {
    use crate::error::SynthError;
    let n = a.nrows();
    let shape = |what: &str, m: MatRef<'_, f64>, r: usize, c: usize| {
        if m.nrows() != r || m.ncols() != c {
            Err(SynthError::DimensionMismatch {
                what: what.into(),
                expected: format!("{r}x{c}"),
                got: format!("{}x{}", m.nrows(), m.ncols()),
            })
        } else {
            Ok(())
        }
    };
    if a.ncols() != n {
        return Err(SynthError::NotSquare {
            what: "A".into(),
            rows: a.nrows(),
            cols: a.ncols(),
        });
    }
    shape("G (noise input, n x k)", g, n, g.ncols())?;
    shape("C (measurement, p x n)", c, c.nrows(), n)?;
    shape(
        "Q (process noise covariance, k x k)",
        qn,
        g.ncols(),
        g.ncols(),
    )?;
    if let Some(nm) = nn {
        shape("N (cross covariance, k x p)", nm, g.ncols(), c.nrows())?;
    }
    let gq = g * qn * g.transpose();
    // Symmetrize G Q G^T against rounding.
    let gq = Mat::from_fn(n, n, |i, j| 0.5 * (gq[(i, j)] + gq[(j, i)]));
    let s = nn.map(|nm| g * nm);
    Ok((a.transpose().to_owned(), c.transpose().to_owned(), gq, s))
}
