//! Optimal regulators and estimators on top of the Riccati solvers: `lqr`, `dlqr`,
//! `lqe` / `kalman`, `dlqe` (python-control's names and conventions).//!
//! - `regulator.rs`: [`lqr`], [`dlqr`]; `estimator.rs`: [`lqe`] / [`kalman`], [`dlqe`],
//!   as the regulator of the dual problem;
//! - `weights.rs`: the check that the cost (or the noise statistics) admits a minimum.

mod estimator;
mod regulator;
mod weights;

pub use estimator::{dlqe, kalman, lqe};
pub use regulator::{dlqr, lqr};

use faer::{Mat, MatRef};

use crate::error::Result;
use crate::riccati::{RiccatiOptions, RiccatiSolution, RiccatiStatus};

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

/// A continuous or discrete Riccati solver ([`care`](crate::riccati::care) or
/// [`dare`](crate::riccati::dare)).
type Riccati = fn(
    MatRef<'_, f64>,
    MatRef<'_, f64>,
    MatRef<'_, f64>,
    MatRef<'_, f64>,
    &RiccatiOptions<'_>,
) -> Result<RiccatiSolution>;

/// The default Riccati options with the cross term `s`.
fn with_cross(s: Option<MatRef<'_, f64>>) -> RiccatiOptions<'_> {
    RiccatiOptions {
        s,
        ..RiccatiOptions::default()
    }
}
