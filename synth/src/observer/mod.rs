//! State observers.
//!
//! - [`decentralized`]: the per-motor disturbance observer of [Y97] 3.2.

pub mod decentralized;
