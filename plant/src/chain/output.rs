//! Output maps of a serial chain: the position of a point on the last link, and the
//! task coordinates `(x, y, z, phi_4)` of the [TA81] arm.

use nalgebra::{DMatrix, DVector, Vector3};

use super::kinematics::{frames_na, with_scratch, FrameNa};
use super::model::{JointKind, SerialChain};
use super::rnea::{forward_pass, Motion};
use crate::error::{check_finite, check_vec, PlantError, Result};
use crate::system::{check_out_mat, check_out_vec, OutputMap};

/// `h(q) = p_n(q) + R_n(q) r` (selected world components): the position of a point `r`
/// fixed in the last link's frame.
///
/// `J` column `k` is `z_k x (h - p_k)` (revolute) or `z_k` (prismatic); `Jdot qd` is
/// the point's acceleration at `qdd = 0` without gravity, from the RNEA forward pass
/// (exact).
///
/// # References
/// Spong, Hutchinson, Vidyasagar, *Robot Modeling and Control*, 2006, eq. (4.62);
/// Featherstone, *Rigid Body Dynamics Algorithms*, 2008, sec. 5.3.
#[derive(Debug, Clone, PartialEq)]
pub struct FramePointMap {
    chain: SerialChain,
    point: Vector3<f64>,
    rows: Vec<usize>,
}

impl FramePointMap {
    /// The full world position `(x, y, z)` of `point` (last-link frame).
    ///
    /// # Errors
    /// [`PlantError::NonFinite`] for a non-finite point.
    pub fn new(chain: &SerialChain, point: Vector3<f64>) -> Result<Self> {
        Self::with_rows(chain, point, &[0, 1, 2])
    }

    /// Only the world components listed in `rows` (0 = x, 1 = y, 2 = z), in that order,
    /// e.g. `&[0, 1]` for a planar arm.
    ///
    /// # Errors
    /// [`PlantError::NonFinite`]; [`PlantError::InvalidModel`] for an empty row list,
    /// a row `> 2` or a repeated row.
    pub fn with_rows(chain: &SerialChain, point: Vector3<f64>, rows: &[usize]) -> Result<Self> {
        check_finite("frame point", point.as_slice())?;
        let bad = rows.is_empty()
            || rows.iter().any(|&r| r > 2)
            || rows.iter().enumerate().any(|(i, r)| rows[..i].contains(r));
        if bad {
            return Err(PlantError::InvalidModel {
                what: "frame point map rows".into(),
                reason: format!("expected distinct indices in 0..=2, got {rows:?}"),
            });
        }
        Ok(Self {
            chain: chain.clone(),
            point,
            rows: rows.to_vec(),
        })
    }

    /// The point in the last link's frame.
    pub fn point(&self) -> Vector3<f64> {
        self.point
    }

    /// The world components it reports (0 = x, 1 = y, 2 = z), in order.
    pub fn rows(&self) -> &[usize] {
        &self.rows
    }

    fn check_q(&self, q: &[f64]) -> Result<()> {
        check_vec("q", q, self.chain.nq_internal())
    }
}

impl OutputMap for FramePointMap {
    fn ny(&self) -> usize {
        self.rows.len()
    }

    fn nq_out(&self) -> usize {
        self.chain.nq_internal()
    }

    fn output(&self, q: &[f64], y: &mut DVector<f64>) -> Result<()> {
        self.check_q(q)?;
        check_out_vec("y", y, self.rows.len())?;
        let n = q.len();
        with_scratch(n, FrameNa::zero(), |fr| {
            frames_na(&self.chain, q, fr);
            let last = &fr[n - 1];
            let h = last.p + last.r * self.point;
            for (yi, &r) in y.iter_mut().zip(&self.rows) {
                *yi = h[r];
            }
        });
        Ok(())
    }

    fn jacobian(&self, q: &[f64], j: &mut DMatrix<f64>) -> Result<()> {
        self.check_q(q)?;
        let n = q.len();
        check_out_mat("J", j, self.rows.len(), n)?;
        with_scratch(n, FrameNa::zero(), |fr| {
            frames_na(&self.chain, q, fr);
            let last = &fr[n - 1];
            let h = last.p + last.r * self.point;
            for (k, (f, d)) in fr.iter().zip(&self.chain.data).enumerate() {
                let col = match d.kind {
                    JointKind::Revolute => f.z.cross(&(h - f.p)),
                    JointKind::Prismatic => f.z,
                };
                for (i, &r) in self.rows.iter().enumerate() {
                    j[(i, k)] = col[r];
                }
            }
        });
        Ok(())
    }

    fn jacobian_dot_qd(&self, q: &[f64], qd: &[f64], out: &mut DVector<f64>) -> Result<()> {
        self.check_q(q)?;
        let n = q.len();
        check_vec("qd", qd, n)?;
        check_out_vec("Jdot qd", out, self.rows.len())?;
        with_scratch(n, Motion::zero(), |mo| {
            forward_pass(&self.chain, q, qd, None, Vector3::zeros(), mo);
            let m = &mo[n - 1];
            let r = m.frame.r * self.point;
            let a = m.a + m.alpha.cross(&r) + m.w.cross(&m.w.cross(&r));
            for (o, &row) in out.iter_mut().zip(&self.rows) {
                *o = a[row];
            }
        });
        Ok(())
    }
}

/// The task map of the [TA81] arm: `y = (x, y, z, phi_4)` with
/// `phi_k = theta_2 + ... + theta_k`, `rho = sum_k l_k sin phi_k`,
/// `z = sum_k l_k cos phi_k`, `(x, y) = rho (cos theta_1, sin theta_1)`.
///
/// `J` and `Jdot qd` are analytic: with `rho_j = sum_{k >= j} l_k cos phi_k` and
/// `zeta_j = -sum_{k >= j} l_k sin phi_k`, `dx/dtheta_j = rho_j cos theta_1`, etc.;
/// `rhodd = -sum l_k sin phi_k phid_k^2`, `zdd = -sum l_k cos phi_k phid_k^2` at `qdd = 0`.
///
/// # References
/// [TA81] Table 1 and sec. 3 (task coordinates); docs/models.md 3.
#[derive(Debug, Clone, PartialEq)]
pub struct Ta81TaskMap {
    lengths: [f64; 3],
}

impl Default for Ta81TaskMap {
    /// The [TA81] Table 1 lengths `(0.6, 0.5, 0.3)` m.
    fn default() -> Self {
        Self {
            lengths: [0.6, 0.5, 0.3],
        }
    }
}

impl Ta81TaskMap {
    /// A task map with link lengths `(l_2, l_3, l_4)` (link 1 has no length).
    ///
    /// # Errors
    /// [`PlantError::NonFinite`], [`PlantError::NonPositive`].
    pub fn new(lengths: [f64; 3]) -> Result<Self> {
        for (k, &l) in lengths.iter().enumerate() {
            crate::error::check_positive(&format!("TA81 task map l_{}", k + 2), l)?;
        }
        Ok(Self { lengths })
    }

    /// The link lengths `(l_2, l_3, l_4)`.
    pub fn lengths(&self) -> [f64; 3] {
        self.lengths
    }

    /// `(phi_k, sin phi_k, cos phi_k)` for k = 2..4.
    fn angles(q: &[f64]) -> [(f64, f64); 3] {
        let mut phi = 0.0;
        let mut out = [(0.0, 0.0); 3];
        for (o, &t) in out.iter_mut().zip(&q[1..4]) {
            phi += t;
            *o = phi.sin_cos();
        }
        out
    }
}

impl OutputMap for Ta81TaskMap {
    fn ny(&self) -> usize {
        4
    }

    fn nq_out(&self) -> usize {
        4
    }

    fn output(&self, q: &[f64], y: &mut DVector<f64>) -> Result<()> {
        check_vec("q", q, 4)?;
        check_out_vec("y", y, 4)?;
        let sc = Self::angles(q);
        let rho: f64 = self.lengths.iter().zip(&sc).map(|(l, (s, _))| l * s).sum();
        let z: f64 = self.lengths.iter().zip(&sc).map(|(l, (_, c))| l * c).sum();
        let (s1, c1) = q[0].sin_cos();
        y[0] = rho * c1;
        y[1] = rho * s1;
        y[2] = z;
        y[3] = q[1] + q[2] + q[3];
        Ok(())
    }

    fn jacobian(&self, q: &[f64], j: &mut DMatrix<f64>) -> Result<()> {
        check_vec("q", q, 4)?;
        check_out_mat("J", j, 4, 4)?;
        let sc = Self::angles(q);
        let l = &self.lengths;
        let rho: f64 = l.iter().zip(&sc).map(|(l, (s, _))| l * s).sum();
        let (s1, c1) = q[0].sin_cos();
        j.fill(0.0);
        j[(0, 0)] = -rho * s1;
        j[(1, 0)] = rho * c1;
        for col in 1..4 {
            // Joint `col` (theta_{col+1}) moves phi_k for k >= col+1.
            let mut drho = 0.0;
            let mut dz = 0.0;
            for k in (col - 1)..3 {
                drho += l[k] * sc[k].1;
                dz -= l[k] * sc[k].0;
            }
            j[(0, col)] = drho * c1;
            j[(1, col)] = drho * s1;
            j[(2, col)] = dz;
            j[(3, col)] = 1.0;
        }
        Ok(())
    }

    fn jacobian_dot_qd(&self, q: &[f64], qd: &[f64], out: &mut DVector<f64>) -> Result<()> {
        check_vec("q", q, 4)?;
        check_vec("qd", qd, 4)?;
        check_out_vec("Jdot qd", out, 4)?;
        let sc = Self::angles(q);
        let l = &self.lengths;
        let mut phid = 0.0;
        let (mut rho, mut rhod, mut rhodd, mut zdd) = (0.0, 0.0, 0.0, 0.0);
        for k in 0..3 {
            phid += qd[k + 1];
            let (s, c) = sc[k];
            rho += l[k] * s;
            rhod += l[k] * c * phid;
            rhodd -= l[k] * s * phid * phid;
            zdd -= l[k] * c * phid * phid;
        }
        let (s1, c1) = q[0].sin_cos();
        let t1d = qd[0];
        out[0] = rhodd * c1 - 2.0 * rhod * s1 * t1d - rho * c1 * t1d * t1d;
        out[1] = rhodd * s1 + 2.0 * rhod * c1 * t1d - rho * s1 * t1d * t1d;
        out[2] = zdd;
        out[3] = 0.0;
        Ok(())
    }
}
