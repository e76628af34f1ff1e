//! The immutable serial-chain model: joints, links, gravity, and its validation.

use nalgebra::{DMatrix, Matrix3, Rotation3, SymmetricEigen, Vector3};

use crate::error::{check_finite, check_nonnegative, PlantError, Result};

/// Default gravity, 9.8 m/s^2 along world `-z` ([TA81] Table 1).
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.8];

/// The kind of a joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation by `q` (rad) about the axis.
    Revolute,
    /// Translation by `q` (m) along the axis.
    Prismatic,
}

/// Joint limits as given by a model description. Stored, never enforced by
/// [`crate::NaturalSystem::check_configuration`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lower position limit (rad or m).
    pub lower: f64,
    /// Upper position limit (rad or m).
    pub upper: f64,
    /// Effort limit (N m or N), if given.
    pub effort: Option<f64>,
    /// Velocity limit (rad/s or m/s), if given.
    pub velocity: Option<f64>,
}

/// One joint of a serial chain: link `k` hangs from link `k - 1` (or the fixed base) by
/// joint `k`.
///
/// The child frame is `T_parent * (rotation, translation) * Motion(q)`, where
/// `Motion` rotates about / translates along `axis`. `axis` is expressed in the
/// parent link frame (and is normalized at construction of the chain); the rotation
/// acts about the line through `translation`.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// A name for error messages and URDF round trips.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Joint axis in the parent link frame (need not be normalized, must be nonzero).
    pub axis: Vector3<f64>,
    /// Fixed rotation from the parent frame to the joint frame at `q = 0`.
    pub rotation: Rotation3<f64>,
    /// Fixed translation of the joint origin in the parent frame (m).
    pub translation: Vector3<f64>,
    /// Position/effort/velocity limits, if known (stored only).
    pub limits: Option<JointLimits>,
}

impl Joint {
    /// A revolute joint about `axis`, at the parent origin, no rotation.
    pub fn revolute(name: &str, axis: Vector3<f64>) -> Self {
        Self {
            name: name.to_string(),
            kind: JointKind::Revolute,
            axis,
            rotation: Rotation3::identity(),
            translation: Vector3::zeros(),
            limits: None,
        }
    }

    /// A prismatic joint along `axis`, at the parent origin, no rotation.
    pub fn prismatic(name: &str, axis: Vector3<f64>) -> Self {
        Self {
            kind: JointKind::Prismatic,
            ..Self::revolute(name, axis)
        }
    }

    /// The same joint with the fixed placement `(rotation, translation)` from the parent frame.
    pub fn with_placement(mut self, rotation: Rotation3<f64>, translation: Vector3<f64>) -> Self {
        self.rotation = rotation;
        self.translation = translation;
        self
    }

    /// The same joint with stored limits.
    pub fn with_limits(mut self, limits: JointLimits) -> Self {
        self.limits = Some(limits);
        self
    }
}

/// The rigid body carried by a joint: mass, centre of mass and inertia in the link frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// A name for error messages.
    pub name: String,
    /// Mass (kg), `>= 0`.
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the COM, in link-frame axes (kg m^2): symmetric positive
    /// semidefinite with principal moments satisfying the triangle inequality.
    pub inertia: Matrix3<f64>,
}

impl Link {
    /// A link with the given mass properties.
    pub fn new(name: &str, mass: f64, com: Vector3<f64>, inertia: Matrix3<f64>) -> Self {
        Self {
            name: name.to_string(),
            mass,
            com,
            inertia,
        }
    }

    /// A link with no mass and no inertia.
    pub fn massless(name: &str) -> Self {
        Self::new(name, 0.0, Vector3::zeros(), Matrix3::zeros())
    }
}

/// A rank-one inertia term `(w, u, Some(a) if u = +-e_a)`: `w u u^T`.
pub(crate) type InertiaTerm = (f64, Vector3<f64>, Option<usize>);

/// Per-joint data precomputed at construction (internal).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct JointData {
    pub kind: JointKind,
    /// Unit axis in the parent frame.
    pub axis: Vector3<f64>,
    /// `a a^T`, for Rodrigues' formula.
    pub aat: Matrix3<f64>,
    /// Placement rotation as a matrix, `None` if it is the identity.
    pub rot: Option<Matrix3<f64>>,
    pub trans: Vector3<f64>,
    pub mass: f64,
    pub com: Vector3<f64>,
    pub inertia: Matrix3<f64>,
    /// `Some((a, sign))` if the axis is `sign * e_a` (a fast path of the kinematics).
    pub coord_axis: Option<(usize, f64)>,
    /// `inertia = iso 1 + sum_k w_k u_k u_k^T` (at most two nonzero terms).
    pub inertia_iso: f64,
    /// The terms `(w_k, u_k, Some(a) if u_k = +-e_a)`; `w_k = 0` terms are unused.
    pub inertia_terms: [InertiaTerm; 2],
}

/// An immutable serial chain of rigid links joined by revolute and prismatic joints,
/// fixed at its base, under uniform gravity.
///
/// `M(q) qdd + C(q, qd) qd + g(q) = tau` with `q_k` the joint-`k` coordinate
/// (relative joint angles), `tau_k` the joint-`k` torque or force.
///
/// # References
/// docs/models.md 1 and 3; Featherstone, *Rigid Body Dynamics Algorithms*, 2008, ch. 4.
#[derive(Debug, Clone, PartialEq)]
pub struct SerialChain {
    pub(crate) joints: Vec<Joint>,
    pub(crate) links: Vec<Link>,
    pub(crate) data: Vec<JointData>,
    pub(crate) gravity: Vector3<f64>,
}

/// Relative tolerance of the inertia checks (positive semidefiniteness, triangle
/// inequality), a fraction of the largest principal moment.
///
/// Fit for inertias written as text: a URDF writes each entry to about 5 significant
/// digits, which rounds each principal moment by up to `5e-6` of itself (half a unit in
/// the fifth digit); the triangle test `I_a + I_b >= I_c` sums three such roundings, about
/// `1e-5` of the largest moment (the thin disc `0.00083333, 0.00083333, 0.00166667` misses
/// it by `6e-6`). `1e-4` leaves a factor of about 10 over that and still rejects physical
/// nonsense (a moment 1 % above the sum of the others). Violations within it are reported
/// as warnings by the URDF loader and accepted by [`SerialChain::with_gravity`].
pub const INERTIA_TOL: f64 = 1e-4;

/// Violations below this fraction of the largest moment are floating-point roundoff of
/// the parallel-axis sums, not worth a warning.
const INERTIA_ROUNDOFF: f64 = 1e-12;

impl SerialChain {
    /// A chain from its joints and links (`links[k]` is carried by `joints[k]`) under
    /// the default gravity `(0, 0, -9.8)`.
    ///
    /// # Errors
    /// As [`SerialChain::with_gravity`].
    pub fn new(joints: Vec<Joint>, links: Vec<Link>) -> Result<Self> {
        let [gx, gy, gz] = DEFAULT_GRAVITY;
        Self::with_gravity(joints, links, Vector3::new(gx, gy, gz))
    }

    /// A chain with a given gravity vector (m/s^2, world frame).
    ///
    /// Checks: at least one joint, as many links as joints; all numbers finite; axes
    /// nonzero; masses `>= 0`; inertias symmetric positive semidefinite satisfying the
    /// triangle inequality (principal moments `I_a + I_b >= I_c`); and the mass matrix
    /// `M(0)` positive definite.
    ///
    /// # Errors
    /// [`PlantError::InvalidModel`] (empty chain, zero axis, asymmetric inertia),
    /// [`PlantError::DimensionMismatch`] (link count), [`PlantError::NonFinite`],
    /// [`PlantError::Negative`] (mass), [`PlantError::NotPositiveDefinite`] (a link
    /// inertia or `M(0)`), [`PlantError::TriangleInequality`].
    pub fn with_gravity(
        joints: Vec<Joint>,
        links: Vec<Link>,
        gravity: Vector3<f64>,
    ) -> Result<Self> {
        if joints.is_empty() {
            return Err(PlantError::InvalidModel {
                what: "serial chain".into(),
                reason: "needs at least one joint".into(),
            });
        }
        if links.len() != joints.len() {
            return Err(PlantError::DimensionMismatch {
                what: "links (one per joint)".into(),
                expected: joints.len(),
                got: links.len(),
            });
        }
        check_finite("gravity", gravity.as_slice())?;
        let mut data = Vec::with_capacity(joints.len());
        for (j, l) in joints.iter().zip(&links) {
            data.push(validate(j, l)?);
        }
        let chain = Self {
            joints,
            links,
            data,
            gravity,
        };
        let n = chain.nq_internal();
        let mut m = DMatrix::zeros(n, n);
        chain.mass_matrix_unchecked(&vec![0.0; n], &mut m);
        let min_eigenvalue = SymmetricEigen::new(m.clone())
            .eigenvalues
            .iter()
            .fold(f64::INFINITY, |a, &b| a.min(b));
        let scale = m.diagonal().amax().max(f64::MIN_POSITIVE);
        if min_eigenvalue.is_nan() || min_eigenvalue <= 1e-12 * scale {
            return Err(PlantError::NotPositiveDefinite {
                what: "mass matrix M(q = 0) of the chain".into(),
                min_eigenvalue,
            });
        }
        Ok(chain)
    }

    /// The joints, base first.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The links, `links()[k]` carried by `joints()[k]`.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// The gravity vector (m/s^2, world frame).
    pub fn gravity_vector(&self) -> Vector3<f64> {
        self.gravity
    }

    pub(crate) fn nq_internal(&self) -> usize {
        self.data.len()
    }
}

/// Validates one joint/link pair and precomputes its data.
fn validate(j: &Joint, l: &Link) -> Result<JointData> {
    let jn = |f: &str| format!("joint '{}' {f}", j.name);
    let ln = |f: &str| format!("link '{}' {f}", l.name);
    check_finite(&jn("axis"), j.axis.as_slice())?;
    check_finite(&jn("translation"), j.translation.as_slice())?;
    check_finite(&jn("rotation"), j.rotation.matrix().as_slice())?;
    let norm = j.axis.norm();
    if norm.is_nan() || norm <= 1e-12 {
        return Err(PlantError::InvalidModel {
            what: jn("axis"),
            reason: format!("must be a nonzero vector, got {:?}", j.axis.as_slice()),
        });
    }
    let axis = j.axis / norm;
    let r = j.rotation.matrix();
    let rot = if (r - Matrix3::identity()).amax() == 0.0 {
        None
    } else {
        Some(*r)
    };
    check_nonnegative(&ln("mass"), l.mass)?;
    check_finite(&ln("com"), l.com.as_slice())?;
    // Violations within INERTIA_TOL are accepted here; the URDF loader warns of them.
    let _within_tolerance = check_inertia(&ln("inertia"), &l.inertia)?;
    let coord_axis = (0..3).find_map(|a| {
        let others_zero = (0..3).all(|b| b == a || axis[b] == 0.0);
        (others_zero && axis[a].abs() == 1.0).then_some((a, axis[a]))
    });
    let (inertia_iso, inertia_terms) = split_inertia(&l.inertia);
    Ok(JointData {
        coord_axis,
        inertia_iso,
        inertia_terms,
        kind: j.kind,
        axis,
        aat: axis * axis.transpose(),
        rot,
        trans: j.translation,
        mass: l.mass,
        com: l.com,
        inertia: l.inertia,
    })
}

/// Checks a rotational inertia: finite, symmetric, positive semidefinite, triangle
/// inequality on its principal moments `I_a + I_b >= I_c`, both within [`INERTIA_TOL`]
/// of the largest principal moment.
///
/// Returns `Some(note)` describing a violation inside the tolerance (larger than
/// roundoff), `None` for an inertia that passes exactly.
///
/// # Errors
/// [`PlantError::NonFinite`], [`PlantError::InvalidModel`] (asymmetric),
/// [`PlantError::NotPositiveDefinite`] and [`PlantError::TriangleInequality`] for
/// violations beyond the tolerance.
pub(crate) fn check_inertia(what: &str, i: &Matrix3<f64>) -> Result<Option<String>> {
    check_finite(what, i.as_slice())?;
    if (i - i.transpose()).amax() > 1e-9 * i.amax() {
        return Err(PlantError::InvalidModel {
            what: what.to_string(),
            reason: "inertia tensor must be symmetric".into(),
        });
    }
    let e = SymmetricEigen::new(*i).eigenvalues;
    let mut m = [e[0], e[1], e[2]];
    m.sort_by(f64::total_cmp);
    let scale = m[0].abs().max(m[2].abs());
    let tol = INERTIA_TOL * scale;
    let noise = INERTIA_ROUNDOFF * scale;
    if m[0] < -tol {
        return Err(PlantError::NotPositiveDefinite {
            what: what.to_string(),
            min_eigenvalue: m[0],
        });
    }
    let gap = m[2] - m[0] - m[1];
    if gap > tol {
        return Err(PlantError::TriangleInequality {
            what: what.to_string(),
            moments: m,
        });
    }
    if m[0] < -noise {
        return Ok(Some(format!(
            "smallest principal moment {:e} is negative by {:.1e} of the largest moment {:e}, within the tolerance {INERTIA_TOL:e} for rounded text: accepted",
            m[0],
            -m[0] / scale,
            m[2]
        )));
    }
    if gap > noise {
        return Ok(Some(format!(
            "principal moments {:?} miss the triangle inequality I1 + I2 >= I3 by {:.1e} of the largest moment, within the tolerance {INERTIA_TOL:e} for rounded text: accepted",
            m,
            gap / scale
        )));
    }
    Ok(None)
}

/// `I = iso 1 + sum_k w_k u_k u_k^T` with `iso` the middle principal moment: one term
/// vanishes for an axisymmetric body, both for a spherical one. Exact for diagonal `I`.
fn split_inertia(i: &Matrix3<f64>) -> (f64, [InertiaTerm; 2]) {
    let diagonal = (0..3).all(|r| (0..3).all(|c| r == c || i[(r, c)] == 0.0));
    let mut pairs: [InertiaTerm; 3] = if diagonal {
        [0, 1, 2].map(|a| {
            let mut u = Vector3::zeros();
            u[a] = 1.0;
            (i[(a, a)], u, Some(a))
        })
    } else {
        let e = SymmetricEigen::new(*i);
        [0, 1, 2].map(|k| {
            (
                e.eigenvalues[k],
                e.eigenvectors.column(k).into_owned(),
                None,
            )
        })
    };
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let iso = pairs[1].0;
    let [lo, _, hi] = pairs;
    (iso, [(lo.0 - iso, lo.1, lo.2), (hi.0 - iso, hi.1, hi.2)])
}
