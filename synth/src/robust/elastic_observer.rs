//! The elastic rig's constant observer gain by the Riccati route (docs/models.md 4.6):
//! the Petersen-Hollot gamma-search on the structured cover of [`elastic_uncertainty`],
//! then the same checks as the LMI route's design (a grid of the region with `F(q)` from
//! the LPV model itself, and the LMI polytope's vertices).

use agon_plant::ElasticTendonPositioner;
use faer::Mat;
use nalgebra::DMatrix;

use super::elastic::{elastic_uncertainty, ElasticUncertainty};
use super::gamma::{riccati_quadratic_observer, GammaSearchOptions, RobustObserverSearch};
use crate::elastic::robust::grid_check;
use crate::elastic::{
    certificate_lambda_max, ElasticLpv, GridCheck, LpvPolytope, Tightness, WorkspaceRegion,
};
use crate::error::{Result, SynthError};
use crate::linalg::convert::{to_faer, to_nalgebra};

/// Options of [`elastic_riccati_observer`].
#[derive(Debug, Clone)]
pub struct ElasticRiccatiOptions {
    /// The region `|x| + |y| <= radius` (m) around `q0 = 0` (default 0.06, the thesis's).
    pub radius: f64,
    /// A required decay rate `alpha0 >= 0` (1/s): the route runs on `F(0) + alpha0 I`
    /// (default 0).
    pub decay: f64,
    /// `Q = q_weight I` (`nx x nx`, default 100).
    pub q_weight: f64,
    /// `R = r_weight I` (`ny x ny`, default `1e-4`).
    pub r_weight: f64,
    /// The cover's block weight `s^2` ([`elastic_uncertainty`], default 1: the two blocks
    /// balanced).
    pub block_weight: f64,
    /// Points per axis of the cover's grid ([`elastic_uncertainty`], default 401).
    pub cover_grid: usize,
    /// Points per side of the check grid over the region's bounding box (default 121,
    /// as the LMI route's).
    pub check_grid: usize,
    /// The gamma-search.
    pub search: GammaSearchOptions,
}

impl Default for ElasticRiccatiOptions {
    fn default() -> Self {
        Self {
            radius: 0.06,
            decay: 0.0,
            q_weight: 100.0,
            r_weight: 1e-4,
            block_weight: 1.0,
            cover_grid: 401,
            check_grid: 121,
            search: GammaSearchOptions::default(),
        }
    }
}

/// The outcome of [`elastic_riccati_observer`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum RiccatiObserverStatus {
    /// An admissible `gamma` gave a gain whose certificate holds in SI and agrees with the
    /// check grid.
    Certified,
    /// No scanned `gamma` is admissible; the evidence is the search's classes
    /// ([`super::GammaSearch::runs`] of [`RobustObserverSearch::dual`]).
    NoAdmissibleGamma,
    /// Some `gamma` is admissible, but the observer-form certificate re-checked on the
    /// given data does not hold, or the check grid contradicts it.
    NotCertified,
}

/// The Riccati route's observer for the elastic rig, with its evidence.
#[derive(Debug, Clone)]
pub struct ElasticRiccatiObserver {
    /// The outcome.
    pub status: RiccatiObserverStatus,
    /// The gain `L` (`nx x ny`, SI), when the search found one.
    pub l: Option<DMatrix<f64>>,
    /// Its certificate `P` (`nx x nx`, SI): `V(e) = e^T P e`.
    pub p: Option<DMatrix<f64>>,
    /// The observer-form `gamma` of the gain ([`super::RobustObserver::gamma`]).
    pub gamma: Option<f64>,
    /// The guaranteed decay rate `alpha0 + alpha` (1/s) when certified, `alpha` being the
    /// certificate's on `F(0) + alpha0 I`.
    pub decay_rate: Option<f64>,
    /// The required decay rate `alpha0` the route ran with.
    pub decay_shift: f64,
    /// The cover `F(q) - F(0) = D Delta(q) E`, `|Delta| <= 1`, over the region.
    pub cover: ElasticUncertainty,
    /// The gamma-search on the dual with every scanned `gamma`'s class and evidence.
    pub search: RobustObserverSearch,
    /// The check of `L` (and of `P` with the decay rate, when certified) on the grid.
    pub grid: Option<GridCheck>,
    /// Per vertex of the LMI route's parameter polytope ([`LpvPolytope`]), `-lambda_max`
    /// of the certificate's matrix with `P` and the decay rate (SI; empty without a
    /// certificate). The polytope is a different cover of `F(region)` from this route's
    /// norm ball, larger in some directions, so a negative margin here does not contradict
    /// the certificate.
    pub vertex_margins: Vec<f64>,
    /// How tight the polytope of [`ElasticRiccatiObserver::vertex_margins`] is.
    pub tightness: Tightness,
}

/// One constant observer gain for the elastic rig over `|x| + |y| <= c` by the Riccati
/// route: with the cover `F(q) = F(0) + D Delta(q) E`, `|Delta(q)|_2 <= 1`, of
/// [`elastic_uncertainty`] (two blocks, `q0 = 0`), [`riccati_quadratic_observer`] on
/// `(F(0) + alpha0 I, H, D, E)` with `Q = q_weight I`, `R = r_weight I` finds `gamma`,
/// `L` and `X > 0` with
///
/// ```text
/// (F(0) + alpha0 I - L H)^T X + X (F(0) + alpha0 I - L H) + gamma X D D^T X
///     + E^T E / gamma <= -2 alpha X
/// ```
///
/// and since `X D Delta E + E^T Delta^T D^T X <= gamma X D D^T X + E^T E / gamma` for
/// `|Delta| <= 1` ([PH86] Lemma 3.1),
///
/// ```text
/// (F(q) - L H)^T X + X (F(q) - L H) + 2 (alpha0 + alpha) X <= 0     for every q of the region
/// ```
///
/// (the shift `F(0) + alpha0 I` asks for the extra decay rate `alpha0`: `e(t) exp(alpha0
/// t)` obeys the shifted error equation). The gain is then checked, independently of the
/// route, on a `check_grid x check_grid` grid of the region with `F(q)` from
/// [`ElasticLpv`] ([`grid_check`]), and at the vertices of the LMI route's polytope.
///
/// # Errors
/// `radius`, `q_weight`, `r_weight` or `block_weight` not a finite number `> 0`, `decay`
/// negative or not finite, a region reaching the passage points, the search's option
/// errors.
///
/// # References
/// [PH86] I. R. Petersen, C. V. Hollot, Automatica 22(4), 397-411, 1986; [P87]
/// I. R. Petersen, Systems & Control Letters 8, 351-357, 1987 (by duality, see
/// [`riccati_quadratic_observer`]); [Y97 (4.34)-(4.45)]; docs/models.md 4.6.
pub fn elastic_riccati_observer(
    model: &ElasticTendonPositioner,
    o: &ElasticRiccatiOptions,
) -> Result<ElasticRiccatiObserver> {
    crate::error::check_positive("radius", o.radius)?;
    crate::error::check_positive("q_weight", o.q_weight)?;
    crate::error::check_positive("r_weight", o.r_weight)?;
    if !(o.decay.is_finite() && o.decay >= 0.0) {
        return Err(SynthError::OutOfRange {
            what: "decay".into(),
            expected: "a finite decay rate >= 0 (1/s)".into(),
            got: o.decay,
        });
    }
    let lpv = ElasticLpv::new(model);
    let region = WorkspaceRegion::diamond(o.radius)?;
    let poly = LpvPolytope::new(&lpv, &region)?;
    let cover = elastic_uncertainty(model, [0.0, 0.0], o.radius, o.cover_grid, o.block_weight)?;
    let (nx, ny) = (lpv.nx(), lpv.ny());
    let h = lpv.h();
    let a0 = &cover.f0 + &(Mat::<f64>::identity(nx, nx) * o.decay);
    let q = Mat::<f64>::identity(nx, nx) * o.q_weight;
    let r = Mat::<f64>::identity(ny, ny) * o.r_weight;
    let search = riccati_quadratic_observer(
        a0.as_ref(),
        to_faer(&h).as_ref(),
        cover.d.as_ref(),
        cover.e.as_ref(),
        q.as_ref(),
        r.as_ref(),
        &o.search,
    )?;
    let Some(obs) = search.observer.as_ref() else {
        let status = if search.dual.admissible.is_empty() {
            RiccatiObserverStatus::NoAdmissibleGamma
        } else {
            RiccatiObserverStatus::NotCertified
        };
        return Ok(ElasticRiccatiObserver {
            status,
            l: None,
            p: None,
            gamma: None,
            decay_rate: None,
            decay_shift: o.decay,
            cover,
            search,
            grid: None,
            vertex_margins: Vec::new(),
            tightness: poly.tightness(),
        });
    };
    let l = to_nalgebra(obs.l.as_ref());
    let p = to_nalgebra(obs.p.as_ref());
    let holds = obs.certificate.holds;
    let alpha = o.decay + obs.certificate.decay_rate;
    let cert = holds.then_some((&p, alpha));
    let grid = grid_check(&lpv, &region, o.check_grid, &l, cert)?;
    let vertex_margins: Vec<f64> = if holds {
        let lh = &l * &h;
        poly.vertex_matrices()
            .iter()
            .map(|f| -certificate_lambda_max(&(f - &lh), &p, alpha))
            .collect()
    } else {
        Vec::new()
    };
    let on_grid = grid.max_certificate_eigenvalue.is_some_and(|v| v < 0.0);
    let certified = holds && on_grid;
    Ok(ElasticRiccatiObserver {
        status: if certified {
            RiccatiObserverStatus::Certified
        } else {
            RiccatiObserverStatus::NotCertified
        },
        l: Some(l),
        p: Some(p),
        gamma: Some(obs.gamma),
        decay_rate: certified.then_some(alpha),
        decay_shift: o.decay,
        cover,
        search,
        grid: Some(grid),
        vertex_margins,
        tightness: poly.tightness(),
    })
}
