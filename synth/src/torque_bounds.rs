//! Motor torque bounds `0 <= T_min <= T <= T_max`, checked once for every allocation path.

use serde::Serialize;

use crate::error::{Bound, BoundsError};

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

/// Per-motor torque bounds (N m) of a tendon rig, valid by construction:
///
/// ```text
/// 0 <= T_min,i <= T_max,i,    T_min,i finite,    T_max,i finite or +inf
/// ```
///
/// A tendon can only pull, so `T_min >= 0` (a positive `T_min` is a pretension);
/// `T_max = +inf` means no upper bound. The allocator, the thesis baseline and the
/// wrench-feasible workspace take this type, so the rule is checked here only; a
/// path that needs more (the workspace margin needs a finite `T_max`) says so with
/// [`TorqueBounds::require_finite_upper`].
///
/// # Examples
/// ```
/// use agon_synth::allocation::TorqueBounds;
/// use agon_synth::error::{Bound, BoundsError};
/// let b = TorqueBounds::uniform(4, 0.005, 1.13).unwrap();
/// assert_eq!(b.upper(), &[1.13; 4]);
/// // T_min above T_max: the error names the motor and both values.
/// let e = TorqueBounds::new(&[0.1, 0.5], &[1.0, 0.2]).unwrap_err();
/// assert_eq!(e, BoundsError::Crossed { motor: 1, min: 0.5, max: 0.2 });
/// assert_eq!(e.bound(), Bound::Min);
/// ```
///
/// # References
/// docs/models.md 6.1 (the requirements), 4.3 (why tendons only pull).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TorqueBounds {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl TorqueBounds {
    /// Bounds `lower[i] <= T_i <= upper[i]`.
    ///
    /// # Errors
    /// The first rule broken, in this order: [`BoundsError::Length`] when the
    /// vectors differ in length; then per motor, [`BoundsError::NotFinite`] for a
    /// NaN or infinite `T_min`, [`BoundsError::Negative`] for `T_min < 0`,
    /// [`BoundsError::NotFinite`] for a NaN or `-inf` `T_max`, and
    /// [`BoundsError::Crossed`] for `T_min > T_max`.
    pub fn new(lower: &[f64], upper: &[f64]) -> Result<Self, BoundsError> {
        if upper.len() != lower.len() {
            return Err(BoundsError::Length {
                bound: Bound::Max,
                expected: lower.len(),
                got: upper.len(),
            });
        }
        for (motor, (&min, &max)) in lower.iter().zip(upper).enumerate() {
            check_pair(motor, min, max)?;
        }
        Ok(Self {
            lower: lower.to_vec(),
            upper: upper.to_vec(),
        })
    }

    /// The same bounds `[lower, upper]` on each of `n_motors` motors.
    ///
    /// # Errors
    /// As [`TorqueBounds::new`] (reported for motor 0).
    pub fn uniform(n_motors: usize, lower: f64, upper: f64) -> Result<Self, BoundsError> {
        check_pair(0, lower, upper)?;
        Ok(Self {
            lower: vec![lower; n_motors],
            upper: vec![upper; n_motors],
        })
    }

    /// Number of motors.
    pub fn n_motors(&self) -> usize {
        self.lower.len()
    }

    /// Lower bounds `T_min` (N m).
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper bounds `T_max` (N m), `+inf` where unbounded.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// Checks that the bounds are for `n` motors.
    ///
    /// # Errors
    /// [`BoundsError::Length`] otherwise.
    pub fn require_motors(&self, n: usize) -> Result<(), BoundsError> {
        if self.n_motors() != n {
            return Err(BoundsError::Length {
                bound: Bound::Min,
                expected: n,
                got: self.n_motors(),
            });
        }
        Ok(())
    }

    /// Checks that every `T_max` is finite, for the paths that need a bounded
    /// box (the wrench-feasible workspace's zonotope).
    ///
    /// # Errors
    /// [`BoundsError::Unbounded`] naming the first motor with `T_max = +inf`.
    pub fn require_finite_upper(&self) -> Result<(), BoundsError> {
        match self.upper.iter().position(|t| !t.is_finite()) {
            Some(motor) => Err(BoundsError::Unbounded { motor }),
            None => Ok(()),
        }
    }

    /// The torques outside their bounds, in motor order: `T_i < T_min,i` is
    /// reported against `T_min,i`, `T_i > T_max,i` against `T_max,i`; nothing is clipped.
    pub fn violations(&self, torques: &[f64]) -> Vec<BoundViolation> {
        torques
            .iter()
            .zip(self.lower.iter().zip(&self.upper))
            .enumerate()
            .filter_map(|(motor, (&torque, (&lo, &hi)))| {
                let bound = if torque < lo {
                    lo
                } else if torque > hi {
                    hi
                } else {
                    return None;
                };
                Some(BoundViolation {
                    motor,
                    torque,
                    bound,
                })
            })
            .collect()
    }
}

/// The rule of [`TorqueBounds`] for one motor.
fn check_pair(motor: usize, min: f64, max: f64) -> Result<(), BoundsError> {
    if !min.is_finite() {
        return Err(BoundsError::NotFinite {
            bound: Bound::Min,
            motor,
            value: min,
        });
    }
    if min < 0.0 {
        return Err(BoundsError::Negative { motor, value: min });
    }
    if max.is_nan() || max == f64::NEG_INFINITY {
        return Err(BoundsError::NotFinite {
            bound: Bound::Max,
            motor,
            value: max,
        });
    }
    if min > max {
        return Err(BoundsError::Crossed { motor, min, max });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_broken_rule_has_its_variant() {
        let nan = f64::NAN;
        let e = |lo: &[f64], hi: &[f64]| TorqueBounds::new(lo, hi).unwrap_err();
        assert_eq!(
            e(&[0.0; 3], &[1.0; 4]),
            BoundsError::Length {
                bound: Bound::Max,
                expected: 3,
                got: 4
            }
        );
        assert!(matches!(
            e(&[0.0, nan], &[1.0; 2]),
            BoundsError::NotFinite { bound: Bound::Min, motor: 1, value } if value.is_nan()
        ));
        assert_eq!(
            e(&[f64::INFINITY], &[f64::INFINITY]),
            BoundsError::NotFinite {
                bound: Bound::Min,
                motor: 0,
                value: f64::INFINITY
            }
        );
        assert_eq!(
            e(&[-0.1], &[1.0]),
            BoundsError::Negative {
                motor: 0,
                value: -0.1
            }
        );
        assert_eq!(
            e(&[0.1], &[f64::NEG_INFINITY]),
            BoundsError::NotFinite {
                bound: Bound::Max,
                motor: 0,
                value: f64::NEG_INFINITY
            }
        );
        assert_eq!(
            e(&[0.5], &[0.1]),
            BoundsError::Crossed {
                motor: 0,
                min: 0.5,
                max: 0.1
            }
        );
        // Equal bounds and an unbounded T_max are allowed.
        assert!(TorqueBounds::uniform(4, 0.1, 0.1).is_ok());
        let open = TorqueBounds::uniform(4, 0.0, f64::INFINITY).unwrap();
        assert_eq!(
            open.require_finite_upper(),
            Err(BoundsError::Unbounded { motor: 0 })
        );
        assert_eq!(
            open.require_motors(3),
            Err(BoundsError::Length {
                bound: Bound::Min,
                expected: 3,
                got: 4
            })
        );
    }

    /// The messages of the checks this type replaced (the allocator's and the
    /// workspace map's), kept word for word where the value is the same.
    #[test]
    fn messages_say_which_bound_and_why() {
        let msg = |lo: &[f64], hi: &[f64]| TorqueBounds::new(lo, hi).unwrap_err().to_string();
        assert_eq!(
            msg(&[0.0, -0.1], &[1.0; 2]),
            "T_min[1] (pretension): expected T_min >= 0 (tendons can only pull), got -0.1"
        );
        assert_eq!(
            msg(&[0.5], &[0.1]),
            "T_min[0]: expected T_min <= T_max = 0.1, got 0.5"
        );
        assert_eq!(
            msg(&[0.0], &[f64::NAN]),
            "T_max[0]: value NaN is not finite"
        );
        assert_eq!(
            msg(&[0.0; 2], &[1.0]),
            "T_max: expected length 2, got length 1"
        );
        let open = TorqueBounds::uniform(2, 0.0, f64::INFINITY).unwrap();
        assert_eq!(
            open.require_finite_upper().unwrap_err().to_string(),
            "T_max[0]: value inf is not finite (a finite upper bound is needed here)"
        );
    }

    #[test]
    fn violations_are_listed_not_clipped() {
        let b = TorqueBounds::new(&[0.01, 0.01, 0.01], &[1.0, 1.0, f64::INFINITY]).unwrap();
        let v = b.violations(&[-0.01, 2.0, 1e9]);
        assert_eq!(
            v,
            vec![
                BoundViolation {
                    motor: 0,
                    torque: -0.01,
                    bound: 0.01
                },
                BoundViolation {
                    motor: 1,
                    torque: 2.0,
                    bound: 1.0
                },
            ]
        );
    }
}
