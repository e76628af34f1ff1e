//! Matching the achieved eigenvalues to the requested poles: the minimum-cost
//! (Hungarian) assignment and the matched relative errors against the tolerances.

use faer::c64;

use super::poles::{pair_tol, pole_tolerance, PLACE_TOL};

/// Minimum-cost assignment (Hungarian algorithm, O(n^3)) of the rows of a square cost
/// matrix to its columns; returns `col_of_row`.
pub(crate) fn hungarian(cost: &[Vec<f64>]) -> Vec<usize> {
    let n = cost.len();
    let inf = f64::INFINITY;
    let mut u = vec![0.0; n + 1];
    let mut v = vec![0.0; n + 1];
    let mut p = vec![0usize; n + 1];
    let mut way = vec![0usize; n + 1];
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        let mut minv = vec![inf; n + 1];
        let mut used = vec![false; n + 1];
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = inf;
            let mut j1 = 0;
            for j in 1..=n {
                if !used[j] {
                    let cur = cost[i0 - 1][j - 1] - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=n {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut col_of_row = vec![0; n];
    for j in 1..=n {
        if p[j] > 0 {
            col_of_row[p[j] - 1] = j - 1;
        }
    }
    col_of_row
}

/// `max_i |achieved - target| / max(|target|, 1)` under the minimum-cost matching.
pub(crate) fn matched_pole_error(targets: &[c64], achieved: &[c64]) -> f64 {
    matched_errors(targets, achieved).0
}

/// The matched error and, for the pole with the largest ratio of its error to its
/// tolerance [`pole_tolerance`] (multiplicity counted among `targets`), that ratio and
/// tolerance: `(max error, max ratio, tolerance of the worst pole)`.
pub(crate) fn matched_errors(targets: &[c64], achieved: &[c64]) -> (f64, f64, f64) {
    if targets.len() != achieved.len() || targets.is_empty() {
        return if targets.len() == achieved.len() {
            (0.0, 0.0, PLACE_TOL)
        } else {
            (f64::INFINITY, f64::INFINITY, PLACE_TOL)
        };
    }
    let cost = error_matrix(targets, achieved);
    let assign = hungarian(&cost);
    let mut worst = (0.0_f64, -1.0_f64, PLACE_TOL);
    for (i, &j) in assign.iter().enumerate() {
        let t = targets[i];
        let k = targets
            .iter()
            .filter(|z| (*z - t).norm() <= pair_tol(t.re, t.im))
            .count();
        let tol = pole_tolerance(k);
        let e = cost[i][j];
        let ratio = if e.is_finite() {
            e / tol
        } else {
            f64::INFINITY
        };
        worst.0 = worst.0.max(if e.is_nan() { f64::INFINITY } else { e });
        if ratio > worst.1 {
            worst.1 = ratio;
            worst.2 = tol;
        }
    }
    worst
}

fn error_matrix(targets: &[c64], achieved: &[c64]) -> Vec<Vec<f64>> {
    targets
        .iter()
        .map(|t| {
            achieved
                .iter()
                .map(|a| {
                    let e = (a - t).norm() / t.norm().max(1.0);
                    if e.is_nan() {
                        f64::INFINITY
                    } else {
                        e
                    }
                })
                .collect()
        })
        .collect()
}
