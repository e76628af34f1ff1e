//! Robust multi-input pole placement, Kautsky-Nichols-Van Dooren method 0 [KNV85].
//!
//! With `B = U_0 Z` (`U = [U_0, U_1]` orthogonal, `Z` of full row rank `r`), a vector
//! `x_j` can be a closed-loop eigenvector for the pole `p_j` iff
//! `U_1^T (A - p_j I) x_j = 0`; the gain then follows from
//! `A - B K = X Lambda X^{-1}`:  `K = Z^+ U_0^T (A - X Lambda X^{-1})`.
//! Method 0 sweeps over the columns, replacing each `x_j` by the unit vector of its
//! admissible subspace `S_j` closest to the normal of the other columns, which drives
//! `X` towards orthogonality (a well-conditioned eigenproblem).
//!
//! Complex pairs are handled in real arithmetic: `x = u + i v` is stored as the two
//! columns `(u, v)` with the block `[[sigma, omega], [-omega, sigma]]` in `Lambda`; the
//! update of a pair projects the isotropic vectors `q_1 +- i q_2` of the normal plane
//! of the other columns onto the complex subspace `S_j` (the choice of [TY93] for pairs).

use faer::{c64, Mat, MatRef};

use super::Pole;
use crate::error::Result;
use crate::linalg::kernels::svd_full;

/// What KNV0 produced.
#[derive(Debug, Clone)]
pub(crate) enum KnvOutcome {
    /// The gain.
    Gain {
        /// `m x n` gain.
        k: Mat<f64>,
        /// Sweeps performed.
        iterations: usize,
        /// Condition number of `X` with unit columns.
        condition: f64,
    },
    /// `X` is numerically singular.
    Singular {
        /// `sigma_min / sigma_max` of `X` with unit columns.
        reciprocal_condition: f64,
    },
}

/// Admissible eigenvector subspace of one pole (orthonormal columns).
enum Space {
    Real(Mat<f64>),
    Complex(Mat<c64>),
}

const MAX_SWEEPS: usize = 30;
const RTOL: f64 = 1e-3;

fn unit_columns(x: MatRef<'_, f64>) -> Mat<f64> {
    let mut y = x.to_owned();
    for j in 0..y.ncols() {
        let nrm = (0..y.nrows())
            .map(|i| y[(i, j)] * y[(i, j)])
            .sum::<f64>()
            .sqrt();
        if nrm > 0.0 {
            for i in 0..y.nrows() {
                y[(i, j)] /= nrm;
            }
        }
    }
    y
}

/// `(|det|, sigma_min / sigma_max)` of `X` with unit columns.
fn measure(x: MatRef<'_, f64>) -> Result<(f64, f64)> {
    let sv = svd_full("X", unit_columns(x).as_ref())?;
    let det = sv.s.iter().product::<f64>();
    let smax = sv.s.first().copied().unwrap_or(0.0);
    let smin = sv.s.last().copied().unwrap_or(0.0);
    Ok((det, if smax > 0.0 { smin / smax } else { 0.0 }))
}

/// The `n x c` orthonormal normal space of all columns of `x` except `skip`.
fn normal_space(x: MatRef<'_, f64>, skip: &[usize]) -> Result<Mat<f64>> {
    let n = x.nrows();
    let keep: Vec<usize> = (0..x.ncols()).filter(|j| !skip.contains(j)).collect();
    let others = Mat::from_fn(n, keep.len(), |i, j| x[(i, keep[j])]);
    let sv = svd_full("X without column", others.as_ref())?;
    let c = skip.len();
    Ok(sv.u.as_ref().submatrix(0, n - c, n, c).to_owned())
}

/// KNV method 0 for `rank B = r >= 2`, every pole's multiplicity at most `r`.
pub(crate) fn knv0(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    r: usize,
    poles: &[Pole],
) -> Result<KnvOutcome> {
    let n = a.nrows();
    let m = b.ncols();
    let sb = svd_full("B", b)?;
    let u0 = sb.u.as_ref().submatrix(0, 0, n, r).to_owned();
    let u1 = sb.u.as_ref().submatrix(0, r, n, n - r).to_owned();
    // Z^+ = V_r diag(1 / s_r), so that B Z^+ U_0^T = U_0 U_0^T.
    let zpinv = Mat::from_fn(m, r, |i, j| sb.v[(i, j)] / sb.s[j]);

    // Real block-diagonal Lambda and the column layout.
    let mut lambda = Mat::<f64>::zeros(n, n);
    let mut starts = Vec::with_capacity(poles.len());
    let mut col = 0;
    for p in poles {
        starts.push(col);
        match *p {
            Pole::Real(s) => {
                lambda[(col, col)] = s;
                col += 1;
            }
            Pole::Pair(s, w) => {
                lambda[(col, col)] = s;
                lambda[(col + 1, col + 1)] = s;
                lambda[(col, col + 1)] = w;
                lambda[(col + 1, col)] = -w;
                col += 2;
            }
        }
    }

    let gain = |x: MatRef<'_, f64>| -> Result<Option<(Mat<f64>, f64)>> {
        let (_, rcond) = measure(x)?;
        if rcond < 1e-13 {
            return Ok(None);
        }
        let sv = svd_full("X", x)?;
        let xinv = Mat::from_fn(n, n, |i, j| {
            (0..n)
                .map(|l| sv.v[(i, l)] * sv.u[(j, l)] / sv.s[l])
                .sum::<f64>()
        });
        let mcl = x * &lambda * &xinv;
        let k = &zpinv * u0.transpose() * (a - &mcl);
        Ok(Some((k, 1.0 / rcond)))
    };

    if r == n {
        // X = I: A - B K = Lambda directly.
        return Ok(match gain(Mat::<f64>::identity(n, n).as_ref())? {
            Some((k, condition)) => KnvOutcome::Gain {
                k,
                iterations: 0,
                condition,
            },
            None => KnvOutcome::Singular {
                reciprocal_condition: 0.0,
            },
        });
    }

    // Admissible subspaces S_j = ker U_1^T (A - p_j I), and the initial X.
    let mut spaces = Vec::with_capacity(poles.len());
    let mut x = Mat::<f64>::zeros(n, n);
    for (idx, p) in poles.iter().enumerate() {
        let occurrence = poles[..idx].iter().filter(|q| *q == p).count();
        let weights: Vec<f64> = (0..r)
            .map(|l| {
                if occurrence == 0 || l == (occurrence - 1) % r {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        let j = starts[idx];
        match *p {
            Pole::Real(s) => {
                let shifted = Mat::from_fn(n, n, |i, k| a[(i, k)] - if i == k { s } else { 0.0 });
                let sm = u1.transpose() * &shifted;
                let sv = svd_full("U1^T (A - p I)", sm.as_ref())?;
                let ker = sv.v.as_ref().submatrix(0, n - r, n, r).to_owned();
                let v: Vec<f64> = (0..n)
                    .map(|i| (0..r).map(|l| ker[(i, l)] * weights[l]).sum())
                    .collect();
                let nrm = v
                    .iter()
                    .map(|t| t * t)
                    .sum::<f64>()
                    .sqrt()
                    .max(f64::MIN_POSITIVE);
                for i in 0..n {
                    x[(i, j)] = v[i] / nrm;
                }
                spaces.push(Space::Real(ker));
            }
            Pole::Pair(s, w) => {
                let z = c64::new(s, w);
                let shifted = Mat::<c64>::from_fn(n, n, |i, k| {
                    c64::new(a[(i, k)], 0.0) - if i == k { z } else { c64::new(0.0, 0.0) }
                });
                let u1c = Mat::<c64>::from_fn(n - r, n, |i, k| c64::new(u1[(k, i)], 0.0));
                let sm = &u1c * &shifted;
                let sv = svd_full("U1^T (A - p I)", sm.as_ref())?;
                let ker = sv.v.as_ref().submatrix(0, n - r, n, r).to_owned();
                let v: Vec<c64> = (0..n)
                    .map(|i| (0..r).map(|l| ker[(i, l)] * weights[l]).sum())
                    .collect();
                let nrm = v
                    .iter()
                    .map(|t| t.norm_sqr())
                    .sum::<f64>()
                    .sqrt()
                    .max(f64::MIN_POSITIVE);
                for i in 0..n {
                    x[(i, j)] = v[i].re / nrm;
                    x[(i, j + 1)] = v[i].im / nrm;
                }
                spaces.push(Space::Complex(ker));
            }
        }
    }

    let mut best = x.clone();
    let (mut det_old, _) = measure(x.as_ref())?;
    let mut best_det = det_old;
    let mut sweeps = 0;
    let sqrt_eps = f64::EPSILON.sqrt();
    while sweeps < MAX_SWEEPS {
        sweeps += 1;
        for (idx, space) in spaces.iter().enumerate() {
            let j = starts[idx];
            match space {
                Space::Real(ker) => {
                    let q = normal_space(x.as_ref(), &[j])?;
                    let c = ker.transpose() * &q;
                    let y = ker * &c;
                    let nrm = (0..n).map(|i| y[(i, 0)] * y[(i, 0)]).sum::<f64>().sqrt();
                    if nrm > 1e-10 {
                        for i in 0..n {
                            x[(i, j)] = y[(i, 0)] / nrm;
                        }
                    }
                }
                Space::Complex(ker) => {
                    let q = normal_space(x.as_ref(), &[j, j + 1])?;
                    let mut pick: Option<(f64, Vec<c64>)> = None;
                    for sign in [1.0, -1.0] {
                        let z: Vec<c64> = (0..n)
                            .map(|i| c64::new(q[(i, 0)], sign * q[(i, 1)]))
                            .collect();
                        // y = ker (ker^H z)
                        let c: Vec<c64> = (0..r)
                            .map(|l| (0..n).map(|i| ker[(i, l)].conj() * z[i]).sum())
                            .collect();
                        let y: Vec<c64> = (0..n)
                            .map(|i| (0..r).map(|l| ker[(i, l)] * c[l]).sum())
                            .collect();
                        let nrm = y.iter().map(|t| t.norm_sqr()).sum::<f64>().sqrt();
                        if pick.as_ref().is_none_or(|(best_n, _)| nrm > *best_n) {
                            pick = Some((nrm, y));
                        }
                    }
                    if let Some((nrm, y)) = pick {
                        if nrm > 1e-10 {
                            for i in 0..n {
                                x[(i, j)] = y[i].re / nrm;
                                x[(i, j + 1)] = y[i].im / nrm;
                            }
                        }
                    }
                }
            }
        }
        let (det, _) = measure(x.as_ref())?;
        if det > best_det {
            best_det = det;
            best = x.clone();
        }
        let det_c = det.max(sqrt_eps);
        let change = ((det_c - det_old) / det_c).abs();
        det_old = det;
        if change < RTOL && det_c > sqrt_eps {
            break;
        }
    }
    Ok(match gain(best.as_ref())? {
        Some((k, condition)) => KnvOutcome::Gain {
            k,
            iterations: sweeps,
            condition,
        },
        None => {
            let (_, rcond) = measure(best.as_ref())?;
            KnvOutcome::Singular {
                reciprocal_condition: rcond,
            }
        }
    })
}
