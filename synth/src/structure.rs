//! Structural properties of a linear system `x' = A x + B u`, `y = C x`:
//! controllability and observability matrices, controllability rank by an orthogonal
//! staircase, and the PBH tests for stabilizability and detectability.
//!
//! Names follow python-control (`ctrb`, `obsv`); the PBH functions return the evidence
//! (the tested eigenvalues and the smallest singular values) rather than a bare `bool`.

use faer::{c64, Mat, MatRef};

use crate::error::{Result, SynthError};
use crate::linalg::checks::{check_cols, check_rows, check_square};
use crate::linalg::kernels::{eigenvalues, fro, svd_full};

/// Default relative tolerance of the PBH tests: a mode fails when
/// `sigma_min([A - lambda I, B]) <= tol * max(|A|_F, |B|_F, |lambda|)`.
pub const DEFAULT_PBH_TOL: f64 = 1e-8;

/// The time domain a stability region refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Domain {
    /// `x' = A x + B u`: a mode is unstable when `Re lambda >= 0`.
    Continuous,
    /// `x[k+1] = A x[k] + B u[k]`: a mode is unstable when `|lambda| >= 1`.
    Discrete,
}

/// One eigenvalue tested by a PBH test, with its evidence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PbhMode {
    /// Real part of the eigenvalue `lambda` of `A`.
    pub re: f64,
    /// Imaginary part of `lambda`.
    pub im: f64,
    /// Smallest singular value of `[A - lambda I, B]` (or of `[A - lambda I; C]`).
    pub sigma_min: f64,
    /// `sigma_min / max(|A|_F, |B|_F, |lambda|)`, the number compared with `tol`.
    pub relative: f64,
}

/// The outcome of a PBH test.
#[derive(Debug, Clone, PartialEq)]
pub struct PbhReport {
    /// `true` when every tested mode has full rank (stabilizable / detectable).
    pub holds: bool,
    /// The unstable modes whose PBH matrix loses rank: uncontrollable modes for
    /// [`is_stabilizable`], unobservable modes for [`is_detectable`].
    pub uncontrollable_modes: Vec<PbhMode>,
    /// Every tested (unstable) mode, with its singular value.
    pub tested: Vec<PbhMode>,
}

/// The controllability matrix `ctrb(A, B) = [B, A B, A^2 B, ..., A^{n-1} B]` (`n x n m`).
///
/// # Errors
/// [`SynthError::NotSquare`] if `A` is not square, [`SynthError::DimensionMismatch`]
/// if `B` does not have `n` rows, [`SynthError::NonFinite`] for NaN or infinite entries.
///
/// # Examples
/// ```
/// use agon_synth::structure::ctrb;
/// let a = faer::mat![[0.0, 1.0], [0.0, 0.0]];
/// let b = faer::mat![[0.0], [1.0]];
/// let w = ctrb(a.as_ref(), b.as_ref()).unwrap();
/// assert_eq!((w.nrows(), w.ncols()), (2, 2));
/// assert_eq!(w[(0, 1)], 1.0); // A b = [1, 0]^T
/// ```
///
/// # References
/// Kalman's rank condition; python-control `ctrb`; [O10] Modern Control Engineering,
/// Ogata, 5th ed., eq. (9-52).
pub fn ctrb(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<Mat<f64>> {
    let n = check_square("A", a)?;
    check_rows("B", b, n)?;
    let m = b.ncols();
    let mut w = Mat::<f64>::zeros(n, n * m);
    let mut block = b.to_owned();
    for k in 0..n {
        w.as_mut()
            .submatrix_mut(0, k * m, n, m)
            .copy_from(block.as_ref());
        if k + 1 < n {
            block = a * &block;
        }
    }
    Ok(w)
}

/// The observability matrix `obsv(A, C) = [C; C A; C A^2; ...; C A^{n-1}]` (`n p x n`).
///
/// # Errors
/// [`SynthError::NotSquare`] if `A` is not square, [`SynthError::DimensionMismatch`]
/// if `C` does not have `n` columns, [`SynthError::NonFinite`] for NaN or infinite entries.
///
/// # Examples
/// ```
/// use agon_synth::structure::obsv;
/// let a = faer::mat![[0.0, 1.0], [0.0, 0.0]];
/// let c = faer::mat![[1.0, 0.0]];
/// let o = obsv(a.as_ref(), c.as_ref()).unwrap();
/// assert_eq!(o[(1, 1)], 1.0); // C A = [0, 1]
/// ```
///
/// # References
/// python-control `obsv`; [O10] eq. (9-60).
pub fn obsv(a: MatRef<'_, f64>, c: MatRef<'_, f64>) -> Result<Mat<f64>> {
    let n = check_square("A", a)?;
    check_cols("C", c, n)?;
    let w = ctrb(a.transpose(), c.transpose())?;
    Ok(w.transpose().to_owned())
}

/// The orthogonal controllability staircase of `(A, B)`.
#[derive(Debug, Clone)]
pub(crate) struct Staircase {
    /// Dimension of the controllable subspace.
    pub controllable_dim: usize,
    /// Eigenvalues of the uncontrollable part (empty when controllable).
    pub uncontrollable_modes: Vec<c64>,
}

/// Default relative rank tolerance of the staircase: `10 n eps`.
pub(crate) fn default_rank_tol(n: usize) -> f64 {
    10.0 * (n.max(1) as f64) * f64::EPSILON
}

/// Orthogonal staircase reduction (Van Dooren / `ctrbf`): repeatedly compress `B` by
/// an SVD and continue on the part of `A` it does not reach.
pub(crate) fn staircase(a: MatRef<'_, f64>, b: MatRef<'_, f64>, tol: f64) -> Result<Staircase> {
    let scale = fro(a).max(fro(b));
    let tol_abs = tol * scale;
    let mut acur = a.to_owned();
    let mut bcur = b.to_owned();
    let mut k = 0;
    loop {
        let nr = acur.nrows();
        if nr == 0 || bcur.ncols() == 0 {
            break;
        }
        let d = svd_full("B (staircase)", bcur.as_ref())?;
        let r = d.s.iter().filter(|&&s| s > tol_abs).count();
        if r == 0 {
            break;
        }
        k += r;
        if r == nr {
            acur = Mat::zeros(0, 0);
            break;
        }
        let at = d.u.transpose() * &acur * &d.u;
        bcur = at.as_ref().submatrix(r, 0, nr - r, r).to_owned();
        acur = at.as_ref().submatrix(r, r, nr - r, nr - r).to_owned();
    }
    let uncontrollable_modes = eigenvalues("A (uncontrollable part)", acur.as_ref())?;
    Ok(Staircase {
        controllable_dim: k,
        uncontrollable_modes,
    })
}

fn check_tol(tol: f64) -> Result<()> {
    if !tol.is_finite() || tol <= 0.0 {
        return Err(SynthError::OutOfRange {
            what: "tol".into(),
            expected: "a finite number > 0".into(),
            got: tol,
        });
    }
    Ok(())
}

/// The dimension of the controllable subspace of `(A, B)`, i.e. `rank ctrb(A, B)`,
/// computed by an orthogonal staircase reduction (no powers of `A` are formed).
///
/// A singular value of a compressed `B` block counts when it exceeds
/// `tol * max(|A|_F, |B|_F)`; `tol = None` uses `10 n eps`.
///
/// # Errors
/// As [`ctrb`]; [`SynthError::OutOfRange`] for a `tol` that is not finite and positive;
/// [`SynthError::Decomposition`] if an SVD fails to converge.
///
/// # Examples
/// ```
/// use agon_synth::structure::controllability_rank;
/// let a = faer::mat![[0.0, 1.0], [0.0, 0.0]];
/// let b = faer::mat![[0.0], [1.0]];
/// assert_eq!(controllability_rank(a.as_ref(), b.as_ref(), None).unwrap(), 2);
/// let b_bad = faer::mat![[1.0], [0.0]];
/// assert_eq!(controllability_rank(a.as_ref(), b_bad.as_ref(), None).unwrap(), 1);
/// ```
///
/// # References
/// P. Van Dooren, "The generalized eigenstructure problem in linear system theory",
/// IEEE TAC 26 (1981), the staircase form; MATLAB `ctrbf`.
pub fn controllability_rank(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    tol: Option<f64>,
) -> Result<usize> {
    let n = check_square("A", a)?;
    check_rows("B", b, n)?;
    let tol = tol.unwrap_or_else(|| default_rank_tol(n));
    check_tol(tol)?;
    Ok(staircase(a, b, tol)?.controllable_dim)
}

/// The dimension of the observable subspace of `(A, C)`, i.e. `rank obsv(A, C)`:
/// [`controllability_rank`] of the dual pair `(A^T, C^T)`.
///
/// # Errors
/// As [`obsv`] and [`controllability_rank`].
///
/// # Examples
/// ```
/// use agon_synth::structure::observability_rank;
/// let a = faer::mat![[0.0, 1.0], [0.0, 0.0]];
/// let c = faer::mat![[0.0, 1.0]]; // velocity only: position unobservable
/// assert_eq!(observability_rank(a.as_ref(), c.as_ref(), None).unwrap(), 1);
/// ```
///
/// # References
/// Duality of controllability and observability, [O10] 9-7.
pub fn observability_rank(
    a: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    tol: Option<f64>,
) -> Result<usize> {
    let n = check_square("A", a)?;
    check_cols("C", c, n)?;
    controllability_rank(a.transpose(), c.transpose(), tol)
}

/// The PBH (Popov-Belevitch-Hautus) test on the unstable modes of `A`:
/// for every eigenvalue `lambda` of `A` outside the stability region of `domain`,
/// `rank [A - lambda I, B] = n`, measured by the smallest singular value of that
/// complex `n x (n + m)` matrix relative to `max(|A|_F, |B|_F, |lambda|)`.
///
/// # Errors
/// As [`ctrb`]; [`SynthError::OutOfRange`] for a `tol` that is not finite and positive;
/// [`SynthError::Decomposition`] if an eigenvalue or SVD computation fails.
///
/// # Examples
/// ```
/// use agon_synth::structure::{pbh_controllability, Domain};
/// // mode +1 is not reached by u
/// let a = faer::mat![[1.0, 0.0], [0.0, -2.0]];
/// let b = faer::mat![[0.0], [1.0]];
/// let r = pbh_controllability(a.as_ref(), b.as_ref(), Domain::Continuous, 1e-8).unwrap();
/// assert!(!r.holds);
/// assert_eq!(r.uncontrollable_modes[0].re, 1.0);
/// ```
///
/// # References
/// M. L. J. Hautus, "Controllability and observability conditions of linear autonomous
/// systems", Indag. Math. 31 (1969); python-control `statesp` stabilizability checks.
pub fn pbh_controllability(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    domain: Domain,
    tol: f64,
) -> Result<PbhReport> {
    let n = check_square("A", a)?;
    check_rows("B", b, n)?;
    check_tol(tol)?;
    let m = b.ncols();
    let norm = fro(a).max(fro(b));
    let mut tested = Vec::new();
    let mut failing = Vec::new();
    for lambda in eigenvalues("A", a)? {
        let unstable = match domain {
            Domain::Continuous => lambda.re >= 0.0,
            Domain::Discrete => lambda.norm() >= 1.0,
        };
        if !unstable {
            continue;
        }
        let pbh = Mat::<c64>::from_fn(n, n + m, |i, j| {
            if j < n {
                let d = if i == j { lambda } else { c64::new(0.0, 0.0) };
                c64::new(a[(i, j)], 0.0) - d
            } else {
                c64::new(b[(i, j - n)], 0.0)
            }
        });
        let sv = svd_full("[A - lambda I, B]", pbh.as_ref())?;
        let sigma_min = sv.s.last().copied().unwrap_or(0.0);
        let scale = norm.max(lambda.norm());
        let relative = if scale > 0.0 { sigma_min / scale } else { 0.0 };
        let mode = PbhMode {
            re: lambda.re,
            im: lambda.im,
            sigma_min,
            relative,
        };
        if relative <= tol {
            failing.push(mode);
        }
        tested.push(mode);
    }
    Ok(PbhReport {
        holds: failing.is_empty(),
        uncontrollable_modes: failing,
        tested,
    })
}

/// Stabilizability of `x' = A x + B u`: the PBH test on every eigenvalue with
/// `Re lambda >= 0` ([`pbh_controllability`] with [`Domain::Continuous`]).
///
/// # Errors
/// As [`pbh_controllability`].
///
/// # Examples
/// ```
/// use agon_synth::structure::{is_stabilizable, DEFAULT_PBH_TOL};
/// let a = faer::mat![[1.0, 0.0], [0.0, -2.0]];
/// let b = faer::mat![[1.0], [0.0]]; // the unstable mode is actuated
/// let r = is_stabilizable(a.as_ref(), b.as_ref(), DEFAULT_PBH_TOL).unwrap();
/// assert!(r.holds);
/// assert!((r.tested[0].sigma_min - 1.0).abs() < 1e-12);
/// ```
///
/// # References
/// Hautus (1969); [ZDG96] K. Zhou, J. Doyle, K. Glover, Robust and Optimal Control,
/// Theorem 3.2.
pub fn is_stabilizable(a: MatRef<'_, f64>, b: MatRef<'_, f64>, tol: f64) -> Result<PbhReport> {
    pbh_controllability(a, b, Domain::Continuous, tol)
}

/// Stabilizability of `x[k+1] = A x[k] + B u[k]`: the PBH test on every eigenvalue with
/// `|lambda| >= 1`.
///
/// # Errors
/// As [`pbh_controllability`].
///
/// # Examples
/// ```
/// use agon_synth::structure::{is_stabilizable_discrete, DEFAULT_PBH_TOL};
/// let a = faer::mat![[0.5, 0.0], [0.0, 2.0]];
/// let b = faer::mat![[1.0], [0.0]]; // |2| >= 1 is not actuated
/// let r = is_stabilizable_discrete(a.as_ref(), b.as_ref(), DEFAULT_PBH_TOL).unwrap();
/// assert!(!r.holds);
/// assert_eq!(r.uncontrollable_modes[0].re, 2.0);
/// ```
///
/// # References
/// Hautus (1969); [ZDG96] Theorem 3.2 (discrete analogue).
pub fn is_stabilizable_discrete(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    tol: f64,
) -> Result<PbhReport> {
    pbh_controllability(a, b, Domain::Discrete, tol)
}

/// Detectability of `x' = A x, y = C x`: for every eigenvalue with `Re lambda >= 0`,
/// `rank [A - lambda I; C] = n` (the PBH test on the dual pair `(A^T, C^T)`).
/// The report's `uncontrollable_modes` are the unobservable unstable modes.
///
/// # Errors
/// As [`obsv`] and [`pbh_controllability`].
///
/// # Examples
/// ```
/// use agon_synth::structure::{is_detectable, DEFAULT_PBH_TOL};
/// let a = faer::mat![[0.0, 1.0], [0.0, 0.0]];
/// let c = faer::mat![[1.0, 0.0]];
/// assert!(is_detectable(a.as_ref(), c.as_ref(), DEFAULT_PBH_TOL).unwrap().holds);
/// ```
///
/// # References
/// Hautus (1969); [ZDG96] Theorem 3.3.
pub fn is_detectable(a: MatRef<'_, f64>, c: MatRef<'_, f64>, tol: f64) -> Result<PbhReport> {
    let n = check_square("A", a)?;
    check_cols("C", c, n)?;
    pbh_controllability(a.transpose(), c.transpose(), Domain::Continuous, tol)
}

/// Detectability in discrete time: the PBH test on every eigenvalue with `|lambda| >= 1`.
///
/// # Errors
/// As [`is_detectable`].
///
/// # Examples
/// ```
/// use agon_synth::structure::{is_detectable_discrete, DEFAULT_PBH_TOL};
/// let a = faer::mat![[0.5, 0.0], [0.0, 1.5]];
/// let c = faer::mat![[1.0, 0.0]]; // the mode 1.5 is not seen
/// let r = is_detectable_discrete(a.as_ref(), c.as_ref(), DEFAULT_PBH_TOL).unwrap();
/// assert!(!r.holds);
/// assert!(r.uncontrollable_modes[0].sigma_min < 1e-12);
/// ```
///
/// # References
/// Hautus (1969); [ZDG96] Theorem 3.3 (discrete analogue).
pub fn is_detectable_discrete(
    a: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    tol: f64,
) -> Result<PbhReport> {
    let n = check_square("A", a)?;
    check_cols("C", c, n)?;
    pbh_controllability(a.transpose(), c.transpose(), Domain::Discrete, tol)
}
