//! Residuals of the Riccati equations and the eigenvalue evidence for the outcomes.

use faer::{Mat, MatRef};

use super::RiccatiStatus;
use crate::linalg::checks::is_psd;
use crate::structure::Domain;

/// `R(X) = A^T X + X A - X G X + Q` and its relative size
/// `|R|_F / max(1, |Q|_F + 2 |A^T X|_F + |X G X|_F)`.
pub(crate) fn care_residual(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: MatRef<'_, f64>,
) -> (Mat<f64>, f64) {
    let atx = a.transpose() * x;
    let xgx = x * g * x;
    let r = &atx + atx.transpose() - &xgx + q;
    let rel = r.norm_l2() / (q.norm_l2() + 2.0 * atx.norm_l2() + xgx.norm_l2()).max(1.0);
    (r, rel)
}

/// `R(X) = A^T X (I + G X)^-1 A - X + Q`, its relative size
/// `|R|_F / max(1, |Q|_F + |X|_F + |A^T X (I + G X)^-1 A|_F)` and the closed-loop matrix
/// `(I + G X)^-1 A`; `None` if `I + G X` is singular.
pub(crate) fn dare_residual(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: MatRef<'_, f64>,
) -> Option<(Mat<f64>, f64, Mat<f64>)> {
    let n = a.nrows();
    let w = Mat::<f64>::identity(n, n) + g * x;
    let lu = w.partial_piv_lu();
    let u = lu.U();
    if (0..n).any(|i| u[(i, i)] == 0.0 || !u[(i, i)].is_finite()) {
        return None;
    }
    let mut ac = a.to_owned();
    faer::linalg::solvers::Solve::solve_in_place(&lu, ac.as_mut());
    let t = a.transpose() * x * &ac;
    let r = &t - x + q;
    let rel = r.norm_l2() / (q.norm_l2() + x.norm_l2() + t.norm_l2()).max(1.0);
    if !rel.is_finite() {
        return None;
    }
    Some((r, rel, ac))
}

/// A mode `(re, im)` that fails stabilizability, and one that fails detectability.
type Issues = (Option<(f64, f64)>, Option<(f64, f64)>);

/// The structure verdicts by rank tests on the (balanced) data, overriding the
/// Hamiltonian eigenvector evidence where they apply: stabilizability by the PBH test
/// `sigma_min([A - lambda I, G]) <= DEFAULT_PBH_TOL max(|A|_F, |G|_F, |lambda|)` on the
/// unstable eigenvalues of `A` (`range G = range B`), and, when `Q >= 0`, detectability
/// by the same test on `[A^T - lambda I, Q]` (`ker Q = ker Q^(1/2)`) restricted to the
/// modes on the boundary (`on_boundary`). Returns the (possibly replaced) issues.
fn rank_verdicts(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    domain: crate::structure::Domain,
    on_boundary: impl Fn(f64, f64) -> bool,
    eigvec: Issues,
) -> Issues {
    use crate::structure::{pbh_controllability, DEFAULT_PBH_TOL};
    // Controllability of (A, G) does not change with G -> c G: the test is taken with G
    // (and Q) scaled to the size of A, so that it does not depend on that scale either.
    let norm_a = a.norm_l2();
    let to_a = |m: MatRef<'_, f64>| {
        let nm = m.norm_l2();
        let f = if nm > 0.0 && norm_a > 0.0 {
            norm_a / nm
        } else {
            1.0
        };
        m * f
    };
    let (g, q) = (&to_a(g), &to_a(q));
    let (g, q) = (g.as_ref(), q.as_ref());
    let stab = match pbh_controllability(a, g, domain, DEFAULT_PBH_TOL) {
        Ok(r) => r.uncontrollable_modes.first().map(|m| (m.re, m.im)),
        Err(_) => eigvec.0,
    };
    let det = if is_psd(q) {
        match pbh_controllability(a.transpose(), q, domain, DEFAULT_PBH_TOL) {
            Ok(r) => r
                .uncontrollable_modes
                .iter()
                .find(|m| on_boundary(m.re, m.im))
                .map(|m| (m.re, m.im)),
            Err(_) => eigvec.1,
        }
    } else {
        eigvec.1
    };
    (stab, det)
}

/// [ZDG96] K. Zhou, J. C. Doyle, K. Glover, Robust and Optimal Control, 1996.
///
/// The Hamiltonian `H = [[A, -G], [-Q, -A^T]]` of the CARE
/// `A^T X + X A - X G X + Q = 0` [GL86]: its stable invariant subspace, when it
/// is a graph `[I; X]`, gives the stabilizing solution.
pub(crate) fn hamiltonian(a: MatRef<'_, f64>, g: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Mat<f64> {
    let n = a.nrows();
    Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => a[(i, j)],
        (true, false) => -g[(i, j - n)],
        (false, true) => -q[(i - n, j)],
        (false, false) => -a[(j - n, i - n)],
    })
}

/// Eigenvalue evidence (if any) why the Hamiltonian `H = [[A, -G], [-Q, -A^T]]` has no stabilizing graph subspace,
/// and `min |Re(lambda(H))|`.
pub(crate) fn classify_care(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
) -> (Option<RiccatiStatus>, f64) {
    let n = a.nrows();
    let h = hamiltonian(a, g, q);
    let Ok(evd) = h.eigen() else {
        return (None, f64::NAN);
    };
    let hn = h.norm_l2().max(f64::MIN_POSITIVE);
    let axis_tol = 1e-8 * hn;
    let s = evd.S();
    let u = evd.U();
    let mut min_re = f64::INFINITY;
    let mut stabilizable_issue: Option<(f64, f64)> = None;
    let mut detectable_issue: Option<(f64, f64)> = None;
    for k in 0..2 * n {
        let mu = s[k];
        min_re = min_re.min(mu.re.abs());
        let top: f64 = (0..n).map(|i| u[(i, k)].norm().powi(2)).sum::<f64>().sqrt();
        let bot: f64 = (n..2 * n)
            .map(|i| u[(i, k)].norm().powi(2))
            .sum::<f64>()
            .sqrt();
        // [0; w] with A^T w = -mu w, G w = 0: mode -mu of A uncontrollable; a problem if
        // -mu is not strictly stable, i.e. mu is in the closed left half-plane.
        if top <= 1e-6 * bot && mu.re <= axis_tol {
            stabilizable_issue.get_or_insert((-mu.re, mu.im));
        }
        // [v; 0] with A v = mu v, Q v = 0 on the imaginary axis: unobservable mode.
        if bot <= 1e-6 * top && mu.re.abs() <= axis_tol {
            detectable_issue.get_or_insert((mu.re, mu.im));
        }
    }
    let rel_axis = 1e-8 * (a.norm_l2() + g.norm_l2() + q.norm_l2()).max(f64::MIN_POSITIVE);
    let (stabilizable_issue, detectable_issue) = rank_verdicts(
        a,
        g,
        q,
        crate::structure::Domain::Continuous,
        |re, _| re.abs() <= rel_axis,
        (stabilizable_issue, detectable_issue),
    );
    if let Some(mode) = stabilizable_issue {
        return (
            Some(RiccatiStatus::NotStabilizable {
                mode,
                min_abs_real_part_hamiltonian_eig: min_re,
            }),
            min_re,
        );
    }
    if let Some(mode) = detectable_issue {
        return (
            Some(RiccatiStatus::NotDetectable {
                mode,
                min_abs_real_part_hamiltonian_eig: min_re,
            }),
            min_re,
        );
    }
    // With G, Q >= 0, (A, G) stabilizable and no unobservable mode on the axis, theory
    // excludes Hamiltonian eigenvalues on the axis ([ZDG96] Ch. 13): near-axis
    // eigenvalues then mean ill conditioning, left to the caller (no evidence).
    let guaranteed = is_psd(g) && is_psd(q);
    if min_re <= axis_tol && !guaranteed {
        return (
            Some(RiccatiStatus::NoStabilizingSolution {
                reason: "Hamiltonian eigenvalues on the imaginary axis (to 1e-8 |H|_F)".into(),
                min_abs_real_part_hamiltonian_eig: min_re,
            }),
            min_re,
        );
    }
    (None, min_re)
}

/// Eigenvalue evidence (if any) why the symplectic pencil `L - lambda M`, `L = [[A, 0], [-Q, I]]`,
/// `M = [[I, G], [0, A^T]]`, has no stabilizing deflating graph
/// subspace, and `min ||lambda| - 1|`.
pub(crate) fn classify_dare(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
) -> (Option<RiccatiStatus>, f64) {
    let n = a.nrows();
    let l = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => a[(i, j)],
        (true, false) => 0.0,
        (false, true) => -q[(i - n, j)],
        (false, false) => f64::from(u8::from(i == j)),
    });
    let m = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => f64::from(u8::from(i == j)),
        (true, false) => g[(i, j - n)],
        (false, true) => 0.0,
        (false, false) => a[(j - n, i - n)],
    });
    let Ok(gevd) = l.generalized_eigen(m.as_ref()) else {
        return (None, f64::NAN);
    };
    let (sa, sb, u) = (gevd.S_a(), gevd.S_b(), gevd.U());
    let circle_tol = 1e-8;
    let mut min_dist = f64::INFINITY;
    let mut stabilizable_issue: Option<(f64, f64)> = None;
    let mut detectable_issue: Option<(f64, f64)> = None;
    for k in 0..2 * n {
        let (alpha, beta) = (sa[k], sb[k]);
        let (an, bn) = (alpha.norm(), beta.norm());
        let top: f64 = (0..n).map(|i| u[(i, k)].norm().powi(2)).sum::<f64>().sqrt();
        let bot: f64 = (n..2 * n)
            .map(|i| u[(i, k)].norm().powi(2))
            .sum::<f64>()
            .sqrt();
        // |mu| = an / bn; finite and compared with 1 without dividing.
        let dist = if bn > 0.0 {
            (an / bn - 1.0).abs()
        } else {
            f64::INFINITY
        };
        min_dist = min_dist.min(dist);
        // [0; w]: uncontrollable mode 1/mu of A, a problem if |1/mu| >= 1.
        if top <= 1e-6 * bot && an <= bn * (1.0 + circle_tol) {
            let mu = alpha / beta;
            let inv = faer::c64::new(1.0, 0.0) / mu;
            stabilizable_issue.get_or_insert((inv.re, inv.im));
        }
        if bot <= 1e-6 * top && dist <= circle_tol {
            let mu = alpha / beta;
            detectable_issue.get_or_insert((mu.re, mu.im));
        }
    }
    let (stabilizable_issue, detectable_issue) = rank_verdicts(
        a,
        g,
        q,
        crate::structure::Domain::Discrete,
        |re, im| (re.hypot(im) - 1.0).abs() <= circle_tol,
        (stabilizable_issue, detectable_issue),
    );
    if let Some(mode) = stabilizable_issue {
        return (
            Some(RiccatiStatus::NotStabilizable {
                mode,
                min_abs_real_part_hamiltonian_eig: min_dist,
            }),
            min_dist,
        );
    }
    if let Some(mode) = detectable_issue {
        return (
            Some(RiccatiStatus::NotDetectable {
                mode,
                min_abs_real_part_hamiltonian_eig: min_dist,
            }),
            min_dist,
        );
    }
    // As for CARE: with G, Q >= 0 and the rank tests passed, a solution exists
    // ([ZDG96] Ch. 21), so near-circle eigenvalues mean ill conditioning.
    let guaranteed = is_psd(g) && is_psd(q);
    if min_dist <= circle_tol && !guaranteed {
        return (
            Some(RiccatiStatus::NoStabilizingSolution {
                reason: "symplectic pencil eigenvalues on the unit circle (to 1e-8)".into(),
                min_abs_real_part_hamiltonian_eig: min_dist,
            }),
            min_dist,
        );
    }
    (None, min_dist)
}

/// Re-checks a structural verdict reached on the balanced problem against the
/// original data: "not stabilizable" / "not detectable" must hold in both coordinate
/// systems (balancing is an ill-conditioned similarity, so a rank lost in one may not be
/// lost in the other; a clear rank in either certifies the property). A verdict the
/// original data refutes becomes "ill conditioned" when `G, Q >= 0` guarantee a
/// solution, else "no stabilizing solution".
pub(crate) fn confirm_verdict(
    status: RiccatiStatus,
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    domain: crate::structure::Domain,
    condition_estimate: f64,
    residual: f64,
) -> RiccatiStatus {
    let boundary = |re: f64, im: f64| match domain {
        crate::structure::Domain::Continuous => {
            re.abs() <= 1e-8 * (a.norm_l2() + g.norm_l2() + q.norm_l2())
        }
        crate::structure::Domain::Discrete => (re.hypot(im) - 1.0).abs() <= 1e-8,
    };
    let refuted = match status {
        RiccatiStatus::NotStabilizable { .. } | RiccatiStatus::NotDetectable { .. } => {
            let (stab, det) = rank_verdicts(a, g, q, domain, boundary, (None, None));
            match status {
                RiccatiStatus::NotStabilizable { .. } => stab.is_none(),
                _ => is_psd(q) && det.is_none(),
            }
        }
        _ => false,
    };
    if !refuted {
        return status;
    }
    let min_re = match &status {
        RiccatiStatus::NotStabilizable {
            min_abs_real_part_hamiltonian_eig,
            ..
        }
        | RiccatiStatus::NotDetectable {
            min_abs_real_part_hamiltonian_eig,
            ..
        } => *min_abs_real_part_hamiltonian_eig,
        _ => f64::NAN,
    };
    if is_psd(g) && is_psd(q) {
        RiccatiStatus::IllConditioned {
            condition_estimate,
            residual,
        }
    } else {
        RiccatiStatus::NoStabilizingSolution {
            reason: "the structure tests disagree between the original and the balanced \
                     data: too ill conditioned to decide"
                .into(),
            min_abs_real_part_hamiltonian_eig: min_re,
        }
    }
}

/// The outcome when no acceptable `X` came out, decided on the balanced problem:
/// eigenvalue evidence if there is any ([`classify_care`], [`classify_dare`]); else, if
/// the candidate was `plausible` (stabilizing, residual merely too large) or the theory
/// guarantees a stabilizing solution (`G, Q >= 0`, and no evidence against
/// stabilizability or on the stability boundary), "ill conditioned" with
/// `condition_estimate` and the `residual` reached; else "no stabilizing solution": the
/// stable invariant (CARE: `U1` singular) or deflating (DARE) subspace is not a graph or
/// too ill conditioned.
pub(crate) fn fail_status(
    domain: Domain,
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    residual: f64,
    plausible: bool,
    condition_estimate: f64,
) -> RiccatiStatus {
    let classified = match domain {
        Domain::Continuous => classify_care(a, g, q),
        Domain::Discrete => classify_dare(a, g, q),
    };
    match classified {
        (Some(status), _) => status,
        (None, _) if plausible || is_psd(g) && is_psd(q) => RiccatiStatus::IllConditioned {
            condition_estimate,
            residual,
        },
        (None, evidence) => RiccatiStatus::NoStabilizingSolution {
            reason: match domain {
                Domain::Continuous => format!(
                    "the stable invariant subspace is not a graph (U1 singular) or too ill \
                     conditioned; min |Re(lambda(H))| = {evidence:e}"
                ),
                Domain::Discrete => format!(
                    "the stable deflating subspace is not a graph or too ill conditioned; \
                     min ||lambda| - 1| = {evidence:e}"
                ),
            },
            min_abs_real_part_hamiltonian_eig: evidence,
        },
    }
}
