//! The shared dense linear algebra of the linear synthesis, at the bottom of its modules.
//!
//! - [`checks`]: the input checks (square, shape, finite, symmetric, semidefinite).
//! - [`kernels`]: SVD and eigenvalues (sequential), norms, asymmetry, symmetrization.
//! - [`schur`]: the real Schur decomposition (Hessenberg reduction, then the Francis
//!   QR iteration of `francis.rs` with the `2 x 2` standardization of `lanv2.rs`).
//! - [`convert`]: conversions between nalgebra, faer and nested rows (the crate's
//!   public [`crate::dense`]).
//!
//! `lyapunov`, `riccati`, `place`, `structure`, `lqr` and `observer` build on these;
//! nothing here uses any of them.

pub(crate) mod checks;
pub mod convert;
mod francis;
pub(crate) mod kernels;
mod lanv2;
pub mod schur;
