//! Linearizations of a natural system about a rest point, for pole maps: the plant
//! alone (open loop) and the plant under a [`ControlLaw`] (closed loop).
//!
//! With the state `x = (q, qd)` the plant under a generalized force `w` is
//!
//! ```text
//! xdot = f(x) = (qd, M(q)^-1 (w - C(q, qd) qd - g(q)))          docs/models.md 1
//! ```
//!
//! - **Open loop**: `w = g(q0)` held constant, the force that keeps the plant at rest at
//!   `q0` (zero for a tendon rig, which has no gravity). The linearization about
//!   `(q0, 0)` is `A = [[0, I], [-M(q0)^-1 dg/dq(q0), 0]]` (the Coriolis term is
//!   quadratic in `qd`, so it drops out at rest).
//! - **Closed loop**: `w = w(q, qd, r)` of the law with its reference held at the rest
//!   point `r` (`q_d = q0` or, for a task-space law, `y_d = y(q0)`; zero rates). For
//!   computed torque the closed loop is `edd + k_v edot + k_p e = 0` exactly
//!   ([K87 6], [Y97 (3.3)]), so the poles are the roots of `s^2 + k_v s + k_p`, each
//!   `nq` times.
//!
//! Both Jacobians are taken by central differences of `f` (steps
//! `h_j = 1e-6 max(1, |x_j|)`; the truncation error is `O(h^2 |f'''|)`, far below the
//! pole maps' resolution), so that every law, present and future, gets its poles from
//! its own `wrench` without a hand-derived Jacobian. The closed loop assumes the
//! actuators produce `w` exactly (for a tendon rig: an allocation inside its bounds).
//!
//! # References
//! docs/models.md 1, 4.1-4.3, 5.7; [K87] 6; [Y97] (3.3); H. Khalil, *Nonlinear Systems*, 3rd
//! ed., Prentice Hall 2002, Theorem 4.7 (Lyapunov's indirect method: the rest point is
//! exponentially stable when every eigenvalue of the linearization has a negative real
//! part).

use agon_plant::NaturalSystem;
use nalgebra::{DMatrix, DVector};

use crate::error::{Result, SynthError};
use crate::laws::{ControlLaw, LawInput, LawWorkspace};
use crate::reference::ReferencePoint;

/// Relative step of the central differences.
const STEP: f64 = 1e-6;

/// The open loop's `A` (`2 nq x 2 nq`) about the rest point `(q0, 0)`, with
/// `w = g(q0)` held (see the module documentation).
///
/// # Errors
/// The model's errors for a configuration it refuses (`q0` or a point `1e-6` away).
pub fn open_loop_matrix(sys: &dyn NaturalSystem, q0: &[f64]) -> Result<DMatrix<f64>> {
    let n = sys.nq();
    check_point(n, q0)?;
    let mut data = sys.data();
    let mut g0 = DVector::zeros(n);
    sys.gravity_with(&mut data, q0, &mut g0)?;
    let w: Vec<f64> = g0.iter().copied().collect();
    let mut qdd = DVector::zeros(n);
    jacobian(n, q0, |q, qd, out| {
        sys.forward_dynamics_with(&mut data, q, qd, &w, &mut qdd)?;
        out.copy_from_slice(qdd.as_slice());
        Ok(())
    })
}

/// The closed loop's `A` (`2 nq x 2 nq`) about `(q0, 0)` under `law` with its
/// reference held at `r` (see the module documentation).
///
/// # Errors
/// The law's and the model's errors (a reference of the wrong dimension for the law's
/// space, a configuration the model refuses).
pub fn closed_loop_matrix(
    law: &dyn ControlLaw,
    sys: &dyn NaturalSystem,
    q0: &[f64],
    r: &ReferencePoint,
) -> Result<DMatrix<f64>> {
    let n = sys.nq();
    check_point(n, q0)?;
    let mut ws = LawWorkspace::for_system(sys);
    let mut data = sys.data();
    let mut w = vec![0.0; n];
    let mut qdd = DVector::zeros(n);
    jacobian(n, q0, |q, qd, out| {
        law.wrench(&LawInput { sys, q, qd, r }, &mut ws, &mut w)?;
        sys.forward_dynamics_with(&mut data, q, qd, &w, &mut qdd)?;
        out.copy_from_slice(qdd.as_slice());
        Ok(())
    })
}

/// The eigenvalues `(re, im)` of a real square matrix (faer's real Schur form), sorted
/// by real part, then imaginary part, so that a pole list reads the same every run.
///
/// # Errors
/// [`SynthError::NotSquare`]; [`SynthError::NonFinite`] for a NaN or infinite entry;
/// [`SynthError::Decomposition`] when the eigenvalue iteration fails.
pub fn poles(what: &str, a: &DMatrix<f64>) -> Result<Vec<(f64, f64)>> {
    if a.nrows() != a.ncols() {
        return Err(SynthError::NotSquare {
            what: what.to_string(),
            rows: a.nrows(),
            cols: a.ncols(),
        });
    }
    if let Some(&v) = a.iter().find(|v| !v.is_finite()) {
        return Err(SynthError::NonFinite {
            what: what.to_string(),
            value: v,
        });
    }
    let f = crate::dense::to_faer(a);
    let mut p: Vec<(f64, f64)> = crate::linalg::kernels::eigenvalues(what, f.as_ref())?
        .iter()
        .map(|z| (z.re, z.im))
        .collect();
    sort_poles(&mut p);
    Ok(p)
}

/// Sorts poles `(re, im)` by real part, then imaginary part: the order [`poles`] returns.
pub fn sort_poles(p: &mut [(f64, f64)]) {
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
}

fn check_point(n: usize, q0: &[f64]) -> Result<()> {
    if q0.len() != n {
        return Err(SynthError::DimensionMismatch {
            what: "rest point q0".into(),
            expected: format!("{n} coordinates"),
            got: format!("{}", q0.len()),
        });
    }
    if let Some(&v) = q0.iter().find(|v| !v.is_finite()) {
        return Err(SynthError::NonFinite {
            what: "rest point q0".into(),
            value: v,
        });
    }
    Ok(())
}

/// `A = d f / d x` at `(q0, 0)` for `f(x) = (qd, qdd(q, qd))`, the acceleration part by
/// central differences of `accel(q, qd, out)`.
fn jacobian(
    n: usize,
    q0: &[f64],
    mut accel: impl FnMut(&[f64], &[f64], &mut [f64]) -> Result<()>,
) -> Result<DMatrix<f64>> {
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
    }
    let (mut q, mut qd) = (q0.to_vec(), vec![0.0; n]);
    let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
    for j in 0..2 * n {
        let x0 = if j < n { q0[j] } else { 0.0 };
        let h = STEP * x0.abs().max(1.0);
        let set = |q: &mut [f64], qd: &mut [f64], v: f64| {
            if j < n {
                q[j] = v;
            } else {
                qd[j - n] = v;
            }
        };
        set(&mut q, &mut qd, x0 + h);
        accel(&q, &qd, &mut plus)?;
        set(&mut q, &mut qd, x0 - h);
        accel(&q, &qd, &mut minus)?;
        set(&mut q, &mut qd, x0);
        for i in 0..n {
            a[(n + i, j)] = (plus[i] - minus[i]) / (2.0 * h);
        }
    }
    Ok(a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::laws::LawKind;
    use crate::reference::Reference;
    use agon_plant::StiffTendonPositioner;

    /// Computed torque on the thesis rig: the poles are the roots of
    /// `s^2 + k_v s + k_p` ([K87 6], [Y97 (3.3)]), twice; with the thesis's
    /// `wn = 125.6`, `zeta = 0.707` that is `-88.80 +- 88.83 j` (wn (-zeta +- j sqrt(1 - zeta^2)), [Y97] 5.1).
    #[test]
    fn computed_torque_poles_are_the_error_dynamics_roots() {
        let rig = StiffTendonPositioner::thesis_rig();
        let gains = crate::pd_gains(125.6, 0.707).unwrap();
        let q0 = [0.02, -0.01];
        let r = Reference::SetPoint { q: q0.to_vec() };
        let law = LawKind::from_key("computed-torque")
            .unwrap()
            .build(&rig, &gains, &r)
            .unwrap();
        let a = closed_loop_matrix(law.as_ref(), &rig, &q0, &r.at(0.0)).unwrap();
        let p = poles("closed loop", &a).unwrap();
        let (re, im) = (
            -gains.kv / 2.0,
            (gains.kp - gains.kv * gains.kv / 4.0).sqrt(),
        );
        assert_eq!(p.len(), 4);
        for (k, (pr, pi)) in p.iter().enumerate() {
            let want_im = if k % 2 == 0 { -im } else { im };
            assert!((pr - re).abs() < 1e-5 * re.abs(), "{p:?}");
            assert!((pi - want_im).abs() < 1e-5 * im, "{p:?}");
        }
        assert!((re + 88.7992).abs() < 1e-3 && (im - 88.8260).abs() < 1e-3);
    }

    /// The open tendon rig (no gravity, no springs) is a double integrator per
    /// coordinate: every pole at 0 (docs/models.md 2.1).
    #[test]
    fn the_open_tendon_rig_is_a_double_integrator() {
        let rig = StiffTendonPositioner::thesis_rig();
        let a = open_loop_matrix(&rig, &[0.01, 0.03]).unwrap();
        for ((i, j), v) in a.iter().enumerate().map(|(k, v)| ((k % 4, k / 4), v)) {
            let want = if i < 2 && j == i + 2 { 1.0 } else { 0.0 };
            assert!((v - want).abs() < 1e-9, "A[{i},{j}] = {v}");
        }
        let p = poles("open loop", &a).unwrap();
        assert!(p.iter().all(|(r, i)| r.abs() < 1e-6 && i.abs() < 1e-6));
    }

    #[test]
    fn bad_points_and_matrices_are_errors() {
        let rig = StiffTendonPositioner::thesis_rig();
        assert!(open_loop_matrix(&rig, &[0.0]).is_err());
        assert!(open_loop_matrix(&rig, &[f64::NAN, 0.0]).is_err());
        assert!(poles("x", &DMatrix::zeros(2, 3)).is_err());
        assert!(poles("x", &DMatrix::from_element(2, 2, f64::INFINITY)).is_err());
    }
}
