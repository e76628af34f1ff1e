//! What the task-space laws share: their buffers in the [`LawWorkspace`], the task
//! kinematics `y = h(q)`, `J`, `J qd`, `Jdot qd` at a state, the singularity guard, and
//! small in-place dense solvers (Cholesky, LU with partial pivoting, cyclic Jacobi) so
//! that a call allocates nothing once the buffers exist.
//!
//! # References
//! docs/models.md 4.1, 4.2; Golub, Van Loan, *Matrix Computations*, 4th ed., 2013,
//! sec. 3.2 (LU), 4.2 (Cholesky), 8.5 (Jacobi).

use agon_plant::{Data, OutputMap, Terms};
use nalgebra::{DMatrix, DVector};

use super::{check_out, LawInput, LawWorkspace};
use crate::error::{Result, SynthError};

/// Scratch of a task-space law with `ny` outputs on a system with `nq` coordinates.
#[derive(Debug, Clone)]
pub(crate) struct TaskBuffers {
    pub ny: usize,
    pub nq: usize,
    /// `y = h(q)`.
    pub y: DVector<f64>,
    /// `e = y - y_d`.
    pub e: DVector<f64>,
    /// `edot = ydot - yd_d`.
    pub ed: DVector<f64>,
    /// `ydot = J qd`.
    pub ydot: DVector<f64>,
    /// `Jdot qd`.
    pub jdqd: DVector<f64>,
    /// An `ny` vector: the outer loop `u`, a task force.
    pub u: DVector<f64>,
    /// A second `ny` vector (right-hand sides, products).
    pub b: DVector<f64>,
    /// A third `ny` vector.
    pub s: DVector<f64>,
    /// `J(q)`.
    pub j: DMatrix<f64>,
    /// `ny x ny` work matrices.
    pub g: DMatrix<f64>,
    pub gw: DMatrix<f64>,
    /// `M^-1 J^T` (`nq x ny`).
    pub mj: DMatrix<f64>,
    /// `nq x nq` work matrix (a factorization of `M` or of a square `J`).
    pub l: DMatrix<f64>,
    /// `nq` vectors.
    pub xi: DVector<f64>,
    pub tq: DVector<f64>,
    pub col: DVector<f64>,
    /// Row permutation of an LU factorization.
    pub perm: Vec<usize>,
}

impl TaskBuffers {
    pub(crate) fn new(ny: usize, nq: usize) -> Self {
        let v = |n| DVector::zeros(n);
        Self {
            ny,
            nq,
            y: v(ny),
            e: v(ny),
            ed: v(ny),
            ydot: v(ny),
            jdqd: v(ny),
            u: v(ny),
            b: v(ny),
            s: v(ny),
            j: DMatrix::zeros(ny, nq),
            g: DMatrix::zeros(ny, ny),
            gw: DMatrix::zeros(ny, ny),
            mj: DMatrix::zeros(nq, ny),
            l: DMatrix::zeros(nq, nq),
            xi: v(nq),
            tq: v(nq),
            col: v(nq),
            perm: vec![0; nq],
        }
    }
}

/// The parts of a workspace a task-space law uses at once.
pub(crate) struct TaskParts<'w> {
    pub terms: &'w mut Terms,
    pub data: &'w mut Data,
    pub tb: &'w mut TaskBuffers,
}

impl LawWorkspace {
    /// The task buffers for `(ny, nq)` (made on first use), with the plant's parts.
    pub(crate) fn task_parts(&mut self, ny: usize, nq: usize) -> TaskParts<'_> {
        let fits = matches!(&self.task, Some(t) if t.ny == ny && t.nq == nq);
        if !fits {
            self.task = None;
        }
        let tb = self.task.get_or_insert_with(|| TaskBuffers::new(ny, nq));
        TaskParts {
            terms: &mut self.terms,
            data: &mut self.data,
            tb,
        }
    }
}

/// Checks a task-space law's inputs: the workspace against `nq`, the output map
/// against the model, the reference point against `ny`, the output buffer (if any)
/// against `nq`, and the state. Returns `(ny, nq)`.
pub(crate) fn check_task(
    at: &LawInput<'_>,
    ws: &LawWorkspace,
    output: &dyn OutputMap,
    w: Option<&[f64]>,
) -> Result<(usize, usize)> {
    let nq = at.sys.nq();
    super::check_ws(nq, ws)?;
    if output.nq_out() != nq {
        return Err(SynthError::DimensionMismatch {
            what: "output map y = h(q)".into(),
            expected: format!("a map of nq = {nq} coordinates"),
            got: format!("nq = {}", output.nq_out()),
        });
    }
    let ny = output.ny();
    crate::error::check_len("reference y_d", &at.r.q, ny)?;
    crate::error::check_len("reference yd_d", &at.r.qd, ny)?;
    crate::error::check_len("reference ydd_d", &at.r.qdd, ny)?;
    if let Some(w) = w {
        check_out(nq, w)?;
    }
    at.sys.check_state(at.q, at.qd)?;
    Ok((ny, nq))
}

/// `y`, `J`, `ydot = J qd`, `e = y - y_d`, `edot = ydot - yd_d` and (if asked)
/// `Jdot qd` into the buffers.
pub(crate) fn task_kinematics(
    output: &dyn OutputMap,
    at: &LawInput<'_>,
    tb: &mut TaskBuffers,
    with_jdqd: bool,
) -> Result<()> {
    output.output(at.q, &mut tb.y)?;
    output.jacobian(at.q, &mut tb.j)?;
    if with_jdqd {
        output.jacobian_dot_qd(at.q, at.qd, &mut tb.jdqd)?;
    }
    for i in 0..tb.ny {
        let mut yd = 0.0;
        for k in 0..tb.nq {
            yd += tb.j[(i, k)] * at.qd[k];
        }
        tb.ydot[i] = yd;
        tb.e[i] = tb.y[i] - at.r.q[i];
        tb.ed[i] = yd - at.r.qd[i];
    }
    Ok(())
}

/// `x^T A y` for a square `A`.
pub(crate) fn quad(a: &DMatrix<f64>, x: &DVector<f64>, y: &DVector<f64>) -> f64 {
    let mut s = 0.0;
    for i in 0..a.nrows() {
        let mut r = 0.0;
        for k in 0..a.ncols() {
            r += a[(i, k)] * y[k];
        }
        s += x[i] * r;
    }
    s
}

/// The singularity guard of [K87]: refuses unless `sigma_min(J) >= guard`.
///
/// `sigma_min^2` is the smallest eigenvalue of `J J^T`, found by cyclic Jacobi in
/// place; where it falls below `guard^2` the refusal reports `sigma_min` from an
/// SVD of `J` (the one allocation, on the refusal path only).
///
/// # Errors
/// [`SynthError::SingularJacobian`] with the configuration and `sigma_min`.
pub(crate) fn singularity_guard(
    law: &str,
    q: &[f64],
    tb: &mut TaskBuffers,
    guard: f64,
) -> Result<()> {
    let (ny, nq) = (tb.ny, tb.nq);
    for a in 0..ny {
        for b in 0..=a {
            let mut s = 0.0;
            for k in 0..nq {
                s += tb.j[(a, k)] * tb.j[(b, k)];
            }
            tb.gw[(a, b)] = s;
            tb.gw[(b, a)] = s;
        }
    }
    let lam = sym_min_eigenvalue(&mut tb.gw);
    if lam >= guard * guard {
        return Ok(());
    }
    let sigma_min = smallest_singular_value(&tb.j);
    if sigma_min >= guard {
        return Ok(());
    }
    Err(SynthError::SingularJacobian {
        law: law.to_string(),
        q: q.to_vec(),
        sigma_min,
        guard,
    })
}

/// The smallest of the `min(rows, cols)` singular values of `a`, from nalgebra's SVD
/// (allocates). `0` for a matrix whose SVD does not converge (treated as singular).
pub(crate) fn smallest_singular_value(a: &DMatrix<f64>) -> f64 {
    a.clone()
        .try_svd(false, false, f64::EPSILON, 200)
        .map_or(0.0, |s| s.singular_values.min())
}

/// The smallest eigenvalue of the symmetric matrix `a` by the cyclic Jacobi method
/// (Golub, Van Loan 8.5.3); `a` is overwritten (its diagonal ends as the spectrum).
pub(crate) fn sym_min_eigenvalue(a: &mut DMatrix<f64>) -> f64 {
    let n = a.nrows();
    for _sweep in 0..60 {
        let mut off = 0.0;
        let mut scale = 0.0;
        for i in 0..n {
            scale += a[(i, i)] * a[(i, i)];
            for j in 0..n {
                if i != j {
                    off += a[(i, j)] * a[(i, j)];
                }
            }
        }
        if off <= f64::EPSILON * f64::EPSILON * scale.max(f64::MIN_POSITIVE) {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[(p, q)];
                if apq == 0.0 {
                    continue;
                }
                let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[(k, p)], a[(k, q)]);
                    a[(k, p)] = c * akp - s * akq;
                    a[(k, q)] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[(p, k)], a[(q, k)]);
                    a[(p, k)] = c * apk - s * aqk;
                    a[(q, k)] = s * apk + c * aqk;
                }
            }
        }
    }
    (0..n).map(|i| a[(i, i)]).fold(f64::INFINITY, f64::min)
}

/// `A = L L^T` in place (the lower triangle of `a` becomes `L`); `false` unless `A`
/// is numerically positive definite.
pub(crate) fn cholesky_in_place(a: &mut DMatrix<f64>) -> bool {
    let n = a.nrows();
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        a[(j, j)] = d;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / d;
        }
    }
    true
}

/// Solves `L L^T x = b` in place for the factor of [`cholesky_in_place`].
pub(crate) fn cholesky_solve(l: &DMatrix<f64>, b: &mut DVector<f64>) {
    let n = l.nrows();
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

/// `P A = L U` in place with partial pivoting (`perm[i]` is the row of `A` in row
/// `i`); `false` for an exactly singular pivot.
pub(crate) fn lu_in_place(a: &mut DMatrix<f64>, perm: &mut [usize]) -> bool {
    let n = a.nrows();
    for (i, p) in perm.iter_mut().enumerate() {
        *p = i;
    }
    for k in 0..n {
        let mut piv = k;
        for i in k + 1..n {
            if a[(i, k)].abs() > a[(piv, k)].abs() {
                piv = i;
            }
        }
        if a[(piv, k)] == 0.0 {
            return false;
        }
        if piv != k {
            a.swap_rows(k, piv);
            perm.swap(k, piv);
        }
        for i in k + 1..n {
            let f = a[(i, k)] / a[(k, k)];
            a[(i, k)] = f;
            for j in k + 1..n {
                a[(i, j)] -= f * a[(k, j)];
            }
        }
    }
    true
}

/// Solves `A x = b` from the factors of [`lu_in_place`]; `x` into `out`.
pub(crate) fn lu_solve(
    lu: &DMatrix<f64>,
    perm: &[usize],
    b: &DVector<f64>,
    out: &mut DVector<f64>,
) {
    let n = lu.nrows();
    for i in 0..n {
        let mut s = b[perm[i]];
        for k in 0..i {
            s -= lu[(i, k)] * out[k];
        }
        out[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = out[i];
        for k in i + 1..n {
            s -= lu[(i, k)] * out[k];
        }
        out[i] = s / lu[(i, i)];
    }
}

/// Checks a gain matrix's shape and symmetry.
pub(crate) fn check_gain(what: &str, k: &DMatrix<f64>, n: usize) -> Result<()> {
    if k.nrows() != n || k.ncols() != n {
        return Err(SynthError::DimensionMismatch {
            what: what.into(),
            expected: format!("{n}x{n}"),
            got: format!("{}x{}", k.nrows(), k.ncols()),
        });
    }
    if let Some(&value) = k.iter().find(|v| !v.is_finite()) {
        return Err(SynthError::NonFinite {
            what: what.into(),
            value,
        });
    }
    let norm = k.norm();
    let asym = (k - k.transpose()).norm();
    if asym > 1e-12 * norm.max(f64::MIN_POSITIVE) {
        return Err(SynthError::NotSymmetric {
            what: what.into(),
            asymmetry: asym / norm,
        });
    }
    Ok(())
}

/// `k I_n`.
/// The stiffness (`damping = false`) or damping gain of a law built from `s`, of size
/// `n`: the diagonal of [`super::DiagonalGains`] when given, else the scalar gain times `I`.
pub(crate) fn setup_gain(s: &super::LawSetup<'_>, damping: bool, n: usize) -> Result<DMatrix<f64>> {
    match s.diagonal {
        Some(d) => {
            let (v, what) = if damping {
                (&d.kd, "K_d diagonal")
            } else {
                (&d.kp, "K_p diagonal")
            };
            if v.len() != n {
                return Err(crate::SynthError::DimensionMismatch {
                    what: what.into(),
                    expected: format!("{n} entries"),
                    got: format!("{}", v.len()),
                });
            }
            Ok(DMatrix::from_diagonal(
                &nalgebra::DVector::from_column_slice(v),
            ))
        }
        None => Ok(scalar_gain(
            if damping { s.gains.kv } else { s.gains.kp },
            n,
        )),
    }
}

pub(crate) fn scalar_gain(k: f64, n: usize) -> DMatrix<f64> {
    DMatrix::from_diagonal_element(n, n, k)
}

/// The output map a registered task-space law needs, or the refusal.
pub(crate) fn need_output<'a>(
    law: &str,
    output: Option<&'a agon_plant::ChainOutput>,
) -> Result<&'a agon_plant::ChainOutput> {
    output.ok_or_else(|| SynthError::MissingOutputMap { law: law.into() })
}
