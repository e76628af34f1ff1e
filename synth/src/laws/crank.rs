//! The crank-turning task of [TA81] section 4: the task coordinates
//! `y = (r, phi, z, phi_4)` of the [TA81] arm about a vertical crank axis, and the
//! task-space PD law that turns the crank, feeding back all coordinates or only those
//! the crank leaves free.

use std::sync::Arc;

use agon_plant::chain::Ta81TaskMap;
use agon_plant::OutputMap;
use nalgebra::{DMatrix, DVector};

use super::task_pd::{TaskDamping, TaskPd};
use crate::error::Result;

/// Cylindrical task coordinates of the [TA81] arm's hand about the vertical crank axis
/// through `(c_x, c_y)`:
///
/// ```text
/// p = (x - c_x, y - c_y),   r = |p|,   phi = theta_1 + wrap(atan2(p_y, p_x) - theta_1),
/// y = (r, phi, z, phi_4)
/// ```
///
/// with `(x, y, z, phi_4)` of [`Ta81TaskMap`]. `phi` is the hand's azimuth about the
/// crank axis, unwrapped against `theta_1` (so it is continuous over many turns; for a
/// crank on the shoulder axis, `c = 0`, it is `theta_1` while `rho > 0`). With
/// `pd = J_xy qd`, `pdd = (Jdot qd)_xy`:
///
/// ```text
/// rdot = p.pd / r,   phidot = (p x pd) / r^2
/// (Jdot qd)_r   = (pd.pd + p.pdd) / r - (p.pd)^2 / r^3
/// (Jdot qd)_phi = (p x pdd) / r^2 - 2 (p x pd)(p.pd) / r^4
/// ```
///
/// A hand on the crank axis (`r = 0`) has no azimuth; there `J` is reported non-finite
/// and a law using it fails with the model's error.
///
/// # References
/// [TA81] sec. 4 (crank turning, coordinates `(r, phi, z, phi_4)`); docs/models.md 3, 4.1.
#[derive(Debug, Clone, PartialEq)]
pub struct CrankTaskMap {
    base: Ta81TaskMap,
    center: [f64; 2],
}

impl CrankTaskMap {
    /// The map about the vertical axis through `center` (m) for the arm of `base`.
    pub fn new(base: Ta81TaskMap, center: [f64; 2]) -> Self {
        Self { base, center }
    }

    /// The crank axis `(c_x, c_y)`.
    pub fn center(&self) -> [f64; 2] {
        self.center
    }

    /// `(p_x, p_y, pd_x, pd_y, z)` from the arm's kinematics.
    fn planar(&self, q: &[f64], qd: &[f64]) -> [f64; 5] {
        let l = self.base.lengths();
        let (mut phi, mut phid) = (0.0, 0.0);
        let (mut rho, mut rhod, mut z) = (0.0, 0.0, 0.0);
        for k in 0..3 {
            phi += q[k + 1];
            phid += qd.get(k + 1).copied().unwrap_or(0.0);
            let (s, c) = f64::sin_cos(phi);
            rho += l[k] * s;
            z += l[k] * c;
            rhod += l[k] * c * phid;
        }
        let (s1, c1) = q[0].sin_cos();
        let t1d = qd.first().copied().unwrap_or(0.0);
        [
            rho * c1 - self.center[0],
            rho * s1 - self.center[1],
            rhod * c1 - rho * s1 * t1d,
            rhod * s1 + rho * c1 * t1d,
            z,
        ]
    }
}

fn check_q(q: &[f64]) -> agon_plant::Result<()> {
    if q.len() != 4 {
        return Err(agon_plant::PlantError::DimensionMismatch {
            what: "q".into(),
            expected: 4,
            got: q.len(),
        });
    }
    Ok(())
}

impl OutputMap for CrankTaskMap {
    fn ny(&self) -> usize {
        4
    }

    fn nq_out(&self) -> usize {
        4
    }

    fn output(&self, q: &[f64], y: &mut DVector<f64>) -> agon_plant::Result<()> {
        self.base.output(q, y)?;
        let [px, py, _, _, z] = self.planar(q, &[]);
        let az = py.atan2(px);
        let d = az - q[0];
        let wrapped = d.sin().atan2(d.cos());
        y[0] = px.hypot(py);
        y[1] = q[0] + wrapped;
        y[2] = z;
        Ok(())
    }

    fn jacobian(&self, q: &[f64], j: &mut DMatrix<f64>) -> agon_plant::Result<()> {
        self.base.jacobian(q, j)?;
        let [px, py, _, _, _] = self.planar(q, &[]);
        let r2 = px * px + py * py;
        let r = r2.sqrt();
        for k in 0..4 {
            let (jx, jy) = (j[(0, k)], j[(1, k)]);
            j[(0, k)] = (px * jx + py * jy) / r;
            j[(1, k)] = (px * jy - py * jx) / r2;
        }
        Ok(())
    }

    fn jacobian_dot_qd(
        &self,
        q: &[f64],
        qd: &[f64],
        out: &mut DVector<f64>,
    ) -> agon_plant::Result<()> {
        self.base.jacobian_dot_qd(q, qd, out)?;
        check_q(qd)?;
        let [px, py, vx, vy, _] = self.planar(q, qd);
        let (ax, ay) = (out[0], out[1]);
        let r2 = px * px + py * py;
        let r = r2.sqrt();
        let pv = px * vx + py * vy;
        let cross_v = px * vy - py * vx;
        let cross_a = px * ay - py * ax;
        out[0] = (vx * vx + vy * vy + px * ax + py * ay) / r - pv * pv / (r2 * r);
        out[1] = cross_a / r2 - 2.0 * cross_v * pv / (r2 * r2);
        Ok(())
    }
}

/// Which task coordinates the crank law feeds back [TA81 4].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CrankFeedback {
    /// All of `(r, phi, z, phi_4)`: the constraint holds `r`, `z`, and the law's
    /// springs on them push against it.
    All,
    /// The coordinates the crank leaves free, `(phi, phi_4)` (docs/models.md 4.1).
    Free,
    /// The crank angle `phi` alone: `phi_4` (the wrist) has neither spring nor damper.
    CrankAngleOnly,
}

impl CrankFeedback {
    /// The selection `(r, phi, z, phi_4)` of fed-back coordinates.
    pub fn mask(self) -> [bool; 4] {
        match self {
            Self::All => [true; 4],
            Self::Free => [false, true, false, true],
            Self::CrankAngleOnly => [false, true, false, false],
        }
    }
}

/// The crank-turning law of [TA81] section 4: [`TaskPd`] with task damping on the map
/// `map`, `K_p = S diag(w) S`, `K_d = S diag(qd) S`, where `S` selects the coordinates
/// of `feedback`:
///
/// ```text
/// tau = g(q) - J^T S (diag(w) e + diag(d) edot),    e = y - y_d(t),  y = (r, phi, z, phi_4)
/// ```
///
/// [TA81]'s W and Q are the stiffness and damping: `w = W`, `d = Q` (docs/experiments.md T3).
///
/// # Errors
/// As [`TaskPd::new`].
///
/// # References
/// [TA81] sec. 4, eq. (32) with the selection; docs/models.md 4.1.
pub fn crank_pd(
    map: CrankTaskMap,
    w: [f64; 4],
    d: [f64; 4],
    feedback: CrankFeedback,
) -> Result<TaskPd> {
    let m = feedback.mask();
    let pick = |v: [f64; 4]| {
        DMatrix::from_diagonal(&DVector::from_iterator(
            4,
            v.iter().zip(m).map(|(x, on)| if on { *x } else { 0.0 }),
        ))
    };
    TaskPd::new(Arc::new(map), pick(w), TaskDamping::Task(pick(d)))
}
