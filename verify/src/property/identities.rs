//! `identities`: the rest of the natural-system identities of docs/models.md 1 (beyond
//! `mass-matrix` and `skew`), over sampled states.

use agon_plant::NaturalSystem;

use super::{Eval, Property};
use crate::error::Result;
use crate::identities::{identity_residuals, IdentityWorkspace};
use crate::sampling::{Block, Domain};

/// The identities in the order of [`Identities::NAMES`] (the counterexample's index).
///
/// ```text
/// M = M^T,  C(q, 0) = 0,  Mdot = C + C^T,  C qd = ID(q, qd, 0) - g,  1/2 qd^T M qd = T
/// ```
#[derive(Debug)]
pub struct Identities<'a> {
    sys: &'a dyn NaturalSystem,
    domain: Domain,
    /// Relative tolerance of every residual (default `1e-9`).
    pub tol: f64,
}

impl<'a> Identities<'a> {
    /// Names of the identities, by counterexample index.
    pub const NAMES: [&'static str; 5] = [
        "M = M^T",
        "C(q, 0) = 0",
        "Mdot = C + C^T",
        "C qd = ID(q, qd, 0) - g",
        "1/2 qd^T M qd = kinetic energy",
    ];

    /// The property for `sys` over `q` and `qd`.
    pub fn new(sys: &'a dyn NaturalSystem, q: Block, qd: Block) -> Self {
        Self {
            sys,
            domain: Domain::new(vec![q, qd]),
            tol: 1e-9,
        }
    }
}

impl Property for Identities<'_> {
    type Workspace = IdentityWorkspace;

    fn name(&self) -> &'static str {
        "identities"
    }

    fn statement(&self) -> String {
        format!(
            "{} at every sampled state, each to a relative residual {:e} (docs/models.md 1; ID is the model's own recursive inverse dynamics)",
            Self::NAMES.join(", "),
            self.tol
        )
    }

    fn domain(&self) -> &Domain {
        &self.domain
    }

    fn workspace(&self) -> IdentityWorkspace {
        IdentityWorkspace::new(self.sys.nq())
    }

    fn component(&self, e: &Eval) -> Option<String> {
        e.index
            .and_then(|i| Self::NAMES.get(i))
            .map(|n| (*n).to_string())
    }

    fn evaluate(&self, p: &[f64], ws: &mut IdentityWorkspace) -> Result<Eval> {
        let n = self.sys.nq();
        let (q, qd) = (&p[..n], &p[n..2 * n]);
        // The skew form is `skew`'s business; any x will do for the rest.
        let r = identity_residuals(self.sys, q, qd, qd, ws)?;
        let all = [
            r.mass_asymmetry,
            r.coriolis_at_rest,
            r.mdot_vs_c,
            r.velocity_product,
            r.kinetic_energy,
        ];
        let (index, worst) =
            all.iter()
                .copied()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |(i, w), (k, v)| {
                    // NaN is worst of all.
                    if v.is_nan() || v > w {
                        (k, if v.is_nan() { f64::INFINITY } else { v })
                    } else {
                        (i, w)
                    }
                });
        Ok(Eval {
            margin: self.tol - worst,
            value: worst,
            range: None,
            index: Some(index),
        })
    }
}
