//! The certified properties: `mass-matrix` (rig and chains), `tension-positivity` /
//! `feasibility` (the rig's wrench-feasible condition for a force set) and
//! `torque-bounds` (the bias allocation's torques for a force set).

use super::chain::ChainSpec;
use super::eigen::{eigen_bounds, interval_cholesky};
use super::rig::RigSpec;
use super::{Certify, Enclosure, ForceSet};
use crate::interval::Interval;

/// The test name of a box outside the workspace (not part of the region).
pub const OUTSIDE: &str = "outside-workspace";

/// The enclosure of a box that lies wholly outside the workspace polygon `hull`: no
/// model there, so the box leaves the region (closed by the `outside-workspace` test).
fn outside(hull: &[[f64; 2]], q: &[Interval]) -> Option<Enclosure> {
    RigSpec::box_outside(hull, q).then_some(Enclosure {
        margin: Interval::ENTIRE,
        test: OUTSIDE,
        range: None,
    })
}

/// A model whose mass matrix can be enclosed over a box.
pub trait IntervalMass: Sync + std::fmt::Debug {
    /// Coordinates.
    fn nq(&self) -> usize;
    /// `M(q)` over the box `q`, row-major `n x n` into `m`.
    fn mass_enclosure(&self, q: &[Interval], m: &mut [Interval]);
}

impl IntervalMass for RigSpec {
    fn nq(&self) -> usize {
        2
    }
    fn mass_enclosure(&self, q: &[Interval], m: &mut [Interval]) {
        self.mass_matrix(q, m);
    }
}

impl IntervalMass for ChainSpec {
    fn nq(&self) -> usize {
        ChainSpec::nq(self)
    }
    fn mass_enclosure(&self, q: &[Interval], m: &mut [Interval]) {
        self.mass_matrix(q, m);
    }
}

/// `mass-matrix`: `lambda_min(M(q)) >= max(ratio lambda_max(M(q)), floor)` on the box;
/// margin `lambda_min - max(ratio lambda_max, floor)` (kg m^2), enclosed by
/// [`eigen_bounds`] (Weyl with a Cholesky-verified midpoint bound, and the 2 x 2
/// closed form). `M` is symmetric by construction (its upper triangle is mirrored).
#[derive(Debug)]
pub struct MassCertify<'a> {
    model: &'a dyn IntervalMass,
    /// Smallest accepted `lambda_min / lambda_max`.
    pub ratio: f64,
    /// Smallest accepted `lambda_min` (kg m^2).
    pub floor: f64,
}

impl<'a> MassCertify<'a> {
    /// The property of `model` with `lambda_min >= max(ratio lambda_max, floor)`.
    pub fn new(model: &'a dyn IntervalMass, ratio: f64, floor: f64) -> Self {
        Self {
            model,
            ratio,
            floor,
        }
    }
}

impl Certify for MassCertify<'_> {
    fn name(&self) -> &'static str {
        "mass-matrix"
    }
    fn statement(&self) -> String {
        format!(
            "M(q) positive definite with lambda_min(M) >= max({:e} lambda_max(M), {:e}) at every q of the box (docs/models.md 1)",
            self.ratio, self.floor
        )
    }
    fn dim(&self) -> usize {
        self.model.nq()
    }
    fn range_names(&self) -> Option<[&'static str; 2]> {
        Some(["lambda_min", "lambda_max"])
    }
    fn enclose(&self, q: &[Interval]) -> Enclosure {
        let n = self.model.nq();
        let mut m = vec![Interval::point(0.0); n * n];
        self.model.mass_enclosure(q, &mut m);
        let [lmin, lmax] = eigen_bounds(&m, n);
        let need = (lmax * self.ratio).max(Interval::point(self.floor));
        let margin = lmin - need;
        if margin.lo < 0.0 {
            // Every member of [M] - s I positive definite (interval Cholesky) gives
            // lambda_min > s; s from the estimate of lambda_min down to what is needed.
            let est = lmin.hi;
            for s in [0.9 * est, 0.6 * est, 0.3 * est, 0.1 * est, need.hi] {
                if s >= need.hi && interval_cholesky(&m, n, Interval::point(s)) {
                    let lo = (Interval::point(s) - Interval::point(need.hi)).lo.max(0.0);
                    return Enclosure {
                        margin: Interval::new(lo, margin.hi.max(lo)),
                        test: "interval-cholesky",
                        range: Some([Interval::new(lmin.lo.max(s), lmin.hi.max(s)), lmax]),
                    };
                }
            }
        }
        Enclosure {
            margin,
            test: if n == 2 {
                "weyl-or-2x2-closed-form"
            } else {
                "weyl"
            },
            range: Some([lmin, lmax]),
        }
    }
}

/// `tension-positivity` / `feasibility`: every force of the set is producible,
/// `F = W(q) f` with tensions `T_min,i / r <= f_i <= T_max,i / r`, at every `q` of
/// the box that lies in the workspace (margin: the zonotope facet test, N; see
/// [`RigSpec::feasibility_margin`]). Boxes outside the workspace polygon are not
/// part of the region.
#[derive(Debug)]
pub struct FeasibilityCertify<'a> {
    rig: &'a RigSpec,
    hull: Vec<[f64; 2]>,
    t_min: Vec<f64>,
    t_max: Vec<f64>,
    set: ForceSet,
    name: &'static str,
}

impl<'a> FeasibilityCertify<'a> {
    /// The property (named `name`: `tension-positivity` or `feasibility`) of `rig`,
    /// with the workspace polygon `hull` (counter-clockwise), torque bounds and the
    /// force set.
    pub fn new(
        rig: &'a RigSpec,
        hull: Vec<[f64; 2]>,
        t_min: Vec<f64>,
        t_max: Vec<f64>,
        set: ForceSet,
        name: &'static str,
    ) -> Self {
        Self {
            rig,
            hull,
            t_min,
            t_max,
            set,
            name,
        }
    }
}

impl Certify for FeasibilityCertify<'_> {
    fn name(&self) -> &'static str {
        self.name
    }
    fn statement(&self) -> String {
        "every force of the set is producible with tendon tensions T_min / r <= f_i <= T_max / r (positive when T_min > 0), at every workpiece position of the box inside the workspace: the zonotope facet test (docs/models.md 6; Bosscher et al. 2006)".into()
    }
    fn dim(&self) -> usize {
        2
    }
    fn enclose(&self, q: &[Interval]) -> Enclosure {
        if let Some(e) = outside(&self.hull, q) {
            return e;
        }
        Enclosure {
            margin: self
                .rig
                .feasibility_margin(q, &self.t_min, &self.t_max, &self.set),
            test: "zonotope-facets",
            range: None,
        }
    }
}

/// `torque-bounds` of the bias allocation `T = B^+ w + (I - B^+ B) N` [Y97 (3.6)]:
/// `T_min,i <= T_i <= T_max,i` for every force of the set at every `q` of the box
/// inside the workspace (margin N m; see [`RigSpec::bias_torque_margin`]).
#[derive(Debug)]
pub struct BiasTorqueCertify<'a> {
    rig: &'a RigSpec,
    hull: Vec<[f64; 2]>,
    t_min: Vec<f64>,
    t_max: Vec<f64>,
    bias: f64,
    set: ForceSet,
}

impl<'a> BiasTorqueCertify<'a> {
    /// The property of `rig` with bias torque `bias` (N m).
    pub fn new(
        rig: &'a RigSpec,
        hull: Vec<[f64; 2]>,
        t_min: Vec<f64>,
        t_max: Vec<f64>,
        bias: f64,
        set: ForceSet,
    ) -> Self {
        Self {
            rig,
            hull,
            t_min,
            t_max,
            bias,
            set,
        }
    }
}

impl Certify for BiasTorqueCertify<'_> {
    fn name(&self) -> &'static str {
        "torque-bounds"
    }
    fn statement(&self) -> String {
        format!(
            "every motor torque of the bias allocation T = B^+ w + (I - B^+ B) N (N = {} N m) within [T_min, T_max] for every force of the set, at every workpiece position of the box inside the workspace ([Y97 (3.6)], docs/models.md 6)",
            self.bias
        )
    }
    fn dim(&self) -> usize {
        2
    }
    fn enclose(&self, q: &[Interval]) -> Enclosure {
        if let Some(e) = outside(&self.hull, q) {
            return e;
        }
        Enclosure {
            margin: self
                .rig
                .bias_torque_margin(q, &self.t_min, &self.t_max, self.bias, &self.set),
            test: "bias-pseudoinverse",
            range: None,
        }
    }
}
