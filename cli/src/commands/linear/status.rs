//! The stable kebab-case words of the Riccati and pole-placement outcomes, and a
//! sentence with their evidence.

/// A number for a message: plain when moderate, else in exponent form (never 300 digits).
pub(super) fn num(x: f64) -> String {
    if x == 0.0 || (1e-4..1e6).contains(&x.abs()) {
        let t = format!("{x:.6}");
        let t = t.trim_end_matches('0').trim_end_matches('.');
        if t == "-0" {
            "0".into()
        } else {
            t.into()
        }
    } else {
        format!("{x:.6e}")
    }
}

/// The stable kebab-case word of a Riccati outcome and a sentence with its evidence.
pub(crate) fn riccati_status(s: &agon_synth::riccati::RiccatiStatus) -> (&'static str, String) {
    use agon_synth::riccati::RiccatiStatus as S;
    match s {
        S::Ok => ("ok", "stabilizing solution, residual below 1e-8".into()),
        S::NoStabilizingSolution {
            reason,
            min_abs_real_part_hamiltonian_eig,
        } => (
            "no-stabilizing-solution",
            format!(
                "{reason} (min |Re lambda| of the Hamiltonian, DARE: min ||lambda| - 1| of the \
                 symplectic pencil, {})",
                num(*min_abs_real_part_hamiltonian_eig)
            ),
        ),
        S::NotStabilizable { mode, .. } => (
            "not-stabilizable",
            format!(
                "uncontrollable mode {} {:+}i of A outside the stability region",
                num(mode.0),
                num(mode.1)
            ),
        ),
        S::NotDetectable { mode, .. } => (
            "not-detectable",
            format!(
                "unobservable mode {} {:+}i of (Q, A) on the stability boundary",
                num(mode.0),
                num(mode.1)
            ),
        ),
        S::IllConditioned {
            condition_estimate,
            residual,
        } => (
            "ill-conditioned",
            format!(
                "a stabilizing solution exists, but could not be computed in double precision \
                 to a stable closed loop with residual below 1e-8 (condition estimate {}, \
                 residual reached {})",
                num(*condition_estimate),
                num(*residual)
            ),
        ),
        S::IterationLimit { residual } => (
            "iteration-limit",
            format!("iteration limit, residual reached {}", num(*residual)),
        ),
        _ => ("failed", "unknown outcome".into()),
    }
}

/// The stable kebab-case word of a pole-placement outcome and a sentence with its evidence.
pub(super) fn place_status(s: &agon_synth::PlaceStatus) -> (&'static str, String) {
    use agon_synth::PlaceStatus as P;
    match s {
        P::Placed => (
            "ok",
            format!(
                "every pole placed to its tolerance ({} relative, k-th root for a k-fold pole)",
                agon_synth::place::PLACE_TOL
            ),
        ),
        P::Inaccurate {
            max_pole_error,
            tolerance,
        } => (
            "inaccurate",
            format!(
                "a closed-loop pole misses its target by {} relative, tolerance {}",
                num(*max_pole_error),
                num(*tolerance)
            ),
        ),
        P::Uncontrollable {
            fixed_modes,
            controllable_dim,
        } => (
            "uncontrollable",
            format!(
                "(A, B) is not controllable: controllable subspace of dimension {controllable_dim}, \
                 fixed modes {}",
                fixed_modes
                    .iter()
                    .map(|m| format!("{} {:+}i", num(m.0), num(m.1)))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ),
        P::MultiplicityExceedsRank {
            pole,
            multiplicity,
            rank_b,
        } => (
            "multiplicity-exceeds-rank",
            format!(
                "pole {} {:+}i requested {multiplicity} times with rank B = {rank_b}, and no \
                 single-input reduction was found controllable",
                num(pole.0),
                num(pole.1)
            ),
        ),
        P::SingularEigenvectors {
            reciprocal_condition,
        } => (
            "singular-eigenvectors",
            format!(
                "the closed-loop eigenvector matrix is singular (reciprocal condition {})",
                num(*reciprocal_condition)
            ),
        ),
        _ => ("failed", "unknown outcome".into()),
    }
}
