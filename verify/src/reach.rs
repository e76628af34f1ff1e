//! Reachability of a task-space set point before it is simulated: the target against
//! the arm's reach, with its distance to the reachable set (docs/experiments.md T1).

use agon_plant::chain::{FramePointMap, JointKind, Ta81TaskMap};
use agon_plant::{ChainOutput, OutputMap, SerialChain};
use serde::Serialize;

use crate::error::{Result, VerifyError};

/// Whether a set of targets contains a point, with the evidence.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "verdict", rename_all = "kebab-case")]
pub enum ReachVerdict {
    /// Inside; `margin` is the distance to the set's boundary (m).
    Reachable {
        /// Distance inside the boundary (m).
        margin: f64,
    },
    /// Outside by `distance` (m), the distance to the reachable set.
    Unreachable {
        /// Distance to the reachable set (m).
        distance: f64,
    },
}

impl ReachVerdict {
    /// `r_in <= d <= r_out`, as a verdict with its margin or distance.
    fn shell(d: f64, r_in: f64, r_out: f64) -> Self {
        let outside = (d - r_out).max(r_in - d);
        if outside > 0.0 {
            Self::Unreachable { distance: outside }
        } else {
            Self::Reachable { margin: -outside }
        }
    }

    /// Whether the point is inside.
    pub fn is_reachable(&self) -> bool {
        matches!(self, Self::Reachable { .. })
    }

    /// The distance to the set (0 inside).
    pub fn distance(&self) -> f64 {
        match self {
            Self::Reachable { .. } => 0.0,
            Self::Unreachable { distance } => *distance,
        }
    }
}

/// A set point `y_d` checked against the arm's reach.
///
/// The hand's positions lie in the spherical shell `inner_reach <= |p - shoulder| <=
/// reach` about the shoulder (the first joint's origin), `reach` the sum of the link
/// lengths from the shoulder. For the [TA81] task map the shell is exact (every radius
/// in it is attained) and `pose` adds the orientation `phi_4`: with the hand's last
/// link fixed at `phi_4`, the wrist `w = (rho - l_4 sin phi_4, z - l_4 cos phi_4)` must
/// lie in `|l_2 - l_3| <= |w| <= l_2 + l_3` for one of the two arm planes
/// (`rho = +-sqrt(x^2 + y^2)`); its distance is measured in that plane. For a point map
/// of a revolute chain the shell is an outer bound (`exact = false`): outside it the
/// target is certainly unreachable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reachability {
    /// The target `y_d`.
    pub target: Vec<f64>,
    /// The shoulder: the first joint's origin (m).
    pub shoulder: [f64; 3],
    /// Outer radius of the hand's positions (m): the sum of the link lengths.
    pub reach: f64,
    /// Inner radius (m).
    pub inner_reach: f64,
    /// `|p_target - shoulder|` over the position components the map reports (m).
    pub distance_from_shoulder: f64,
    /// The position against the shell.
    pub position: ReachVerdict,
    /// Position and orientation together (the [TA81] map), if the map has an orientation.
    pub pose: Option<ReachVerdict>,
    /// Whether the shell is the exact set of positions (else an outer bound).
    pub exact: bool,
}

impl Reachability {
    /// Whether the target is reachable by every test made.
    pub fn is_reachable(&self) -> bool {
        self.position.is_reachable() && self.pose.is_none_or(|p| p.is_reachable())
    }

    /// The largest distance to a reachable set among the tests (0 if reachable).
    pub fn distance(&self) -> f64 {
        self.position
            .distance()
            .max(self.pose.map_or(0.0, |p| p.distance()))
    }
}

/// Checks the set point `target` (in the output's coordinates) against the reach of
/// `chain` with output map `output`, as [`Reachability`] describes.
///
/// # Errors
/// [`VerifyError::InvalidOption`] for a target of the wrong length or non-finite, or a
/// point map on a chain with a prismatic joint (its reach has no bound without limits).
///
/// # Examples
/// ```
/// use agon_plant::chain::{ta81_arm, Ta81TaskMap};
/// use agon_plant::ChainOutput;
/// // T1's target, y(0) + (0.4, 0.3, 0.2, 0) (docs/experiments.md T1): 6.71 mm beyond
/// // the 1.4 m reach, 0.1035 m out with phi_4 = 1.57.
/// let arm = ta81_arm().unwrap();
/// let out = ChainOutput::Ta81(Ta81TaskMap::default());
/// let r = agon_verify::reachability(&arm, &out, &[0.98871, 0.3, 0.95462, 1.57]).unwrap();
/// assert!(!r.is_reachable());
/// assert!((r.position.distance() - 0.00671).abs() < 1e-5);
/// assert!((r.distance() - 0.1035).abs() < 1e-4);
/// ```
///
/// # References
/// docs/experiments.md T1; docs/models.md 3 (the [TA81] kinematics).
pub fn reachability(
    chain: &SerialChain,
    output: &ChainOutput,
    target: &[f64],
) -> Result<Reachability> {
    if target.len() != output.ny() || target.iter().any(|v| !v.is_finite()) {
        return Err(VerifyError::InvalidOption {
            what: "set point y_d".into(),
            reason: format!(
                "expected {} finite task coordinates, got {:?}",
                output.ny(),
                target
            ),
        });
    }
    match output {
        ChainOutput::Ta81(map) => Ok(ta81(map, target)),
        ChainOutput::Point(map) => point(chain, map, target),
    }
}

fn ta81(map: &Ta81TaskMap, t: &[f64]) -> Reachability {
    let [l2, l3, l4] = map.lengths();
    let reach = l2 + l3 + l4;
    let inner = (l2 - l3 - l4).max(l3 - l2 - l4).max(l4 - l2 - l3).max(0.0);
    let d = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
    let (s4, c4) = t[3].sin_cos();
    let rho = t[0].hypot(t[1]);
    let pose = [rho, -rho]
        .iter()
        .map(|&r| {
            let w = (r - l4 * s4).hypot(t[2] - l4 * c4);
            ReachVerdict::shell(w, (l2 - l3).abs(), l2 + l3)
        })
        .min_by(|a, b| a.distance().total_cmp(&b.distance()));
    Reachability {
        target: t.to_vec(),
        shoulder: [0.0; 3],
        reach,
        inner_reach: inner,
        distance_from_shoulder: d,
        position: ReachVerdict::shell(d, inner, reach),
        pose,
        exact: true,
    }
}

fn point(chain: &SerialChain, map: &FramePointMap, t: &[f64]) -> Result<Reachability> {
    let joints = chain.joints();
    if joints.iter().any(|j| j.kind == JointKind::Prismatic) {
        return Err(VerifyError::InvalidOption {
            what: "reachability".into(),
            reason: "a chain with a prismatic joint has no reach bound without joint limits".into(),
        });
    }
    let shoulder = joints.first().map_or([0.0; 3], |j| {
        [j.translation[0], j.translation[1], j.translation[2]]
    });
    let reach: f64 = joints
        .iter()
        .skip(1)
        .map(|j| j.translation.norm())
        .sum::<f64>()
        + map.point().norm();
    let d = map
        .rows()
        .iter()
        .zip(t)
        .map(|(&r, &v)| (v - shoulder[r]).powi(2))
        .sum::<f64>()
        .sqrt();
    Ok(Reachability {
        target: t.to_vec(),
        shoulder,
        reach,
        inner_reach: 0.0,
        distance_from_shoulder: d,
        position: ReachVerdict::shell(d, 0.0, reach),
        pose: None,
        exact: false,
    })
}
