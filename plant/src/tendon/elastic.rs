//! The elastic-tendon planar positioner with slack [Y97 2.2].

use nalgebra::{DMatrix, DVector, Vector2};

use super::geometry::{Tendon, TendonGeometry};
use super::stiff::sign;
use super::TendonParams;
use crate::error::{
    check_finite, check_nonnegative, check_positive, check_vec, PlantError, Result,
};
use crate::system::{
    check_out_mat, check_out_slice, check_out_vec, Data, NaturalSystem, OutputMap,
};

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

    /// Every tendon at `q = (x, y, theta)` with its extension
    /// `e_i = l_i(q) - l_i0 + r theta_i` and spring tension `f_s,i = k max(e_i, 0)`,
    /// from [`TendonGeometry::tendons`] (no allocation, no checks).
    fn springs<'a>(&'a self, q: &'a [f64]) -> impl Iterator<Item = Spring> + 'a {
        let (p, th) = self.split(q);
        let r = self.params.pulley_radius;
        self.geometry
            .tendons(p)
            .zip(&self.free_lengths)
            .zip(th)
            .map(move |((tendon, l0), th_i)| {
                let extension = tendon.length - l0 + r * th_i;
                Spring {
                    tendon,
                    extension,
                    force: self.stiffness * extension.max(0.0),
                }
            })
    }

    /// `f_i = max(0, k e_i + c edot_i)` while taut (`e_i > 0`), else 0, with
    /// `edot_i = -b_i^T qd + r thetad_i`.
    fn tension(&self, s: &Spring, qd: Vector2<f64>, thetad: f64) -> f64 {
        if s.extension <= 0.0 {
            return 0.0;
        }
        let ed = -s.tendon.direction.dot(&qd) + self.params.pulley_radius * thetad;
        (self.stiffness * s.extension + self.damping * ed).max(0.0)
    }

    /// Tendon extensions `e_i = l_i(q) - l_i0 + r theta_i` (m); `e_i <= 0` is slack.
    ///
    /// # Errors
    /// As [`NaturalSystem::check_configuration`].
    pub fn extensions(&self, q: &[f64]) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.n_tendons()];
        self.extensions_into(q, &mut out)?;
        Ok(out)
    }

    /// [`ElasticTendonPositioner::extensions`] into `out` (one per tendon).
    ///
    /// # Errors
    /// As [`NaturalSystem::check_configuration`], or a wrong `out` length.
    pub fn extensions_into(&self, q: &[f64], out: &mut [f64]) -> Result<()> {
        self.check_configuration(q)?;
        check_out_slice("extensions", out, self.n_tendons())?;
        for (o, s) in out.iter_mut().zip(self.springs(q)) {
            *o = s.extension;
        }
        Ok(())
    }

    /// Tendon tensions `f_i = max(0, k e_i + c edot_i)` for `e_i > 0`, else 0, with
    /// `edot_i = -b_i^T qd + r thetad_i` (N).
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`].
    pub fn tensions(&self, q: &[f64], qd: &[f64]) -> Result<Vec<f64>> {
        self.check_state(q, qd)?;
        let qdv = Vector2::new(qd[0], qd[1]);
        Ok(self
            .springs(q)
            .zip(&qd[2..])
            .map(|(s, &thd)| self.tension(&s, qdv, thd))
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
        let mut out = DVector::zeros(2 + self.n_tendons());
        self.forces(q, qd, torques, |i, u, _| {
            if i < 2 {
                out[i] += u;
            } else {
                out[i] = u;
            }
        })?;
        Ok(out)
    }

    /// Accelerations `(qdd, thetadd)` under motor torques `T`.
    ///
    /// # Errors
    /// As [`ElasticTendonPositioner::acceleration_into`].
    pub fn acceleration(&self, q: &[f64], qd: &[f64], torques: &[f64]) -> Result<DVector<f64>> {
        let mut acc = DVector::zeros(2 + self.n_tendons());
        self.acceleration_into(q, qd, torques, acc.as_mut_slice())?;
        Ok(acc)
    }

    /// [`ElasticTendonPositioner::acceleration`] into `acc` (length `nq`):
    /// `M^-1 (generalized_force - g)` with the diagonal `M`, no allocation.
    ///
    /// # Errors
    /// As [`ElasticTendonPositioner::generalized_force`], or a wrong `acc` length.
    pub fn acceleration_into(
        &self,
        q: &[f64],
        qd: &[f64],
        torques: &[f64],
        acc: &mut [f64],
    ) -> Result<()> {
        check_out_slice("accelerations", acc, self.nq())?;
        // The force and gravity sums, each from zero in tendon order, as
        // `generalized_force` and `gravity` form them.
        let (mut u, mut g) = ([0.0; 2], [0.0; 2]);
        self.forces(q, qd, torques, |i, ui, gi| {
            if i < 2 {
                u[i] += ui;
                g[i] -= gi;
            } else {
                acc[i] = (ui - gi) / self.params.rotor_inertia;
            }
        })?;
        for i in 0..2 {
            acc[i] = (u[i] - g[i]) / self.params.mass;
        }
        Ok(())
    }

    /// Checks the inputs, then hands every term of the generalized force and of
    /// gravity to `add(index, u, g)`: `(b_x f_d, b_x f_s)` for index 0,
    /// `(b_y f_d, b_y f_s)` for 1, and `(T_i - r f_d - alpha r sign(thetad_i), r f_s)`
    /// for `2 + i`, with the damping part `f_d = f_i - f_s` of the tension.
    fn forces(
        &self,
        q: &[f64],
        qd: &[f64],
        torques: &[f64],
        mut add: impl FnMut(usize, f64, f64),
    ) -> Result<()> {
        check_vec("T (motor torques)", torques, self.n_tendons())?;
        check_finite("T (motor torques)", torques)?;
        self.check_state(q, qd)?;
        let qdv = Vector2::new(qd[0], qd[1]);
        let r = self.params.pulley_radius;
        let alpha = self.params.coulomb_friction;
        for (i, s) in self.springs(q).enumerate() {
            let thd = qd[2 + i];
            let fd = self.tension(&s, qdv, thd) - s.force;
            let b = s.tendon.direction;
            add(0, b.x * fd, b.x * s.force);
            add(1, b.y * fd, b.y * s.force);
            add(
                2 + i,
                torques[i] - r * fd - alpha * r * sign(thd),
                r * s.force,
            );
        }
        Ok(())
    }

    fn mass_of(&self, i: usize) -> f64 {
        if i < 2 {
            self.params.mass
        } else {
            self.params.rotor_inertia
        }
    }
}

/// One tendon of the elastic rig at a configuration.
struct Spring {
    tendon: Tendon,
    /// `e_i` (m).
    extension: f64,
    /// `f_s,i = k max(e_i, 0)` (N).
    force: f64,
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
            m[(i, i)] = self.mass_of(i);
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
        let r = self.params.pulley_radius;
        g.fill(0.0);
        for (i, s) in self.springs(q).enumerate() {
            let (b, fs) = (s.tendon.direction, s.force);
            g[0] -= b.x * fs;
            g[1] -= b.y * fs;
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
        let r = self.params.pulley_radius;
        let mut force = Vector2::new(qdd[0], qdd[1]) * self.params.mass;
        for (i, s) in self.springs(q).enumerate() {
            force -= s.tendon.direction * s.force;
            tau[2 + i] = self.params.rotor_inertia * qdd[2 + i] + r * s.force;
        }
        tau[0] = force.x;
        tau[1] = force.y;
        Ok(())
    }

    fn potential_energy(&self, q: &[f64]) -> Result<f64> {
        self.check_configuration(q)?;
        Ok(self
            .springs(q)
            .map(|s| 0.5 * self.stiffness * s.extension.max(0.0).powi(2))
            .sum())
    }

    fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> Result<f64> {
        self.check_state(q, qd)?;
        let p = &self.params;
        let work = 0.5 * p.mass * (qd[0] * qd[0] + qd[1] * qd[1]);
        let rotors: f64 = qd[2..].iter().map(|w| 0.5 * p.rotor_inertia * w * w).sum();
        Ok(work + rotors)
    }

    /// `qdd = M^-1 (tau - g)` with the diagonal `M` (`C = 0`), in place in
    /// `qdd`; `data` is not needed.
    fn forward_dynamics_with(
        &self,
        _data: &mut Data,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut DVector<f64>,
    ) -> Result<()> {
        self.check_state(q, qd)?;
        let n = self.nq();
        check_vec("tau", tau, n)?;
        check_out_vec("qdd", qdd, n)?;
        self.gravity(q, qdd)?;
        for i in 0..n {
            qdd[i] = (tau[i] - qdd[i]) / self.mass_of(i);
        }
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
