//! Control of the elastic-tendon rig [Y97 3.1.2, 4.3]: the composite (slow + fast) law
//! with the optional sliding-mode term, the LPV model of docs/models.md 2.3 and the
//! nominal-point LQG observer that feeds the law with estimates.
//!
//! - [`lpv`]: `xd = F(q) x + G T`, `y = H x` with `x = (q, qd, v, z)`, for any tendon count.
//! - [`composite`]: `T = T_s + T_f` [Y97 (3.26)-(3.29)], docs/models.md 4.4.
//! - [`polytope`]: `F(q) = F0 + sum_j F_j theta_j(q)` over a region and a polytope of
//!   parameter vertices that contains it (the robust observer's vertices).
//! - [`robust`]: one constant observer gain with a quadratic certificate over a region (the
//!   LMI route), and the nominal LQG gain checked over the same region.
//! - [`observer`]: `xhat' = F(q) xhat + L (y - H xhat) + G T` with an LQE gain at `q = 0`
//!   or a given constant gain (the LMI gain of [`robust`]).

pub mod composite;
pub mod lpv;
pub mod observer;
pub mod polytope;
pub mod robust;

pub use composite::{
    boundary_layer_poles, rest_pretension, CompositeController, CompositeDesign, CompositeLyapunov,
    EtaRate, FastGains, SlidingMode,
};
pub use lpv::ElasticLpv;
pub use observer::{ElasticObserver, ObserverDesign, ObserverWeights};
pub use polytope::{LpvPolytope, TendonArc, Tightness, WorkspaceRegion};
pub use robust::{
    certificate_lambda_max, check_fixed_gain, design_lmi_observer, grid_check, vertex_decay_rate,
    GridCheck, LmiPoints, RobustObserver, RobustObserverOptions,
};
