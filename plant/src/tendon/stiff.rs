//! The stiff (inextensible) planar tendon positioner [Y97 2.1].

use nalgebra::{Cholesky, DMatrix, DVector, Matrix2, Vector2};

use super::geometry::{Tendon, TendonGeometry};
use super::TendonParams;
use crate::error::{check_vec, PlantError, Result};
use crate::system::{
    check_out_mat, check_out_slice, check_out_vec, Data, NaturalSystem, OutputMap,
};

/// The planar tendon positioner with inextensible tendons, a 2-DOF natural system
///
/// ```text
/// M(q) qdd + C(q, qd) qd = r W(q) T
/// M(q) = m r^2 I_2 + J W W^T,   C(q, qd) = J W Wdot^T,   g = 0
/// ```
///
/// obtained by eliminating the tensions from `m qdd = W f` and
/// `J thetadd_i = T_i - r f_i` with the constraint `l_i(q) = l_i0 - r theta_i`.
/// The equation is the thesis's, multiplied through by `r^2`: `M` has units of
/// kg m^2 and the kinetic energy of the rig is `qd^T M qd / (2 r^2)`; the
/// generalized force that [`NaturalSystem::inverse_dynamics`] returns is `r W T`
/// (N m). `C` is the Christoffel form (checked in the tests), and the rig is
/// horizontal so `g = 0`.
///
/// # References
/// [Y97] eq. (2.16); docs/models.md 2.1.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffTendonPositioner {
    /// Passage points and workspace.
    pub geometry: TendonGeometry,
    /// Physical parameters.
    pub params: TendonParams,
}

impl StiffTendonPositioner {
    /// A stiff rig; the parameters are checked.
    ///
    /// # Errors
    /// [`crate::PlantError::NonPositive`] for a non-positive mass, radius or
    /// rotor inertia, [`crate::PlantError::Negative`] for negative friction.
    pub fn new(geometry: TendonGeometry, params: TendonParams) -> Result<Self> {
        params.check()?;
        Ok(Self { geometry, params })
    }

    /// The thesis rig of [Y97] 5.1: a = 0.08 m, m = 0.01 kg, r = 0.01 m, J = 1e-6 kg m^2.
    pub fn thesis_rig() -> Self {
        Self {
            geometry: super::thesis_geometry(),
            params: TendonParams::thesis(),
        }
    }

    /// Number of tendons (and motors).
    pub fn n_tendons(&self) -> usize {
        self.geometry.n_tendons()
    }

    /// `l_i` and `b_i` of every tendon at `q` from [`TendonGeometry::tendons`]
    /// (no allocation, no checks).
    fn tendons(&self, q: &[f64]) -> impl Iterator<Item = Tendon> + '_ {
        self.geometry.tendons(Vector2::new(q[0], q[1]))
    }

    /// Pulley accelerations `thetadd_i = (b_i^T qdd + bdot_i^T qd) / r`, from
    /// `l_i = l_i0 - r theta_i` differentiated twice (docs/models.md 2.1).
    ///
    /// # Errors
    /// As [`StiffTendonPositioner::pulley_accelerations_into`].
    pub fn pulley_accelerations(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.n_tendons()];
        self.pulley_accelerations_into(q, qd, qdd, &mut out)?;
        Ok(out)
    }

    /// [`StiffTendonPositioner::pulley_accelerations`] into `out` (one per tendon).
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`], a wrong `qdd` or `out` length.
    pub fn pulley_accelerations_into(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        self.check_state(q, qd)?;
        check_vec("qdd", qdd, 2)?;
        check_out_slice("pulley accelerations", out, self.n_tendons())?;
        let (qdv, qddv) = (Vector2::new(qd[0], qd[1]), Vector2::new(qdd[0], qdd[1]));
        for (o, t) in out.iter_mut().zip(self.tendons(q)) {
            *o = self.pulley_acceleration(&t, qdv, qddv);
        }
        Ok(())
    }

    fn pulley_acceleration(&self, t: &Tendon, qd: Vector2<f64>, qdd: Vector2<f64>) -> f64 {
        (t.direction.dot(&qdd) + t.direction_rate(qd).dot(&qd)) / self.params.pulley_radius
    }

    /// Pulley speeds `thetad_i = b_i^T qd / r` (winding positive).
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`].
    pub fn pulley_speeds(&self, q: &[f64], qd: &[f64]) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.n_tendons()];
        self.pulley_speeds_into(q, qd, &mut out)?;
        Ok(out)
    }

    /// [`StiffTendonPositioner::pulley_speeds`] into `out` (one per tendon).
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`], or a wrong `out` length.
    pub fn pulley_speeds_into(&self, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<()> {
        self.check_state(q, qd)?;
        check_out_slice("pulley speeds", out, self.n_tendons())?;
        let qdv = Vector2::new(qd[0], qd[1]);
        for (o, t) in out.iter_mut().zip(self.tendons(q)) {
            *o = self.pulley_speed(&t, qdv);
        }
        Ok(())
    }

    fn pulley_speed(&self, t: &Tendon, qd: Vector2<f64>) -> f64 {
        t.direction.dot(&qd) / self.params.pulley_radius
    }

    /// Coulomb friction torque `alpha r sign(ldot_i)` of one pulley, `ldot_i = -r thetad_i`.
    fn friction_torque(&self, t: &Tendon, qd: Vector2<f64>) -> f64 {
        let r = self.params.pulley_radius;
        self.params.coulomb_friction * r * sign(-r * self.pulley_speed(t, qd))
    }

    /// Pulley Coulomb friction torques `alpha r sign(ldot_i)` (zero without
    /// friction). They act on the pulleys in the winding direction when the
    /// tendon pays out, opposing the pulley's rotation [Y97 5.1].
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`].
    pub fn friction_torques(&self, q: &[f64], qd: &[f64]) -> Result<Vec<f64>> {
        self.check_state(q, qd)?;
        let qdv = Vector2::new(qd[0], qd[1]);
        Ok(self
            .tendons(q)
            .map(|t| self.friction_torque(&t, qdv))
            .collect())
    }

    /// Tensions `f_i = (T_i + tau_fric,i - J thetadd_i) / r` that the motors'
    /// equations imply at a motion (docs/models.md 2.1). A tendon is taut only while
    /// its tension is positive.
    ///
    /// # Errors
    /// As [`StiffTendonPositioner::tensions_into`].
    pub fn tensions(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        torques: &[f64],
    ) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.n_tendons()];
        self.tensions_into(q, qd, qdd, torques, &mut out)?;
        Ok(out)
    }

    /// [`StiffTendonPositioner::tensions`] into `out` (one per tendon).
    ///
    /// # Errors
    /// As [`StiffTendonPositioner::pulley_accelerations`], a wrong `torques` or
    /// `out` length.
    pub fn tensions_into(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        torques: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        check_vec("T (motor torques)", torques, self.n_tendons())?;
        self.pulley_accelerations_into(q, qd, qdd, out)?;
        let p = &self.params;
        let qdv = Vector2::new(qd[0], qd[1]);
        for ((f, t), tau) in out.iter_mut().zip(self.tendons(q)).zip(torques) {
            let thdd = *f;
            *f = (tau + self.friction_torque(&t, qdv) - p.rotor_inertia * thdd) / p.pulley_radius;
        }
        Ok(())
    }

    /// The generalized force `r W(q) (T + tau_fric)` that motor torques produce.
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`], or a wrong `torques` length.
    pub fn generalized_force(
        &self,
        q: &[f64],
        qd: &[f64],
        torques: &[f64],
    ) -> Result<DVector<f64>> {
        let w = self.generalized_force2(q, qd, torques)?;
        Ok(DVector::from_column_slice(w.as_slice()))
    }

    /// [`StiffTendonPositioner::generalized_force`] as a fixed-size vector.
    fn generalized_force2(&self, q: &[f64], qd: &[f64], torques: &[f64]) -> Result<Vector2<f64>> {
        check_vec("T (motor torques)", torques, self.n_tendons())?;
        self.check_state(q, qd)?;
        let qdv = Vector2::new(qd[0], qd[1]);
        let r = self.params.pulley_radius;
        let mut w = Vector2::zeros();
        for (t, tau) in self.tendons(q).zip(torques) {
            w += t.direction * (r * (tau + self.friction_torque(&t, qdv)));
        }
        Ok(w)
    }

    /// Workpiece acceleration under motor torques `T`:
    /// `qdd = M^-1 (r W (T + tau_fric) - C qd)`.
    ///
    /// # Errors
    /// As [`StiffTendonPositioner::acceleration_into`].
    pub fn acceleration(&self, q: &[f64], qd: &[f64], torques: &[f64]) -> Result<DVector<f64>> {
        let mut qdd = DVector::zeros(2);
        self.acceleration_into(q, qd, torques, qdd.as_mut_slice())?;
        Ok(qdd)
    }

    /// [`StiffTendonPositioner::acceleration`] into `qdd` (length 2), on the
    /// stack: fixed 2 x 2 algebra, no allocation.
    ///
    /// # Errors
    /// As [`StiffTendonPositioner::generalized_force`], a wrong `qdd` length, or
    /// [`crate::PlantError::Numerical`] if `M` is not positive definite.
    pub fn acceleration_into(
        &self,
        q: &[f64],
        qd: &[f64],
        torques: &[f64],
        qdd: &mut [f64],
    ) -> Result<()> {
        let w = self.generalized_force2(q, qd, torques)?;
        check_out_slice("qdd", qdd, 2)?;
        let a = self.solve_forward(q, Vector2::new(qd[0], qd[1]), w)?;
        qdd.copy_from_slice(a.as_slice());
        Ok(())
    }

    /// `M(q)` as a fixed 2 x 2 matrix (no checks).
    fn mass2(&self, q: &[f64]) -> Matrix2<f64> {
        let p = &self.params;
        let d = p.mass * p.pulley_radius * p.pulley_radius;
        let mut acc = Matrix2::identity() * d;
        for t in self.tendons(q) {
            let b = t.direction;
            acc += b * b.transpose() * p.rotor_inertia;
        }
        acc
    }

    /// `C(q, qd) = J W Wdot^T` as a fixed 2 x 2 matrix (no checks).
    fn coriolis2(&self, q: &[f64], qd: Vector2<f64>) -> Matrix2<f64> {
        let mut acc = Matrix2::zeros();
        for t in self.tendons(q) {
            acc += t.direction * t.direction_rate(qd).transpose();
        }
        acc * self.params.rotor_inertia
    }

    /// `qdd = M^-1 (w - C qd)` by a fixed-size Cholesky solve (`g = 0`), for a
    /// checked state.
    fn solve_forward(&self, q: &[f64], qd: Vector2<f64>, w: Vector2<f64>) -> Result<Vector2<f64>> {
        let rhs = w - self.coriolis2(q, qd) * qd;
        let chol = Cholesky::new(self.mass2(q)).ok_or_else(|| PlantError::Numerical {
            what: "forward dynamics".into(),
            reason: "mass matrix is not positive definite".into(),
        })?;
        Ok(chol.solve(&rhs))
    }
}

pub(crate) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl NaturalSystem for StiffTendonPositioner {
    fn nq(&self) -> usize {
        2
    }

    fn check_configuration(&self, q: &[f64]) -> Result<()> {
        self.geometry.check_configuration(q)
    }

    fn mass_matrix(&self, q: &[f64], m: &mut DMatrix<f64>) -> Result<()> {
        self.check_configuration(q)?;
        check_out_mat("M", m, 2, 2)?;
        m.copy_from(&self.mass2(q));
        Ok(())
    }

    fn coriolis_matrix(&self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>) -> Result<()> {
        self.check_state(q, qd)?;
        check_out_mat("C", c, 2, 2)?;
        c.copy_from(&self.coriolis2(q, Vector2::new(qd[0], qd[1])));
        Ok(())
    }

    fn gravity(&self, q: &[f64], g: &mut DVector<f64>) -> Result<()> {
        self.check_configuration(q)?;
        check_out_vec("g", g, 2)?;
        g.fill(0.0);
        Ok(())
    }

    fn mass_matrix_dot(&self, q: &[f64], qd: &[f64], mdot: &mut DMatrix<f64>) -> Result<()> {
        self.check_state(q, qd)?;
        check_out_mat("Mdot", mdot, 2, 2)?;
        let qdv = Vector2::new(qd[0], qd[1]);
        let mut acc = Matrix2::zeros();
        for t in self.tendons(q) {
            let (b, bd) = (t.direction, t.direction_rate(qdv));
            acc += bd * b.transpose() + b * bd.transpose();
        }
        mdot.copy_from(&(acc * self.params.rotor_inertia));
        Ok(())
    }

    /// `w = r (m r qdd) + r W (J thetadd)`: the workpiece's inertial force and
    /// each rotor's, mapped through its tendon (docs/models.md 2.1, multiplied by `r^2`).
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut DVector<f64>,
    ) -> Result<()> {
        check_out_vec("tau", tau, 2)?;
        self.check_state(q, qd)?;
        check_vec("qdd", qdd, 2)?;
        let p = &self.params;
        let r = p.pulley_radius;
        let (qdv, qddv) = (Vector2::new(qd[0], qd[1]), Vector2::new(qdd[0], qdd[1]));
        let mut w = qddv * (p.mass * r * r);
        for t in self.tendons(q) {
            let thdd_i = self.pulley_acceleration(&t, qdv, qddv);
            w += t.direction * (r * p.rotor_inertia * thdd_i);
        }
        tau.copy_from_slice(w.as_slice());
        Ok(())
    }

    fn potential_energy(&self, q: &[f64]) -> Result<f64> {
        self.check_configuration(q)?;
        Ok(0.0)
    }

    /// The fixed-size solve of [`StiffTendonPositioner::acceleration_into`]
    /// with the generalized force `tau`; `data` is not needed.
    fn forward_dynamics_with(
        &self,
        _data: &mut Data,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut DVector<f64>,
    ) -> Result<()> {
        check_vec("tau", tau, 2)?;
        self.check_state(q, qd)?;
        let a = self.solve_forward(q, Vector2::new(qd[0], qd[1]), Vector2::new(tau[0], tau[1]))?;
        check_out_vec("qdd", qdd, 2)?;
        qdd.copy_from(&a);
        Ok(())
    }

    /// `r^2 (1/2 m |qd|^2 + sum_i 1/2 J thetad_i^2)`: workpiece and rotors, in the
    /// `r^2`-scaled units of this model's `M`.
    fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> Result<f64> {
        self.check_state(q, qd)?;
        let qdv = Vector2::new(qd[0], qd[1]);
        let p = &self.params;
        let r2 = p.pulley_radius * p.pulley_radius;
        let work = 0.5 * p.mass * (qd[0] * qd[0] + qd[1] * qd[1]);
        let rotors: f64 = self
            .tendons(q)
            .map(|t| self.pulley_speed(&t, qdv))
            .map(|wi| 0.5 * p.rotor_inertia * wi * wi)
            .sum();
        Ok(r2 * (work + rotors))
    }
}

/// The identity output map `h(q) = q` of the workpiece position.
impl OutputMap for StiffTendonPositioner {
    fn ny(&self) -> usize {
        2
    }

    fn nq_out(&self) -> usize {
        2
    }

    fn output(&self, q: &[f64], y: &mut DVector<f64>) -> Result<()> {
        check_vec("q", q, 2)?;
        check_out_vec("h", y, 2)?;
        y.copy_from_slice(q);
        Ok(())
    }

    fn jacobian(&self, q: &[f64], j: &mut DMatrix<f64>) -> Result<()> {
        check_vec("q", q, 2)?;
        check_out_mat("J", j, 2, 2)?;
        j.fill_with_identity();
        Ok(())
    }

    fn jacobian_dot_qd(&self, q: &[f64], qd: &[f64], out: &mut DVector<f64>) -> Result<()> {
        check_vec("q", q, 2)?;
        check_vec("qd", qd, 2)?;
        check_out_vec("Jdot qd", out, 2)?;
        out.fill(0.0);
        Ok(())
    }
}
