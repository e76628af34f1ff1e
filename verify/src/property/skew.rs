//! `skew`: `x^T (Mdot - 2 C) x = 0` with the exact `Mdot`, over states and test vectors.

use agon_plant::{Data, NaturalSystem};
use nalgebra::{DMatrix, DVector};

use super::{Eval, Property};
use crate::error::Result;
use crate::sampling::{Block, Domain};

/// `|x^T (Mdot(q, qd) - 2 C(q, qd)) x| <= tol |x|^2 max(|Mdot|_F, |C|_F)` at every
/// sampled `(q, qd, x)`: the skew symmetry of `Mdot - 2C` that the Christoffel form of
/// `C` gives ([TA81] sec. 2; docs/models.md 1).
#[derive(Debug)]
pub struct Skew<'a> {
    sys: &'a dyn NaturalSystem,
    domain: Domain,
    /// Relative tolerance (default `1e-10`).
    pub tol: f64,
}

impl<'a> Skew<'a> {
    /// The property for `sys` over `q` and `qd`, with test vectors in `[-1, 1]^n`.
    pub fn new(sys: &'a dyn NaturalSystem, q: Block, qd: Block) -> Self {
        let n = sys.nq();
        Self {
            sys,
            domain: Domain::new(vec![q, qd, Block::new("x", vec![-1.0; n], vec![1.0; n])]),
            tol: 1e-10,
        }
    }
}

/// Scratch for one evaluation.
#[derive(Debug)]
pub struct SkewWorkspace {
    data: Data,
    mdot: DMatrix<f64>,
    c: DMatrix<f64>,
    x: DVector<f64>,
    y: DVector<f64>,
}

impl Property for Skew<'_> {
    type Workspace = SkewWorkspace;

    fn name(&self) -> &'static str {
        "skew"
    }

    fn statement(&self) -> String {
        format!(
            "x^T (Mdot - 2C) x = 0 with the exact Mdot, to {:e} |x|^2 max(|Mdot|_F, |C|_F) ([TA81] sec. 2, docs/models.md 1)",
            self.tol
        )
    }

    fn domain(&self) -> &Domain {
        &self.domain
    }

    fn workspace(&self) -> SkewWorkspace {
        let n = self.sys.nq();
        SkewWorkspace {
            data: self.sys.data(),
            mdot: DMatrix::zeros(n, n),
            c: DMatrix::zeros(n, n),
            x: DVector::zeros(n),
            y: DVector::zeros(n),
        }
    }

    fn evaluate(&self, p: &[f64], ws: &mut SkewWorkspace) -> Result<Eval> {
        let n = self.sys.nq();
        let (q, qd, x) = (&p[..n], &p[n..2 * n], &p[2 * n..3 * n]);
        self.sys
            .mass_matrix_dot_with(&mut ws.data, q, qd, &mut ws.mdot)?;
        self.sys
            .coriolis_matrix_with(&mut ws.data, q, qd, &mut ws.c)?;
        ws.x.copy_from_slice(x);
        // y = (Mdot - 2C) x, without a temporary matrix.
        ws.mdot.mul_to(&ws.x, &mut ws.y);
        ws.y.gemv(-2.0, &ws.c, &ws.x, 1.0);
        let form = ws.x.dot(&ws.y);
        let scale = ws
            .mdot
            .norm()
            .max(ws.c.norm())
            .max(f64::MIN_POSITIVE.sqrt());
        let r = form.abs() / (ws.x.norm_squared().max(f64::MIN_POSITIVE) * scale);
        Ok(Eval::new(self.tol - r, r))
    }
}
