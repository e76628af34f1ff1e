//! The elastic rows of docs/experiments.md (Y5, Y6, Y7) by `run_elastic`: the thesis
//! rig with k = 1000 N/m, the composite law with the slow gains of Y1 (wn = 125.6 rad/s,
//! zeta = 0.707), the bias allocation with N = 0.05 N m, fast gains 50 / 15, the circle
//! of radius 0.04 m at 5 rad/s, started on the circle at rest at (0.04, 0) m with the
//! allocation's pretension, 3 s at a 1e-4 s control period
//! ([`ElasticSetup::thesis`]). Settled figures are over the last revolution.

use agon_plant::sim::ControlMode;
use agon_synth::EtaRate;
use agon_verify::{run_elastic, ElasticRow, ElasticRun, ElasticSetup, VerifyError};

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
