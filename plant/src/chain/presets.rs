//! Preset chains: the 4-DOF arm of [TA81] and a planar two-link arm.

use nalgebra::{Matrix3, Rotation3, Vector3};

use super::model::{Joint, Link, SerialChain};
use super::output::{FramePointMap, Ta81TaskMap};
use crate::error::Result;

/// A chain together with an output map.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainWithOutput<H> {
    /// The chain.
    pub chain: SerialChain,
    /// Its output map.
    pub output: H,
}

/// The 4-DOF arm of [TA81] Table 1 (relative joint angles, docs/models.md 3).
///
/// Joint 1 yaws about world `z`; joints 2-4 pitch about the (yawed) local `y` axis, so
/// that `theta_1 = 0`, `phi_2 > 0` moves the tip towards `+x`. Link `k` points along
/// its local `z`; at `q = 0` the arm points straight up.
///
/// | link | mass kg | Ix, Iy, Iz kg m^2 | length m | COM m |
/// |---|---|---|---|---|
/// | 1 | 4.0 | 0.02, 0.02, 0.04 | 0 | 0 |
/// | 2 | 2.0 | 0.06, 0.06, 0.008 | 0.6 | 0.3 |
/// | 3 | 1.5 | 0.03, 0.03, 0.0025 | 0.5 | 0.25 |
/// | 4 | 1.0 | 0.01, 0.01, 0.001 | 0.3 | 0.15 |
///
/// Gravity 9.8 m/s^2 along `-z`. The paper gives only `Iz = 0.04` for link 1; an
/// inertia `diag(0, 0, 0.04)` violates the triangle inequality, so this preset uses
/// the thin-disc values `Ix = Iy = Iz / 2 = 0.02`. They do not enter the dynamics:
/// link 1 only ever rotates about `z`.
///
/// # Errors
/// None in practice (the parameters are valid); the `Result` is the chain constructor's.
///
/// # References
/// [TA81] Table 1; docs/models.md 3.
pub fn ta81_arm() -> Result<SerialChain> {
    let y = Vector3::y();
    let up = |d: f64| Vector3::new(0.0, 0.0, d);
    let id = Rotation3::identity();
    let joints = vec![
        Joint::revolute("theta1", Vector3::z()),
        Joint::revolute("theta2", y),
        Joint::revolute("theta3", y).with_placement(id, up(0.6)),
        Joint::revolute("theta4", y).with_placement(id, up(0.5)),
    ];
    let diag = |x: f64, y: f64, z: f64| Matrix3::from_diagonal(&Vector3::new(x, y, z));
    let links = vec![
        Link::new("link1", 4.0, Vector3::zeros(), diag(0.02, 0.02, 0.04)),
        Link::new("link2", 2.0, up(0.3), diag(0.06, 0.06, 0.008)),
        Link::new("link3", 1.5, up(0.25), diag(0.03, 0.03, 0.0025)),
        Link::new("link4", 1.0, up(0.15), diag(0.01, 0.01, 0.001)),
    ];
    SerialChain::new(joints, links)
}

/// [`ta81_arm`] with its task map `y = (x, y, z, phi_4)` ([`Ta81TaskMap`]).
///
/// # Errors
/// As [`ta81_arm`].
///
/// # References
/// [TA81] Table 1; docs/models.md 3.
pub fn ta81_arm_with_task_map() -> Result<ChainWithOutput<Ta81TaskMap>> {
    Ok(ChainWithOutput {
        chain: ta81_arm()?,
        output: Ta81TaskMap::default(),
    })
}

/// A planar two-link arm in the vertical `x`-`y` plane: two revolute joints about `z`,
/// links along their local `x`, lengths `l1 = l2 = 1.0` m, masses `1.0` kg, COMs at
/// mid-link, `Izz = m l^2 / 12` (thin rod; `Ixx = 0`, `Iyy = Izz`), gravity 9.8 m/s^2
/// along `-y`. `q = 0` is the arm stretched along `+x`.
///
/// The textbook closed form holds: `M11 = m1 lc1^2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 cos q2)
/// + I1 + I2`, `M12 = m2 (lc2^2 + l1 lc2 cos q2) + I2`, `M22 = m2 lc2^2 + I2`.
///
/// # Errors
/// None in practice; the `Result` is the chain constructor's.
///
/// # References
/// Spong, Hutchinson, Vidyasagar, *Robot Modeling and Control*, 2006, sec. 7.4.1.
pub fn planar_2link() -> Result<SerialChain> {
    let (l, m) = (1.0, 1.0);
    let izz = m * l * l / 12.0;
    let inertia = Matrix3::from_diagonal(&Vector3::new(0.0, izz, izz));
    let joints = vec![
        Joint::revolute("q1", Vector3::z()),
        Joint::revolute("q2", Vector3::z())
            .with_placement(Rotation3::identity(), Vector3::new(l, 0.0, 0.0)),
    ];
    let com = Vector3::new(l / 2.0, 0.0, 0.0);
    let links = vec![
        Link::new("link1", m, com, inertia),
        Link::new("link2", m, com, inertia),
    ];
    SerialChain::with_gravity(joints, links, Vector3::new(0.0, -9.8, 0.0))
}

/// [`planar_2link`] with the tip position map `h = (x, y)` of the point `(l2, 0, 0)` on
/// link 2 (a 2x2 Jacobian).
///
/// # Errors
/// As [`planar_2link`].
///
/// # References
/// Spong, Hutchinson, Vidyasagar, *Robot Modeling and Control*, 2006, sec. 7.4.1.
pub fn planar_2link_with_tip() -> Result<ChainWithOutput<FramePointMap>> {
    let chain = planar_2link()?;
    let output = FramePointMap::with_rows(&chain, Vector3::new(1.0, 0.0, 0.0), &[0, 1])?;
    Ok(ChainWithOutput { chain, output })
}
