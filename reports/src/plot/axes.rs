//! Axis ranges and tick labels: data bounds over finite points, padding, user ranges,
//! equal aspect and the tick formatter.

use crate::error::ReportError;
use crate::table::format_significant;

use super::canvas::{MARGIN, Y_LABEL_AREA};

/// Data bounds of a plot: `(x_min, x_max, y_min, y_max)` over finite points.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bounds {
    pub(crate) x: (f64, f64),
    pub(crate) y: (f64, f64),
}

/// Accumulates the bounds of the points added.
#[derive(Default)]
pub(crate) struct BoundsAcc {
    pub(crate) x: Option<(f64, f64)>,
    pub(crate) y: Option<(f64, f64)>,
}

impl BoundsAcc {
    pub(crate) fn add_x(&mut self, v: f64) {
        self.x = Some(extend(self.x, v));
    }
    pub(crate) fn add_y(&mut self, v: f64) {
        self.y = Some(extend(self.y, v));
    }
}

fn extend(r: Option<(f64, f64)>, v: f64) -> (f64, f64) {
    match r {
        Some((lo, hi)) => (lo.min(v), hi.max(v)),
        None => (v, v),
    }
}

/// Tick labels with up to 6 significant digits; values that are zero up to rounding
/// noise relative to the axis span print as `0` (not `-0.0` or `1e-17`).
pub(crate) fn tick_formatter((lo, hi): (f64, f64)) -> impl Fn(&f64) -> String {
    let tiny = (hi - lo).abs() * 1e-9;
    move |v: &f64| {
        if v.abs() <= tiny {
            "0".to_string()
        } else {
            format_significant(*v, 6)
        }
    }
}

/// The finite range `(lo, hi)` of `values`, if any value is finite.
pub(crate) fn finite_range(values: &[f64]) -> Option<(f64, f64)> {
    values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(None, |r, v| Some(extend(r, v)))
}

/// Widens a finite data range by 5 % on each side; a degenerate (constant) range is
/// widened by 10 % of its magnitude, or by 1 around zero.
pub(crate) fn pad_range((lo, hi): (f64, f64)) -> (f64, f64) {
    let span = hi - lo;
    let (lo, hi) = if span.is_finite() && span > f64::EPSILON * lo.abs().max(hi.abs()) {
        (lo - 0.05 * span, hi + 0.05 * span)
    } else if span.is_finite() {
        let mid = 0.5 * (lo + hi);
        let d = if mid == 0.0 { 1.0 } else { 0.1 * mid.abs() };
        (mid - d, mid + d)
    } else {
        (lo, hi)
    };
    (lo.max(-f64::MAX), hi.min(f64::MAX))
}

pub(crate) fn checked_range((lo, hi): (f64, f64), what: &str) -> Result<(f64, f64), ReportError> {
    if lo.is_finite() && hi.is_finite() && lo < hi {
        Ok((lo, hi))
    } else {
        Err(ReportError::invalid(
            what,
            format!("expected finite min < max, got [{lo}, {hi}]"),
        ))
    }
}

/// Expands one of the two ranges so that a unit has the same length in pixels on both
/// axes of a `pw x ph` plotting area.
pub(crate) fn equalize(
    xr: (f64, f64),
    yr: (f64, f64),
    pw: f64,
    ph: f64,
) -> ((f64, f64), (f64, f64)) {
    let ux = (xr.1 - xr.0) / pw;
    let uy = (yr.1 - yr.0) / ph;
    let u = ux.max(uy);
    let grow = |r: (f64, f64), len: f64| {
        let mid = 0.5 * (r.0 + r.1);
        (mid - 0.5 * len, mid + 0.5 * len)
    };
    (grow(xr, u * pw), grow(yr, u * ph))
}

/// The x and y ranges made equal in aspect ([`equalize`]) for the plotting area that a
/// chart with the standard margins, `x_label_area` below and the y label area leaves
/// in an `area` of `(w, h)` pixels.
pub(crate) fn equalize_in(
    (w, h): (u32, u32),
    x_label_area: u32,
    xr: (f64, f64),
    yr: (f64, f64),
) -> ((f64, f64), (f64, f64)) {
    let pw = f64::from(w.saturating_sub(2 * MARGIN + Y_LABEL_AREA).max(1));
    let ph = f64::from(h.saturating_sub(2 * MARGIN + x_label_area).max(1));
    equalize(xr, yr, pw, ph)
}
