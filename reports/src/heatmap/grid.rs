//! The grid of a heat map: checks of the centres and values, and the cell edges.

use crate::error::ReportError;

/// Checks that `x` and `y` are non-empty, finite and strictly increasing and that `z`
/// holds `y.len() * x.len()` values.
pub(super) fn check_grid(x: &[f64], y: &[f64], z: &[f64]) -> Result<(), ReportError> {
    for (name, c) in [("heat map x", x), ("heat map y", y)] {
        if c.is_empty() {
            return Err(ReportError::invalid(
                name,
                "expected at least one grid centre",
            ));
        }
        if c.iter().any(|v| !v.is_finite()) || c.windows(2).any(|w| w[1] <= w[0]) {
            return Err(ReportError::invalid(
                name,
                "expected finite, strictly increasing grid centres",
            ));
        }
    }
    let expected = x.len().saturating_mul(y.len());
    if z.len() != expected {
        return Err(ReportError::DimensionMismatch {
            what: "heat map z (y.len() * x.len(), row-major)".to_string(),
            expected,
            got: z.len(),
        });
    }
    Ok(())
}

/// Cell edges around centres: midpoints between neighbours, and half a spacing
/// beyond the first and last centre (half a unit for a single centre).
pub(super) fn edges(c: &[f64]) -> Vec<f64> {
    let n = c.len();
    if n == 1 {
        return vec![c[0] - 0.5, c[0] + 0.5];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    e
}
