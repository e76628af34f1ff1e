//! The elastic rig's observer gain over a workspace region (docs/models.md 4.6): one
//! constant `L` with a quadratic certificate `P` by the LMI route, and the thesis's
//! nominal-point LQG fallback with its stability checked over the same region.
//!
//! Both answers rest on [`LpvPolytope`]: `F(q)` lies in the convex hull of `F` at the
//! polytope's vertices for every `q` of the region, so LMIs at the vertices hold on the
//! whole region. Every design is then checked, independently of the solver, on a grid of
//! the region with `F(q)` built by [`ElasticLpv`] itself.

use faer::Mat;
use nalgebra::DMatrix;

use super::lpv::ElasticLpv;
use super::polytope::{LpvPolytope, Tightness, WorkspaceRegion};
use crate::error::Result;
use crate::linalg::convert::{to_faer, to_nalgebra};
use crate::lmi::{max_decay_observer, DecaySearch, LmiStatus, ObserverLmiOptions};

/// Where the design's LMIs are imposed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LmiPoints {
    /// At the `3^n` vertices of the parameter polytope: a certificate for the whole region
    /// by convexity (81 LMIs for four tendons; about 11 s per Clarabel solve on the thesis
    /// rig in a release build, so a decay-rate bisection takes minutes).
    Vertices,
    /// At the region's points of a `k x k` grid (and its corners): the design is then
    /// checked at the polytope's vertices and on the dense check grid, and proved over the
    /// region by `agon verify --property observer-certificate --certify`.
    Grid(usize),
}

/// Options of [`design_lmi_observer`] and [`check_fixed_gain`].
#[derive(Debug, Clone)]
pub struct RobustObserverOptions {
    /// Where the LMIs are imposed (default a 5 x 5 grid: 13 points of the thesis region).
    pub points: LmiPoints,
    /// The region of workpiece positions the gain must serve.
    pub region: WorkspaceRegion,
    /// A required decay rate (1/s); `None`: the largest one the LMIs certify.
    pub decay: Option<f64>,
    /// Points per side of the check grid over the region's bounding box (default 121).
    pub check_grid: usize,
    /// The LMI options (scaling, margin, objective).
    pub lmi: ObserverLmiOptions,
    /// The decay-rate bisection.
    pub search: DecaySearch,
}

impl RobustObserverOptions {
    /// The defaults over `region`.
    pub fn new(region: WorkspaceRegion) -> Self {
        Self {
            points: LmiPoints::Grid(5),
            region,
            decay: None,
            check_grid: 121,
            // Feasibility: the min-gain objective stops at AlmostSolved on the thesis rig.
            lmi: ObserverLmiOptions {
                objective: crate::lmi::GainObjective::Feasibility,
                ..ObserverLmiOptions::default()
            },
            search: DecaySearch::default(),
        }
    }
}

/// The worst point of a check over the region's grid.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GridCheck {
    /// Grid points inside the region.
    pub points: usize,
    /// The largest real part of the eigenvalues of `F(q) - L H` (frozen `q`; negative:
    /// every frozen error system decays).
    pub max_real_part: f64,
    /// Where it is largest.
    pub max_real_part_at: [f64; 2],
    /// With a certificate: the largest `lambda_max((F(q) - L H)^T P + P (F(q) - L H) +
    /// 2 alpha P)` (negative: the certificate holds at every grid point).
    pub max_certificate_eigenvalue: Option<f64>,
    /// Where it is largest.
    pub max_certificate_eigenvalue_at: Option<[f64; 2]>,
}

/// An observer gain over a region with what certifies it.
#[derive(Debug, Clone)]
pub struct RobustObserver {
    /// `L` (`nx x ny`, SI).
    pub l: DMatrix<f64>,
    /// The quadratic certificate `P` (`nx x nx`, SI), when one was found.
    pub p: Option<DMatrix<f64>>,
    /// The certified decay rate `alpha` (1/s), when certified.
    pub decay_rate: Option<f64>,
    /// The smallest decay rate tried and not certified (the bracket's upper end).
    pub decay_upper: Option<f64>,
    /// Clarabel's status of the design's last solve (the certificate's solve).
    pub status: LmiStatus,
    /// Whether `P > 0` and every vertex LMI holds, checked in SI.
    pub certified: bool,
    /// Per polytope vertex, `-lambda_max` of the certificate's matrix (SI).
    pub vertex_margins: Vec<f64>,
    /// LMI solves used.
    pub solves: usize,
    /// The check on the region's grid.
    pub grid: GridCheck,
    /// How tight the parameter polytope is.
    pub tightness: Tightness,
}

/// One constant observer gain `L` for every `q` of the region, with `P > 0` and the
/// largest decay rate `alpha` (or the required one) such that
///
/// ```text
/// (F_j - L H)^T P + P (F_j - L H) + 2 alpha P <= -margin I    at every polytope vertex F_j
/// ```
///
/// solved as `F_j^T P + P F_j - H^T Y^T - Y H + 2 alpha P <= -margin I`, `L = P^-1 Y`, by
/// Clarabel (crate::lmi), with the states balanced first. Then `V(e) = e^T P e` falls as
/// `exp(-2 alpha t)` along `e' = (F(q(t)) - L H) e` for every path `q(t)` in the region.
///
/// # Errors
/// A region outside the workspace; the LMI layer's input errors.
///
/// # References
/// docs/models.md 4.6 (the LMI route (b)); [Y97 4.3]; Boyd, El Ghaoui, Feron,
/// Balakrishnan, *Linear Matrix Inequalities in System and Control Theory*, SIAM 1994, 5.1.
pub fn design_lmi_observer(lpv: &ElasticLpv, o: &RobustObserverOptions) -> Result<RobustObserver> {
    let poly = LpvPolytope::new(lpv, &o.region)?;
    let vertices: Vec<Mat<f64>> = match o.points {
        LmiPoints::Vertices => poly.vertex_matrices().iter().map(to_faer).collect(),
        LmiPoints::Grid(k) => {
            let mut pts = o.region.grid(k);
            pts.extend_from_slice(o.region.vertices());
            pts.iter()
                .map(|q| lpv.f(q).map(|f| to_faer(&f)))
                .collect::<Result<_>>()?
        }
    };
    let h = to_faer(&lpv.h());
    let mut lmi = o.lmi.clone();
    let (design, lower, upper, solves) = match o.decay {
        Some(alpha) => {
            lmi.alpha = alpha;
            let d = crate::lmi::observer_quadratic_stabilization(&vertices, h.as_ref(), &lmi)?;
            let certified = d.certified;
            (
                d,
                certified.then_some(alpha),
                (!certified).then_some(alpha),
                1,
            )
        }
        None => {
            let r = max_decay_observer(&vertices, h.as_ref(), &lmi, &o.search)?;
            (r.design, r.lower, r.upper, r.solves)
        }
    };
    let l = to_nalgebra(design.l.as_ref());
    let p = design.certified.then(|| to_nalgebra(design.p.as_ref()));
    let grid = grid_check(lpv, &o.region, o.check_grid, &l, p.as_ref().zip(lower))?;
    // The certificate at the polytope's vertices (SI), whatever points the LMIs used:
    // all positive means it holds on the whole region.
    let vertex_margins: Vec<f64> = match (&p, lower) {
        (Some(p), Some(alpha)) => poly
            .vertex_matrices()
            .iter()
            .map(|f| -certificate_lambda_max(&(f - &l * lpv.h()), p, alpha))
            .collect(),
        _ => Vec::new(),
    };
    let on_region = !vertex_margins.is_empty() && vertex_margins.iter().all(|&m| m > 0.0);
    Ok(RobustObserver {
        l,
        p,
        decay_rate: lower.filter(|_| design.certified),
        decay_upper: upper,
        status: design.status,
        certified: design.certified && on_region,
        vertex_margins,
        solves,
        grid,
        tightness: poly.tightness(),
    })
}

/// Whether a given gain `l` (e.g. the thesis's LQG gain at `q = 0`) is safe over the
/// region: the frozen-`q` eigenvalues of `F(q) - L H` on the grid, and the largest decay
/// rate of a common quadratic certificate `P` at the polytope's vertices, the LMI
/// `(F_j - L H)^T P + P (F_j - L H) + 2 alpha P <= -margin I` in `P` alone (the observer
/// LMI of [`design_lmi_observer`] with `H = 0`, so that `Y` drops out). Frozen-`q`
/// stability is necessary; the common `P` is what makes it safe while `q` moves.
///
/// # Errors
/// As [`design_lmi_observer`]; a gain of the wrong shape.
pub fn check_fixed_gain(
    lpv: &ElasticLpv,
    l: &DMatrix<f64>,
    o: &RobustObserverOptions,
) -> Result<RobustObserver> {
    super::lpv::check_shape("L", l, lpv.nx(), lpv.ny())?;
    let poly = LpvPolytope::new(lpv, &o.region)?;
    let lh = l * lpv.h();
    let vertices: Vec<Mat<f64>> = poly
        .vertex_matrices()
        .iter()
        .map(|f| to_faer(&(f - &lh)))
        .collect();
    let zero_h = Mat::<f64>::zeros(1, lpv.nx());
    let mut lmi = o.lmi.clone();
    lmi.objective = crate::lmi::GainObjective::Feasibility;
    let r = max_decay_observer(&vertices, zero_h.as_ref(), &lmi, &o.search)?;
    let p = r.design.certified.then(|| to_nalgebra(r.design.p.as_ref()));
    let grid = grid_check(lpv, &o.region, o.check_grid, l, p.as_ref().zip(r.lower))?;
    Ok(RobustObserver {
        l: l.clone(),
        p,
        decay_rate: r.lower.filter(|_| r.design.certified),
        decay_upper: r.upper,
        status: r.design.status,
        certified: r.design.certified,
        vertex_margins: r.design.vertex_margins,
        solves: r.solves,
        grid,
        tightness: poly.tightness(),
    })
}

/// `lambda_max((F - L H)^T P + P (F - L H) + 2 alpha P)` with `a = F - L H`: the quadratic
/// certificate's matrix (negative: `e^T P e` falls at least as `exp(-2 alpha t)`), the one
/// place it is formed (docs/models.md 4.6).
pub fn certificate_lambda_max(a: &DMatrix<f64>, p: &DMatrix<f64>, alpha: f64) -> f64 {
    let m = a.transpose() * p + p * a + p * (2.0 * alpha);
    ((&m + m.transpose()) * 0.5).symmetric_eigenvalues().max()
}

/// The check of a constant gain `l` on a grid of the region, independent of how `l` and
/// `P` were found: at the region's points of a `count x count` grid over its bounding
/// box and at its vertices, with `F(q)` built by [`ElasticLpv`] itself, the largest real
/// part of the eigenvalues of `F(q) - L H` (frozen `q`) and, with `cert = (P, alpha)`,
/// the largest `lambda_max((F(q) - L H)^T P + P (F(q) - L H) + 2 alpha P)`
/// ([`certificate_lambda_max`]; negative at every point: the quadratic certificate of
/// docs/models.md 4.6 holds there), each with the point where it is attained.
///
/// # Errors
/// `l` not `nx x ny` or `P` not `nx x nx`; a grid point outside the workspace (the
/// model's error).
pub fn grid_check(
    lpv: &ElasticLpv,
    region: &WorkspaceRegion,
    count: usize,
    l: &DMatrix<f64>,
    cert: Option<(&DMatrix<f64>, f64)>,
) -> Result<GridCheck> {
    super::lpv::check_shape("L", l, lpv.nx(), lpv.ny())?;
    if let Some((p, _)) = cert {
        super::lpv::check_shape("P", p, lpv.nx(), lpv.nx())?;
    }
    let lh = l * lpv.h();
    let mut f = DMatrix::zeros(lpv.nx(), lpv.nx());
    let mut out = GridCheck {
        points: 0,
        max_real_part: f64::NEG_INFINITY,
        max_real_part_at: [f64::NAN; 2],
        max_certificate_eigenvalue: cert.map(|_| f64::NEG_INFINITY),
        max_certificate_eigenvalue_at: None,
    };
    let mut pts = region.grid(count);
    pts.extend_from_slice(region.vertices());
    for q in pts {
        lpv.f_into(&q, &mut f)?;
        let a = &f - &lh;
        let re = a
            .complex_eigenvalues()
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max);
        if re > out.max_real_part {
            out.max_real_part = re;
            out.max_real_part_at = q;
        }
        if let Some((p, alpha)) = cert {
            let lmax = certificate_lambda_max(&a, p, alpha);
            if out.max_certificate_eigenvalue.is_some_and(|cur| lmax > cur) {
                out.max_certificate_eigenvalue = Some(lmax);
                out.max_certificate_eigenvalue_at = Some(q);
            }
        }
        out.points += 1;
    }
    Ok(out)
}
