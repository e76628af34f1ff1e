//! `NaturalSystem` for [`SerialChain`]: `M` by the CRBA, `dM/dq` by forward-mode AD of
//! the same CRBA, `C` and `Mdot` in exact Christoffel form, `g` from the composite
//! bodies, inverse dynamics by the RNEA, and the in-place `*_with` variants that
//! allocate nothing per call.

use nalgebra::{DMatrix, DVector, Rotation3, Unit, Vector3};

use super::ad::Dual;
use super::crba::{crba, CrbaState};
use super::kinematics::{with_scratch, with_scratch_n};
use super::model::{JointKind, SerialChain};
use super::{energy, rnea};
use crate::error::{check_vec, PlantError, Result};
use crate::system::{check_out_mat, check_out_vec, Data, NaturalSystem, Terms};

/// Scratch memory for the in-place dynamics of one [`SerialChain`]
/// (`SerialChain::mcg_with`, `SerialChain::terms_with`).
///
/// Holds the mass-matrix partials `dM/dq_k` (`nq^3` numbers) and the `M` that an
/// AD pass computes as a by-product. Create one per thread with
/// [`SerialChain::workspace`] (or, inside a [`crate::system::Data`], with
/// [`NaturalSystem::data`]) and reuse it for every state.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainData {
    nq: usize,
    /// `dM_ij/dq_k` at `dm[(k * nq + i) * nq + j]`.
    dm: Vec<f64>,
    /// `M` recomputed by the AD pass of `C` or `Mdot` alone.
    m: DMatrix<f64>,
}

impl ChainData {
    /// Scratch for a chain with `nq` joints.
    pub fn new(nq: usize) -> Self {
        Self {
            nq,
            dm: vec![0.0; nq * nq * nq],
            m: DMatrix::zeros(nq, nq),
        }
    }

    /// Number of joints it was built for.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// `dM_ij/dq_k` from the last call that computed `C` or `Mdot`.
    pub fn dm_dq(&self, k: usize, i: usize, j: usize) -> Option<f64> {
        if k < self.nq && i < self.nq && j < self.nq {
            self.dm.get((k * self.nq + i) * self.nq + j).copied()
        } else {
            None
        }
    }
}

/// `C = 1/2 (Mdot + A - A^T)` with `Mdot_ij = sum_k dM_ij/dq_k qd_k` and
/// `A_ij = sum_k dM_ik/dq_j qd_k`, which is
/// `C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k`.
///
/// # References
/// docs/models.md 1; Spong, Hutchinson, Vidyasagar, *Robot Modeling and Control*, 2006, eq. (7.53).
fn christoffel(
    n: usize,
    dm: &[f64],
    qd: &[f64],
    mut c: Option<&mut DMatrix<f64>>,
    mut mdot: Option<&mut DMatrix<f64>>,
) {
    let nn = n * n;
    let dot = |row: &[f64]| row.iter().zip(qd).map(|(a, b)| a * b).sum::<f64>();
    for i in 0..n {
        for j in 0..n {
            let md: f64 = dm[i * n + j..]
                .iter()
                .step_by(nn)
                .zip(qd)
                .map(|(a, b)| a * b)
                .sum();
            if let Some(c) = c.as_deref_mut() {
                let aij = dot(&dm[j * nn + i * n..][..n]);
                let aji = dot(&dm[i * nn + j * n..][..n]);
                c[(i, j)] = 0.5 * (md + aij - aji);
            }
            if let Some(m) = mdot.as_deref_mut() {
                m[(i, j)] = md;
            }
        }
    }
}

impl SerialChain {
    /// Scratch memory for the in-place methods of this chain.
    pub fn workspace(&self) -> ChainData {
        ChainData::new(self.nq_internal())
    }

    /// `M(q)` by the CRBA, without input checks (internal).
    pub(crate) fn mass_matrix_unchecked(&self, q: &[f64], m: &mut DMatrix<f64>) {
        let n = q.len();
        let run = |st: &mut [CrbaState<f64>]| {
            crba(
                self,
                q,
                st,
                |i, j, v| {
                    m[(i, j)] = v;
                    m[(j, i)] = v;
                },
                None,
            );
        };
        if n <= 4 {
            with_scratch_n::<4, _, _>(n, CrbaState::<f64>::default(), run);
        } else {
            with_scratch(n, CrbaState::<f64>::default(), run);
        }
    }

    /// One AD pass of the CRBA seeded along `q_{k0+1} .. q_{k0+N}`: `M`, those
    /// partials of `M` into `dm`, and optionally `g`. Scratch lives on the stack when
    /// `nq <= NQ` (callers pass `NQ = nq`), on the heap otherwise.
    ///
    /// Uses the base symmetry: joint 1 moves the whole chain rigidly, so
    /// `M(q) = M(0, q_2, ..)` and `dM/dq_1 = 0` for every chain, and
    /// `g(q) = g(0, q_2, ..)` under the gravity seen from the moved chain,
    /// `gamma' = Rot(a_1, q_1)^T gamma` (revolute) or `gamma` (prismatic).
    fn dual_pass_n<const N: usize, const NQ: usize>(
        &self,
        q: &[f64],
        k0: usize,
        m: &mut DMatrix<f64>,
        dm: &mut [f64],
        g: Option<&mut [f64]>,
    ) {
        let n = q.len();
        let g = g.map(|g| (g, self.base_gravity(q[0])));
        with_scratch_n::<NQ, _, _>(n, Dual::<N>::default(), |qs| {
            for (i, (s, &v)) in qs.iter_mut().zip(q).enumerate().skip(1) {
                *s = Dual::var(v, (i - 1).wrapping_sub(k0));
            }
            with_scratch_n::<NQ, _, _>(n, CrbaState::<Dual<N>>::default(), |st| {
                crba(
                    self,
                    qs,
                    st,
                    |i, j, v| {
                        m[(i, j)] = v.re;
                        m[(j, i)] = v.re;
                        for (t, &e) in v.eps.iter().enumerate() {
                            let k = k0 + t + 1;
                            if k < n {
                                dm[(k * n + i) * n + j] = e;
                                dm[(k * n + j) * n + i] = e;
                            }
                        }
                    },
                    g,
                );
            });
        });
    }

    /// Gravity as seen from the chain with `q_1 = 0`.
    fn base_gravity(&self, q1: f64) -> Vector3<f64> {
        let d = &self.data[0];
        match d.kind {
            JointKind::Revolute => {
                Rotation3::from_axis_angle(&Unit::new_unchecked(d.axis), -q1) * self.gravity
            }
            JointKind::Prismatic => self.gravity,
        }
    }

    /// `M`, all `dM/dq_k` and optionally `g`: monomorphized dual numbers with
    /// `nq - 1` directions for `nq <= 9`, chunks of 8 directions beyond.
    fn dual_pass(&self, q: &[f64], m: &mut DMatrix<f64>, dm: &mut [f64], g: Option<&mut [f64]>) {
        let n = q.len();
        dm[..n * n].fill(0.0);
        match n {
            1 => self.dual_pass_n::<0, 1>(q, 0, m, dm, g),
            2 => self.dual_pass_n::<1, 2>(q, 0, m, dm, g),
            3 => self.dual_pass_n::<2, 3>(q, 0, m, dm, g),
            4 => self.dual_pass_n::<3, 4>(q, 0, m, dm, g),
            5 => self.dual_pass_n::<4, 5>(q, 0, m, dm, g),
            6 => self.dual_pass_n::<5, 6>(q, 0, m, dm, g),
            7 => self.dual_pass_n::<6, 7>(q, 0, m, dm, g),
            8 => self.dual_pass_n::<7, 8>(q, 0, m, dm, g),
            9 => self.dual_pass_n::<8, 9>(q, 0, m, dm, g),
            n => {
                let mut g = g;
                for k0 in (0..n - 1).step_by(8) {
                    self.dual_pass_n::<8, 0>(q, k0, m, dm, g.take());
                }
            }
        }
    }

    fn check_data(&self, data: &ChainData) -> Result<()> {
        let n = self.nq_internal();
        if data.nq != n || data.dm.len() != n * n * n || data.m.shape() != (n, n) {
            return Err(PlantError::DimensionMismatch {
                what: "ChainData (workspace of another chain)".into(),
                expected: n,
                got: data.nq,
            });
        }
        Ok(())
    }

    /// `M(q)`, `C(q, qd)` and `g(q)` together from one AD pass of the CRBA, in place,
    /// allocating nothing (for `nq <= 8`).
    ///
    /// `M_ij = S_i^T I^c_max(i,j) S_j`; `C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j -
    /// dM_jk/dq_i) qd_k` with `dM/dq_k` exact by forward-mode AD; `g = dV/dq`.
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`], wrongly shaped outputs, or `data` made for
    /// another chain ([`PlantError::DimensionMismatch`]).
    ///
    /// # References
    /// Featherstone, *Rigid Body Dynamics Algorithms*, 2008, sec. 6.2; docs/models.md 1.
    pub fn mcg_with(
        &self,
        data: &mut ChainData,
        q: &[f64],
        qd: &[f64],
        m: &mut DMatrix<f64>,
        c: &mut DMatrix<f64>,
        g: &mut DVector<f64>,
    ) -> Result<()> {
        let n = self.nq_internal();
        self.check_state(q, qd)?;
        self.check_data(data)?;
        check_out_mat("M", m, n, n)?;
        check_out_mat("C", c, n, n)?;
        check_out_vec("g", g, n)?;
        self.dual_pass(q, m, &mut data.dm, Some(g.as_mut_slice()));
        christoffel(n, &data.dm, qd, Some(c), None);
        Ok(())
    }

    /// `M`, `C`, `g` and `Mdot` together from one AD pass, in place.
    ///
    /// `Mdot = sum_k dM/dq_k qd_k` exactly; the rest as [`SerialChain::mcg_with`].
    ///
    /// # Errors
    /// As [`SerialChain::mcg_with`].
    ///
    /// # References
    /// docs/models.md 1.
    pub fn terms_with(
        &self,
        data: &mut ChainData,
        q: &[f64],
        qd: &[f64],
        out: &mut Terms,
    ) -> Result<()> {
        let n = self.nq_internal();
        self.check_state(q, qd)?;
        self.check_data(data)?;
        check_out_mat("M", &out.m, n, n)?;
        check_out_mat("C", &out.c, n, n)?;
        check_out_mat("Mdot", &out.mdot, n, n)?;
        check_out_vec("g", &out.g, n)?;
        self.dual_pass(q, &mut out.m, &mut data.dm, Some(out.g.as_mut_slice()));
        christoffel(n, &data.dm, qd, Some(&mut out.c), Some(&mut out.mdot));
        Ok(())
    }

    /// `C(q, qd)` (and optionally `Mdot`) in place using `data` as scratch, after
    /// checking the state and the output shapes.
    fn c_or_mdot_checked(
        &self,
        data: &mut ChainData,
        q: &[f64],
        qd: &[f64],
        c: Option<&mut DMatrix<f64>>,
        mdot: Option<&mut DMatrix<f64>>,
    ) -> Result<()> {
        let n = self.nq_internal();
        self.check_state(q, qd)?;
        if let Some(c) = c.as_deref() {
            check_out_mat("C", c, n, n)?;
        }
        if let Some(m) = mdot.as_deref() {
            check_out_mat("Mdot", m, n, n)?;
        }
        // M is recomputed as a by-product of the AD pass, into the scratch.
        self.dual_pass(q, &mut data.m, &mut data.dm, None);
        christoffel(n, &data.dm, qd, c, mdot);
        Ok(())
    }
}

impl NaturalSystem for SerialChain {
    fn nq(&self) -> usize {
        self.nq_internal()
    }

    /// Length `nq` and finite; joint limits (if any) are not enforced.
    fn check_configuration(&self, q: &[f64]) -> Result<()> {
        check_vec("q", q, self.nq_internal())
    }

    /// `M_ij = S_i^T I^c_max(i,j) S_j` by the composite-rigid-body algorithm.
    ///
    /// # References
    /// Featherstone, *Rigid Body Dynamics Algorithms*, 2008, sec. 6.2 (CRBA).
    fn mass_matrix(&self, q: &[f64], m: &mut DMatrix<f64>) -> Result<()> {
        let n = self.nq_internal();
        self.check_configuration(q)?;
        check_out_mat("M", m, n, n)?;
        self.mass_matrix_unchecked(q, m);
        Ok(())
    }

    /// `C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k`, `dM/dq_k` exact
    /// by forward-mode AD of the CRBA.
    ///
    /// # References
    /// docs/models.md 1.
    fn coriolis_matrix(&self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>) -> Result<()> {
        self.c_or_mdot_checked(&mut self.workspace(), q, qd, Some(c), None)
    }

    /// `g_k = dV/dq_k` from the composite masses and first moments.
    ///
    /// # References
    /// docs/models.md 1.
    fn gravity(&self, q: &[f64], g: &mut DVector<f64>) -> Result<()> {
        self.check_configuration(q)?;
        check_out_vec("g", g, self.nq_internal())?;
        energy::gravity(self, q, g.as_mut_slice());
        Ok(())
    }

    /// `Mdot = sum_k dM/dq_k qd_k`, exact by forward-mode AD of the CRBA.
    ///
    /// # References
    /// docs/models.md 1.
    fn mass_matrix_dot(&self, q: &[f64], qd: &[f64], mdot: &mut DMatrix<f64>) -> Result<()> {
        self.c_or_mdot_checked(&mut self.workspace(), q, qd, None, Some(mdot))
    }

    /// `tau` by the recursive Newton-Euler algorithm.
    ///
    /// # References
    /// Featherstone, *Rigid Body Dynamics Algorithms*, 2008, sec. 5.3 (RNEA).
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut DVector<f64>,
    ) -> Result<()> {
        let n = self.nq_internal();
        self.check_state(q, qd)?;
        check_vec("qdd", qdd, n)?;
        check_out_vec("tau", tau, n)?;
        rnea::rnea(self, q, qd, qdd, tau.as_mut_slice());
        Ok(())
    }

    /// `V = sum_k m_k (-gamma . c_k)`.
    fn potential_energy(&self, q: &[f64]) -> Result<f64> {
        self.check_configuration(q)?;
        Ok(energy::potential_energy(self, q))
    }

    /// `T = sum_k 1/2 m_k |v_ck|^2 + 1/2 w_k^T I_k w_k` from the link velocities.
    fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> Result<f64> {
        self.check_state(q, qd)?;
        Ok(energy::kinetic_energy(self, q, qd))
    }

    /// A [`Data`] holding this chain's [`ChainData`].
    fn data(&self) -> Data {
        Data::with_chain(self.workspace())
    }

    /// As [`NaturalSystem::coriolis_matrix`], with the AD scratch in `data`.
    fn coriolis_matrix_with(
        &self,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
        c: &mut DMatrix<f64>,
    ) -> Result<()> {
        self.c_or_mdot_checked(data.chain_mut(self.nq_internal()), q, qd, Some(c), None)
    }

    /// As [`NaturalSystem::mass_matrix_dot`], with the AD scratch in `data`.
    fn mass_matrix_dot_with(
        &self,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
        mdot: &mut DMatrix<f64>,
    ) -> Result<()> {
        self.c_or_mdot_checked(data.chain_mut(self.nq_internal()), q, qd, None, Some(mdot))
    }

    /// One AD pass for all four terms (overrides the default of four calls).
    fn terms(&self, q: &[f64], qd: &[f64], out: &mut Terms) -> Result<()> {
        let mut data = self.workspace();
        self.terms_with(&mut data, q, qd, out)
    }
}
