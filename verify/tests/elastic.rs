//! The elastic rows of docs/experiments.md (Y5, Y6, Y7) by `run_elastic`: the thesis
//! rig with k = 1000 N/m, the composite law with the slow gains of Y1 (wn = 125.6 rad/s,
//! zeta = 0.707), the bias allocation with N = 0.05 N m, fast gains 50 / 15, the circle
//! of radius 0.04 m at 5 rad/s, started on the circle at rest at (0.04, 0) m with the
//! allocation's pretension, 3 s at a 1e-4 s control period
//! ([`ElasticSetup::thesis`]). Settled figures are over the last revolution.

use agon_plant::sim::ControlMode;
use agon_synth::EtaRate;
use agon_verify::{run_elastic, ElasticRow, ElasticRun, ElasticSetup, ObserverGain, VerifyError};

fn run(row: ElasticRow, rate: EtaRate) -> ElasticRun {
    let mut s = ElasticSetup::thesis(row).unwrap();
    s.design.eta_rate = rate;
    let r = run_elastic(&s).unwrap();
    assert!(r.summary.completed, "{row:?}: {}", r.summary.end);
    r
}

/// Every run of the rows keeps its tendons taut and its motors inside the supply.
fn healthy(r: &ElasticRun) {
    let s = &r.summary;
    assert!(s.slack_events.is_empty(), "{:?}", s.slack_events);
    // The bias allocation's pretension is 3.1 to 6.9 N; the circle needs about 0.01 N of
    // net force, so a tension under 1 N would mean the loop misbehaved.
    assert!(s.min_tension.0 > 1.0, "{:?}", s.min_tension);
    assert!(s.max_voltage.0 < s.voltage_limit, "{:?}", s.max_voltage);
    assert!(s.torque_range[0] > 0.0, "{:?}", s.torque_range);
    assert_eq!(s.bound_violations, 0);
    // The certified part of the composite law's Vdot never rises above zero, and V stays
    // finite and non-negative along the run.
    assert!(s.lyapunov_vdot_max <= 0.0, "{}", s.lyapunov_vdot_max);
    assert!(s.lyapunov_range[0] >= 0.0 && s.lyapunov_range[1].is_finite());
}

/// Y5: the thesis reports the radius settling at 3.86 cm. With `zbar` solved exactly
/// and `etad` the literal rate (docs/experiments.md Y5), the composite law leaves far
/// less: measured mean radius 4.00025 cm, band +-6.3 um. The band asserted, 2e-5 m on
/// the largest radial error, is three times the measured 6.3 um and seventy times below
/// the thesis's 1.4 mm: our model does not reproduce the thesis's shrink (see
/// docs/experiments.md for why), and the test pins that finding.
#[test]
fn y5_composite_settles_on_the_circle() {
    let r = run(ElasticRow::Y5, EtaRate::Total);
    healthy(&r);
    let s = &r.summary;
    let mean = s.radius_mean.unwrap();
    assert!((mean - 0.04).abs() < 1e-5, "{mean}");
    assert!(s.radial_error_max < 2e-5, "{}", s.radial_error_max);
    // The frozen rate (etad = zd) leaves the larger orbit error of the neglected zbard:
    // measured 0.17 mm, still an order below the thesis's 1.4 mm.
    let f = run(ElasticRow::Y5, EtaRate::Frozen);
    healthy(&f);
    assert!(
        f.summary.radial_error_max > 1e-4 && f.summary.radial_error_max < 5e-4,
        "{}",
        f.summary.radial_error_max
    );
}

/// Y6: radius 3.99 cm and a fast variable that decays quickly. Ours: mean radius
/// 4.0002 cm, within 1e-4 m of R (the thesis's 3.99 cm is R to the 0.1 mm it prints);
/// `eta` falls from its 0.26 N peak to within 10 % of its settled 1.5e-3 N in 22 ms
/// (asserted: under 50 ms, a quarter of a 20 Hz period of the slow loop, and settled
/// below 2 % of the peak).
///
/// Sliding term against Y5: in its boundary layer (|s| <= delta, where the settled
/// loop runs) the term adds `alpha / delta = 200` 1/s to `k_v` and
/// `alpha lambda / delta = 1600` 1/s^2 to `k_p = 15775`, so a slowly varying disturbance
/// leaves `k_p / (k_p + 1600) = 0.91` of its error. Measured: 0.88 of Y5's largest
/// radial error (literal rate), 0.93 (frozen rate). The test asserts the ratio in
/// [0.8, 0.97] for both: the term reduces the orbit error by the amount the linear
/// analysis predicts, not by "most" of it as the thesis reports (docs/experiments.md Y6).
#[test]
fn y6_sliding_mode_term() {
    let r5 = run(ElasticRow::Y5, EtaRate::Total);
    let r6 = run(ElasticRow::Y6, EtaRate::Total);
    healthy(&r6);
    let s = &r6.summary;
    let mean = s.radius_mean.unwrap();
    assert!((mean - 0.04).abs() < 1e-4, "{mean}");
    assert!(s.eta_decay_time < 0.05, "{}", s.eta_decay_time);
    assert!(
        s.eta_settled < 0.02 * s.eta_peak,
        "{} vs {}",
        s.eta_settled,
        s.eta_peak
    );
    let ratio = s.radial_error_max / r5.summary.radial_error_max;
    assert!((0.8..0.97).contains(&ratio), "Y6 / Y5 = {ratio}");
    let f5 = run(ElasticRow::Y5, EtaRate::Frozen);
    let f6 = run(ElasticRow::Y6, EtaRate::Frozen);
    let ratio = f6.summary.radial_error_max / f5.summary.radial_error_max;
    assert!((0.8..0.97).contains(&ratio), "frozen Y6 / Y5 = {ratio}");
}

/// Y7: with the observer in the loop the law works and the radial error is a little
/// larger than Y6's. Measured 9.1 um against 5.5 um (1.65 times); asserted: larger, and
/// under three times Y6's (still 150 times below R / 100). The estimator's poles at
/// the nominal point are stable.
#[test]
fn y7_observer_in_the_loop() {
    let r6 = run(ElasticRow::Y6, EtaRate::Total);
    let r7 = run(ElasticRow::Y7, EtaRate::Total);
    healthy(&r7);
    let (e6, e7) = (r6.summary.radial_error_max, r7.summary.radial_error_max);
    assert!(e7 > e6 && e7 < 3.0 * e6, "Y7 {e7} vs Y6 {e6}");
    // After the start transient the loop runs inside the sliding term's boundary layer.
    assert!(r7.summary.lyapunov_certified_fraction > 0.9);
    let poles = r7.summary.observer_poles.as_ref().unwrap();
    assert_eq!(poles.len(), 12);
    assert!(poles.iter().all(|p| p.0 < 0.0), "{poles:?}");
}

/// The digital controller against continuous control (the comparison option): at a
/// 1e-4 s period the Y6 orbit error differs by less than 1 um (measured 5.51 against
/// 5.40 um).
#[test]
fn sampled_and_continuous_control_agree() {
    let sampled = run(ElasticRow::Y6, EtaRate::Total);
    let mut s = ElasticSetup::thesis(ElasticRow::Y6).unwrap();
    s.control = ControlMode::Continuous;
    let cont = run_elastic(&s).unwrap();
    assert!(cont.summary.completed);
    let d = (sampled.summary.radial_error_max - cont.summary.radial_error_max).abs();
    assert!(d < 1e-6, "{d}");
}

/// The record: the rig starts at rest with the allocation's pretension, and the
/// `agon simulate` columns.
#[test]
fn record_and_columns() {
    let r = run(ElasticRow::Y5, EtaRate::Total);
    let first = &r.samples[0];
    assert_eq!(first.t, 0.0);
    assert_eq!(first.q, [0.04, 0.0]);
    assert_eq!(first.tensions, r.summary.pretension);
    let cols = r.columns();
    let want: Vec<&str> = vec![
        "t", "x", "y", "xd", "yd", "T1", "T2", "T3", "T4", "f1", "f2", "f3", "f4", "V1", "V2",
        "V3", "V4",
    ];
    assert_eq!(cols, want);
    assert_eq!(r.row(0).unwrap().len(), cols.len());
    assert_eq!(r.samples.len(), 3001);
    assert!(r.row(3001).is_none());
}

/// An observer needs sampled control: continuous control is refused, naming the option.
#[test]
fn observer_under_continuous_control_is_refused() {
    let mut s = ElasticSetup::thesis(ElasticRow::Y7).unwrap();
    s.control = ControlMode::Continuous;
    let e = run_elastic(&s).unwrap_err();
    assert!(matches!(e, VerifyError::Plant(_)), "{e:?}");
    assert!(e.to_string().contains("control_period"), "{e}");
}

/// Y7 with `observer` in the loop, its velocity estimate started `e0` off.
fn y7_with(observer: &ObserverGain, e0: [f64; 2]) -> ElasticRun {
    let mut s = ElasticSetup::thesis(ElasticRow::Y7).unwrap();
    s.observer = Some(observer.clone());
    let mut err = vec![0.0; 12];
    err[2..4].copy_from_slice(&e0);
    s.observer_initial_error = err;
    let r = run_elastic(&s).unwrap();
    assert!(r.summary.completed, "{}", r.summary.end);
    r
}

/// The estimates against the truth in Y7, for the thesis's LQE gain at q = 0 and for the
/// LMI gain (one constant `L` with `P > 0` at decay rate 20 1/s over `|x| + |y| <= 0.06`,
/// the shipped designs y7-observer and y7-observer-lmi), each started with its velocity
/// estimate `e0 = (0.05, -0.03)` m/s off (a quarter of the circle's 0.2 m/s speed).
///
/// - The record: the first sample's velocity error is `|e0|`.
/// - Forgotten: the error dynamics `e' = (F(q) - L H) e` do not depend on the torques
///   (the observer is fed the applied `T`), and the LPV model is exact for this rig
///   (taut, undamped, frictionless), so the offset run's error differs from the
///   nominal run's by the decaying transient alone. For the LMI gain it is bounded by
///   `sqrt(cond P) exp(-alpha t) |e0|`: measured cond P = 4.5e4, so 9e-15 m/s at the
///   window's start (1.74 s); for the LQE gain the slowest frozen pole is -124 1/s (no
///   certificate off q = 0). Asserted: the two runs' errors agree within 1e-9 m/s over the
///   last revolution (rounding through the closed loop; measured 1e-15), and within
///   1 % of `|e0|` from 0.3 s on (measured 2.6e-3 |e0| at 0.2 s for the LMI gain, whose
///   slowest frozen pole at q = 0 is -42 1/s).
/// - The floor both runs share: what the digital observer leaves with `y`, `q` and `T`
///   held over the 1e-4 s period. Measured over the last revolution: 2.9e-4 m/s and
///   4.4e-4 N (LQE), 1.1e-3 m/s and 1.6e-3 N (LMI, whose larger gain amplifies the held
///   measurement's lag). Asserted: under 1 % of the 0.2 m/s speed, and under the 1e-2 N
///   load-cell resolution the LQE weights assume ([`agon_synth::ObserverWeights::thesis`]).
#[test]
fn y7_estimates_converge_for_both_gains() {
    use agon_synth::elastic::{design_lmi_observer, RobustObserverOptions, WorkspaceRegion};
    let lpv = agon_synth::ElasticLpv::new(&agon_plant::ElasticTendonPositioner::thesis_rig());
    let mut o = RobustObserverOptions::new(WorkspaceRegion::diamond(0.06).unwrap());
    o.decay = Some(20.0);
    let lmi = design_lmi_observer(&lpv, &o).unwrap();
    let alpha = lmi.decay_rate.expect("feasible at 20 1/s on the grid");
    let eig = lmi.p.clone().unwrap().symmetric_eigen().eigenvalues;
    let cond = eig.max() / eig.min();
    let gains = [
        (
            "lqe-nominal",
            ObserverGain::Lqe(agon_synth::ObserverDesign::thesis(4)),
            None,
        ),
        (
            "lmi",
            ObserverGain::Given {
                l: lmi.l.clone(),
                about: "lmi".into(),
                certificate: None,
            },
            Some((alpha, cond)),
        ),
    ];
    let e0 = [0.05, -0.03];
    let e0n = f64::hypot(e0[0], e0[1]);
    for (name, gain, cert) in &gains {
        let nominal = y7_with(gain, [0.0, 0.0]);
        let off = y7_with(gain, e0);
        let en = nominal.summary.estimation_error.unwrap();
        let eo = off.summary.estimation_error.unwrap();
        assert_eq!(en.velocity_initial, 0.0, "{name}");
        assert!((eo.velocity_initial - e0n).abs() < 1e-12, "{name}: {eo:?}");
        let window = off.summary.window[0];
        if let Some((alpha, cond)) = cert {
            let bound = cond.sqrt() * (-alpha * window).exp() * e0n;
            assert!(bound < 1e-12, "{name}: certified bound {bound}");
        }
        for (a, b) in off.samples.iter().zip(&nominal.samples) {
            let d = (a.estimation_error().unwrap().0 - b.estimation_error().unwrap().0).abs();
            if a.t >= window {
                assert!(d < 1e-9, "{name}: t = {} differs by {d}", a.t);
            } else if a.t >= 0.3 {
                assert!(d < 0.01 * e0n, "{name}: t = {} differs by {d}", a.t);
            }
        }
        for e in [&en, &eo] {
            assert!(e.velocity_settled < 2e-3, "{name}: {e:?}");
            assert!(e.velocity_final <= e.velocity_settled, "{name}: {e:?}");
            assert!(e.tension_settled < 1e-2, "{name}: {e:?}");
        }
        assert!(off.summary.observer.as_deref().unwrap().starts_with(name));
    }
}

/// With an observer the record carries its estimates and the table the columns
/// `vx, vy, vx_hat, vy_hat, f1_hat..f4_hat` after the unchanged tendon columns; the
/// estimated tensions start at the measured ones (the observer starts at the true state).
#[test]
fn observer_columns() {
    let r = run(ElasticRow::Y7, EtaRate::Total);
    assert!(r.has_estimates());
    let cols = r.columns();
    let want: Vec<&str> = vec![
        "t", "x", "y", "xd", "yd", "T1", "T2", "T3", "T4", "f1", "f2", "f3", "f4", "V1", "V2",
        "V3", "V4", "vx", "vy", "vx_hat", "vy_hat", "f1_hat", "f2_hat", "f3_hat", "f4_hat",
    ];
    assert_eq!(cols, want);
    let row = r.row(1500).unwrap();
    assert_eq!(row.len(), cols.len());
    let s = &r.samples[1500];
    let e = s.estimate.as_ref().unwrap();
    assert_eq!(row[17..19], s.qd);
    assert_eq!(row[19..21], e.qd);
    assert_eq!(row[21..], e.tensions[..]);
    // Every sample's estimate is the one of the controller call at its own time (the
    // 1e-3 s outputs fall on the 1e-4 s control grid).
    for s in &r.samples {
        let e = s.estimate.as_ref().unwrap();
        assert!((e.t - s.t).abs() < 1e-12, "{} vs {}", e.t, s.t);
    }
    let first = r.samples[0].estimate.as_ref().unwrap();
    for (a, b) in first.tensions.iter().zip(&r.samples[0].tensions) {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
}

/// The model properties of the elastic rig sample its whole configuration
/// `(x, y, theta_1..theta_4)` (docs/models.md 2.2): the configuration block has
/// `nq = 6` coordinates, the position cut by the workspace polygon, the motor angles
/// over one turn; each property is evaluated (it used to index past the 2-coordinate
/// block and panic) and holds, as `M = diag(m, m, J..J)` is constant, `C = 0`.
#[test]
fn the_elastic_rigs_model_properties_sample_its_whole_configuration() {
    let plant =
        agon_plant::PlantModel::TendonElastic(agon_plant::ElasticTendonPositioner::thesis_rig());
    let b = agon_verify::suite::configuration_block(&plant, None).unwrap();
    assert_eq!(b.lo.len(), 6);
    assert_eq!(b.hi.len(), 6);
    let pi = std::f64::consts::PI;
    assert_eq!(
        (b.lo[2..].to_vec(), b.hi[2..].to_vec()),
        (vec![-pi; 4], vec![pi; 4])
    );
    let o = agon_verify::SuiteOptions {
        sample: agon_verify::SampleOptions {
            samples: 200,
            ..agon_verify::SampleOptions::default()
        },
        map: Some((5, 5)),
        map_inner: 4,
        ..agon_verify::SuiteOptions::default()
    };
    let reports = agon_verify::verify_model(&plant, &o).unwrap();
    let names: Vec<&str> = reports.iter().map(|r| r.property.as_str()).collect();
    assert_eq!(names, ["mass-matrix", "skew", "identities"]);
    for r in &reports {
        assert_eq!(
            r.status,
            agon_verify::Status::Holds,
            "{}: {:?}",
            r.property,
            r.reason
        );
        assert!(
            r.samples > 50,
            "{}: {} samples inside the workspace",
            r.property,
            r.samples
        );
        let m = r.map.as_ref().unwrap();
        // 4 Sobol draws, and for mass-matrix (a function of q alone) the 2^4 corners
        // of the four motor angles' box; skew and identities also draw qd (and more),
        // above MAX_CORNER_DIMS other coordinates, so no corners.
        let corners = if r.property == "mass-matrix" { 16 } else { 0 };
        assert_eq!(
            (m.x.len(), m.y.len(), m.inner),
            (5, 5, 4 + corners),
            "{}",
            r.property
        );
    }
}
