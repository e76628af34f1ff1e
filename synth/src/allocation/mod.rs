//! Bounded torque allocation for tendon positioners: the minimum-norm (or weighted,
//! or reference-tracking) motor torques that produce a generalized force.
//!
//! ```text
//! minimize    (T - T_ref)^T D (T - T_ref)
//! subject to  r W(q) T = w,    T_min <= T <= T_max
//! ```
//!
//! - [`Allocator`]: built once per rig (pulley radius, [`TorqueBounds`],
//!   objective). It owns the Clarabel problem structure and all scratch memory;
//!   each call only overwrites what changes with `q` and `w`.
//! - [`Method`]: the QP through Clarabel (any tendon count), the exact
//!   active-set fast path for four tendons, or the thesis's bias allocation
//!   [Y97 (3.6)], all returning the same [`Allocation`].
//! - When no torques satisfy the bounds, the outcome is
//!   [`AllocationStatus::Infeasible`] with the nearest producible wrench, never
//!   an error and never a silent clip.
//!
//! # References
//! docs/models.md 4.3; [Y97] eq. (3.6); P. Goulart, Y. Chen, "Clarabel: An
//! interior-point solver for conic programs with quadratic objectives",
//! arXiv:2405.12762 (2024).
//! Files: `method.rs` (what is asked), `outcome.rs` (what comes back), `allocator.rs`
//! (the allocator and its entry points), `solve.rs` (the methods), and the solvers
//! `clarabel.rs`, `fast.rs`, `kkt.rs` (polishing), `nearest.rs` (the nearest wrench).

mod allocator;
mod clarabel;
mod fast;
mod kkt;
mod method;
mod nearest;
mod outcome;
mod solve;

pub use crate::torque_bounds::{BoundViolation, TorqueBounds};
pub use allocator::Allocator;
pub use method::{Method, Objective};
pub use outcome::{Allocation, AllocationStatus, BoundActivity, ACTIVE_TOL};
