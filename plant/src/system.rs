//! The natural-system and output-map traits every model implements.
//!
//! A natural mechanical system is
//!
//! ```text
//! M(q) qdd + C(q, qd) qd + g(q) = tau                     [K87 (1)], [TA81 (3)-(4)]
//! ```
//!
//! with `M` symmetric positive definite, `C` in Christoffel form
//! `C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k` (the choice that
//! makes `Mdot - 2C` skew-symmetric) and `g = dV/dq` (docs/models.md section 1).
//!
//! Methods write into caller-owned outputs; [`Terms`] bundles the four outputs for
//! one state. A model is immutable: the scratch memory of a per-sample call lives
//! in a [`Data`] built once by [`NaturalSystem::data`] and passed to the `*_with`
//! methods (Pinocchio's model/data split), so that a sweep or a closed loop
//! allocates nothing per sample. The methods without `_with` are conveniences
//! that make their scratch per call.

use nalgebra::{Cholesky, DMatrix, DVector};

use crate::chain::ChainData;
use crate::error::{check_vec, PlantError, Result};

/// `M(q) qdd + C(q, qd) qd + g(q) = tau`: a natural mechanical system (docs/models.md 1).
///
/// Every method checks the lengths and finiteness of its inputs and that `q` lies
/// in the model's workspace, and returns [`PlantError`] rather than panicking.
/// Output buffers must already have the right shape (`nq x nq` or `nq`);
/// [`Terms::new`] and [`NaturalSystem::eval`] make them.
pub trait NaturalSystem: std::fmt::Debug + Send + Sync {
    /// Number of generalized coordinates.
    fn nq(&self) -> usize;

    /// Checks that `q` has length `nq`, is finite and lies in the workspace.
    ///
    /// # Errors
    /// [`PlantError::DimensionMismatch`], [`PlantError::NonFinite`],
    /// [`PlantError::OutsideWorkspace`].
    fn check_configuration(&self, q: &[f64]) -> Result<()>;

    /// The mass matrix `M(q)` (symmetric positive definite).
    ///
    /// # Errors
    /// As [`NaturalSystem::check_configuration`], or a wrongly shaped output.
    fn mass_matrix(&self, q: &[f64], m: &mut DMatrix<f64>) -> Result<()>;

    /// The Coriolis/centrifugal matrix `C(q, qd)` in Christoffel form.
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`].
    fn coriolis_matrix(&self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>) -> Result<()>;

    /// The gravity (potential-force) vector `g(q) = dV/dq`.
    ///
    /// # Errors
    /// As [`NaturalSystem::check_configuration`].
    fn gravity(&self, q: &[f64], g: &mut DVector<f64>) -> Result<()>;

    /// The exact time derivative `Mdot = sum_k dM/dq_k qd_k` (not a finite difference).
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`].
    fn mass_matrix_dot(&self, q: &[f64], qd: &[f64], mdot: &mut DMatrix<f64>) -> Result<()>;

    /// Inverse dynamics `tau = M qdd + C qd + g`, computed by the model's own
    /// recursion (not from the three matrices), so that the two can check each other.
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`], or a wrong `qdd` length.
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut DVector<f64>,
    ) -> Result<()>;

    /// The potential energy `V(q)` whose gradient is `g(q)`.
    ///
    /// # Errors
    /// As [`NaturalSystem::check_configuration`].
    fn potential_energy(&self, q: &[f64]) -> Result<f64>;

    /// The kinetic energy computed directly from the bodies' velocities (not from
    /// `M`), so that `1/2 qd^T M qd` can be checked against it.
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`].
    fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> Result<f64>;

    /// Checks a whole state: `q` as in [`NaturalSystem::check_configuration`] and
    /// `qd` of length `nq`, finite.
    ///
    /// # Errors
    /// As [`NaturalSystem::check_configuration`].
    fn check_state(&self, q: &[f64], qd: &[f64]) -> Result<()> {
        self.check_configuration(q)?;
        check_vec("qd", qd, self.nq())
    }

    /// Forward dynamics `qdd = M^-1 (tau - C qd - g)` by a Cholesky solve, with a
    /// fresh [`Data`] (allocates; a loop over states calls
    /// [`NaturalSystem::forward_dynamics_with`] instead).
    ///
    /// # Errors
    /// As [`NaturalSystem::forward_dynamics_with`].
    fn forward_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut DVector<f64>,
    ) -> Result<()> {
        let mut data = self.data();
        self.forward_dynamics_with(&mut data, q, qd, tau, qdd)
    }

    /// A workspace sized for this model, to be built once (per thread) and passed
    /// to every `*_with` call (Pinocchio's model/data split).
    fn data(&self) -> Data {
        Data::new(self.nq())
    }

    /// [`NaturalSystem::mass_matrix`] with the scratch memory in `data`. The
    /// default calls `mass_matrix`, which allocates nothing for the models that
    /// keep this default; a model whose `M` needs scratch overrides it.
    ///
    /// # Errors
    /// As [`NaturalSystem::mass_matrix`].
    fn mass_matrix_with(&self, data: &mut Data, q: &[f64], m: &mut DMatrix<f64>) -> Result<()> {
        let _ = data;
        self.mass_matrix(q, m)
    }

    /// [`NaturalSystem::coriolis_matrix`] with the scratch memory in `data`
    /// (default: `coriolis_matrix`, as for [`NaturalSystem::mass_matrix_with`]).
    ///
    /// # Errors
    /// As [`NaturalSystem::coriolis_matrix`].
    fn coriolis_matrix_with(
        &self,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
        c: &mut DMatrix<f64>,
    ) -> Result<()> {
        let _ = data;
        self.coriolis_matrix(q, qd, c)
    }

    /// [`NaturalSystem::gravity`] with the scratch memory in `data` (default:
    /// `gravity`, as for [`NaturalSystem::mass_matrix_with`]).
    ///
    /// # Errors
    /// As [`NaturalSystem::gravity`].
    fn gravity_with(&self, data: &mut Data, q: &[f64], g: &mut DVector<f64>) -> Result<()> {
        let _ = data;
        self.gravity(q, g)
    }

    /// [`NaturalSystem::mass_matrix_dot`] with the scratch memory in `data`
    /// (default: `mass_matrix_dot`, as for [`NaturalSystem::mass_matrix_with`]).
    ///
    /// # Errors
    /// As [`NaturalSystem::mass_matrix_dot`].
    fn mass_matrix_dot_with(
        &self,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
        mdot: &mut DMatrix<f64>,
    ) -> Result<()> {
        let _ = data;
        self.mass_matrix_dot(q, qd, mdot)
    }

    /// Forward dynamics `qdd = M^-1 (tau - C qd - g)` by a Cholesky solve, with
    /// `M`, `C`, `g`, the right-hand side and the factor kept in `data`: no
    /// allocation per call once `data` was built by [`NaturalSystem::data`].
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`], a wrong `tau` length or a `data` built
    /// for another size ([`PlantError::DimensionMismatch`]); [`PlantError::Numerical`]
    /// if `M` is not positive definite at `q`.
    fn forward_dynamics_with(
        &self,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut DVector<f64>,
    ) -> Result<()> {
        let n = self.nq();
        check_vec("tau", tau, n)?;
        data.check(n)?;
        let mut fd = std::mem::take(&mut data.fd);
        let res = forward_dynamics_in(self, data, &mut fd, q, qd, tau, qdd);
        data.fd = fd;
        res
    }

    /// `M`, `C`, `g` and `Mdot` at one state, into preallocated [`Terms`].
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`].
    fn terms(&self, q: &[f64], qd: &[f64], out: &mut Terms) -> Result<()> {
        self.mass_matrix(q, &mut out.m)?;
        self.coriolis_matrix(q, qd, &mut out.c)?;
        self.gravity(q, &mut out.g)?;
        self.mass_matrix_dot(q, qd, &mut out.mdot)
    }

    /// `M`, `C`, `g` and `Mdot` at one state, freshly allocated.
    ///
    /// # Errors
    /// As [`NaturalSystem::check_state`].
    fn eval(&self, q: &[f64], qd: &[f64]) -> Result<Terms> {
        let mut t = Terms::new(self.nq());
        self.terms(q, qd, &mut t)?;
        Ok(t)
    }
}

/// An output map `y = h(q)` with Jacobian `J(q) = dh/dq` and `Jdot qd` (docs/models.md 1).
pub trait OutputMap: std::fmt::Debug + Send + Sync {
    /// Number of outputs.
    fn ny(&self) -> usize;

    /// Number of generalized coordinates the map takes.
    fn nq_out(&self) -> usize;

    /// `y = h(q)`.
    ///
    /// # Errors
    /// Wrong length or non-finite `q`, or a wrongly shaped output.
    fn output(&self, q: &[f64], y: &mut DVector<f64>) -> Result<()>;

    /// `J(q) = dh/dq` (`ny x nq`).
    ///
    /// # Errors
    /// As [`OutputMap::output`].
    fn jacobian(&self, q: &[f64], j: &mut DMatrix<f64>) -> Result<()>;

    /// `Jdot(q, qd) qd`, the velocity-product part of `ydd = J qdd + Jdot qd`.
    ///
    /// # Errors
    /// As [`OutputMap::output`].
    fn jacobian_dot_qd(&self, q: &[f64], qd: &[f64], out: &mut DVector<f64>) -> Result<()>;
}

/// `M`, `C`, `g` and `Mdot` of a natural system at one state.
#[derive(Debug, Clone, PartialEq)]
pub struct Terms {
    /// Mass matrix `M(q)`.
    pub m: DMatrix<f64>,
    /// Coriolis matrix `C(q, qd)` (Christoffel form).
    pub c: DMatrix<f64>,
    /// Gravity vector `g(q)`.
    pub g: DVector<f64>,
    /// `Mdot(q, qd)`.
    pub mdot: DMatrix<f64>,
}

impl Terms {
    /// Zeroed buffers for a system with `nq` coordinates.
    pub fn new(nq: usize) -> Self {
        Self {
            m: DMatrix::zeros(nq, nq),
            c: DMatrix::zeros(nq, nq),
            g: DVector::zeros(nq),
            mdot: DMatrix::zeros(nq, nq),
        }
    }
}

/// The workspace of a [`NaturalSystem`] for its `*_with` methods (the model/data
/// split of Pinocchio): buffers sized for one model, built once by
/// [`NaturalSystem::data`] and overwritten at every state, so that per-sample
/// calls allocate nothing. The model stays immutable.
///
/// It holds the buffers of the generic forward dynamics (`M`, `C`, `g`, `C qd`,
/// the right-hand side and the Cholesky factor, made on first use) and, for a
/// serial chain, its [`ChainData`] (the mass-matrix partials `dM/dq_k`).
#[derive(Debug, Clone, PartialEq)]
pub struct Data {
    nq: usize,
    pub(crate) fd: ForwardBuffers,
    pub(crate) chain: Option<ChainData>,
}

impl Data {
    /// A workspace for a model with `nq` coordinates, without chain scratch.
    /// Nothing is allocated here: the forward-dynamics buffers are sized by the
    /// first [`NaturalSystem::forward_dynamics_with`] that needs them (models with
    /// a closed-form forward dynamics never do), then reused.
    pub fn new(nq: usize) -> Self {
        Self {
            nq,
            fd: ForwardBuffers::default(),
            chain: None,
        }
    }

    /// Buffers for a serial chain, with its [`ChainData`].
    pub fn with_chain(chain: ChainData) -> Self {
        let mut data = Self::new(chain.nq());
        data.chain = Some(chain);
        data
    }

    /// Number of coordinates it was built for.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// The chain scratch, if this workspace holds one.
    pub fn chain(&self) -> Option<&ChainData> {
        self.chain.as_ref()
    }

    /// The chain scratch for `nq` joints, made on first use (the only allocation:
    /// a `Data` from [`NaturalSystem::data`] of a chain already has it).
    pub(crate) fn chain_mut(&mut self, nq: usize) -> &mut ChainData {
        let chain = self.chain.get_or_insert_with(|| ChainData::new(nq));
        if chain.nq() != nq {
            *chain = ChainData::new(nq);
        }
        chain
    }

    fn check(&self, n: usize) -> Result<()> {
        if self.nq != n {
            return Err(PlantError::DimensionMismatch {
                what: "Data (workspace of another model)".into(),
                expected: n,
                got: self.nq,
            });
        }
        Ok(())
    }
}

/// Buffers of [`NaturalSystem::forward_dynamics_with`].
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct ForwardBuffers {
    m: DMatrix<f64>,
    c: DMatrix<f64>,
    g: DVector<f64>,
    qd: DVector<f64>,
    cqd: DVector<f64>,
    rhs: DVector<f64>,
    /// `M` and then its Cholesky factor (empty after a failed factorization).
    factor: DMatrix<f64>,
}

impl ForwardBuffers {
    fn new(n: usize) -> Self {
        Self {
            m: DMatrix::zeros(n, n),
            c: DMatrix::zeros(n, n),
            g: DVector::zeros(n),
            qd: DVector::zeros(n),
            cqd: DVector::zeros(n),
            rhs: DVector::zeros(n),
            factor: DMatrix::zeros(n, n),
        }
    }
}

/// `qdd = M^-1 ((tau - C qd) - g)` (summed in that order) into `qdd`, with the
/// buffers `fd` taken out of `data` so that the model's `*_with` methods can
/// use the rest of it.
fn forward_dynamics_in<S: NaturalSystem + ?Sized>(
    sys: &S,
    data: &mut Data,
    fd: &mut ForwardBuffers,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    qdd: &mut DVector<f64>,
) -> Result<()> {
    let n = tau.len();
    if fd.m.shape() != (n, n) {
        // The first call (the buffers are made on first use).
        *fd = ForwardBuffers::new(n);
    }
    sys.mass_matrix_with(data, q, &mut fd.m)?;
    sys.coriolis_matrix_with(data, q, qd, &mut fd.c)?;
    sys.gravity_with(data, q, &mut fd.g)?;
    fd.qd.copy_from_slice(qd);
    fd.c.mul_to(&fd.qd, &mut fd.cqd);
    for (((r, t), cqd), g) in fd.rhs.iter_mut().zip(tau).zip(&fd.cqd).zip(&fd.g) {
        *r = t - cqd - g;
    }
    let mut factor = std::mem::take(&mut fd.factor);
    if factor.shape() != (n, n) {
        // Only after a failed factorization dropped the buffer.
        factor = DMatrix::zeros(n, n);
    }
    factor.copy_from(&fd.m);
    let chol = Cholesky::new(factor).ok_or_else(|| PlantError::Numerical {
        what: "forward dynamics".into(),
        reason: "mass matrix is not positive definite".into(),
    })?;
    check_out_vec("qdd", qdd, n)?;
    chol.solve_mut(&mut fd.rhs);
    fd.factor = chol.unpack_dirty();
    qdd.copy_from(&fd.rhs);
    Ok(())
}

/// Checks that an output matrix buffer is `rows x cols`.
pub(crate) fn check_out_mat(what: &str, m: &DMatrix<f64>, rows: usize, cols: usize) -> Result<()> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(PlantError::DimensionMismatch {
            what: format!("{what} (output buffer, {rows}x{cols} expected)"),
            expected: rows * cols,
            got: m.nrows() * m.ncols(),
        });
    }
    Ok(())
}

/// Checks that an output vector buffer has length `n`.
pub(crate) fn check_out_vec(what: &str, v: &DVector<f64>, n: usize) -> Result<()> {
    check_out_slice(what, v.as_slice(), n)
}

/// Checks that an output slice has length `n`.
pub(crate) fn check_out_slice(what: &str, out: &[f64], n: usize) -> Result<()> {
    if out.len() != n {
        return Err(PlantError::DimensionMismatch {
            what: format!("{what} (output buffer)"),
            expected: n,
            got: out.len(),
        });
    }
    Ok(())
}
