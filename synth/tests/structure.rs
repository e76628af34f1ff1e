//! Structural tests: ctrb / obsv shapes and ranks, the staircase rank, PBH evidence.

use agon_synth::structure::{
    controllability_rank, ctrb, is_detectable, is_detectable_discrete, is_stabilizable,
    is_stabilizable_discrete, observability_rank, obsv, pbh_controllability, Domain,
    DEFAULT_PBH_TOL,
};
use agon_synth::SynthError;
use faer::{mat, Mat};

#[test]
fn double_integrator_ctrb_obsv_shapes_and_rank() {
    let a = mat![[0.0, 1.0], [0.0, 0.0]];
    let b = mat![[0.0], [1.0]];
    let c = mat![[1.0, 0.0]];
    let w = ctrb(a.as_ref(), b.as_ref()).unwrap();
    assert_eq!((w.nrows(), w.ncols()), (2, 2));
    assert_eq!(w, mat![[0.0, 1.0], [1.0, 0.0]]);
    let o = obsv(a.as_ref(), c.as_ref()).unwrap();
    assert_eq!((o.nrows(), o.ncols()), (2, 2));
    assert_eq!(o, mat![[1.0, 0.0], [0.0, 1.0]]);
    assert_eq!(
        controllability_rank(a.as_ref(), b.as_ref(), None).unwrap(),
        2
    );
    assert_eq!(observability_rank(a.as_ref(), c.as_ref(), None).unwrap(), 2);
    // velocity sensor only: position unobservable, the double integrator not detectable
    let cv = mat![[0.0, 1.0]];
    assert_eq!(
        observability_rank(a.as_ref(), cv.as_ref(), None).unwrap(),
        1
    );
    let r = is_detectable(a.as_ref(), cv.as_ref(), DEFAULT_PBH_TOL).unwrap();
    assert!(!r.holds);
    assert!(r
        .uncontrollable_modes
        .iter()
        .all(|m| m.re.abs() < 1e-12 && m.sigma_min < 1e-12));
}

#[test]
fn multi_input_shapes() {
    let a = Mat::<f64>::identity(3, 3);
    let b = Mat::<f64>::ones(3, 2);
    let w = ctrb(a.as_ref(), b.as_ref()).unwrap();
    assert_eq!((w.nrows(), w.ncols()), (3, 6));
    let c = Mat::<f64>::ones(2, 3);
    let o = obsv(a.as_ref(), c.as_ref()).unwrap();
    assert_eq!((o.nrows(), o.ncols()), (6, 3));
    // A = I: every column of ctrb is a copy of B's span, rank 1
    assert_eq!(
        controllability_rank(a.as_ref(), b.as_ref(), None).unwrap(),
        1
    );
}

/// A known uncontrollable unstable mode: x1' = x1 is not reached by u; the other
/// block is a controllable companion pair.
#[test]
fn pbh_reports_the_uncontrollable_unstable_mode() {
    let a = mat![[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -2.0, -3.0]];
    let b = mat![[0.0], [0.0], [1.0]];
    assert_eq!(
        controllability_rank(a.as_ref(), b.as_ref(), None).unwrap(),
        2
    );
    let r = is_stabilizable(a.as_ref(), b.as_ref(), DEFAULT_PBH_TOL).unwrap();
    assert!(!r.holds);
    // only +1 is unstable (the companion block has the roots -1, -2)
    assert_eq!(r.tested.len(), 1);
    assert_eq!(r.uncontrollable_modes.len(), 1);
    let m = r.uncontrollable_modes[0];
    assert!((m.re - 1.0).abs() < 1e-12 && m.im == 0.0);
    assert!(m.sigma_min < 1e-12, "{}", m.sigma_min);
    // with u also acting on x1 the pair is stabilizable, with a clear singular value
    let b2 = mat![[1.0], [0.0], [1.0]];
    let r = is_stabilizable(a.as_ref(), b2.as_ref(), DEFAULT_PBH_TOL).unwrap();
    assert!(r.holds && r.tested[0].relative > 0.1, "{r:?}");
}

#[test]
fn pbh_complex_uncontrollable_pair_and_stable_uncontrollable_mode() {
    // an unactuated unstable oscillation 0.5 +- 2i, and an actuated stable mode
    let a = mat![[0.5, 2.0, 0.0], [-2.0, 0.5, 0.0], [0.0, 0.0, -1.0]];
    let b = mat![[0.0], [0.0], [1.0]];
    let r = is_stabilizable(a.as_ref(), b.as_ref(), DEFAULT_PBH_TOL).unwrap();
    assert!(!r.holds);
    assert_eq!(r.uncontrollable_modes.len(), 2);
    for m in &r.uncontrollable_modes {
        assert!((m.re - 0.5).abs() < 1e-12 && (m.im.abs() - 2.0).abs() < 1e-12);
    }
    // the same oscillation made stable: uncontrollable but stabilizable
    let a = mat![[-0.5, 2.0, 0.0], [-2.0, -0.5, 0.0], [0.0, 0.0, 1.0]];
    let r = is_stabilizable(a.as_ref(), b.as_ref(), DEFAULT_PBH_TOL).unwrap();
    assert!(r.holds, "{r:?}");
    assert_eq!(r.tested.len(), 1);
    assert!(r.tested[0].sigma_min > 0.1, "{r:?}");
}

#[test]
fn discrete_pbh() {
    let a = mat![[0.5, 0.0], [0.0, 1.2]];
    let b = mat![[1.0], [0.0]];
    let r = is_stabilizable_discrete(a.as_ref(), b.as_ref(), DEFAULT_PBH_TOL).unwrap();
    assert!(!r.holds);
    assert!((r.uncontrollable_modes[0].re - 1.2).abs() < 1e-12);
    // continuous-time, both modes (0.5, 1.2) are unstable; 0.5 is actuated
    let r =
        pbh_controllability(a.as_ref(), b.as_ref(), Domain::Continuous, DEFAULT_PBH_TOL).unwrap();
    assert_eq!(r.tested.len(), 2);
    assert_eq!(r.uncontrollable_modes.len(), 1);
    let c = mat![[0.0, 1.0]];
    assert!(
        is_detectable_discrete(a.as_ref(), c.as_ref(), DEFAULT_PBH_TOL)
            .unwrap()
            .holds
    );
    let c = mat![[1.0, 0.0]];
    assert!(
        !is_detectable_discrete(a.as_ref(), c.as_ref(), DEFAULT_PBH_TOL)
            .unwrap()
            .holds
    );
}

#[test]
fn structure_bad_input() {
    let a = mat![[0.0, 1.0], [0.0, 0.0]];
    let b = mat![[0.0], [1.0]];
    let ns = Mat::<f64>::zeros(2, 3);
    assert!(matches!(
        ctrb(ns.as_ref(), b.as_ref()),
        Err(SynthError::NotSquare { .. })
    ));
    let b3 = Mat::<f64>::zeros(3, 1);
    assert!(matches!(
        ctrb(a.as_ref(), b3.as_ref()),
        Err(SynthError::DimensionMismatch { .. })
    ));
    let c3 = Mat::<f64>::zeros(1, 3);
    assert!(matches!(
        obsv(a.as_ref(), c3.as_ref()),
        Err(SynthError::DimensionMismatch { .. })
    ));
    let mut bn = b.clone();
    bn[(0, 0)] = f64::NAN;
    assert!(matches!(
        ctrb(a.as_ref(), bn.as_ref()),
        Err(SynthError::NonFinite { .. })
    ));
    assert!(matches!(
        is_stabilizable(a.as_ref(), bn.as_ref(), 1e-8),
        Err(SynthError::NonFinite { .. })
    ));
    assert!(matches!(
        is_stabilizable(a.as_ref(), b.as_ref(), 0.0),
        Err(SynthError::OutOfRange { .. })
    ));
    assert!(matches!(
        controllability_rank(a.as_ref(), b.as_ref(), Some(f64::NAN)),
        Err(SynthError::OutOfRange { .. })
    ));
    assert!(matches!(
        is_detectable(a.as_ref(), c3.as_ref(), 1e-8),
        Err(SynthError::DimensionMismatch { .. })
    ));
}
