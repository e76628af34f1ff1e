//! Pole placement by state feedback: `K` with `eig(A - B K) = {p_1, ..., p_n}`, and the
//! dual observer gain `L` with `eig(A - L C) = {p_i}`.
//!
//! - [`place`]: single input through the controller-Hessenberg form ([`siso`]), several
//!   inputs by Kautsky-Nichols-Van Dooren method 0 ([`knv`]), as SciPy `place_poles`.
//! - [`acker`]: Ackermann's textbook formula, python-control `acker` (reference only).
//! - [`place_observer`]: the dual of [`place`].
//!
//! Malformed input is an `Err`; an uncontrollable pair, a gain that does not place the
//! poles to [`PLACE_TOL`] ([`PlaceStatus::Inaccurate`]) or a pole multiplicity beyond
//! `rank B` that no single-input reduction reached is a [`PlaceStatus`] outcome.
//!
//! # What `Placed` guarantees
//! Every requested pole `p_i` is matched (minimum-cost assignment) to an eigenvalue
//! `lambda_i` of the computed `A - B K` with
//! `|lambda_i - p_i| / max(1, |p_i|) <= PLACE_TOL^(1/k_i)`, `k_i` the multiplicity with
//! which `p_i` was requested. `PLACE_TOL = 1e-6` is a relative backward error: a
//! perturbation of relative size `delta` moves a simple eigenvalue by about `delta`
//! times its condition number, and splits a `k`-fold eigenvalue in a Jordan block into
//! `k` eigenvalues at distance about `delta^(1/k)` (Lidskii; [GV13] Sec. 7.2.2). So a
//! `k`-fold pole is accepted within `1e-6^(1/k)` (`1e-3` for a double pole, `1e-2` for
//! a triple one): the closed loop is then within relative `1e-6` of one with exactly the
//! requested spectrum, up to the eigenvalues' own conditioning.
//!
//! [GV13] G. H. Golub, C. F. Van Loan, Matrix Computations, 4th ed., 2013.
//! Files: `entry.rs` ([`place`], [`place_observer`]), `solution.rs` (what they return),
//! `verdict.rs` (checks and the verdict on a gain), one file per method (`siso.rs`,
//! `knv.rs`, `acker.rs`, with `refine.rs` for the Newton polish), `poles.rs` and
//! `matching.rs` (the requested poles and their matching to the achieved ones).

pub mod acker;
mod entry;
pub mod knv;
mod matching;
mod poles;
pub(crate) mod refine;
pub mod siso;
mod solution;
mod verdict;

pub use acker::acker;
pub use entry::{place, place_observer};
pub(crate) use matching::{hungarian, matched_errors, matched_pole_error};
pub(crate) use poles::{expand, max_multiplicity, pair_tol, parse_poles, Pole};
pub use poles::{pole_tolerance, PLACE_TOL};
pub use solution::{PlaceObserverSolution, PlaceSolution, PlaceStatus};
pub(crate) use verdict::{check_inputs, finish, uncontrollable_outcome};
