//! State observers.
//!
//! - [`decentralized`]: the per-motor disturbance observer of [Y97] 3.2.
//! - [`velocity_filter`]: velocities from positions by filtering [Y97 (4.9)-(4.13)].

pub mod decentralized;
pub mod velocity_filter;
