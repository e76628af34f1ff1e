//! `observer-certificate`: a constant observer gain `L` with its quadratic certificate
//! `P > 0`, decay rate `alpha`, for the elastic rig's LPV model (docs/models.md 2.3, 4.6):
//!
//! ```text
//! lambda_max( (F(q) - L H)^T P + P (F(q) - L H) + 2 alpha P ) < 0   for every q of the region
//! ```
//!
//! so that `V(e) = e^T P e` falls at least as fast as `exp(-2 alpha t)` along the error
//! dynamics `e' = (F(q) - L H) e` for every path of `q` inside the region (quadratic
//! stability, Boyd et al. 1994, 5.1). The sampled check evaluates it at points of the
//! region (the engine's grid or Sobol points) and, in [`ObserverCertificate::vertices`],
//! at the parameter polytope's vertices; `--certify` encloses it over boxes of the region
//! ([`ObserverCertificate`] implements [`crate::certify::Certify`]).
//!
//! The margin is `-lambda_max / lambda_max(P)`, in 1/s: how much faster than `alpha` the
//! certificate's `V` is guaranteed to fall, at least, in the units of `P`'s own scale.

use agon_synth::elastic::{certificate_lambda_max, ElasticLpv, LpvPolytope, WorkspaceRegion};
use nalgebra::DMatrix;

use super::{Eval, Property};
use crate::certify::eigen::{eigen_bounds, interval_cholesky};
use crate::certify::properties::OUTSIDE;
use crate::certify::{Certify, Enclosure};
use crate::error::{Result, VerifyError};
use crate::interval::Interval;
use crate::sampling::{Block, Domain};

/// The certificate of a constant gain over a workspace region (module documentation).
#[derive(Debug, Clone)]
pub struct ObserverCertificate {
    lpv: ElasticLpv,
    region: WorkspaceRegion,
    /// `-L H`, the constant part the gain adds to `F(q)`.
    lh: DMatrix<f64>,
    p: DMatrix<f64>,
    alpha: f64,
    p_max: f64,
    /// `F(q) = F0 + sum_j F_j theta_j(q)` (`synth::elastic::LpvPolytope`).
    f0: DMatrix<f64>,
    fj: Vec<DMatrix<f64>>,
    /// `F` at the polytope's vertices.
    vertex_f: Vec<DMatrix<f64>>,
    domain: Domain,
}

impl ObserverCertificate {
    /// The property for the gain `l` (`nx x ny`), certificate `p` (`nx x nx`, symmetric
    /// positive definite) and decay rate `alpha >= 0`, over `region`.
    ///
    /// # Errors
    /// Wrong shapes, non-finite entries, `P` not symmetric positive definite, a negative
    /// `alpha`, a region outside the workspace.
    pub fn new(
        lpv: &ElasticLpv,
        region: &WorkspaceRegion,
        l: &DMatrix<f64>,
        p: &DMatrix<f64>,
        alpha: f64,
    ) -> Result<Self> {
        let (nx, ny) = (lpv.nx(), lpv.ny());
        let bad = |what: &str, expected: String, got: String| {
            Err(VerifyError::InvalidOption {
                what: format!("observer certificate: {what}"),
                reason: format!("expected {expected}, got {got}"),
            })
        };
        if l.shape() != (nx, ny) {
            return bad(
                "L",
                format!("{nx} x {ny}"),
                format!("{} x {}", l.nrows(), l.ncols()),
            );
        }
        if p.shape() != (nx, nx) {
            return bad(
                "P",
                format!("{nx} x {nx}"),
                format!("{} x {}", p.nrows(), p.ncols()),
            );
        }
        if l.iter().chain(p.iter()).any(|v| !v.is_finite()) {
            return bad("L, P", "finite entries".into(), "NaN or infinity".into());
        }
        if !(alpha.is_finite() && alpha >= 0.0) {
            return bad(
                "decay rate",
                "a finite alpha >= 0".into(),
                alpha.to_string(),
            );
        }
        let p = (p + p.transpose()) * 0.5;
        let eig = p.clone().symmetric_eigenvalues();
        let (p_min, p_max) = eig
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        if p_min.is_nan() || p_min <= 0.0 {
            return bad(
                "P",
                "positive definite".into(),
                format!("lambda_min = {p_min:e}"),
            );
        }
        let poly = LpvPolytope::new(lpv, region)?;
        let lh = -(l * lpv.h());
        let (bx, by) = region.bounding_box();
        let q = Block::new("q", vec![bx[0], by[0]], vec![bx[1], by[1]]);
        Ok(Self {
            lpv: lpv.clone(),
            region: region.clone(),
            lh,
            p,
            alpha,
            p_max,
            f0: poly.f0().clone(),
            fj: poly.fj().to_vec(),
            vertex_f: poly.vertex_matrices(),
            domain: Domain::new(vec![q]),
        })
    }

    /// The decay rate `alpha` the certificate states.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// The region.
    pub fn region(&self) -> &WorkspaceRegion {
        &self.region
    }

    /// `lambda_max` of the certificate's matrix for a given `F`.
    fn lambda_max_of(&self, f: &DMatrix<f64>) -> f64 {
        certificate_lambda_max(&(f + &self.lh), &self.p, self.alpha)
    }

    /// `lambda_max` at every vertex of the region's parameter polytope (which contains
    /// `theta(q)` for every `q` of the region, `synth::elastic::LpvPolytope`): all
    /// negative means the certificate holds on the whole region, by convexity.
    pub fn vertices(&self) -> Vec<f64> {
        self.vertex_f
            .iter()
            .map(|f| self.lambda_max_of(f))
            .collect()
    }

    /// `lambda_max` at `q` (with `F(q)` built by the LPV model itself, independently of
    /// the polytope's decomposition).
    ///
    /// # Errors
    /// `q` outside the workspace.
    pub fn lambda_max(&self, q: [f64; 2], f: &mut DMatrix<f64>) -> Result<f64> {
        self.lpv.f_into(&q, f)?;
        Ok(self.lambda_max_of(f))
    }
}

impl Property for ObserverCertificate {
    type Workspace = DMatrix<f64>;

    fn name(&self) -> &'static str {
        "observer-certificate"
    }

    fn statement(&self) -> String {
        format!(
            "lambda_max((F(q) - L H)^T P + P (F(q) - L H) + 2 alpha P) < 0 with alpha = {} 1/s at every q of {} (quadratic stability of the observer error, docs/models.md 4.6); margin -lambda_max / lambda_max(P) in 1/s",
            self.alpha,
            self.region.name()
        )
    }

    fn domain(&self) -> &Domain {
        &self.domain
    }

    fn workspace(&self) -> DMatrix<f64> {
        DMatrix::zeros(self.lpv.nx(), self.lpv.nx())
    }

    fn evaluate(&self, x: &[f64], f: &mut DMatrix<f64>) -> Result<Eval> {
        let q = [x[0], x[1]];
        if !self.region.contains(q) {
            return Err(VerifyError::InvalidOption {
                what: format!("q = ({}, {})", q[0], q[1]),
                reason: format!("outside the region {}", self.region.name()),
            });
        }
        let lmax = self.lambda_max(q, f)?;
        Ok(Eval::new(-lmax / self.p_max, lmax))
    }
}

impl Certify for ObserverCertificate {
    fn name(&self) -> &'static str {
        "observer-certificate"
    }

    fn statement(&self) -> String {
        Property::statement(self)
    }

    fn dim(&self) -> usize {
        2
    }

    /// Over a box of `q`: each tendon direction `b_i = (p_i - q) / |p_i - q|` enclosed in
    /// interval arithmetic, the certificate's matrix `M0 + sum_j theta_j M_j` as an
    /// interval matrix, then `lambda_max` bounded by [`eigen_bounds`] or, failing that,
    /// `-M - s I` shown positive definite by interval Cholesky (so `lambda_max < -s`).
    /// A box wholly outside the region closes as outside.
    fn enclose(&self, q: &[Interval]) -> Enclosure {
        if crate::certify::RigSpec::box_outside(self.region.vertices(), q) {
            return Enclosure {
                margin: Interval::ENTIRE,
                test: OUTSIDE,
                range: None,
            };
        }
        let n = self.lpv.nx();
        // A = F0 + sum_j theta_j F_j - L H over the box, row-major, every operation in
        // interval arithmetic (outward rounding), then M = A^T P + P A + 2 alpha P.
        let mut a: Vec<Interval> = (0..n * n)
            .map(|k| Interval::point(self.f0[(k / n, k % n)]) + self.lh[(k / n, k % n)])
            .collect();
        for (i, p) in self.lpv.geometry().passage_points().iter().enumerate() {
            let dx = Interval::point(p.x) - q[0];
            let dy = Interval::point(p.y) - q[1];
            let len = (dx.sqr() + dy.sqr()).sqrt();
            for (c, t) in [dx / len, dy / len].into_iter().enumerate() {
                let fj = &self.fj[2 * i + c];
                for (k, ak) in a.iter_mut().enumerate() {
                    let v = fj[(k / n, k % n)];
                    if v != 0.0 {
                        *ak = *ak + t * v;
                    }
                }
            }
        }
        let two_alpha = Interval::point(2.0) * self.alpha;
        let mut m = vec![Interval::point(0.0); n * n];
        for i in 0..n {
            for k in i..n {
                let mut s = two_alpha * self.p[(i, k)];
                for l in 0..n {
                    s = s + a[l * n + i] * self.p[(l, k)] + a[l * n + k] * self.p[(i, l)];
                }
                m[i * n + k] = s;
                m[k * n + i] = s;
            }
        }
        let [_, lmax] = eigen_bounds(&m, n);
        let scale = 1.0 / self.p_max;
        if lmax.hi >= 0.0 {
            // -M - s I positive definite for some s > 0 proves lambda_max(M) < -s.
            let est = -lmax.lo;
            for s in [0.9 * est, 0.5 * est, 0.1 * est, 1e-3 * est] {
                if s > 0.0 {
                    let neg: Vec<Interval> = m.iter().map(|&v| -v).collect();
                    if interval_cholesky(&neg, n, Interval::point(s)) {
                        let lo = (Interval::point(s) * scale).lo;
                        return Enclosure {
                            margin: Interval::new(lo, ((-lmax) * scale).hi.max(lo)),
                            test: "interval-cholesky",
                            range: None,
                        };
                    }
                }
            }
        }
        Enclosure {
            margin: (-lmax) * scale,
            test: "eigen-bounds",
            range: None,
        }
    }
}

/// `agon verify ... --property observer-certificate` on an elastic rig: the constant gain
/// of the design (`gain`: e.g. the nominal LQG gain of a design with `observer =
/// "lqe-nominal"`; `None`: the LMI design of `synth::elastic::design_lmi_observer`) over
/// `region`, checked at the engine's sample of the region (default 10 000 Sobol points,
/// against the polytope's 81 vertices the LMI saw: well over ten times denser) and at
/// every vertex of the parameter polytope. A vertex with `lambda_max >= 0` fails the
/// property even when every sampled `q` holds (it names a member of the polytope, which
/// contains every `F(q)`); a gain without any quadratic certificate at the vertices is
/// `undecided` unless some frozen `F(q) - L H` on the check grid has an eigenvalue in the
/// closed right half plane (then it fails there: the error grows at that `q`).
///
/// # Errors
/// Bad sample options; the region or gain refused by the model.
pub fn verify_observer_certificate(
    rig: &agon_plant::ElasticTendonPositioner,
    region: &WorkspaceRegion,
    gain: Option<&DMatrix<f64>>,
    sample: &super::SampleOptions,
) -> Result<super::PropertyReport> {
    verify_observer_certificate_at(rig, region, gain, None, sample)
}

/// [`verify_observer_certificate`] with the LMI gain (`gain = None`) designed at the decay
/// rate `decay` (one LMI solve, `synth::elastic::RobustObserverOptions::decay`) instead
/// of the largest rate the LMIs certify; `decay` is not used with a given gain.
///
/// # Errors
/// As [`verify_observer_certificate`]; a `decay` that is negative or not finite.
pub fn verify_observer_certificate_at(
    rig: &agon_plant::ElasticTendonPositioner,
    region: &WorkspaceRegion,
    gain: Option<&DMatrix<f64>>,
    decay: Option<f64>,
    sample: &super::SampleOptions,
) -> Result<super::PropertyReport> {
    use agon_synth::elastic::{check_fixed_gain, design_lmi_observer, RobustObserverOptions};
    if let Some(a) = decay {
        if !(a.is_finite() && a >= 0.0) {
            return Err(VerifyError::InvalidOption {
                what: "observer decay rate".into(),
                reason: format!("expected a finite decay rate >= 0 (1/s), got {a}"),
            });
        }
    }
    let lpv = ElasticLpv::new(rig);
    let mut o = RobustObserverOptions::new(region.clone());
    o.decay = decay;
    if decay.is_some() {
        // A given rate: the grid's LMIs alone (one solve); this property then checks
        // that design's P at the polytope's vertices itself.
        o.points = agon_synth::elastic::LmiPoints::Grid(5);
    }
    let (source, obs) = match gain {
        Some(l) => ("the design's gain", check_fixed_gain(&lpv, l, &o)?),
        None => (
            "the LMI gain (synth::elastic::design_lmi_observer)",
            design_lmi_observer(&lpv, &o)?,
        ),
    };
    let mut details = serde_json::Map::new();
    details.insert("gain".into(), source.into());
    details.insert("solver_status".into(), obs.status.as_str().into());
    details.insert("max_frozen_real_part".into(), obs.grid.max_real_part.into());
    details.insert(
        "max_frozen_real_part_at".into(),
        serde_json::json!(obs.grid.max_real_part_at),
    );
    // The rate certified over the region, else the one the LMIs certified at their own
    // points (then the vertices fail and say where).
    let (Some(p), Some(alpha)) = (obs.p.as_ref(), obs.decay_rate.or(obs.lmi_decay_rate)) else {
        // No certificate: report the frozen-q evidence.
        let q = obs.grid.max_real_part_at;
        let re = obs.grid.max_real_part;
        let fails = re >= 0.0;
        let mut point = serde_json::Map::new();
        point.insert("q".into(), serde_json::json!(q));
        return Ok(super::PropertyReport {
            property: "observer-certificate".into(),
            statement: format!(
                "a constant observer gain with P > 0 and (F(q) - L H)^T P + P (F(q) - L H) + 2 alpha P < 0 at every q of {} (docs/models.md 4.6)",
                region.name()
            ),
            status: if fails { super::Status::Fails } else { super::Status::Undecided },
            samples: obs.grid.points as u64,
            skipped: 0,
            worst_value: re,
            margin: -re,
            counterexample: fails.then(|| super::Counterexample {
                point,
                margin: -re,
                value: re,
                index: None,
                component: Some("largest real part of eig(F(q) - L H)".into()),
                rechecked: true,
            }),
            bounds: serde_json::Map::new(),
            seed: sample.seed,
            sampler: crate::sampling::Sampler::Grid,
            throughput_states_per_s: f64::NAN,
            worst_index: None,
            sample_margin: None,
            drawn: obs.grid.points as u64,
            shard: (0, 1),
            reason: (!fails).then(|| format!(
                "no common quadratic certificate at the {} polytope vertices (LMI status {}); every frozen F(q) - L H on the {}-point grid is stable (largest real part {:.3e} at q = ({:.4}, {:.4}))",
                obs.vertex_margins.len(), obs.status.as_str(), obs.grid.points, re, q[0], q[1]
            )),
            details,
            map: None,
        });
    };
    let prop = ObserverCertificate::new(&lpv, region, &obs.l, p, alpha)?;
    let mut report = super::check(&prop, sample)?;
    let vertices = prop.vertices();
    let worst_vertex = vertices.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    report.details.insert("decay_rate".into(), alpha.into());
    report
        .details
        .insert("polytope_vertices".into(), vertices.len().into());
    report
        .details
        .insert("worst_vertex_eigenvalue".into(), worst_vertex.into());
    report.details.extend(details);
    if worst_vertex >= 0.0 && report.status != super::Status::Fails {
        report.status = super::Status::Fails;
        report.reason = Some(format!(
            "a vertex of the parameter polytope has lambda_max = {worst_vertex:.3e} >= 0"
        ));
    }
    Ok(report)
}

/// `agon verify --property observer-certificate --certify`: the LMI gain of
/// `synth::elastic::design_lmi_observer` over `region`, proved by the branch and bound of
/// [`crate::certify::certify`] over the region's bounding box with this property's
/// interval enclosure. `None` when the LMIs find no certificate to prove (then the
/// sampled check says why).
///
/// # Errors
/// The region or the design refused by the model.
pub fn certify_observer(
    rig: &agon_plant::ElasticTendonPositioner,
    region: &WorkspaceRegion,
    opts: &crate::certify::CertifyOptions,
) -> Result<Option<super::PropertyReport>> {
    use agon_synth::elastic::{design_lmi_observer, RobustObserverOptions};
    let lpv = ElasticLpv::new(rig);
    let obs = design_lmi_observer(&lpv, &RobustObserverOptions::new(region.clone()))?;
    // The LMIs' own rate (at their grid points): the polytope's vertices already prove
    // `decay_rate` by convexity, the branch and bound works on `F(q)` itself and may prove
    // the higher rate the loose polytope cannot.
    let (Some(p), Some(alpha)) = (obs.p.as_ref(), obs.lmi_decay_rate.or(obs.decay_rate)) else {
        return Ok(None);
    };
    let prop = ObserverCertificate::new(&lpv, region, &obs.l, p, alpha)?;
    let (bx, by) = region.bounding_box();
    let (lo, hi) = ([bx[0], by[0]], [bx[1], by[1]]);
    let o = crate::certify::certify(&prop, &lo, &hi, opts);
    let mut r = crate::certify::report::report(
        &prop,
        &o,
        &lo,
        &hi,
        "elastic tendon rig, LPV model of docs/models.md 2.3",
    );
    r.details.insert("decay_rate".into(), alpha.into());
    r.details.insert(
        "vertex_certified_decay_rate".into(),
        obs.decay_rate.map_or(serde_json::Value::Null, Into::into),
    );
    r.details
        .insert("region_shape".into(), region.name().into());
    Ok(Some(r))
}
