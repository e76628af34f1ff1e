//! The thesis's closed-form torque allocation with a null-space bias [Y97 (3.6)].

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::error::{check_len, Result, SynthError};

/// A motor torque that left its bounds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoundViolation {
    /// Motor index (0-based).
    pub motor: usize,
    /// The torque (N m).
    pub torque: f64,
    /// The bound it crossed (N m).
    pub bound: f64,
}

/// Result of the bias allocation: the torques and every bound they violate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BiasAllocation {
    /// Motor torques `T` (N m).
    pub torques: Vec<f64>,
    /// Bounds the torques violate (empty when all hold). The method never clips.
    pub violations: Vec<BoundViolation>,
}

/// `T = B^+ w + (I - B^+ B) N` with `B = r W(q)` and a constant bias vector `N`
/// (the thesis uses the same value for every motor).
///
/// `B^+ w` is the minimum-norm solution of `B T = w` and the second term is the
/// bias projected onto the null space of `B`, which adds internal tension without
/// changing the net force. Nothing keeps the result positive: large wrenches make
/// some torques negative, i.e. slack tendons. The violations of `[t_min, t_max]`
/// are reported, never clipped.
///
/// # Errors
/// Shape mismatches, non-finite input, `t_min > t_max`.
///
/// # Examples
/// ```
/// use nalgebra::DMatrix;
/// // Thesis rig at the origin: W = [[-1, 0, 1, 0], [0, -1, 0, 1]], r = 0.01.
/// let b = DMatrix::from_row_slice(2, 4, &[-0.01, 0.0, 0.01, 0.0, 0.0, -0.01, 0.0, 0.01]);
/// let a = agon_synth::bias_allocation(&b, &[0.0, 0.0], &[0.055; 4], 0.0, f64::INFINITY).unwrap();
/// assert!(a.torques.iter().all(|t| (t - 0.055).abs() < 1e-12));
/// ```
///
/// # References
/// [Y97] eqs. (3.6), (3.31).
pub fn bias_allocation(
    b: &DMatrix<f64>,
    w: &[f64],
    bias: &[f64],
    t_min: f64,
    t_max: f64,
) -> Result<BiasAllocation> {
    let (nw, nt) = (b.nrows(), b.ncols());
    check_len("w (generalized force)", w, nw)?;
    check_len("bias N", bias, nt)?;
    if t_min.is_nan() || t_max.is_nan() || t_min > t_max {
        return Err(SynthError::OutOfRange {
            what: "torque bounds".into(),
            expected: format!("t_min <= t_max (t_max = {t_max})"),
            got: t_min,
        });
    }
    if let Some(&value) = b.iter().find(|x| !x.is_finite()) {
        return Err(SynthError::NonFinite {
            what: "B = r W(q)".into(),
            value,
        });
    }
    let pinv = b
        .clone()
        .pseudo_inverse(1e-12)
        .map_err(|e| SynthError::OutOfRange {
            what: "B = r W(q)".into(),
            expected: format!("a matrix with a pseudo-inverse ({e})"),
            got: f64::NAN,
        })?;
    let wv = DVector::from_column_slice(w);
    let nv = DVector::from_column_slice(bias);
    let t = &pinv * &wv + &nv - &pinv * (b * &nv);
    let violations = t
        .iter()
        .enumerate()
        .filter_map(|(i, &ti)| {
            if ti < t_min {
                Some(BoundViolation {
                    motor: i,
                    torque: ti,
                    bound: t_min,
                })
            } else if ti > t_max {
                Some(BoundViolation {
                    motor: i,
                    torque: ti,
                    bound: t_max,
                })
            } else {
                None
            }
        })
        .collect();
    Ok(BiasAllocation {
        torques: t.iter().copied().collect(),
        violations,
    })
}
