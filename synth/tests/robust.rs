//! The Riccati route to quadratic stabilization (docs/models.md 4.6): the gamma-search of
//! `agon_synth::robust` against hand-derived ranges, a case without any admissible
//! `gamma`, sampled members, scaling invariance, bad input, and the thesis rig's
//! observer.

use agon_plant::ElasticTendonPositioner;
use agon_synth::robust::{
    elastic_delta, elastic_uncertainty, riccati_quadratic_observer,
    riccati_quadratic_stabilization, GammaClass, GammaClassKind, GammaSearch, GammaSearchOptions,
};
use agon_synth::{ElasticLpv, SynthError};
use faer::{mat, Mat, MatRef};

fn search(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    e: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
) -> GammaSearch {
    riccati_quadratic_stabilization(a, b, d, e, q, r, &GammaSearchOptions::default()).unwrap()
}

fn rel(x: f64, y: f64) -> f64 {
    (x - y).abs() / y.abs()
}

fn kinds(s: &GammaSearch) -> Vec<GammaClassKind> {
    s.runs.iter().map(|r| r.kind).collect()
}

/// Largest real part of the eigenvalues of `m`.
fn abscissa(m: MatRef<'_, f64>) -> f64 {
    m.eigenvalues()
        .unwrap()
        .iter()
        .map(|c| c.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Scalar `xd = (a + d delta e) x + b u`, `|delta| <= 1`, weights `q`, `r`. By hand: with
/// `g = b^2 / r - gamma d^2` and `c = e^2 / gamma + q` the Riccati equation is
/// `2 a p - g p^2 + c = 0`, the Hamiltonian `[[a, -g], [-c, -a]]` has eigenvalues
/// `+-sqrt(a^2 + g c)`, and the stabilizing root (closed loop `a - g p = -sqrt(a^2 + g c)`)
/// is `p = (a + sqrt(a^2 + g c)) / g` (`p = -c / (2 a)` at `g = 0`).
///
/// Case `a = -1, b = 1, r = 1, d = 2, e = 1/2, q = 1`: for `g >= 0` (`gamma <= 1/4`)
/// `p > 0` always; for `g < 0` the root is real iff `a^2 + g c > 0` and then
/// `p = (a + sqrt(.)) / g > 0` because `sqrt(.) < |a|`. The end is `a^2 + g c = 0`;
/// times `gamma`: `-d^2 q gamma^2 + (b^2 q / r - d^2 e^2 + a^2) gamma + b^2 e^2 / r = 0`,
/// i.e. `4 gamma^2 - gamma - 1/4 = 0`, `gamma* = (1 + sqrt 5) / 8`. Above it the
/// Hamiltonian eigenvalues are imaginary.
#[test]
fn scalar_stable_case_matches_the_hand_derived_range() {
    let s = search(
        mat![[-1.0]].as_ref(),
        mat![[1.0]].as_ref(),
        mat![[2.0]].as_ref(),
        mat![[0.5]].as_ref(),
        mat![[1.0]].as_ref(),
        mat![[1.0]].as_ref(),
    );
    let hand = (1.0 + 5f64.sqrt()) / 8.0;
    assert_eq!(s.admissible.len(), 1, "{:?}", s.runs);
    let iv = s.admissible[0];
    assert!(iv.lo_at_scan_limit && !iv.hi_at_scan_limit, "{iv:?}");
    assert!(rel(iv.hi, hand) < 1e-6, "hi {} vs {hand}", iv.hi);
    assert_eq!(
        kinds(&s),
        [GammaClassKind::Admissible, GammaClassKind::ImaginaryAxis]
    );
    // the evidence above gamma*: eigenvalues on the axis, +-i sqrt(-(a^2 + g c))
    let above = s.scan.iter().find(|p| p.gamma > 2.0 * hand).unwrap();
    let (g, c) = (1.0 - 4.0 * above.gamma, 0.25 / above.gamma + 1.0);
    match above.class {
        GammaClass::ImaginaryAxis { eigenvalue, .. } => {
            assert!(eigenvalue.0.abs() < 1e-9);
            assert!(rel(eigenvalue.1, (-(1.0 + g * c)).sqrt()) < 1e-9);
        }
        ref other => panic!("{other:?}"),
    }
    let des = s.design.unwrap();
    assert!(des.certificate.holds);
}

/// Case `a = 1, b = r = d = e = q = 1` (unstable): `g = 1 - gamma`, `c = 1 / gamma + 1`.
/// For `g > 0` (`gamma < 1`) `p = (1 + sqrt(1 + g c)) / g > 0`; at `g = 0` (`gamma = 1`,
/// a scan point of the default range, which is centred on `gamma0 = 1`) the equation is
/// linear, its only solution `p = -c / 2` does not stabilize (closed loop `a = 1`): the
/// stable eigenvector `[0; 1]` of the Hamiltonian has `U1 = 0`; for `g < 0` with
/// `1 + g c > 0` the stabilizing root is real but `p < 0` (numerator positive); the
/// discriminant vanishes at `1 + (1 - gamma)(1 + 1 / gamma) = 0`, i.e.
/// `gamma^2 - gamma - 1 = 0`, `gamma = (1 + sqrt 5) / 2`, and above that the eigenvalues
/// are imaginary. So: admissible `(0, 1)`, no stabilizing solution at 1, `P` indefinite
/// on `(1, 1.618...)`, axis eigenvalues beyond. The decay rate of the design is
/// `alpha = q / (2 p)` (the certificate matrix is `-Q` for the gain `-b p / (2 r)`),
/// largest where `p(gamma)` is smallest.
#[test]
fn scalar_unstable_case_has_all_three_classes_where_the_hand_analysis_puts_them() {
    let s = search(
        mat![[1.0]].as_ref(),
        mat![[1.0]].as_ref(),
        mat![[1.0]].as_ref(),
        mat![[1.0]].as_ref(),
        mat![[1.0]].as_ref(),
        mat![[1.0]].as_ref(),
    );
    assert_eq!(s.admissible.len(), 1);
    assert!(rel(s.admissible[0].hi, 1.0) < 1e-6, "{:?}", s.admissible);
    assert_eq!(
        kinds(&s),
        [
            GammaClassKind::Admissible,
            GammaClassKind::NoStabilizingSolution,
            GammaClassKind::NotPositiveDefinite,
            GammaClassKind::ImaginaryAxis
        ]
    );
    let golden = (1.0 + 5f64.sqrt()) / 2.0;
    for p in &s.scan {
        let expect = if p.gamma < 1.0 {
            GammaClassKind::Admissible
        } else if p.gamma == 1.0 {
            GammaClassKind::NoStabilizingSolution
        } else if p.gamma < golden {
            GammaClassKind::NotPositiveDefinite
        } else {
            GammaClassKind::ImaginaryAxis
        };
        assert_eq!(p.class.kind(), expect, "gamma {}", p.gamma);
    }
    let p_hand = |gamma: f64| {
        let (g, c) = (1.0 - gamma, 1.0 / gamma + 1.0);
        (1.0 + (1.0 + g * c).sqrt()) / g
    };
    let des = s.design.unwrap();
    // P of care_g and of the hand formula agree (G = 1 - gamma > 0 at the design; the
    // indefinite G of gamma > 1 is checked through the NotPositiveDefinite evidence below)
    assert!(rel(des.p[(0, 0)], p_hand(des.gamma)) < 1e-10);
    assert!(rel(des.k[(0, 0)], -p_hand(des.gamma) / 2.0) < 1e-10);
    assert!(rel(des.certificate.decay_rate, 0.5 / p_hand(des.gamma)) < 1e-9);
    // the chosen gamma maximizes q / (2 p): no scan point does better
    for g in (1..100).map(|i| f64::from(i) / 100.0) {
        assert!(des.certificate.decay_rate >= 0.5 / p_hand(g) * (1.0 - 1e-9));
    }
    // the indefinite evidence in (1, golden): care_g solved with G = 1 - gamma < 0, and
    // its P is the hand root p = (1 + sqrt(1 + g c)) / g < 0
    let mid = s
        .scan
        .iter()
        .find(|p| p.gamma > 1.1 && p.gamma < 1.5)
        .unwrap();
    match mid.class {
        GammaClass::NotPositiveDefinite { min_eig, .. } => {
            assert!(rel(min_eig, p_hand(mid.gamma)) < 1e-9, "{min_eig}");
        }
        ref other => panic!("{other:?}"),
    }
}

/// `x1' = (-1 + 2 delta) x1`, `x2' = x1 + u`: the uncertainty enters the row of `x1`,
/// which the input does not reach (`D = [2; 0]` is not in the range of `B = [0; 1]`: the
/// matching condition fails), and `delta = 1` makes `x1' = x1` unstable for any
/// feedback. No certificate can exist, so no `gamma` may be admissible; every scanned
/// `gamma` must come with evidence (axis eigenvalues or an indefinite `P`), none with an
/// undecided solver status.
#[test]
fn unmatched_uncertainty_too_large_has_no_admissible_gamma() {
    let s = search(
        mat![[-1.0, 0.0], [1.0, 0.0]].as_ref(),
        mat![[0.0], [1.0]].as_ref(),
        mat![[2.0], [0.0]].as_ref(),
        mat![[1.0, 0.0]].as_ref(),
        Mat::<f64>::identity(2, 2).as_ref(),
        mat![[1.0]].as_ref(),
    );
    assert!(s.admissible.is_empty() && s.design.is_none());
    for p in &s.scan {
        assert!(
            matches!(
                p.class.kind(),
                GammaClassKind::ImaginaryAxis | GammaClassKind::NotPositiveDefinite
            ),
            "gamma {}: {:?}",
            p.gamma,
            p.class
        );
    }
    // The uncontrolled x1 alone needs a^2 > d^2 e^2 + gamma d^2 q (the scalar analysis
    // above with b = 0): 1 > 4 + 4 gamma never holds; the x1 block of the Hamiltonian
    // then has eigenvalues +-i sqrt(3 + 4 gamma) for every gamma.
    let p = s
        .scan
        .iter()
        .find(|p| p.class.kind() == GammaClassKind::ImaginaryAxis)
        .unwrap();
    let GammaClass::ImaginaryAxis { eigenvalue, .. } = p.class else {
        unreachable!()
    };
    assert!(eigenvalue.0.abs() < 1e-6);
}

/// The matched counterpart: the same size of uncertainty in the input's row
/// (`D = 2 B`), on the double integrator. Matched uncertainty is always quadratically
/// stabilizable ([PH86] section 1: the matching conditions), and the route finds it.
/// Members `A0 + D delta E` with `delta` sampled in `[-1, 1]` (and its ends) are stable
/// with the returned gain, each with spectral abscissa at most `-alpha`, the
/// guaranteed decay rate (`V` decays at `2 alpha`, every mode at least at `alpha`).
#[test]
fn matched_uncertainty_is_stabilized_for_sampled_members() {
    let a = mat![[0.0, 1.0], [0.0, 0.0]];
    let b = mat![[0.0], [1.0]];
    let d = mat![[0.0], [2.0]];
    let e = mat![[1.0, 1.0]];
    let s = search(
        a.as_ref(),
        b.as_ref(),
        d.as_ref(),
        e.as_ref(),
        Mat::<f64>::identity(2, 2).as_ref(),
        mat![[1.0]].as_ref(),
    );
    let des = s.design.expect("matched uncertainty is stabilizable");
    assert!(des.certificate.holds && des.certificate.decay_rate > 0.0);
    let alpha = des.certificate.decay_rate;
    for i in 0..=40 {
        let delta = -1.0 + f64::from(i) / 20.0;
        let m = &a + &d * &e * delta + &b * &des.k;
        let sa = abscissa(m.as_ref());
        assert!(
            sa <= -alpha * (1.0 - 1e-9),
            "delta {delta}: {sa} vs -{alpha}"
        );
    }
}

/// A 3-state system with a full 2 x 2 `Delta`: random members with `|Delta|_2 <= 1`
/// (Gaussian-like entries scaled to norm in `(0, 1]`, a SplitMix64 stream with a fixed
/// seed), plus the extreme ones (orthogonal `Delta`, norm 1: rotations and
/// reflections at 16 angles) are stable with abscissa at most `-alpha`.
#[test]
fn random_and_extreme_members_are_stable_with_the_returned_gain() {
    let a = mat![[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -2.0, -0.5]];
    let b = mat![[0.0], [0.0], [1.0]];
    let d = mat![[0.0, 0.2], [0.3, 0.0], [1.0, 0.0]];
    let e = mat![[1.0, 0.0, 0.0], [0.0, 0.5, 0.5]];
    let s = search(
        a.as_ref(),
        b.as_ref(),
        d.as_ref(),
        e.as_ref(),
        Mat::<f64>::identity(3, 3).as_ref(),
        mat![[1.0]].as_ref(),
    );
    let des = s.design.expect("admissible");
    assert!(des.certificate.holds);
    let alpha = des.certificate.decay_rate;
    assert!(alpha > 0.0);
    let mut state = 0x5EED_u64;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut deltas: Vec<Mat<f64>> = Vec::new();
    for _ in 0..200 {
        let m = Mat::from_fn(2, 2, |_, _| 2.0 * next() - 1.0);
        let norm = m.singular_values().unwrap()[0];
        let scale = next().max(1e-3) / norm;
        deltas.push(&m * scale);
    }
    for k in 0..16 {
        let th = f64::from(k) * std::f64::consts::PI / 8.0;
        let (c, s) = (th.cos(), th.sin());
        deltas.push(mat![[c, -s], [s, c]]);
        deltas.push(mat![[c, s], [s, -c]]);
    }
    for delta in &deltas {
        let m = &a + &d * delta * &e + &b * &des.k;
        let sa = abscissa(m.as_ref());
        assert!(sa <= -alpha * (1.0 - 1e-9), "{delta:?}: {sa} vs -{alpha}");
    }
}

/// Changing the states' units (`x = T x'`, `T = diag(1e-3, 1, 1e3)`) changes neither the
/// admissible range (the Riccati equation transforms by congruence, `P' = T P T`) nor
/// the guaranteed decay rate; balancing keeps the search accurate when the entries span
/// twelve decades.
#[test]
fn admissible_range_does_not_depend_on_state_units() {
    let a = mat![[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -2.0, -0.5]];
    let b = mat![[0.0], [0.0], [1.0]];
    let d = mat![[0.0, 0.2], [0.3, 0.0], [1.0, 0.0]];
    let e = mat![[1.0, 0.0, 0.0], [0.0, 0.5, 0.5]];
    let q = Mat::<f64>::identity(3, 3);
    let r = mat![[1.0]];
    let t = [1e-3, 1.0, 1e3];
    let at = Mat::from_fn(3, 3, |i, j| a[(i, j)] * t[j] / t[i]);
    let bt = Mat::from_fn(3, 1, |i, j| b[(i, j)] / t[i]);
    let dt = Mat::from_fn(3, 2, |i, j| d[(i, j)] / t[i]);
    let et = Mat::from_fn(2, 3, |i, j| e[(i, j)] * t[j]);
    let qt = Mat::from_fn(3, 3, |i, j| q[(i, j)] * t[i] * t[j]);
    let opts = GammaSearchOptions {
        range: Some((1e-4, 1e4)),
        ..Default::default()
    };
    let s0 = riccati_quadratic_stabilization(
        a.as_ref(),
        b.as_ref(),
        d.as_ref(),
        e.as_ref(),
        q.as_ref(),
        r.as_ref(),
        &opts,
    )
    .unwrap();
    let s1 = riccati_quadratic_stabilization(
        at.as_ref(),
        bt.as_ref(),
        dt.as_ref(),
        et.as_ref(),
        qt.as_ref(),
        r.as_ref(),
        &opts,
    )
    .unwrap();
    assert_eq!(s0.admissible.len(), s1.admissible.len());
    for (i0, i1) in s0.admissible.iter().zip(&s1.admissible) {
        assert!(
            rel(i1.lo, i0.lo) < 1e-6 && rel(i1.hi, i0.hi) < 1e-6,
            "{i0:?} {i1:?}"
        );
    }
    let (d0, d1) = (s0.design.unwrap(), s1.design.unwrap());
    assert!(d1.certificate.holds);
    assert!(rel(d1.certificate.decay_rate, d0.certificate.decay_rate) < 1e-6);
}

#[test]
fn bad_input_is_an_error() {
    let a = mat![[0.0, 1.0], [0.0, 0.0]];
    let b = mat![[0.0], [1.0]];
    let d = mat![[0.0], [1.0]];
    let e = mat![[1.0, 0.0]];
    let q = Mat::<f64>::identity(2, 2);
    let r = mat![[1.0]];
    let o = GammaSearchOptions::default();
    let run = |a: MatRef<'_, f64>,
               b: MatRef<'_, f64>,
               e: MatRef<'_, f64>,
               q: MatRef<'_, f64>,
               o: &GammaSearchOptions| {
        riccati_quadratic_stabilization(a, b, d.as_ref(), e, q, r.as_ref(), o).unwrap_err()
    };
    assert!(matches!(
        run(a.as_ref(), mat![[1.0]].as_ref(), e.as_ref(), q.as_ref(), &o),
        SynthError::DimensionMismatch { .. }
    ));
    assert!(matches!(
        run(a.as_ref(), b.as_ref(), mat![[1.0]].as_ref(), q.as_ref(), &o),
        SynthError::DimensionMismatch { .. }
    ));
    let q_semi = mat![[1.0, 0.0], [0.0, 0.0]];
    assert!(matches!(
        run(a.as_ref(), b.as_ref(), e.as_ref(), q_semi.as_ref(), &o),
        SynthError::NotPositiveDefinite { .. }
    ));
    let a_nan = mat![[f64::NAN, 1.0], [0.0, 0.0]];
    assert!(matches!(
        run(a_nan.as_ref(), b.as_ref(), e.as_ref(), q.as_ref(), &o),
        SynthError::NonFinite { .. }
    ));
    let bad_range = GammaSearchOptions {
        range: Some((1.0, 0.5)),
        ..o
    };
    assert!(matches!(
        run(a.as_ref(), b.as_ref(), e.as_ref(), q.as_ref(), &bad_range),
        SynthError::OutOfRange { .. }
    ));
}

/// The region `|x| + |y| <= 0.06` of the thesis rig (docs/models.md 2.5: passage points
/// `a = 0.08` m from the origin).
const HALF_WIDTH: f64 = 0.06;

/// `F(q) = F(0) + D Delta(q) E` holds exactly at sampled points of the region, and
/// `|Delta(q)| <= 1` there, for the cover built on a coarser grid than the samples.
#[test]
fn elastic_cover_reproduces_f_and_bounds_delta() {
    let model = ElasticTendonPositioner::thesis_rig();
    let lpv = ElasticLpv::new(&model);
    let unc = elastic_uncertainty(&model, [0.0, 0.0], HALF_WIDTH, 61, 1.0).unwrap();
    // |W(q) - W(0)| at the vertex (0.06, 0): tendons 2 and 4 (towards (0, +-a)) turn by
    // atan(0.06 / 0.08); tendon 1 (towards (-a, 0)) and 3 keep their direction.
    assert!(unc.rho >= unc.grid_max && unc.grid_max > 0.0);
    for (x, y) in [
        (0.06, 0.0),
        (0.01, -0.03),
        (-0.02, 0.035),
        (0.0, -0.06),
        (0.03, 0.03),
    ] {
        let q = [x, y];
        let delta = elastic_delta(&model, [0.0, 0.0], unc.rho, q).unwrap();
        let norm = delta.singular_values().unwrap()[0];
        assert!(norm <= 1.0, "{q:?}: {norm}");
        let f = agon_synth::dense::to_faer(&lpv.f(&q).unwrap());
        let rebuilt = &unc.f0 + &unc.d * &delta * &unc.e;
        let err = (&f - &rebuilt).norm_l2() / f.norm_l2();
        assert!(err < 1e-14, "{q:?}: {err}");
    }
}

/// `lambda_max(X^-1 M)` for symmetric `M` and `X > 0`, after the congruence by
/// `diag(X_ii^-1/2)` that takes out the states' units.
fn max_generalized_eig(m: MatRef<'_, f64>, x: MatRef<'_, f64>) -> f64 {
    let n = x.nrows();
    let s: Vec<f64> = (0..n).map(|i| 1.0 / x[(i, i)].sqrt()).collect();
    let ms = Mat::from_fn(n, n, |i, j| m[(i, j)] * s[i] * s[j]);
    let xs = Mat::from_fn(n, n, |i, j| x[(i, j)] * s[i] * s[j]);
    let evd = xs.self_adjoint_eigen(faer::Side::Lower).unwrap();
    let (u, d) = (evd.U(), evd.S());
    let w = Mat::from_fn(n, n, |i, j| u[(i, j)] / d[j].sqrt());
    let c = w.transpose() * &ms * &w;
    let c = Mat::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    *c.self_adjoint_eigenvalues(faer::Side::Lower)
        .unwrap()
        .last()
        .unwrap()
}

/// The thesis problem [Y97 (4.34)-(4.45)], docs/models.md 4.6: the elastic rig's
/// observer error `e' = (F(q) - L H) e` over `|x| + |y| <= 0.06` m, with
/// `F(q) - F(0) = D Delta(q) E` from [`elastic_uncertainty`] (`rho` = the grid maximum of
/// `|W(q) - W(0)|_2` on a 401 x 401 grid plus its Lipschitz margin), the route applied
/// to the dual `(F(0)^T, H^T, E^T, D^T)` with `Q = 100 I`, `R = 1e-4 I` (SI; the state
/// balancing of the search changes the states by factors 2 to 4 only here, the spread
/// of the entries, 1e-2 to 1e4, sits in `F` itself).
///
/// Outcome 1, with the two uncertainty blocks balanced (`block_weight = 1`: the
/// `qd`-row block `dW z / m` and the `z`-row block `-k dW^T qd` each split evenly between
/// `D` and `E`): an admissible `gamma` range exists and the constant gain is certified:
/// the observer-form certificate holds in SI beyond rounding, with a small but positive
/// decay rate. Checked independently: at every point of a 41 x 41 grid of the region
/// (and its vertices) `(F(q) - L H)^T X + X (F(q) - L H) <= -2 alpha X` and the spectral
/// abscissa of `F(q) - L H` is at most `-alpha`.
///
/// Outcome 2, the thesis's failure, reproduced with the cover that ignores the
/// structure: `D = E = sqrt(k rho) I_12`, `Delta = (F(q) - F(0)) / (k rho)` (a ball of
/// radius `k rho`, about 860 1/s, around `F(0)`). Every scanned `gamma` has Hamiltonian
/// eigenvalues on the imaginary axis. This is the matching condition the thesis names
/// failing badly: for the dual, the uncertainty directions `E^T = I` should lie in the
/// range of the injection `H^T`, which holds only for the measured `q` and `z`; the
/// ball also perturbs the unmeasured `qd` and `v` rows by up to 860 1/s. In `F(q)`
/// itself `W(q)` enters the `qd` rows through the measured `z` (matched) and the `z`
/// rows through the unmeasured `qd` (not matched); keeping that structure (two blocks,
/// outcome 1) is what makes the route succeed. The natural factorizations (factors in
/// `D` or in `E`) are within a factor of about 3 of the balanced block weight
/// (`block_weight = 1 / sqrt(k m)` or `sqrt(k m)`, `sqrt(k m) = 3.2` here), where the
/// search also succeeds (with `Q = R = I` instead, weights of 1e4 and 1e-4 found no
/// admissible `gamma`).
#[test]
fn thesis_observer_by_the_riccati_route() {
    let model = ElasticTendonPositioner::thesis_rig();
    let lpv = ElasticLpv::new(&model);
    let h = agon_synth::dense::to_faer(&lpv.h());
    let q = Mat::<f64>::identity(12, 12) * 100.0;
    let r = Mat::<f64>::identity(6, 6) * 1e-4;
    let opts = GammaSearchOptions::default();
    let unc = elastic_uncertainty(&model, [0.0, 0.0], HALF_WIDTH, 401, 1.0).unwrap();
    // |W(q) - W(0)|_2 is largest at the vertices (+-0.06, 0), (0, +-0.06)
    assert!(
        unc.rho < 1.05 * unc.grid_max,
        "{} {}",
        unc.rho,
        unc.grid_max
    );
    let s = riccati_quadratic_observer(
        unc.f0.as_ref(),
        h.as_ref(),
        unc.d.as_ref(),
        unc.e.as_ref(),
        q.as_ref(),
        r.as_ref(),
        &opts,
    )
    .unwrap();
    assert_eq!(s.dual.admissible.len(), 1, "{:?}", s.dual.runs);
    let obs = s.observer.expect("balanced blocks: certified");
    assert!(obs.certificate.holds, "{:?}", obs.certificate);
    let alpha = obs.certificate.decay_rate;
    assert!(alpha > 0.0);
    let x = obs.p.as_ref();
    let n_grid = 41;
    let mut points = vec![[0.06, 0.0], [-0.06, 0.0], [0.0, 0.06], [0.0, -0.06]];
    for iu in 0..n_grid {
        for iw in 0..n_grid {
            let u = -HALF_WIDTH + 2.0 * HALF_WIDTH * f64::from(iu) / f64::from(n_grid - 1);
            let w = -HALF_WIDTH + 2.0 * HALF_WIDTH * f64::from(iw) / f64::from(n_grid - 1);
            points.push([0.5 * (u + w), 0.5 * (u - w)]);
        }
    }
    let mut worst = f64::NEG_INFINITY;
    for pt in &points {
        let f = agon_synth::dense::to_faer(&lpv.f(pt).unwrap());
        let ac = &f - &obs.l * &h;
        let xa = x * &ac;
        let m = &xa + xa.transpose();
        let rate = -0.5 * max_generalized_eig(m.as_ref(), x);
        worst = worst.max(-rate);
        assert!(rate >= alpha * (1.0 - 1e-6), "{pt:?}: {rate} < {alpha}");
        assert!(abscissa(ac.as_ref()) <= -alpha * (1.0 - 1e-6), "{pt:?}");
    }
    eprintln!(
        "thesis observer: gamma {:e}, alpha {alpha:e} 1/s, worst grid rate {:e}, rho {}, \
         scaling {:?}, evaluations {}",
        obs.gamma, -worst, unc.rho, s.dual.scaling, s.dual.evaluations
    );

    // The unstructured cover: |F(q) - F(0)|_2 = max(k, 1 / m) |dW|_2 = k |dW|_2 (the two
    // blocks sit in disjoint rows and columns), so F(q) - F(0) = D Delta E with
    // D = E = sqrt(k rho) I_12 and Delta = (F(q) - F(0)) / (k rho).
    let rho_f = model.stiffness * unc.rho;
    let full = Mat::<f64>::identity(12, 12) * rho_f.sqrt();
    let s_n = riccati_quadratic_observer(
        unc.f0.as_ref(),
        h.as_ref(),
        full.as_ref(),
        full.as_ref(),
        q.as_ref(),
        r.as_ref(),
        &opts,
    )
    .unwrap();
    assert!(s_n.dual.admissible.is_empty() && s_n.observer.is_none());
    assert_eq!(s_n.dual.runs.len(), 1, "{:?}", s_n.dual.runs);
    assert_eq!(s_n.dual.runs[0].kind, GammaClassKind::ImaginaryAxis);
}

/// [`agon_synth::robust::elastic_riccati_observer`] with a required decay rate
/// `alpha0 = 20` 1/s: the route on `F(0) + alpha0 I` (the shifted error `e exp(alpha0 t)`)
/// gives a gain whose certificate `(F(q) - L H)^T X + X (F(q) - L H) + 2 alpha X <= 0`
/// holds with `alpha >= alpha0` over the whole region. Checked here, independently of the
/// function's own 121 x 121 grid, on a 23 x 23 grid in the rotated coordinates (so off
/// that grid), with `F(q)` from the LPV model.
#[test]
fn elastic_riccati_observer_meets_a_required_decay_rate() {
    use agon_synth::robust::{
        elastic_riccati_observer, ElasticRiccatiOptions, RiccatiObserverStatus,
    };
    let model = ElasticTendonPositioner::thesis_rig();
    let o = ElasticRiccatiOptions {
        decay: 20.0,
        ..ElasticRiccatiOptions::default()
    };
    let r = elastic_riccati_observer(&model, &o).unwrap();
    assert_eq!(
        r.status,
        RiccatiObserverStatus::Certified,
        "{:?}",
        r.search.dual.runs
    );
    let alpha = r.decay_rate.unwrap();
    assert!(alpha >= 20.0, "{alpha}");
    assert_eq!(r.vertex_margins.len(), 81);
    let grid = r.grid.unwrap();
    assert!(grid.max_certificate_eigenvalue.unwrap() < 0.0);
    let (l, x) = (r.l.unwrap(), r.p.unwrap());
    let lpv = ElasticLpv::new(&model);
    let h = lpv.h();
    let n = 23;
    for iu in 0..n {
        for iw in 0..n {
            let u = -HALF_WIDTH + 2.0 * HALF_WIDTH * f64::from(iu) / f64::from(n - 1);
            let w = -HALF_WIDTH + 2.0 * HALF_WIDTH * f64::from(iw) / f64::from(n - 1);
            let q = [0.5 * (u + w), 0.5 * (u - w)];
            let a = lpv.f(&q).unwrap() - &l * &h;
            let m = a.transpose() * &x + &x * &a + &x * (2.0 * alpha);
            let lmax = ((&m + m.transpose()) * 0.5).symmetric_eigenvalues().max();
            assert!(lmax < 0.0, "{q:?}: {lmax}");
        }
    }
}

/// With `Q = R = I` and the block weight `1e4` (the qd-row block carried by `D`), the
/// structured cover finds no admissible `gamma` (as the doc comment of
/// [`thesis_observer_by_the_riccati_route`] records): an outcome with the per-`gamma`
/// evidence, not an error, and no gain. Bad options are errors naming the option.
#[test]
fn elastic_riccati_observer_without_an_admissible_gamma_and_bad_options() {
    use agon_synth::robust::{
        elastic_riccati_observer, ElasticRiccatiOptions, RiccatiObserverStatus,
    };
    let model = ElasticTendonPositioner::thesis_rig();
    let o = ElasticRiccatiOptions {
        q_weight: 1.0,
        r_weight: 1.0,
        block_weight: 1e4,
        ..ElasticRiccatiOptions::default()
    };
    let r = elastic_riccati_observer(&model, &o).unwrap();
    assert_eq!(r.status, RiccatiObserverStatus::NoAdmissibleGamma);
    assert!(r.l.is_none() && r.p.is_none() && r.grid.is_none() && r.decay_rate.is_none());
    let runs = &r.search.dual.runs;
    assert!(
        !runs.is_empty()
            && runs
                .iter()
                .all(|run| run.kind != GammaClassKind::Admissible)
    );
    assert_eq!(
        runs.iter().map(|run| run.points).sum::<usize>(),
        r.search.dual.scan.len()
    );
    for (what, bad) in [
        (
            "radius",
            ElasticRiccatiOptions {
                radius: 0.0,
                ..ElasticRiccatiOptions::default()
            },
        ),
        (
            "decay",
            ElasticRiccatiOptions {
                decay: -1.0,
                ..ElasticRiccatiOptions::default()
            },
        ),
        (
            "r_weight",
            ElasticRiccatiOptions {
                r_weight: f64::NAN,
                ..ElasticRiccatiOptions::default()
            },
        ),
    ] {
        match elastic_riccati_observer(&model, &bad) {
            Err(SynthError::OutOfRange { what: w, .. }) => assert_eq!(w, what),
            other => panic!("{what}: {other:?}"),
        }
    }
}
