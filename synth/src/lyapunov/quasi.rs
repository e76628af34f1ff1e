//! Back substitution for the quasi-triangular Sylvester and Stein equations that
//! Bartels-Stewart reduces to ([BS72] section 2; LAPACK `dtrsyl`).

use faer::linalg::matmul::matmul;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{Accum, Mat, MatMut, MatRef, Par};

use crate::linalg::schur::blocks;

/// Solves the `k x k` system `m x = b` (`k <= 4`) in place by Gaussian elimination with
/// complete pivoting. Pivots below `smin` are replaced by `smin`; returns whether that
/// happened (the small system, hence the equation, is singular to working precision).
#[allow(clippy::needless_range_loop)] // index arithmetic mirrors the elimination
fn solve_small(m: &mut [[f64; 4]; 4], b: &mut [f64; 4], k: usize, smin: f64) -> bool {
    let mut perturbed = false;
    let mut colperm = [0usize, 1, 2, 3];
    for p in 0..k {
        let (mut pi, mut pj, mut best) = (p, p, -1.0);
        for (i, row) in m.iter().enumerate().take(k).skip(p) {
            for (j, v) in row.iter().enumerate().take(k).skip(p) {
                if v.abs() > best {
                    best = v.abs();
                    pi = i;
                    pj = j;
                }
            }
        }
        m.swap(p, pi);
        b.swap(p, pi);
        if pj != p {
            for row in m.iter_mut() {
                row.swap(p, pj);
            }
            colperm.swap(p, pj);
        }
        if m[p][p].abs() < smin {
            m[p][p] = if m[p][p] < 0.0 { -smin } else { smin };
            perturbed = true;
        }
        for i in p + 1..k {
            let f = m[i][p] / m[p][p];
            if f != 0.0 {
                for j in p..k {
                    m[i][j] -= f * m[p][j];
                }
                b[i] -= f * b[p];
            }
        }
    }
    let mut x = [0.0; 4];
    for p in (0..k).rev() {
        let mut s = b[p];
        for j in p + 1..k {
            s -= m[p][j] * x[j];
        }
        x[p] = s / m[p][p];
    }
    for p in 0..k {
        b[colperm[p]] = x[p];
    }
    perturbed
}

/// Solves the small system of the `mi x nj` block of `f` at `(i0, j0)`: the unknowns
/// are the block's entries in column-major order (`r + c mi`), the right-hand side the
/// block of `f`, and `coef(r, s, c, d)` the coefficient of unknown `(s, d)` in equation
/// `(r, c)`. Returns the solution in that order and whether a pivot was perturbed
/// ([`solve_small`]).
fn solve_block(
    f: MatRef<'_, f64>,
    (i0, mi): (usize, usize),
    (j0, nj): (usize, usize),
    smin: f64,
    coef: impl Fn(usize, usize, usize, usize) -> f64,
) -> ([f64; 4], bool) {
    let mut mm = [[0.0; 4]; 4];
    let mut rhs = [0.0; 4];
    for c in 0..nj {
        for r in 0..mi {
            let row = r + c * mi;
            rhs[row] = f[(i0 + r, j0 + c)];
            for d in 0..nj {
                for s in 0..mi {
                    mm[row][s + d * mi] += coef(r, s, c, d);
                }
            }
        }
    }
    let perturbed = solve_small(&mut mm, &mut rhs, mi * nj, smin);
    (rhs, perturbed)
}

/// `F[0..i0, j] -= y TA[0..i0, k]`: takes a solved unknown's contribution `y` (through
/// column `k` of `TA`) out of the rows of column `j` above its block; nothing for `y = 0`.
fn eliminate_above(
    mut f: MatMut<'_, f64>,
    ta: MatRef<'_, f64>,
    i0: usize,
    k: usize,
    j: usize,
    y: f64,
) {
    if y != 0.0 {
        let col = ta.col(k);
        let mut fc = f.rb_mut().col_mut(j);
        for r in 0..i0 {
            fc[r] -= col[r] * y;
        }
    }
}

fn smin_of(ta: MatRef<'_, f64>, tb: MatRef<'_, f64>) -> f64 {
    let scale = ta.norm_max().max(tb.norm_max());
    (f64::EPSILON * scale).max(f64::MIN_POSITIVE * 1e10)
}

/// Overwrites `f` with the `Y` of `TA Y + Y TB = F`, `TA` (`m x m`) and `TB` (`n x n`)
/// upper quasi-triangular. Returns `true` if the equation is singular to working
/// precision (some `lambda(TA) + lambda(TB)` is zero); `Y` is then a perturbed solution.
#[allow(clippy::needless_range_loop)]
pub(crate) fn sylvester_quasi(
    ta: MatRef<'_, f64>,
    tb: MatRef<'_, f64>,
    mut f: MatMut<'_, f64>,
) -> bool {
    let ba = blocks(ta);
    let bb = blocks(tb);
    let smin = smin_of(ta, tb);
    let mut singular = false;
    for &(j0, nj) in &bb {
        if j0 > 0 {
            let (left, right) = f.rb_mut().split_at_col_mut(j0);
            matmul(
                right.subcols_mut(0, nj),
                Accum::Add,
                left.rb(),
                tb.submatrix(0, j0, j0, nj),
                -1.0,
                Par::Seq,
            );
        }
        for &(i0, mi) in ba.iter().rev() {
            // (TA Y)_{rc} + (Y TB)_{rc}: TA couples rows within a column, TB columns
            // within a row.
            let (rhs, perturbed) = solve_block(f.rb(), (i0, mi), (j0, nj), smin, |r, s, c, d| {
                let mut v = 0.0;
                if d == c {
                    v += ta[(i0 + r, i0 + s)];
                }
                if s == r {
                    v += tb[(j0 + d, j0 + c)];
                }
                v
            });
            singular |= perturbed;
            for c in 0..nj {
                for s in 0..mi {
                    let y = rhs[s + c * mi];
                    f[(i0 + s, j0 + c)] = y;
                    eliminate_above(f.rb_mut(), ta, i0, i0 + s, j0 + c, y);
                }
            }
        }
    }
    singular
}

/// Overwrites `f` with the `W` of `TA W TB - W = F`, `TA` and `TB` upper
/// quasi-triangular. Returns `true` if singular to working precision (some
/// `lambda(TA) lambda(TB) = 1`).
#[allow(clippy::needless_range_loop)]
pub(crate) fn stein_quasi(
    ta: MatRef<'_, f64>,
    tb: MatRef<'_, f64>,
    mut f: MatMut<'_, f64>,
) -> bool {
    let m = ta.nrows();
    let ba = blocks(ta);
    let bb = blocks(tb);
    let smin = smin_of(ta, tb).max(f64::EPSILON);
    let mut singular = false;
    let mut v = Mat::<f64>::zeros(m, 2);
    for &(j0, nj) in &bb {
        if j0 > 0 {
            let mut vj = v.as_mut().subcols_mut(0, nj);
            matmul(
                vj.rb_mut(),
                Accum::Replace,
                f.rb().subcols(0, j0),
                tb.submatrix(0, j0, j0, nj),
                1.0,
                Par::Seq,
            );
            matmul(
                f.rb_mut().subcols_mut(j0, nj),
                Accum::Add,
                ta,
                vj.rb(),
                -1.0,
                Par::Seq,
            );
        }
        for &(i0, mi) in ba.iter().rev() {
            // (TA W TB)_{rc} - W_{rc}.
            let (rhs, perturbed) = solve_block(f.rb(), (i0, mi), (j0, nj), smin, |r, s, c, d| {
                let v = ta[(i0 + r, i0 + s)] * tb[(j0 + d, j0 + c)];
                if s == r && d == c {
                    v - 1.0
                } else {
                    v
                }
            });
            singular |= perturbed;
            for c in 0..nj {
                for s in 0..mi {
                    f[(i0 + s, j0 + c)] = rhs[s + c * mi];
                }
            }
            for c in 0..nj {
                for s in 0..mi {
                    let mut p = 0.0;
                    for d in 0..nj {
                        p += rhs[s + d * mi] * tb[(j0 + d, j0 + c)];
                    }
                    eliminate_above(f.rb_mut(), ta, i0, i0 + s, j0 + c, p);
                }
            }
        }
    }
    singular
}
