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
use crate::lmi::{
    max_decay_observer, DecaySearch, LmiStatus, ObserverLmiOptions, QuadraticObserver,
};

/// Where the design's LMIs are imposed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LmiPoints {
    /// At the `3^n` vertices of the parameter polytope: a certificate for the whole region
    /// by convexity (81 LMIs for four tendons; about 11 s per Clarabel solve on the thesis
    /// rig in a release build, so a decay-rate bisection from scratch takes minutes).
    Vertices,
    /// At the region's points of a `k x k` grid (and its corners): the design is then
    /// checked at the polytope's vertices and on the dense check grid, and proved over the
    /// region by `agon verify --property observer-certificate --certify`. Fast (about
    /// 0.5 s per solve for `k = 5`), but the grid's `P` need not hold at the vertices.
    Grid(usize),
    /// The decay-rate bisection on a `k x k` grid first (cheap), whose first infeasible
    /// rate bounds every constant gain's certified rate over the region from above (the
    /// grid lies in the region); then the vertex LMIs, bisected inside that bracket
    /// (starting at 3/4 of the grid's rate) to [`RobustObserverOptions::vertex_rel_tol`].
    /// The default: a certificate for the whole region in a handful of vertex solves.
    GridThenVertices(usize),
}

/// Options of [`design_lmi_observer`] and [`check_fixed_gain`].
#[derive(Debug, Clone)]
pub struct RobustObserverOptions {
    /// Where the LMIs are imposed (default [`LmiPoints::GridThenVertices`] on a 5 x 5
    /// grid: 13 points of the thesis region, then the 81 vertices).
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
    /// The relative width at which the vertex stage of [`LmiPoints::GridThenVertices`]
    /// stops (default `1e-2`: each vertex solve costs about 20 grid solves).
    pub vertex_rel_tol: f64,
}

impl RobustObserverOptions {
    /// The defaults over `region`.
    pub fn new(region: WorkspaceRegion) -> Self {
        Self {
            points: LmiPoints::GridThenVertices(5),
            region,
            decay: None,
            check_grid: 121,
            // Feasibility: the min-gain objective stops at AlmostSolved on the thesis rig.
            lmi: ObserverLmiOptions {
                objective: crate::lmi::GainObjective::Feasibility,
                ..ObserverLmiOptions::default()
            },
            search: DecaySearch::default(),
            vertex_rel_tol: 1e-2,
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
    /// The certified decay rate `alpha` (1/s) over the whole region, when certified.
    pub decay_rate: Option<f64>,
    /// The decay rate the LMIs certified at their own points (the grid's or the
    /// vertices'); with [`LmiPoints::Grid`] it can exceed `decay_rate`, which is then
    /// what the same `(L, P)` certifies at the polytope's vertices ([`vertex_decay_rate`]).
    pub lmi_decay_rate: Option<f64>,
    /// The smallest decay rate tried at the LMI points and not certified there (the
    /// bracket's upper end).
    pub decay_upper: Option<f64>,
    /// Clarabel's status at `decay_upper`. Only [`LmiStatus::Infeasible`] proves that no
    /// `(P, Y)` with `p_min I <= P <= I` (balanced coordinates, so `cond P <= 1 / p_min`
    /// there) meets the LMIs at that rate; any other status is a numerical stop. The
    /// observer's error is observable through `H`, so faster rates exist with worse
    /// conditioned `P`: the largest rate is a statement about that bound.
    pub decay_upper_status: Option<LmiStatus>,
    /// With a grid stage: the largest rate certified on the grid.
    pub grid_decay_rate: Option<f64>,
    /// With a grid stage: the smallest rate not certified on the grid, and the status
    /// there. The grid lies in the region, so when that status is infeasible no constant
    /// `L` has a quadratic certificate over the region at this rate with `cond P <= 1 /
    /// p_min` (balanced coordinates).
    pub region_decay_upper: Option<(f64, LmiStatus)>,
    /// Where the LMIs of the returned design were imposed.
    pub points: LmiPoints,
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
    crate::error::check_positive("vertex_rel_tol", o.vertex_rel_tol)?;
    let poly = LpvPolytope::new(lpv, &o.region)?;
    let vertex_fs: Vec<Mat<f64>> = poly.vertex_matrices().iter().map(to_faer).collect();
    let grid_fs = |k: usize| -> Result<Vec<Mat<f64>>> {
        let mut pts = o.region.grid(k);
        pts.extend_from_slice(o.region.vertices());
        pts.iter()
            .map(|q| lpv.f(q).map(|f| to_faer(&f)))
            .collect::<Result<_>>()
    };
    let h = to_faer(&lpv.h());
    let mut lmi = o.lmi.clone();
    // (design, certified rate at its points, smallest rate refused there with its
    // status, solves)
    type Refused = Option<(f64, LmiStatus)>;
    let stage = |fs: &[Mat<f64>]| -> Result<(QuadraticObserver, Option<f64>, Refused, usize)> {
        match o.decay {
            Some(alpha) => {
                let mut lmi = o.lmi.clone();
                lmi.alpha = alpha;
                let d = crate::lmi::observer_quadratic_stabilization(fs, h.as_ref(), &lmi)?;
                let ok = d.certified;
                let refused = (!ok).then_some((alpha, d.status));
                Ok((d, ok.then_some(alpha), refused, 1))
            }
            None => {
                let r = max_decay_observer(fs, h.as_ref(), &o.lmi, &o.search)?;
                Ok((r.design, r.lower, r.upper.zip(r.upper_status), r.solves))
            }
        }
    };
    let (design, lower, upper, solves, grid_rates, points) = match o.points {
        LmiPoints::Vertices => {
            let (d, lo, hi, n) = stage(&vertex_fs)?;
            (d, lo, hi, n, None, LmiPoints::Vertices)
        }
        LmiPoints::Grid(k) => {
            let (d, lo, hi, n) = stage(&grid_fs(k)?)?;
            (d, lo, hi, n, Some((lo, hi)), LmiPoints::Grid(k))
        }
        LmiPoints::GridThenVertices(k) => {
            let (gd, glo, ghi, gn) = stage(&grid_fs(k)?)?;
            match (o.decay, glo.filter(|_| gd.certified)) {
                // Not even the grid: no vertex solve can succeed.
                (_, None) => (gd, glo, ghi, gn, Some((glo, ghi)), LmiPoints::Grid(k)),
                (Some(_), Some(_)) => {
                    let (d, lo, hi, n) = stage(&vertex_fs)?;
                    (d, lo, hi, gn + n, Some((glo, ghi)), LmiPoints::Vertices)
                }
                (None, Some(g)) => {
                    lmi.objective = crate::lmi::GainObjective::Feasibility;
                    let mut solve = |alpha: f64| -> Result<Result<QuadraticObserver, LmiStatus>> {
                        lmi.alpha = alpha;
                        let d = crate::lmi::observer_quadratic_stabilization(
                            &vertex_fs,
                            h.as_ref(),
                            &lmi,
                        )?;
                        Ok(if d.certified { Ok(d) } else { Err(d.status) })
                    };
                    let b = bisect_in(&mut solve, g, ghi, o.vertex_rel_tol)?;
                    match b.design {
                        Some((d, lo)) => (
                            d,
                            Some(lo),
                            b.upper,
                            gn + b.solves,
                            Some((glo, ghi)),
                            LmiPoints::Vertices,
                        ),
                        // The vertex LMIs refuse even alpha = 0: the grid's design, checked.
                        None => (
                            gd,
                            glo,
                            ghi,
                            gn + b.solves,
                            Some((glo, ghi)),
                            LmiPoints::Grid(k),
                        ),
                    }
                }
            }
        }
    };
    let l = to_nalgebra(design.l.as_ref());
    let p = design.certified.then(|| to_nalgebra(design.p.as_ref()));
    let lmi_rate = lower.filter(|_| design.certified);
    // The rate the same (L, P) certifies at the polytope's vertices (SI): with vertex
    // LMIs it is the LMIs' own rate; after grid LMIs it may be lower (or none).
    // F_j - L H at the vertices, formed once for the rate and the margins.
    let lh = &l * lpv.h();
    let closed: Vec<DMatrix<f64>> = poly.vertex_matrices().iter().map(|f| f - &lh).collect();
    let region_rate = match (&p, lmi_rate) {
        (Some(p), Some(alpha)) => {
            match vertex_decay_rate(&closed, p) {
                // The LMIs' rate holds at every vertex.
                Some(v) if v > alpha => Some(alpha),
                // A required rate that does not: not certified.
                _ if o.decay.is_some() => None,
                // Back off by the bisection's tolerance so that every vertex margin is
                // strictly positive at the reported rate.
                Some(v) => Some(v * (1.0 - 1e-3)).filter(|&v| v > 0.0),
                None => None,
            }
        }
        _ => None,
    };
    let cert_alpha = region_rate.or(lmi_rate);
    let grid = grid_check(lpv, &o.region, o.check_grid, &l, p.as_ref().zip(cert_alpha))?;
    // The certificate at the polytope's vertices (SI) at the certified rate: all
    // positive means it holds on the whole region.
    let vertex_margins: Vec<f64> = match (&p, cert_alpha) {
        (Some(p), Some(alpha)) => closed
            .iter()
            .map(|a| -certificate_lambda_max(a, p, alpha))
            .collect(),
        _ => Vec::new(),
    };
    let on_region = !vertex_margins.is_empty() && vertex_margins.iter().all(|&m| m > 0.0);
    Ok(RobustObserver {
        l,
        p,
        decay_rate: region_rate.filter(|_| on_region),
        lmi_decay_rate: lmi_rate,
        decay_upper: upper.map(|u| u.0),
        decay_upper_status: upper.map(|u| u.1),
        grid_decay_rate: grid_rates.and_then(|g| g.0),
        region_decay_upper: grid_rates.and_then(|g| g.1),
        points,
        status: design.status,
        certified: design.certified && on_region,
        vertex_margins,
        solves,
        grid,
        tightness: poly.tightness(),
    })
}

/// The outcome of [`bisect_in`].
struct Bracketed<T, S> {
    /// The design at the largest certified rate, and that rate.
    design: Option<(T, f64)>,
    /// The smallest rate refused, and why (`None` status: the given upper end).
    upper: Option<(f64, S)>,
    solves: usize,
}

/// Bisection of a decay rate inside a known bracket: `hint` (a rate certified by LMIs at
/// a subset of the points) and `upper` (one refused there, or none). `solve(alpha)` gives
/// the design when `alpha` is certified, else why not. The first trial is `3/4 hint`; if
/// refused, the trials halve (down to `1e-3 hint`, then `alpha = 0`, plain quadratic
/// stability); then doubling (without an upper end, to `4 hint`) and bisection to `upper -
/// lower <= rel_tol upper` (or `<= 1e-3 hint`). The observer LMIs' feasible rates are an
/// interval [BEFB94 5.1.1], so the bracket holds.
fn bisect_in<T, S: Copy>(
    solve: &mut dyn FnMut(f64) -> Result<std::result::Result<T, S>>,
    hint: f64,
    upper: Option<(f64, S)>,
    rel_tol: f64,
) -> Result<Bracketed<T, S>> {
    let mut out = Bracketed {
        design: None,
        upper,
        solves: 0,
    };
    let mut trial = 0.75 * hint;
    // Downwards until one is certified.
    while out.design.is_none() {
        out.solves += 1;
        match solve(trial)? {
            Ok(d) => out.design = Some((d, trial)),
            Err(why) => {
                out.upper = Some((trial, why));
                if trial == 0.0 {
                    return Ok(out);
                }
                trial = if trial > 1e-3 * hint {
                    0.5 * trial
                } else {
                    0.0
                };
            }
        }
    }
    let cap = upper.map_or(4.0 * hint.max(1.0), |u| u.0);
    loop {
        let lo = out.design.as_ref().map_or(0.0, |(_, a)| *a);
        let hi = out.upper.map_or(cap, |u| u.0);
        if hi - lo <= rel_tol * hi || hi - lo <= 1e-3 * hint || lo >= cap {
            return Ok(out);
        }
        let mid = if out.upper.is_some() {
            0.5 * (lo + hi)
        } else {
            (2.0 * lo).min(cap)
        };
        out.solves += 1;
        match solve(mid)? {
            Ok(d) => out.design = Some((d, mid)),
            Err(why) => out.upper = Some((mid, why)),
        }
    }
}

/// The largest `alpha` with `A_j^T P + P A_j + 2 alpha P < 0` at every `A_j` (`P > 0`):
///
/// ```text
/// alpha_j = -lambda_max(S^-T (A_j^T P + P A_j) S^-1) / 2,    P = S^T S,
/// ```
///
/// the minimum over `j` (a generalized eigenvalue problem per vertex in closed form,
/// [BEFB94 5.1.1]; congruence by `S^-1` keeps the sign of the matrix). `None` when `P` is
/// not positive definite or a matrix is not square of `P`'s order. With `A_j = F_j - L H`
/// at the vertices of [`LpvPolytope`], `e^T P e` then falls at least as `exp(-2 alpha t)`
/// over the whole region (docs/models.md 4.6).
pub fn vertex_decay_rate(closed_loops: &[DMatrix<f64>], p: &DMatrix<f64>) -> Option<f64> {
    let n = p.nrows();
    let chol = nalgebra::Cholesky::new(p.clone())?;
    // P = S^T S with S = L^T (nalgebra's factor is lower: P = L L^T).
    let l_factor = chol.l();
    let mut worst = f64::INFINITY;
    for a in closed_loops {
        if a.nrows() != n || a.ncols() != n {
            return None;
        }
        let m = a.transpose() * p + p * a;
        // L^-1 M L^-T.
        let x = l_factor.solve_lower_triangular(&m)?;
        let y = l_factor.solve_lower_triangular(&x.transpose())?;
        let lmax = ((&y + y.transpose()) * 0.5).symmetric_eigenvalues().max();
        worst = worst.min(-lmax / 2.0);
    }
    worst.is_finite().then_some(worst)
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
        lmi_decay_rate: r.lower.filter(|_| r.design.certified),
        decay_upper: r.upper,
        decay_upper_status: r.upper_status,
        grid_decay_rate: None,
        region_decay_upper: None,
        points: LmiPoints::Vertices,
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

#[cfg(test)]
mod tests {
    use super::bisect_in;

    /// The bracket logic on a known feasible interval `[0, 10]` (the threshold stands in
    /// for the LMIs' largest certified rate).
    fn run(hint: f64, upper: Option<f64>, threshold: f64) -> (Option<f64>, Option<f64>, usize) {
        let mut solve = |a: f64| Ok(if a <= threshold { Ok(()) } else { Err(()) });
        let b = bisect_in(&mut solve, hint, upper.map(|u| (u, ())), 1e-2).unwrap();
        (b.design.map(|d| d.1), b.upper.map(|u| u.0), b.solves)
    }

    #[test]
    fn brackets_the_threshold_from_every_side() {
        // Inside the grid's bracket [hint, upper): first trial 3/4 hint certified.
        let (lo, hi, n) = run(12.0, Some(12.5), 10.0);
        let (lo, hi) = (lo.unwrap(), hi.unwrap());
        assert!(lo <= 10.0 && hi > 10.0 && hi - lo <= 1e-2 * hi, "{lo} {hi}");
        assert!(n <= 8, "{n} solves");
        // A threshold far below the hint: the trials halve first (to the absolute
        // tolerance 1e-3 hint).
        let (lo, hi, _) = run(64.0, Some(65.0), 1.0);
        let (lo, hi) = (lo.unwrap(), hi.unwrap());
        assert!(lo <= 1.0 && hi > 1.0 && hi - lo <= 0.064, "{lo} {hi}");
        // No upper end: doubling up to 4 hint.
        let (lo, hi, _) = run(2.0, None, 5.0);
        assert!(lo.unwrap() <= 5.0 && hi.unwrap() > 5.0);
        let (lo, hi, _) = run(2.0, None, 100.0);
        assert_eq!((lo, hi), (Some(8.0), None));
        // Only alpha = 0 certified, and nothing certified.
        assert_eq!(run(8.0, Some(9.0), 0.0).0, Some(0.0));
        let (lo, hi, _) = run(8.0, Some(9.0), -1.0);
        assert_eq!((lo, hi), (None, Some(0.0)));
    }
}
