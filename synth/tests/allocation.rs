//! Tests of the bounded torque allocation (`agon_synth::allocation`).

use agon_plant::{PlantError, TendonGeometry};
use agon_synth::allocation::{
    Allocation, AllocationStatus, Allocator, BoundActivity, Method, Objective, TorqueBounds,
};
use agon_synth::{BoundsError, SynthError};
use nalgebra::DMatrix;
use proptest::prelude::*;

/// Thesis rig [Y97 5.1]: a = 0.08 m, r = 0.01 m, passage points of [Y97 (2.2)-(2.5)].
const A: f64 = 0.08;
const R: f64 = 0.01;

fn rig() -> TendonGeometry {
    TendonGeometry::square(A).unwrap()
}

fn w_at(q: [f64; 2]) -> DMatrix<f64> {
    rig().structure_matrix(&q).unwrap()
}

fn wrench(wm: &DMatrix<f64>, t: &[f64]) -> [f64; 2] {
    let mut f = [0.0; 2];
    for (j, tj) in t.iter().enumerate() {
        f[0] += R * wm[(0, j)] * tj;
        f[1] += R * wm[(1, j)] * tj;
    }
    f
}

fn objective(t: &[f64], d: &[f64], t_ref: &[f64]) -> f64 {
    t.iter()
        .zip(d)
        .zip(t_ref)
        .map(|((t, d), r)| d * (t - r) * (t - r))
        .sum()
}

/// KKT check on the active set: recovers lambda by least squares from the free
/// motors' stationarity rows `D_j (T_j - Tref_j) = (rW)_j^T lambda`, then checks
/// the bound multipliers' signs and complementarity. Independent of the solver.
fn check_kkt(
    wm: &DMatrix<f64>,
    w: [f64; 2],
    a: &Allocation,
    lo: &[f64],
    hi: &[f64],
    d: &[f64],
    t_ref: &[f64],
) {
    let t = &a.torques;
    let nt = t.len();
    let f = wrench(wm, t);
    assert!(
        (f[0] - w[0]).hypot(f[1] - w[1]) <= 1e-9 * (1.0 + w[0].hypot(w[1])),
        "primal equality"
    );
    for j in 0..nt {
        assert!(t[j] >= lo[j] - 1e-12 && t[j] <= hi[j] + 1e-12, "bounds");
    }
    let g: Vec<f64> = (0..nt).map(|j| d[j] * (t[j] - t_ref[j])).collect();
    let free: Vec<usize> = (0..nt)
        .filter(|&j| a.active[j] == BoundActivity::Free)
        .collect();
    // Least squares over the free rows (all rows if fewer than 2 free).
    let rows = free.clone();
    let bmat = DMatrix::from_fn(rows.len(), 2, |i, k| R * wm[(k, rows[i])]);
    let rhs = nalgebra::DVector::from_iterator(rows.len(), rows.iter().map(|&j| g[j]));
    if free.len() < 2 {
        // The two equality rows are then met by the bound values alone; the
        // multipliers are not identifiable from the free rows (checked by the
        // null-space optimality property instead).
        return;
    }
    let lambda = bmat.svd(true, true).solve(&rhs, 1e-14).unwrap();
    let scale = 1.0 + g.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    for j in 0..nt {
        let bl = R * (wm[(0, j)] * lambda[0] + wm[(1, j)] * lambda[1]);
        // Stationarity: g_j - (rW)_j^T lambda = mu_lo - mu_hi.
        let mu = g[j] - bl;
        match a.active[j] {
            BoundActivity::Free => assert!(mu.abs() <= 1e-8 * scale, "stationarity {mu}"),
            BoundActivity::AtLower => {
                assert!(mu >= -1e-8 * scale, "dual feasibility at lower {mu}");
                assert!(
                    ((t[j] - lo[j]) * mu).abs() <= 1e-8 * scale,
                    "complementarity"
                );
            }
            BoundActivity::AtUpper => {
                assert!(-mu >= -1e-8 * scale, "dual feasibility at upper {mu}");
                assert!(
                    ((hi[j] - t[j]) * mu).abs() <= 1e-8 * scale,
                    "complementarity"
                );
            }
        }
    }
}

#[test]
fn thesis_rig_at_rest_holds_the_bias_torque() {
    // [Y97 (3.6)]: with w = 0 at q = 0 the thesis's bias N = 0.055 N m is the
    // torque on every motor; the minimum-norm QP with T_min = 0.055 gives the same.
    let mut al = Allocator::uniform(4, R, 0.055, 1.0).unwrap();
    for method in [Method::Clarabel, Method::Fast, Method::Bias { n: 0.055 }] {
        let a = al
            .allocate_with(method, &w_at([0.0, 0.0]), &[0.0, 0.0])
            .unwrap();
        assert_eq!(a.status, AllocationStatus::Ok);
        for t in &a.torques {
            assert!((t - 0.055).abs() < 1e-12, "{method:?}: {t}");
        }
        for f in &a.tensions {
            assert!((f - 5.5).abs() < 1e-10);
        }
    }
}

#[test]
fn bias_goes_negative_where_the_qp_stays_above_pretension() {
    // At q = 0, W = [[-1,0,1,0],[0,-1,0,1]]; the bias method gives
    // T_1 = N - w_x / (2 r) (B^+ = B^T / (2 r^2)). With N = 0.055 and
    // w_x = 2e-3 N m: T_1 = 0.055 - 0.1 = -0.045 < 0.
    let mut al = Allocator::uniform(4, R, 0.055, 1.0).unwrap();
    let wm = w_at([0.0, 0.0]);
    let w = [2e-3, 0.0];
    let bias = al
        .allocate_with(Method::Bias { n: 0.055 }, &wm, &w)
        .unwrap();
    assert!((bias.torques[0] + 0.045).abs() < 1e-12);
    assert_eq!(bias.bound_violations.len(), 1);
    assert_eq!(bias.bound_violations[0].motor, 0);
    let qp = al.allocate(&wm, &w).unwrap();
    assert_eq!(qp.status, AllocationStatus::Ok);
    assert!(qp.bound_violations.is_empty());
    assert!(qp.torques.iter().all(|&t| t >= 0.055 - 1e-12));
    // Minimum norm: T_1 = T_min, T_3 = T_min + w_x / r; T_2 = T_4 = T_min.
    assert!((qp.torques[0] - 0.055).abs() < 1e-12);
    assert!((qp.torques[2] - 0.255).abs() < 1e-12);
    assert_eq!(qp.active[0], BoundActivity::AtLower);
    assert_eq!(qp.active[2], BoundActivity::Free);
}

#[test]
fn bad_input_is_an_error() {
    let wm = w_at([0.0, 0.0]);
    let mut al = Allocator::uniform(4, R, 0.01, 1.0).unwrap();
    assert!(matches!(
        al.allocate(&DMatrix::zeros(2, 3), &[0.0, 0.0]),
        Err(SynthError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        al.allocate(&wm, &[0.0]),
        Err(SynthError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        al.allocate(&wm, &[f64::NAN, 0.0]),
        Err(SynthError::NonFinite { .. })
    ));
    assert!(matches!(
        Allocator::uniform(4, R, 0.5, 0.1),
        Err(SynthError::TorqueBounds(BoundsError::Crossed { motor: 0, min, max }))
            if min == 0.5 && max == 0.1
    ));
    assert!(matches!(
        Allocator::uniform(4, R, -0.1, 0.1),
        Err(SynthError::TorqueBounds(BoundsError::Negative {
            motor: 0,
            ..
        }))
    ));
    assert!(matches!(
        TorqueBounds::new(&[0.0; 3], &[1.0; 4]),
        Err(BoundsError::Length {
            expected: 3,
            got: 4,
            ..
        })
    ));
    assert!(matches!(
        Allocator::new(
            R,
            TorqueBounds::uniform(2, 0.0, 1.0).unwrap(),
            Objective::MinNorm
        ),
        Err(SynthError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        Allocator::new(
            R,
            TorqueBounds::uniform(4, 0.0, 1.0).unwrap(),
            Objective::Weighted { weights: vec![1.0, 0.0, 1.0, 1.0], reference: vec![0.0; 4] }
        ),
        Err(SynthError::OutOfRange { what, .. }) if what.contains("weight")
    ));
    assert!(matches!(
        al.allocate_at(&rig(), &[0.06, 0.06], &[0.0, 0.0]),
        Err(SynthError::Plant(PlantError::OutsideWorkspace { .. }))
    ));
    let mut three = Allocator::uniform(3, R, 0.01, 1.0).unwrap();
    assert!(matches!(
        three.allocate_with(Method::Fast, &DMatrix::from_element(2, 3, 0.5), &[0.0, 0.0]),
        Err(SynthError::DimensionMismatch { .. })
    ));
}

#[test]
fn infeasible_one_dimensional_case_reports_nearest_wrench() {
    // q = 0, T in [0.01, 0.2]: w_x = r (T_3 - T_1) is at most r (0.2 - 0.01)
    // = 1.9e-3 N m (analytic). Ask for 3e-3: nearest wrench (1.9e-3, 0),
    // T_1 at its lower and T_3 at its upper bound.
    let mut al = Allocator::uniform(4, R, 0.01, 0.2).unwrap();
    let wm = w_at([0.0, 0.0]);
    for method in [Method::Clarabel, Method::Fast] {
        let a = al.allocate_with(method, &wm, &[3e-3, 0.0]).unwrap();
        let AllocationStatus::Infeasible {
            nearest_wrench,
            nearest_torques,
            violation_norm,
        } = &a.status
        else {
            panic!("{method:?}: expected infeasible, got {:?}", a.status);
        };
        assert!(
            (nearest_wrench[0] - 1.9e-3).abs() < 1e-10,
            "{nearest_wrench:?}"
        );
        assert!(nearest_wrench[1].abs() < 1e-10);
        assert!((violation_norm - 1.1e-3).abs() < 1e-10);
        assert!((nearest_torques[0] - 0.01).abs() < 1e-8);
        assert!((nearest_torques[2] - 0.2).abs() < 1e-8);
        assert_eq!(a.active[0], BoundActivity::AtLower);
        assert_eq!(a.active[2], BoundActivity::AtUpper);
        assert!(a.bound_violations.is_empty());
    }
}

/// A configuration inside the thesis diamond with margin > 5 mm:
/// `|x| + |y| = max(|u|, |v|) (a - 0.0075)`, margin >= 0.0075 / sqrt 2 > 5 mm.
fn diamond_point(u: f64, v: f64) -> [f64; 2] {
    let s = A - 0.0075;
    [(u + v) / 2.0 * s, (u - v) / 2.0 * s]
}

/// Exact nearest point of the feasible wrench set `{r W T : lo <= T <= hi}` to
/// `w`: the set is the convex hull of the images of the box's 2^nt vertices, and
/// the distance to a convex hull equals the minimum over all segments between
/// its generating points (every segment lies in the hull, the boundary edges
/// are among them).
fn brute_nearest(wm: &DMatrix<f64>, lo: &[f64], hi: &[f64], w: [f64; 2]) -> [f64; 2] {
    let nt = lo.len();
    let pts: Vec<[f64; 2]> = (0..1usize << nt)
        .map(|mask| {
            let t: Vec<f64> = (0..nt)
                .map(|j| if mask >> j & 1 == 1 { hi[j] } else { lo[j] })
                .collect();
            wrench(wm, &t)
        })
        .collect();
    let mut best = (f64::INFINITY, [0.0; 2]);
    for a in &pts {
        for b in &pts {
            let e = [b[0] - a[0], b[1] - a[1]];
            let ee = e[0] * e[0] + e[1] * e[1];
            let s = if ee > 0.0 {
                (((w[0] - a[0]) * e[0] + (w[1] - a[1]) * e[1]) / ee).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let p = [a[0] + s * e[0], a[1] + s * e[1]];
            let d = (p[0] - w[0]).hypot(p[1] - w[1]);
            if d < best.0 {
                best = (d, p);
            }
        }
    }
    best.1
}

#[test]
fn infeasible_outside_the_direction_cone_matches_brute_force() {
    // Near the corner (a, 0) all four tendons pull roughly along -x or along
    // the edge; a large +x force with T_max = 0.05 is out of reach.
    let mut al = Allocator::uniform(4, R, 0.01, 0.05).unwrap();
    let q = [0.06, 0.005];
    let wm = w_at(q);
    let w = [2e-3, 1e-3];
    let expect = brute_nearest(&wm, &[0.01; 4], &[0.05; 4], w);
    for method in [Method::Clarabel, Method::Fast] {
        let a = al.allocate_with(method, &wm, &w).unwrap();
        let AllocationStatus::Infeasible {
            nearest_wrench,
            violation_norm,
            ..
        } = a.status
        else {
            panic!("expected infeasible, got {:?}", a.status);
        };
        assert!((nearest_wrench[0] - expect[0]).hypot(nearest_wrench[1] - expect[1]) < 1e-9);
        assert!((violation_norm - (w[0] - expect[0]).hypot(w[1] - expect[1])).abs() < 1e-9);
        assert!(
            a.active
                .iter()
                .filter(|s| **s != BoundActivity::Free)
                .count()
                >= 3
        );
    }
}

/// `(q, w, T_min, T_max, D, T_ref)`.
type Instance = ([f64; 2], [f64; 2], [f64; 4], [f64; 4], [f64; 4], [f64; 4]);

fn instance() -> impl Strategy<Value = Instance> {
    (
        (-1.0..1.0f64, -1.0..1.0f64),
        (-3e-3..3e-3f64, -3e-3..3e-3f64),
        proptest::array::uniform4(0.0..0.05f64),
        proptest::array::uniform4(0.3..1.0f64),
        proptest::array::uniform4(0.5..2.0f64),
        proptest::array::uniform4(0.0..0.5f64),
    )
        .prop_map(|((u, v), (wx, wy), lo, hi, d, tr)| {
            (diamond_point(u, v), [wx, wy], lo, hi, d, tr)
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn qp_satisfies_kkt_and_fast_path_agrees((q, w, lo, hi, d, tr) in instance()) {
        let wm = w_at(q);
        let obj = Objective::Weighted { weights: d.to_vec(), reference: tr.to_vec() };
        let mut al = Allocator::new(R, TorqueBounds::new(&lo, &hi).unwrap(), obj).unwrap();
        let a = al.allocate(&wm, &w).unwrap();
        let f = al.allocate_with(Method::Fast, &wm, &w).unwrap();
        match &a.status {
            AllocationStatus::Ok => {
                check_kkt(&wm, w, &a, &lo, &hi, &d, &tr);
                prop_assert_eq!(&f.status, &AllocationStatus::Ok);
                for j in 0..4 {
                    prop_assert!((a.torques[j] - f.torques[j]).abs() <= 1e-9,
                        "motor {}: clarabel {} fast {}", j, a.torques[j], f.torques[j]);
                }
                prop_assert!(a.residual <= 1e-9 && f.residual <= 1e-12);
            }
            AllocationStatus::Infeasible { nearest_wrench, .. } => {
                let AllocationStatus::Infeasible { nearest_wrench: fw, .. } = f.status else {
                    return Err(TestCaseError::fail(format!("fast path feasible: {:?}", f.torques)));
                };
                let expect = brute_nearest(&wm, &lo, &hi, w);
                prop_assert!((nearest_wrench[0] - expect[0]).hypot(nearest_wrench[1] - expect[1]) < 1e-9);
                prop_assert!((fw[0] - expect[0]).hypot(fw[1] - expect[1]) < 1e-9);
            }
            other => return Err(TestCaseError::fail(format!("{other:?}"))),
        }
    }

    #[test]
    fn no_feasible_null_space_direction_decreases_the_objective(
        (q, w, lo, hi, d, tr) in instance(),
        dir in (-1.0..1.0f64, -1.0..1.0f64),
    ) {
        let wm = w_at(q);
        let obj = Objective::Weighted { weights: d.to_vec(), reference: tr.to_vec() };
        let mut al = Allocator::new(R, TorqueBounds::new(&lo, &hi).unwrap(), obj).unwrap();
        let a = al.allocate_with(Method::Fast, &wm, &w).unwrap();
        prop_assume!(a.status == AllocationStatus::Ok);
        for j in 0..4 {
            prop_assert!(a.torques[j] >= lo[j] && a.torques[j] <= hi[j]);
        }
        let f = wrench(&wm, &a.torques);
        prop_assert!((f[0] - w[0]).hypot(f[1] - w[1]) <= 1e-9);
        // Null space of W from its full SVD (rows 2 and 3 of V^T).
        let svd = wm.clone().insert_rows(2, 2, 0.0).svd(true, true);
        let vt = svd.v_t.unwrap();
        let mut idx: Vec<usize> = (0..4).collect();
        idx.sort_by(|&i, &k| svd.singular_values[k].total_cmp(&svd.singular_values[i]));
        let n: Vec<f64> = (0..4).map(|j| dir.0 * vt[(idx[2], j)] + dir.1 * vt[(idx[3], j)]).collect();
        let f0 = objective(&a.torques, &d, &tr);
        for s in [1e-6, 1e-4, 1e-2] {
            let t: Vec<f64> = a.torques.iter().zip(&n).map(|(t, n)| t + s * n).collect();
            if (0..4).all(|j| t[j] >= lo[j] && t[j] <= hi[j]) {
                prop_assert!(objective(&t, &d, &tr) >= f0 - 1e-13, "step {} lowers the cost", s);
            }
        }
    }

    #[test]
    fn general_tendon_counts_satisfy_kkt(
        nt in 3usize..7,
        (u, v) in (-0.5..0.5f64, -0.5..0.5f64),
        w in (-1e-3..1e-3f64, -1e-3..1e-3f64),
    ) {
        // A regular n-gon rig of radius 0.1 m; q within half the radius of the centre.
        let pts: Vec<[f64; 2]> = (0..nt)
            .map(|i| {
                let th = std::f64::consts::TAU * i as f64 / nt as f64;
                [0.1 * th.cos(), 0.1 * th.sin()]
            })
            .collect();
        let g = TendonGeometry::new(&pts).unwrap();
        let q = [0.05 * u, 0.05 * v];
        let wm = g.structure_matrix(&q).unwrap();
        let lo = vec![0.02; nt];
        let hi = vec![0.5; nt];
        let mut al = Allocator::new(R, TorqueBounds::new(&lo, &hi).unwrap(), Objective::MinNorm).unwrap();
        let a = al.allocate_at(&g, &q, &[w.0, w.1]).unwrap();
        if a.status == AllocationStatus::Ok {
            check_kkt(&wm, [w.0, w.1], &a, &lo, &hi, &vec![1.0; nt], &vec![0.0; nt]);
        } else {
            let AllocationStatus::Infeasible { nearest_wrench, .. } = a.status else {
                return Err(TestCaseError::fail(format!("{:?}", a.status)));
            };
            let expect = brute_nearest(&wm, &lo, &hi, [w.0, w.1]);
            prop_assert!((nearest_wrench[0] - expect[0]).hypot(nearest_wrench[1] - expect[1]) < 1e-9);
        }
    }
}

/// The case of issue 7 (tension bounds [0.1, 10] N, r = 0.01 m): the interior-point
/// iterate has f1 = 0.10001694 N, 1.7e-5 N above its bound, where the exact optimum
/// (the `Fast` enumeration, and the KKT conditions checked here) has f1 = 0.1 N.
#[test]
fn clarabel_is_polished_onto_the_optimum_of_the_issue_case() {
    let q = [0.03071516, -0.02043445];
    let force = [-0.13029185, 0.39649312];
    let w = [R * R * force[0], R * R * force[1]];
    let wm = w_at(q);
    let (lo, hi) = ([R * 0.1; 4], [R * 10.0; 4]);
    let mut al =
        Allocator::new(R, TorqueBounds::new(&lo, &hi).unwrap(), Objective::MinNorm).unwrap();
    let a = al.allocate(&wm, &w).unwrap();
    let f = al.allocate_with(Method::Fast, &wm, &w).unwrap();
    assert_eq!(a.status, AllocationStatus::Ok);
    assert_eq!(f.status, AllocationStatus::Ok);
    assert!((a.tensions[0] - 0.1).abs() <= 1e-12, "{:?}", a.tensions);
    assert_eq!(a.active[0], BoundActivity::AtLower);
    assert_eq!(a.active[1], BoundActivity::AtLower);
    for j in 0..4 {
        assert!(
            (a.tensions[j] - f.tensions[j]).abs() <= 1e-9,
            "tendon {}: clarabel {} fast {}",
            j + 1,
            a.tensions[j],
            f.tensions[j]
        );
    }
    check_kkt(&wm, w, &a, &lo, &hi, &[1.0; 4], &[0.0; 4]);
}

/// SplitMix64 (Steele, Lea & Flood, OOPSLA 2014): a seeded generator for the
/// randomized comparison, so that CI always runs the same 10,000 cases.
struct SplitMix(u64);

impl SplitMix {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// Issue 7's setting: 10,000 random cases, q uniform in the thesis diamond (within
/// 1 mm of its boundary), net force uniform in the 2 N disc, tension bounds
/// [0.1, 10] N. The polished Clarabel allocation must equal the exact `Fast`
/// enumeration to 1e-9 N in every tension, with status `Ok` (a certified KKT point),
/// and both must agree on which cases are infeasible.
#[test]
fn clarabel_matches_the_exact_fast_path_on_10000_random_cases() {
    let mut rng = SplitMix(0x5EED_0007);
    let g = rig();
    let (lo, hi) = ([R * 0.1; 4], [R * 10.0; 4]);
    let mut al =
        Allocator::new(R, TorqueBounds::new(&lo, &hi).unwrap(), Objective::MinNorm).unwrap();
    let (mut a, mut f) = (Allocation::empty(), Allocation::empty());
    let (mut feasible, mut worst) = (0, 0.0_f64);
    let start = std::time::Instant::now();
    for case in 0..10_000 {
        let q = loop {
            let q = [rng.range(-A, A), rng.range(-A, A)];
            if q[0].abs() + q[1].abs() < A - 1e-3 {
                break q;
            }
        };
        let force = loop {
            let f = [rng.range(-2.0, 2.0), rng.range(-2.0, 2.0)];
            if f[0].hypot(f[1]) <= 2.0 {
                break f;
            }
        };
        let w = [R * R * force[0], R * R * force[1]];
        al.allocate_at_into(Method::Clarabel, &g, &q, &w, &mut a)
            .unwrap();
        al.allocate_at_into(Method::Fast, &g, &q, &w, &mut f)
            .unwrap();
        match (&a.status, &f.status) {
            (AllocationStatus::Ok, AllocationStatus::Ok) => {
                feasible += 1;
                for j in 0..4 {
                    let d = (a.tensions[j] - f.tensions[j]).abs();
                    worst = worst.max(d);
                    assert!(
                        d <= 1e-9,
                        "case {case}: q = {q:?}, F = {force:?}, tendon {}: clarabel {} N, fast {} N",
                        j + 1,
                        a.tensions[j],
                        f.tensions[j]
                    );
                }
            }
            (AllocationStatus::Infeasible { .. }, AllocationStatus::Infeasible { .. }) => {}
            (sa, sf) => {
                panic!("case {case}: q = {q:?}, F = {force:?}: clarabel {sa:?}, fast {sf:?}")
            }
        }
    }
    eprintln!(
        "10000 cases ({feasible} feasible) in {:.2} s, largest tension difference {worst:.2e} N",
        start.elapsed().as_secs_f64()
    );
    // Most of the disc is producible at most of the diamond: the comparison is not vacuous.
    assert!(feasible > 5_000, "{feasible} feasible cases");
}
