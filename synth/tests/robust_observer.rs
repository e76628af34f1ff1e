//! The elastic rig's robust observer (docs/models.md 4.6): one constant gain with a
//! quadratic certificate over the thesis's region `|x| + |y| <= 0.06`, and the thesis's
//! nominal LQG fallback checked over the same region.

use agon_plant::ElasticTendonPositioner;
use agon_synth::elastic::{
    check_fixed_gain, design_lmi_observer, ElasticLpv, LpvPolytope, ObserverDesign,
    RobustObserverOptions, WorkspaceRegion,
};
use agon_synth::ElasticObserver;
use nalgebra::DMatrix;

fn thesis() -> (ElasticTendonPositioner, ElasticLpv, RobustObserverOptions) {
    let rig = ElasticTendonPositioner::thesis_rig();
    let lpv = ElasticLpv::new(&rig);
    let mut o = RobustObserverOptions::new(WorkspaceRegion::diamond(0.06).unwrap());
    o.check_grid = 41;
    // One solve at a fixed decay rate, at the polytope's 81 vertices. The bisection is
    // `agon observer`'s: `agon observer --method lmi --json` (grid bracket, then the
    // vertices) certifies 54.50 1/s, refuses 55.00 at the vertices and 64.63 on the grid
    // (measured 2026-12-20); 50 1/s lies inside.
    o.decay = Some(50.0);
    o.points = agon_synth::elastic::LmiPoints::Vertices;
    // Three solves at most for the fixed-gain check's decay search.
    o.search.max_solves = 3;
    (rig, lpv, o)
}

/// `lambda_max((F(q) - L H)^T P + P (F(q) - L H) + 2 alpha P)` at `q`, computed here from
/// the LPV model directly (not from the polytope the design used).
fn certificate_eigenvalue(
    lpv: &ElasticLpv,
    l: &DMatrix<f64>,
    p: &DMatrix<f64>,
    alpha: f64,
    q: [f64; 2],
) -> f64 {
    let a = lpv.f(&q).unwrap() - l * lpv.h();
    let m = a.transpose() * p + p * &a + p * (2.0 * alpha);
    ((&m + m.transpose()) * 0.5).symmetric_eigenvalues().max()
}

/// The headline: a constant L (12 x 6) with P > 0 and decay rate 50 1/s, designed at
/// the 81 polytope vertices, certified there in SI (so on the whole region, by convexity),
/// and the certificate holding at every point of a 41 x 41 grid of the region (checked
/// independently of the polytope) and at random interior points.
#[test]
fn a_constant_gain_is_certified_over_the_thesis_region() {
    let (_, lpv, o) = thesis();
    let obs = design_lmi_observer(&lpv, &o).unwrap();
    assert!(obs.certified, "status {:?}", obs.status);
    let alpha = obs.decay_rate.unwrap();
    assert!(alpha > 0.0, "decay rate {alpha}");
    let (l, p) = (&obs.l, obs.p.as_ref().unwrap());
    assert_eq!((l.nrows(), l.ncols(), p.nrows()), (12, 6, 12));
    assert_eq!(obs.vertex_margins.len(), 81);
    assert!(obs.vertex_margins.iter().all(|&m| m > 0.0));
    assert!(
        obs.grid.max_certificate_eigenvalue.unwrap() < 0.0,
        "{:?}",
        obs.grid
    );
    assert!(
        obs.grid.max_real_part < -alpha * (1.0 - 1e-6),
        "{:?}",
        obs.grid
    );
    // Random points of the region (a fixed LCG), checked from F(q) itself.
    let mut s: u64 = 7;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let region = &o.region;
    let mut checked = 0;
    while checked < 300 {
        let q = [0.06 * next(), 0.06 * next()];
        if region.contains(q) {
            assert!(
                certificate_eigenvalue(&lpv, l, p, alpha, q) < 0.0,
                "at {q:?}"
            );
            checked += 1;
        }
    }
}

/// The thesis's fallback, the LQG gain at q = 0: every frozen F(q) - L0 H on the grid is
/// stable, and whether a common quadratic certificate exists is reported either way
/// (the test asserts the report is consistent: a certified gain has a certificate that
/// holds on the grid).
#[test]
fn the_nominal_lqg_gain_is_checked_over_the_region() {
    let (rig, lpv, o) = thesis();
    let nominal = ElasticObserver::design(&rig, &ObserverDesign::thesis(4), &[0.0; 12]).unwrap();
    let check = check_fixed_gain(&lpv, nominal.gain(), &o).unwrap();
    assert!(check.grid.max_real_part < 0.0, "{:?}", check.grid);
    if check.certified {
        assert!(check.grid.max_certificate_eigenvalue.unwrap() < 0.0);
        assert!(check.decay_rate.unwrap() >= 0.0);
    } else {
        assert!(check.p.is_none() && check.decay_rate.is_none());
    }
}

/// A required decay rate above the bracket is refused as an outcome, not an error.
#[test]
fn an_unreachable_decay_rate_is_an_outcome() {
    let (_, lpv, mut o) = thesis();
    o.decay = Some(1e6);
    let obs = design_lmi_observer(&lpv, &o).unwrap();
    assert!(!obs.certified && obs.decay_rate.is_none() && obs.p.is_none());
    let poly = LpvPolytope::new(&lpv, &o.region).unwrap();
    assert_eq!(poly.vertices().len(), 81);
}
