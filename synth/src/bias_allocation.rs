//! The thesis's closed-form torque allocation with a null-space bias [Y97 (3.6)].

use nalgebra::{DMatrix, DVector, Matrix2x4, Vector2, Vector4};
use serde::Serialize;

use crate::error::{check_len, Result, SynthError};
pub use crate::torque_bounds::BoundViolation;
use crate::torque_bounds::TorqueBounds;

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
/// some torques negative, i.e. slack tendons. The violations of `bounds` (none
/// without bounds) are reported, never clipped.
///
/// # Errors
/// Shape mismatches (bounds for another motor count among them), non-finite input.
///
/// # Examples
/// ```
/// use nalgebra::DMatrix;
/// // Thesis rig at the origin: W = [[-1, 0, 1, 0], [0, -1, 0, 1]], r = 0.01.
/// let b = DMatrix::from_row_slice(2, 4, &[-0.01, 0.0, 0.01, 0.0, 0.0, -0.01, 0.0, 0.01]);
/// let a = agon_synth::bias_allocation(&b, &[0.0, 0.0], &[0.055; 4], None).unwrap();
/// assert!(a.torques.iter().all(|t| (t - 0.055).abs() < 1e-12));
/// ```
///
/// # References
/// [Y97] eqs. (3.6), (3.31).
pub fn bias_allocation(
    b: &DMatrix<f64>,
    w: &[f64],
    bias: &[f64],
    bounds: Option<&TorqueBounds>,
) -> Result<BiasAllocation> {
    let mut out = BiasAllocation {
        torques: Vec::new(),
        violations: Vec::new(),
    };
    bias_allocation_into(b, w, bias, bounds, &mut out)?;
    Ok(out)
}

/// [`bias_allocation`] into `out`, reusing its vectors. For the planar rig with
/// four tendons (`B` 2 x 4, the thesis rig) the pseudo-inverse is a fixed-size
/// SVD on the stack, the same algorithm as the dynamic one, so a call allocates
/// nothing unless a bound is violated (the violation is recorded); other
/// shapes take the dynamic SVD, which allocates its work space.
///
/// # Errors
/// As [`bias_allocation`].
pub fn bias_allocation_into(
    b: &DMatrix<f64>,
    w: &[f64],
    bias: &[f64],
    bounds: Option<&TorqueBounds>,
    out: &mut BiasAllocation,
) -> Result<()> {
    let (nw, nt) = (b.nrows(), b.ncols());
    check_len("w (generalized force)", w, nw)?;
    check_len("bias N", bias, nt)?;
    if let Some(bounds) = bounds {
        bounds.require_motors(nt)?;
    }
    if let Some(&value) = b.iter().find(|x| !x.is_finite()) {
        return Err(SynthError::NonFinite {
            what: "B = r W(q)".into(),
            value,
        });
    }
    out.torques.clear();
    if (nw, nt) == (2, 4) {
        let b = Matrix2x4::from_column_slice(b.as_slice());
        let pinv = b.pseudo_inverse(1e-12).map_err(pinv_error)?;
        let wv = Vector2::from_column_slice(w);
        let nv = Vector4::from_column_slice(bias);
        let t = pinv * wv + nv - pinv * (b * nv);
        out.torques.extend_from_slice(t.as_slice());
    } else {
        let pinv = b.clone().pseudo_inverse(1e-12).map_err(pinv_error)?;
        let wv = DVector::from_column_slice(w);
        let nv = DVector::from_column_slice(bias);
        let t = &pinv * &wv + &nv - &pinv * (b * &nv);
        out.torques.extend_from_slice(t.as_slice());
    }
    out.violations.clear();
    if let Some(bounds) = bounds {
        // Collects nothing, and so allocates nothing, while every bound holds.
        out.violations = bounds.violations(&out.torques);
    }
    Ok(())
}

fn pinv_error(e: &str) -> SynthError {
    SynthError::OutOfRange {
        what: "B = r W(q)".into(),
        expected: format!("a matrix with a pseudo-inverse ({e})"),
        got: f64::NAN,
    }
}
