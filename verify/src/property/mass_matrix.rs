//! `mass-matrix`: `M(q)` symmetric positive definite with margin over a region, and the
//! bounds `lambda_min`, `lambda_max` of its eigenvalues there.

use agon_plant::{Data, NaturalSystem};
use nalgebra::DMatrix;

use super::{Eval, Property};
use crate::error::Result;
use crate::sampling::{Block, Domain};

/// `M(q) = M(q)^T` (to `sym_tol` relative) and `lambda_min(M) >= ratio lambda_max(M)`
/// at every `q` of the region (docs/models.md 1: `M` is symmetric positive definite;
/// the ratio keeps it away from singular, as `1 / cond(M)`).
#[derive(Debug)]
pub struct MassMatrix<'a> {
    sys: &'a dyn NaturalSystem,
    domain: Domain,
    /// Smallest accepted `lambda_min / lambda_max` (default `1e-9`).
    pub ratio: f64,
    /// Largest accepted `|M - M^T|_F / |M|_F` (default `1e-12`).
    pub sym_tol: f64,
}

impl<'a> MassMatrix<'a> {
    /// The property for `sys` over the configurations `q`.
    pub fn new(sys: &'a dyn NaturalSystem, q: Block) -> Self {
        Self {
            sys,
            domain: Domain::new(vec![q]),
            ratio: 1e-9,
            sym_tol: 1e-12,
        }
    }
}

/// Scratch: the mass matrix and its symmetric part.
#[derive(Debug)]
pub struct MassWorkspace {
    data: Data,
    m: DMatrix<f64>,
}

impl Property for MassMatrix<'_> {
    type Workspace = MassWorkspace;

    fn name(&self) -> &'static str {
        "mass-matrix"
    }

    fn statement(&self) -> String {
        format!(
            "M(q) symmetric (|M - M^T|_F <= {:e} |M|_F) and positive definite with lambda_min(M) >= {:e} lambda_max(M) (docs/models.md 1)",
            self.sym_tol, self.ratio
        )
    }

    fn domain(&self) -> &Domain {
        &self.domain
    }

    fn range_names(&self) -> Option<[&'static str; 2]> {
        Some(["lambda_min", "lambda_max"])
    }

    fn workspace(&self) -> MassWorkspace {
        let n = self.sys.nq();
        MassWorkspace {
            data: self.sys.data(),
            m: DMatrix::zeros(n, n),
        }
    }

    fn evaluate(&self, x: &[f64], ws: &mut MassWorkspace) -> Result<Eval> {
        self.sys.mass_matrix_with(&mut ws.data, x, &mut ws.m)?;
        let norm = ws.m.norm().max(f64::MIN_POSITIVE);
        let asym = (&ws.m - ws.m.transpose()).norm() / norm;
        let sym = (&ws.m + ws.m.transpose()) * 0.5;
        let eig = sym.symmetric_eigenvalues();
        let (lo, hi) = eig
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        // The margin is in units of lambda_max: how far lambda_min / lambda_max is
        // above the ratio, or (if worse) how far the asymmetry is above its tolerance.
        let definite = lo / hi.abs().max(f64::MIN_POSITIVE) - self.ratio;
        let symmetric = self.sym_tol - asym;
        Ok(Eval {
            margin: definite.min(symmetric),
            value: lo,
            range: Some([lo, hi]),
            index: None,
        })
    }
}
