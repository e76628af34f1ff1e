//! Quadratic stabilization of norm-bounded uncertain systems by the Riccati route
//! (docs/models.md 4.6, [Y97 (4.34)-(4.45)]).
//!
//! For `xd = (A0 + D Delta E) x + B0 u` with `|Delta|_2 <= 1`, Petersen and Hollot
//! [PH86], [P87] look for `gamma > 0` such that
//!
//! ```text
//! A0^T P + P A0 - P (B0 R^-1 B0^T - gamma D D^T) P + E^T E / gamma + Q = 0      (Q, R > 0)
//! ```
//!
//! has a stabilizing solution `P > 0`; then `u = -R^-1 B0^T P x / 2` quadratically
//! stabilizes every member with `V = x^T P x`.
//!
//! **Which form.** [P87] writes (for `R = I`) `A^T P' + P' A + P' (D D^T - B B^T / eps) P'
//! + E^T E + eps Q = 0` with the control `u = -B^T P' x / (2 eps)`. Multiply the form above
//! by `gamma` and put `P' = gamma P`: it becomes exactly [P87]'s with `eps = gamma`, and
//! [P87]'s gain is `-B^T P x / 2`. So docs/models.md's placement (`+gamma D D^T` inside the
//! quadratic term with a minus sign in front of the bracket, `E^T E / gamma` in the
//! constant term) is [P87]'s up to the factor `gamma` on `P`; a general `R > 0` is the
//! input change `u = R^-1/2 u'`. The check that makes the sign right is (2) of
//! [`riccati_quadratic_stabilization`]: with this `K`, the closed loop satisfies
//! `Ac^T P + P Ac + gamma P D D^T P + E^T E / gamma = -Q`, and the completion of squares
//! `P D Delta E + E^T Delta^T D^T P <= gamma P D D^T P + E^T E / gamma` ([PH86] Lemma)
//! bounds every member; the opposite sign on `gamma D D^T` would not.
//!
//! [P87] also proves the converse for this uncertainty class (uncertain `A` only): if the
//! system is quadratically stabilizable for all `|Delta| <= 1`, some `eps > 0` works, for
//! any `Q > 0`. A gamma-search that finds nothing over a wide enough range is therefore
//! evidence that no linear state feedback is quadratically stabilizing for the whole
//! norm-bounded set `{A0 + D Delta E : |Delta| <= 1}` - which may be much larger than the
//! parameter set of a physical model (see [`elastic_uncertainty`]). (Statement of the
//! converse as the literature cites [P87]; the paper itself was not available to check.)
//!
//! For an observer `e' = (A0 + D Delta E - L H) e` the route runs on the dual
//! `(A0^T, H^T, E^T, D^T)` ([`riccati_quadratic_observer`]).
//!
//! Files: `gamma.rs` (the search, the certificate), `scaling.rs` (diagonal state
//! balancing before the search), `elastic.rs` (the elastic rig's `F(q) - F(q0)` as
//! `D Delta E`), `elastic_observer.rs` (the elastic rig's observer gain on that cover,
//! checked as the LMI route's, [`elastic_riccati_observer`]; `agon observer --method
//! riccati`).
//!
//! # References
//! - [PH86] I. R. Petersen, C. V. Hollot, "A Riccati equation approach to the
//!   stabilization of uncertain linear systems", Automatica 22(4), 397-411, 1986.
//! - [P87] I. R. Petersen, "A stabilization algorithm for a class of uncertain linear
//!   systems", Systems & Control Letters 8, 351-357, 1987.
//! - [Y97] D. Yang, thesis, 1997, (4.34)-(4.45) (docs/models.md 4.6).

mod elastic;
mod elastic_observer;
mod gamma;
mod scaling;

pub use elastic::{elastic_delta, elastic_uncertainty, ElasticUncertainty};
pub use elastic_observer::{
    elastic_riccati_observer, ElasticRiccatiObserver, ElasticRiccatiOptions, RiccatiObserverStatus,
};
pub use gamma::{
    riccati_quadratic_observer, riccati_quadratic_stabilization, Certificate, GammaClass,
    GammaClassKind, GammaInterval, GammaPoint, GammaRun, GammaSearch, GammaSearchOptions,
    RobustGain, RobustObserver, RobustObserverSearch,
};
