//! What a pole-placement request returns: the status, the state-feedback solution and
//! its observer dual.

use faer::Mat;

/// What became of a pole-placement request.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum PlaceStatus {
    /// `k` places every pole to its tolerance (see the module documentation):
    /// `max_pole_error` and `pole_tolerance` say how accurately.
    Placed,
    /// A gain was computed, but some eigenvalue of `A - B K` misses its requested pole
    /// by more than the tolerance: `k` is returned for inspection, not for use.
    Inaccurate {
        /// The matched relative error of the worst pole, `|lambda - p| / max(1, |p|)`.
        max_pole_error: f64,
        /// The tolerance that pole was held to, `PLACE_TOL^(1/k)` for a `k`-fold pole.
        tolerance: f64,
    },
    /// The pair is not controllable (for [`place_observer`](super::place_observer): not observable); these
    /// modes of `A` cannot be moved by any feedback. `k` is zero.
    Uncontrollable {
        /// The fixed modes, `(re, im)`.
        fixed_modes: Vec<(f64, f64)>,
        /// Dimension of the controllable (observable) subspace.
        controllable_dim: usize,
    },
    /// A pole repeats more often than `rank B` and no single-input reduction
    /// `(A - B F, B g)` (Heymann's lemma, random `F`, `g`) came out controllable to
    /// working precision within the tries, so no gain is proposed. `k` is zero. For a
    /// controllable `(A, B)` such a reduction exists in theory, so this outcome is a
    /// numerical failure, not a structural one.
    MultiplicityExceedsRank {
        /// The repeated pole, `(re, im)`.
        pole: (f64, f64),
        /// How often it was requested.
        multiplicity: usize,
        /// `rank B`.
        rank_b: usize,
    },
    /// KNV's eigenvector matrix `X` came out numerically singular. `k` is zero.
    SingularEigenvectors {
        /// `sigma_min(X) / sigma_max(X)` with unit columns.
        reciprocal_condition: f64,
    },
}

/// A state-feedback gain and the evidence that it places the poles.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaceSolution {
    /// `m x n` gain with `eig(A - B K) = poles` (zero unless `status` is `Placed`).
    pub k: Mat<f64>,
    /// The eigenvalues of `A - B K`, `(re, im)`.
    pub achieved_poles: Vec<(f64, f64)>,
    /// `max_i |achieved_i - target_i| / max(|target_i|, 1)` after a minimum-cost matching
    /// of achieved to requested poles.
    pub max_pole_error: f64,
    /// The tolerance of the pole with the largest error-to-tolerance ratio,
    /// `PLACE_TOL^(1/k)` for a pole requested `k` times.
    pub pole_tolerance: f64,
    /// Which algorithm produced `k`.
    pub method: String,
    /// Whether the poles were placed.
    pub status: PlaceStatus,
    /// KNV sweeps performed (0 for the direct methods).
    pub iterations: usize,
    /// Condition number of the closed-loop eigenvector matrix with unit columns (the
    /// robustness measure KNV minimises); `None` when the method does not compute it.
    pub eigenvector_condition: Option<f64>,
}

/// An observer gain `L` with `eig(A - L C) = poles`, the dual of [`PlaceSolution`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlaceObserverSolution {
    /// `n x p` observer gain.
    pub l: Mat<f64>,
    /// The eigenvalues of `A - L C`, `(re, im)`.
    pub achieved_poles: Vec<(f64, f64)>,
    /// As [`PlaceSolution::max_pole_error`].
    pub max_pole_error: f64,
    /// As [`PlaceSolution::pole_tolerance`].
    pub pole_tolerance: f64,
    /// Which algorithm produced `l`.
    pub method: String,
    /// Whether the poles were placed; `Uncontrollable` here means unobservable.
    pub status: PlaceStatus,
    /// As [`PlaceSolution::iterations`].
    pub iterations: usize,
    /// As [`PlaceSolution::eigenvector_condition`].
    pub eigenvector_condition: Option<f64>,
}
