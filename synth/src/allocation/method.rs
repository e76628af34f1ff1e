//! What an allocation is asked: the algorithm and the cost it minimizes.

use serde::Serialize;

/// Which algorithm computes the torques.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Method {
    /// The QP solved by Clarabel (any tendon count), polished to the exact
    /// optimum and certified by its KKT residual (else [`AllocationStatus::Unpolished`](super::AllocationStatus::Unpolished)).
    Clarabel,
    /// The exact active-set enumeration for four tendons (2-D null space);
    /// same QP, same answer, allocation-free on feasible instances.
    Fast,
    /// The thesis baseline `T = B^+ w + (I - B^+ B) N` with the bias `n` on
    /// every motor [Y97 (3.6)]; bound violations are listed, not prevented.
    Bias {
        /// The bias torque `N_i` (N m), the same for every motor.
        n: f64,
    },
}

/// The cost the allocation minimizes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Objective {
    /// `|T|^2`, the minimum-norm allocation.
    MinNorm,
    /// `|T - T_ref|^2`.
    Reference(Vec<f64>),
    /// `(T - T_ref)^T D (T - T_ref)` with `D = diag(weights)`, every weight > 0.
    Weighted {
        /// Diagonal of `D`.
        weights: Vec<f64>,
        /// `T_ref` (N m).
        reference: Vec<f64>,
    },
}
