//! The elastic-tendon planar positioner with slack [Y97 2.2].

use nalgebra::{DMatrix, DVector, Vector2};

use super::geometry::{Tendon, TendonGeometry};
use super::stiff::sign;
use super::TendonParams;
use crate::error::{
    check_finite, check_nonnegative, check_positive, check_vec, PlantError, Result,
};
use crate::system::{check_out_mat, check_out_vec, NaturalSystem, OutputMap};

/// The planar tendon positioner with elastic tendons, as a natural system in the
/// `2 + n_t` coordinates `(x, y, theta_1, ..., theta_nt)`:
///
/// ```text
/// m qdd = W(q) f,        J thetadd_i = T_i - r f_i
/// e_i = l_i(q) - l_i0 + r theta_i,   f_i = k max(e_i, 0) (+ c edot_i while taut, never < 0)
/// ```
///
/// In natural-system form `M = diag(m, m, J, ..., J)`, `C = 0`, `Mdot = 0`, and
/// `g = dV/d(q, theta)` with the tendon energy `V = sum_i k/2 max(e_i, 0)^2`, so
/// `g = (-W f_s, r f_s)` with the spring tensions `f_s = k max(e, 0)`. Motor
/// torques, tendon damping and pulley friction enter as the generalized force
/// [`ElasticTendonPositioner::generalized_force`]. A tendon with `e_i <= 0` is
/// slack and carries nothing; a simulator reports it through
/// [`ElasticTendonPositioner::extensions`] crossing zero.
///
/// Pulley friction opposes the pulley's rotation, `-alpha r sign(thetad_i)`; with
/// stiff tendons `thetad_i = -ldot_i / r` and this is [Y97 5.1]'s `alpha r sign(ldot_i)`.
///
/// # References
/// [Y97] eqs. (2.42)-(2.43); docs/models.md 2.2.
#[derive(Debug, Clone, PartialEq)]
pub struct ElasticTendonPositioner {
    /// Passage points and workspace.
    pub geometry: TendonGeometry,
    /// Physical parameters.
    pub params: TendonParams,
    /// Tendon stiffness `k` (N/m).
    pub stiffness: f64,
    /// Tendon damping `c` (N s/m) while taut; 0 for none.
    pub damping: f64,
    /// Free lengths `l_i0` (m): tendon `i` is slack while `l_i(q) + r theta_i <= l_i0`.
    free_lengths: Vec<f64>,
}

impl ElasticTendonPositioner {
    /// A rig with given free lengths.
    ///
    /// # Errors
    /// Non-physical parameters ([`TendonParams::check`], non-positive `k`,
    /// negative `c`), or `free_lengths` of the wrong length, non-finite or not positive.
    pub fn new(
        geometry: TendonGeometry,
        params: TendonParams,
        stiffness: f64,
        damping: f64,
        free_lengths: Vec<f64>,
    ) -> Result<Self> {
        params.check()?;
        check_positive("tendon_stiffness (k)", stiffness)?;
        check_nonnegative("tendon_damping (c)", damping)?;
        check_vec("free_lengths", &free_lengths, geometry.n_tendons())?;
        for (i, &l0) in free_lengths.iter().enumerate() {
            check_positive(&format!("free length of tendon {}", i + 1), l0)?;
        }
        Ok(Self {
            geometry,
            params,
            stiffness,
            damping,
            free_lengths,
        })
    }

    /// A rig whose free lengths make it rest in static equilibrium at the
    /// workpiece position `q0` (pulley angles 0) with tensions `pretension`:
    /// `l_i0 = l_i(q0) - f_i / k`, so that `e_i = f_i / k` there (docs/models.md 2.2).
    ///
    /// # Errors
    /// As [`ElasticTendonPositioner::new`]; [`PlantError::OutsideWorkspace`] for
    /// `q0`; [`PlantError::InvalidModel`] when a pretension is not positive or the
    /// tensions do not balance (`|W(q0) f| > 1e-9 |f|`), since the rig would then not be at rest.
    pub fn with_pretension(
        geometry: TendonGeometry,
        params: TendonParams,
        stiffness: f64,
        damping: f64,
        q0: &[f64],
        pretension: &[f64],
    ) -> Result<Self> {
        check_positive("tendon_stiffness (k)", stiffness)?;
        check_vec("pretension", pretension, geometry.n_tendons())?;
        if let Some(i) = pretension.iter().position(|&f| f <= 0.0) {
            return Err(PlantError::InvalidModel {
                what: "pretension".into(),
                reason: format!(
                    "tension of tendon {} must be positive, got {}",
                    i + 1,
                    pretension[i]
                ),
            });
        }
        let w = geometry.structure_matrix(q0)?;
        let f = DVector::from_column_slice(pretension);
        let net = &w * &f;
        if net.norm() > 1e-9 * f.norm() {
            return Err(PlantError::InvalidModel {
                what: "pretension".into(),
                reason: format!(
                    "tensions do not balance at q0 (net force ({:.3e}, {:.3e}) N): pick them in the null space of W(q0)",
                    net[0], net[1]
                ),
            });
        }
        let l = geometry.lengths(q0)?;
        let free = l
            .iter()
            .zip(pretension)
            .map(|(li, fi)| li - fi / stiffness)
            .collect();
        Self::new(geometry, params, stiffness, damping, free)
    }

    /// The thesis rig with elastic tendons, k = 1000 N/m [Y97 5.1], no damping, at
    /// rest at the origin with 5 N in each tendon (the bias torque N = 0.05 N m of
    /// EXPERIMENTS.md Y5, divided by r).
    pub fn thesis_rig() -> Self {
        let geometry = super::thesis_geometry();
        let a = super::THESIS_A;
        let f0 = 0.05 / TendonParams::thesis().pulley_radius;
        // At the origin every tendon has length a.
        Self {
            geometry,
            params: TendonParams::thesis(),
            stiffness: super::THESIS_STIFFNESS,
            damping: 0.0,
            free_lengths: vec![a - f0 / super::THESIS_STIFFNESS; 4],
        }
    }

    /// Number of tendons.
    pub fn n_tendons(&self) -> usize {
        self.geometry.n_tendons()
    }

    /// The free lengths `l_i0` (m).
    pub fn free_lengths(&self) -> &[f64] {
        &self.free_lengths
    }

    /// The stiff model with the same geometry and parameters (the limit `k -> inf`).
    pub fn stiff_limit(&self) -> super::StiffTendonPositioner {
        super::StiffTendonPositioner {
            geometry: self.geometry.clone(),
            params: self.params,
        }
    }

    fn split<'a>(&self, q: &'a [f64]) -> (Vector2<f64>, &'a [f64]) {
        (Vector2::new(q[0], q[1]), &q[2..])
    }

    /// `l_i` and `b_i` of every tendon at the workpiece position `p`, from
    /// [`TendonGeometry::tendons`] (no allocation, no checks).
    fn tendons(&self, p: Vector2<f64>) -> impl Iterator<Item = Tendon> + '_ {
        self.geometry.tendons(p)
    }

    /// Tendon extensions `e_i = l_i(q) - l_i0 + r theta_i` (m); `e_i <= 0` is slack.
    ///
    /// # Errors
    /// As [`NaturalSystem::check_configuration`].
    pub fn extensions(&self, q: &[f64]) -> Result<Vec<f64>> {
        self.check_configuration(q)?;
        let (p, th) = self.split(q);
        let r = self.params.pulley_radius;
        Ok(self
            .tendons(p)
            .enumerate()
            .map(|(i, t)| t.length - self.free_lengths[i] + r * th[i])
            .collect())
    }

    /// Tendon tensions `f_i = max(0, k e_i + c edot_i)` for `e_i > 0`, else 0, with
    /// `edot_i = -b_i^T qd + r thetad_i` (N).
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`].
    pub fn tensions(&self, q: &[f64], qd: &[f64]) -> Result<Vec<f64>> {
        self.check_state(q, qd)?;
        let (p, th) = self.split(q);
        let qdv = Vector2::new(qd[0], qd[1]);
        let r = self.params.pulley_radius;
        Ok(self
            .tendons(p)
            .enumerate()
            .map(|(i, t)| {
                let e = t.length - self.free_lengths[i] + r * th[i];
                if e <= 0.0 {
                    return 0.0;
                }
                let ed = -t.direction.dot(&qdv) + r * qd[2 + i];
                (self.stiffness * e + self.damping * ed).max(0.0)
            })
            .collect())
    }

    /// The non-conservative generalized force: motor torques `T`, pulley friction
    /// and the damping part of the tensions, so that `M qdd + g = generalized_force`.
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`], or a wrong `torques` length.
    pub fn generalized_force(
        &self,
        q: &[f64],
        qd: &[f64],
        torques: &[f64],
    ) -> Result<DVector<f64>> {
        let n = self.n_tendons();
        check_vec("T (motor torques)", torques, n)?;
        check_finite("T (motor torques)", torques)?;
        let f = self.tensions(q, qd)?;
        let e = self.extensions(q)?;
        let (p, _) = self.split(q);
        let r = self.params.pulley_radius;
        let alpha = self.params.coulomb_friction;
        let mut out = DVector::zeros(2 + n);
        for (i, t) in self.tendons(p).enumerate() {
            // Damping part of the tension: total minus the spring part.
            let fd = f[i] - self.stiffness * e[i].max(0.0);
            out[0] += t.direction.x * fd;
            out[1] += t.direction.y * fd;
            out[2 + i] = torques[i] - r * fd - alpha * r * sign(qd[2 + i]);
        }
        Ok(out)
    }

    /// Accelerations `(qdd, thetadd)` under motor torques `T`.
    ///
    /// # Errors
    /// As [`ElasticTendonPositioner::generalized_force`].
    pub fn acceleration(&self, q: &[f64], qd: &[f64], torques: &[f64]) -> Result<DVector<f64>> {
        let u = self.generalized_force(q, qd, torques)?;
        let mut acc = DVector::zeros(2 + self.n_tendons());
        self.inverse_mass_times(q, &(u - self.gravity_vec(q)?), &mut acc);
        Ok(acc)
    }

    fn gravity_vec(&self, q: &[f64]) -> Result<DVector<f64>> {
        let mut g = DVector::zeros(2 + self.n_tendons());
        self.gravity(q, &mut g)?;
        Ok(g)
    }

    fn inverse_mass_times(&self, _q: &[f64], rhs: &DVector<f64>, out: &mut DVector<f64>) {
        let p = &self.params;
        for i in 0..rhs.len() {
            out[i] = rhs[i] / if i < 2 { p.mass } else { p.rotor_inertia };
        }
    }
}

impl NaturalSystem for ElasticTendonPositioner {
    fn nq(&self) -> usize {
        2 + self.n_tendons()
    }

    fn check_configuration(&self, q: &[f64]) -> Result<()> {
        check_vec("q (x, y, theta_1..theta_nt)", q, self.nq())?;
        self.geometry.check_configuration(&q[..2])
    }

    fn mass_matrix(&self, q: &[f64], m: &mut DMatrix<f64>) -> Result<()> {
        self.check_configuration(q)?;
        let n = self.nq();
        check_out_mat("M", m, n, n)?;
        m.fill(0.0);
        for i in 0..n {
            m[(i, i)] = if i < 2 {
                self.params.mass
            } else {
                self.params.rotor_inertia
            };
        }
        Ok(())
    }

    fn coriolis_matrix(&self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>) -> Result<()> {
        self.check_state(q, qd)?;
        let n = self.nq();
        check_out_mat("C", c, n, n)?;
        c.fill(0.0);
        Ok(())
    }

    fn gravity(&self, q: &[f64], g: &mut DVector<f64>) -> Result<()> {
        self.check_configuration(q)?;
        let n = self.nq();
        check_out_vec("g", g, n)?;
        let (p, th) = self.split(q);
        let r = self.params.pulley_radius;
        g.fill(0.0);
        for (i, t) in self.tendons(p).enumerate() {
            let fs = self.stiffness * (t.length - self.free_lengths[i] + r * th[i]).max(0.0);
            g[0] -= t.direction.x * fs;
            g[1] -= t.direction.y * fs;
            g[2 + i] = r * fs;
        }
        Ok(())
    }

    fn mass_matrix_dot(&self, q: &[f64], qd: &[f64], mdot: &mut DMatrix<f64>) -> Result<()> {
        self.check_state(q, qd)?;
        let n = self.nq();
        check_out_mat("Mdot", mdot, n, n)?;
        mdot.fill(0.0);
        Ok(())
    }

    /// `(m qdd - W f_s, J thetadd + r f_s)`: Newton's law for the workpiece and each rotor.
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut DVector<f64>,
    ) -> Result<()> {
        self.check_state(q, qd)?;
        let n = self.nq();
        check_vec("qdd", qdd, n)?;
        check_out_vec("tau", tau, n)?;
        let (p, th) = self.split(q);
        let r = self.params.pulley_radius;
        let mut force = Vector2::new(qdd[0], qdd[1]) * self.params.mass;
        for (i, t) in self.tendons(p).enumerate() {
            let fs = self.stiffness * (t.length - self.free_lengths[i] + r * th[i]).max(0.0);
            force -= t.direction * fs;
            tau[2 + i] = self.params.rotor_inertia * qdd[2 + i] + r * fs;
        }
        tau[0] = force.x;
        tau[1] = force.y;
        Ok(())
    }

    fn potential_energy(&self, q: &[f64]) -> Result<f64> {
        let e = self.extensions(q)?;
        Ok(e.iter()
            .map(|&ei| 0.5 * self.stiffness * ei.max(0.0).powi(2))
            .sum())
    }

    fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> Result<f64> {
        self.check_state(q, qd)?;
        let p = &self.params;
        let work = 0.5 * p.mass * (qd[0] * qd[0] + qd[1] * qd[1]);
        let rotors: f64 = qd[2..].iter().map(|w| 0.5 * p.rotor_inertia * w * w).sum();
        Ok(work + rotors)
    }

    fn forward_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut DVector<f64>,
    ) -> Result<()> {
        self.check_state(q, qd)?;
        let n = self.nq();
        check_vec("tau", tau, n)?;
        check_out_vec("qdd", qdd, n)?;
        let rhs = DVector::from_column_slice(tau) - self.gravity_vec(q)?;
        self.inverse_mass_times(q, &rhs, qdd);
        Ok(())
    }
}

/// `h = (x, y)`, the workpiece position.
impl OutputMap for ElasticTendonPositioner {
    fn ny(&self) -> usize {
        2
    }

    fn nq_out(&self) -> usize {
        self.nq()
    }

    fn output(&self, q: &[f64], y: &mut DVector<f64>) -> Result<()> {
        check_vec("q", q, self.nq())?;
        check_out_vec("h", y, 2)?;
        y.copy_from_slice(&q[..2]);
        Ok(())
    }

    fn jacobian(&self, q: &[f64], j: &mut DMatrix<f64>) -> Result<()> {
        check_vec("q", q, self.nq())?;
        check_out_mat("J", j, 2, self.nq())?;
        j.fill(0.0);
        j[(0, 0)] = 1.0;
        j[(1, 1)] = 1.0;
        Ok(())
    }

    fn jacobian_dot_qd(&self, q: &[f64], qd: &[f64], out: &mut DVector<f64>) -> Result<()> {
        check_vec("q", q, self.nq())?;
        check_vec("qd", qd, self.nq())?;
        check_out_vec("Jdot qd", out, 2)?;
        out.fill(0.0);
        Ok(())
    }
}
