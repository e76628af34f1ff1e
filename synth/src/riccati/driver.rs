//! The driver shared by [`super::care`] and [`super::dare`] (and their G forms): the
//! input checks, the reduction of the B/R form to the G form, balancing, the solver of
//! the time domain, the map back, the verdict and the gain.

use faer::{Mat, MatRef, Side};

use super::{RiccatiOptions, RiccatiSolution, RiccatiStatus};
use crate::error::{Result, SynthError};
use crate::linalg::checks::{check_shape, check_square, check_symmetric};
use crate::linalg::kernels::symmetrize;
use crate::structure::Domain;

/// The inputs of a B/R-form Riccati equation reduced to the G form.
struct Reduced {
    /// `A - B R^-1 S^T`.
    pub(crate) a: Mat<f64>,
    /// `B R^-1 B^T`.
    pub(crate) g: Mat<f64>,
    /// `Q - S R^-1 S^T`.
    pub(crate) q: Mat<f64>,
}

/// Checks `(A, B, Q, R, S)` and reduces to `(A - B R^-1 S^T, B R^-1 B^T, Q - S R^-1 S^T)`.
fn reduce(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    s: Option<MatRef<'_, f64>>,
) -> Result<Reduced> {
    let n = check_square("A", a)?;
    if b.nrows() != n {
        return Err(SynthError::DimensionMismatch {
            what: "B".into(),
            expected: format!("{n} rows (as A)"),
            got: format!("{}x{}", b.nrows(), b.ncols()),
        });
    }
    let m = b.ncols();
    check_shape("B", b, n, m)?;
    check_shape("Q", q, n, n)?;
    check_symmetric("Q", q)?;
    check_shape("R", r, m, m)?;
    check_symmetric("R", r)?;
    if let Some(s) = s {
        check_shape("S", s, n, m)?;
    }
    let Ok(llt) = r.llt(Side::Lower) else {
        let min_eigenvalue = r
            .self_adjoint_eigenvalues(Side::Lower)
            .ok()
            .and_then(|v| v.first().copied())
            .unwrap_or(f64::NAN);
        return Err(SynthError::NotPositiveDefinite {
            what: "R".into(),
            required: "positive definite".into(),
            min_eigenvalue,
        });
    };
    // R^-1 [B^T, S^T]
    let mut rhs = Mat::<f64>::zeros(m, if s.is_some() { 2 * n } else { n });
    rhs.as_mut().subcols_mut(0, n).copy_from(b.transpose());
    if let Some(s) = s {
        rhs.as_mut().subcols_mut(n, n).copy_from(s.transpose());
    }
    faer::linalg::solvers::Solve::solve_in_place(&llt, rhs.as_mut());
    let rinv_bt = rhs.as_ref().subcols(0, n);
    let mut g = b * rinv_bt;
    symmetrize(&mut g);
    let (a, q) = match s {
        Some(s) => {
            let rinv_st = rhs.as_ref().subcols(n, n);
            let mut qt = q - s * rinv_st;
            symmetrize(&mut qt);
            (a - b * rinv_st, qt)
        }
        None => (a.to_owned(), q.to_owned()),
    };
    Ok(Reduced { a, g, q })
}

/// The B/R form: checks and reduces `(A, B, Q, R, S)`, solves the G form and, for a
/// stabilizing `X`, forms the gain of the domain (NaN-filled otherwise).
pub(super) fn solve_br(
    domain: Domain,
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    opts: &RiccatiOptions<'_>,
) -> Result<RiccatiSolution> {
    let red = reduce(a, b, q, r, opts.s)?;
    let mut sol = solve_g(domain, red.a.as_ref(), red.g.as_ref(), red.q.as_ref(), opts);
    sol.k = if sol.status == RiccatiStatus::Ok {
        match domain {
            Domain::Continuous => super::care::gain(b, r, opts.s, sol.x.as_ref()),
            Domain::Discrete => super::dare::gain(a, b, r, opts.s, sol.x.as_ref()),
        }
    } else {
        Mat::from_fn(b.ncols(), a.nrows(), |_, _| f64::NAN)
    };
    Ok(sol)
}

/// The G form given directly: checks `(A, G, Q)` and solves.
pub(super) fn solve_g_form(
    domain: Domain,
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    opts: &RiccatiOptions<'_>,
) -> Result<RiccatiSolution> {
    let (gs, qs) = g_form_inputs(a, g, q, opts)?;
    Ok(solve_g(domain, a, gs.as_ref(), qs.as_ref(), opts))
}

/// The G-form solver on checked, symmetric inputs: balances ([`super::balance`], with a
/// time scale `c` in continuous time only), solves and decides the outcome on the
/// balanced problem, and maps `X`, the poles and the reported modes back (in discrete
/// time the poles are invariant). The residual is that of the balanced equation.
fn solve_g(
    domain: Domain,
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    opts: &RiccatiOptions<'_>,
) -> RiccatiSolution {
    let continuous = domain == Domain::Continuous;
    let bal = super::balance::balance(a, g, q, continuous);
    let mut sol = if continuous {
        super::care::solve_balanced(&bal, opts)
    } else {
        super::dare::solve_balanced(&bal, opts)
    };
    if sol.status == RiccatiStatus::Ok {
        sol.x = bal.unscale_x(sol.x.as_ref());
        symmetrize(&mut sol.x);
    }
    if continuous {
        let c = bal.c;
        for p in &mut sol.closed_loop_poles {
            *p = (p.0 / c, p.1 / c);
        }
        sol.spectral_abscissa /= c;
        match &mut sol.status {
            RiccatiStatus::NotStabilizable { mode, .. }
            | RiccatiStatus::NotDetectable { mode, .. } => {
                *mode = (mode.0 / c, mode.1 / c);
            }
            _ => {}
        }
    }
    sol.status = super::diagnostics::confirm_verdict(
        sol.status,
        a,
        g,
        q,
        domain,
        sol.condition_estimate,
        sol.residual,
    );
    sol
}

/// Checks the G-form inputs of [`super::care_g`] and [`super::dare_g`] (`A` square, `G` and `Q`
/// `n x n` symmetric, finite, no cross term) and returns `G` and `Q` symmetrized.
fn g_form_inputs(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    opts: &RiccatiOptions<'_>,
) -> Result<(Mat<f64>, Mat<f64>)> {
    let n = check_square("A", a)?;
    check_shape("G", g, n, n)?;
    check_symmetric("G", g)?;
    check_shape("Q", q, n, n)?;
    check_symmetric("Q", q)?;
    if let Some(s) = opts.s {
        return Err(SynthError::DimensionMismatch {
            what: "S".into(),
            expected: "none (the G form has no cross term)".into(),
            got: format!("{}x{}", s.nrows(), s.ncols()),
        });
    }
    let mut gs = g.to_owned();
    symmetrize(&mut gs);
    let mut qs = q.to_owned();
    symmetrize(&mut qs);
    Ok((gs, qs))
}

/// The public entry points of one time domain: the B/R form `$br(A, B, Q, R, opts)`
/// ([`solve_br`]) and the G form `$g(A, G, Q, opts)` ([`solve_g_form`]), each with the
/// documentation given, so that [`super::care`] and [`super::dare`] are one definition.
macro_rules! riccati_fns {
    (
        $(#[$br_doc:meta])* $br:ident,
        $(#[$g_doc:meta])* $g:ident,
        $domain:expr,
        $opts:ident
    ) => {
        $(#[$br_doc])*
        pub fn $br(
            a: MatRef<'_, f64>,
            b: MatRef<'_, f64>,
            q: MatRef<'_, f64>,
            r: MatRef<'_, f64>,
            opts: &$opts<'_>,
        ) -> Result<RiccatiSolution> {
            super::driver::solve_br($domain, a, b, q, r, opts)
        }

        $(#[$g_doc])*
        pub fn $g(
            a: MatRef<'_, f64>,
            g: MatRef<'_, f64>,
            q: MatRef<'_, f64>,
            opts: &$opts<'_>,
        ) -> Result<RiccatiSolution> {
            super::driver::solve_g_form($domain, a, g, q, opts)
        }
    };
}
pub(super) use riccati_fns;
