//! The arm's pose at its target: inverse kinematics of a chain's output map by damped
//! least squares, for the report's drawing of the links at the start and target poses.

use agon_plant::OutputMap;
use nalgebra::{DMatrix, DVector};

use crate::error::{Result, VerifyError};

/// Settings of [`damped_least_squares`].
#[derive(Debug, Clone, PartialEq)]
pub struct DlsOptions {
    /// Damping `lambda` (in the units of `y`; > 0).
    pub damping: f64,
    /// Converged when `|y_target - h(q)| <= tolerance` (Euclidean, > 0).
    pub tolerance: f64,
    /// Iterations before giving up.
    pub max_iterations: usize,
    /// Components of `y` that are angles (rad): their error is wrapped to `(-pi, pi]`.
    pub angles: Vec<usize>,
}

impl Default for DlsOptions {
    /// `lambda = 1e-2`, tolerance `1e-12`, 500 iterations, no angle components.
    fn default() -> Self {
        Self {
            damping: 1e-2,
            tolerance: 1e-12,
            max_iterations: 500,
            angles: Vec::new(),
        }
    }
}

/// A joint configuration whose output is the target.
#[derive(Debug, Clone, PartialEq)]
pub struct DlsPose {
    /// The joint configuration `q` (rad or m).
    pub q: Vec<f64>,
    /// `|y_target - h(q)|` at `q`.
    pub residual: f64,
    /// Iterations used.
    pub iterations: usize,
}

/// What [`damped_least_squares`] came to.
#[derive(Debug, Clone, PartialEq)]
pub enum IkOutcome {
    /// `h(q)` is within the tolerance of the target.
    Converged(DlsPose),
    /// The iteration did not reach the tolerance (a target outside the reach: the
    /// iteration settles where `J^T e = 0` with `e != 0`); its smallest residual.
    NotConverged {
        /// Smallest `|y_target - h(q)|` met.
        residual: f64,
        /// Iterations used.
        iterations: usize,
    },
}

impl IkOutcome {
    /// The pose, or `None` when the iteration did not converge.
    pub fn pose(&self) -> Option<&DlsPose> {
        match self {
            Self::Converged(p) => Some(p),
            Self::NotConverged { .. } => None,
        }
    }
}

/// `x` wrapped to `(-pi, pi]`.
fn wrap_angle(x: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let w = x - tau * (x / tau).round();
    if w <= -std::f64::consts::PI {
        w + tau
    } else {
        w
    }
}

/// Solves `h(q) = y_target` for the output map `h` from `q_start` by damped least
/// squares (Wampler 1986; Nakamura and Hanafusa 1986):
///
/// ```text
/// e_k     = y_target - h(q_k)
/// q_{k+1} = q_k + J(q_k)^T (J(q_k) J(q_k)^T + lambda^2 I)^{-1} e_k
/// ```
///
/// the step that minimizes `|J dq - e|^2 + lambda^2 |dq|^2` ([W86] eq. (13); [NH86]
/// eq. (3.15) with the singularity-robust inverse), which stays bounded near a
/// singular `J` where the pseudo-inverse step does not. Angle components of `e`
/// (`o.angles`) are wrapped to `(-pi, pi]`. It stops when `|e| <= o.tolerance`.
///
/// # References
/// [W86] C. W. Wampler, "Manipulator inverse kinematic solutions based on vector
/// formulations and damped least-squares methods", IEEE Trans. SMC 16(1), 1986.
/// [NH86] Y. Nakamura, H. Hanafusa, "Inverse kinematic solutions with singularity
/// robustness for robot manipulator control", J. Dyn. Sys. Meas. Control 108, 1986.
///
/// # Errors
/// [`VerifyError::InvalidOption`] for a target or start of the wrong length or not
/// finite, or options out of range; the map's errors.
pub fn damped_least_squares(
    map: &dyn OutputMap,
    target: &[f64],
    q_start: &[f64],
    o: &DlsOptions,
) -> Result<IkOutcome> {
    let (ny, nq) = (map.ny(), map.nq_out());
    let bad = |what: &str, reason: String| VerifyError::InvalidOption {
        what: what.into(),
        reason,
    };
    if target.len() != ny || target.iter().any(|v| !v.is_finite()) {
        return Err(bad(
            "ik target",
            format!("expected {ny} finite values, got {target:?}"),
        ));
    }
    if q_start.len() != nq || q_start.iter().any(|v| !v.is_finite()) {
        return Err(bad(
            "ik start",
            format!("expected {nq} finite joint values, got {q_start:?}"),
        ));
    }
    if !(o.damping.is_finite() && o.damping > 0.0 && o.tolerance.is_finite() && o.tolerance > 0.0) {
        return Err(bad(
            "ik options",
            format!(
                "expected damping and tolerance finite and > 0, got {} and {}",
                o.damping, o.tolerance
            ),
        ));
    }
    if let Some(&k) = o.angles.iter().find(|&&k| k >= ny) {
        return Err(bad(
            "ik options",
            format!("angle component {k} of a {ny}-dimensional output"),
        ));
    }
    let mut q = q_start.to_vec();
    let mut y = DVector::zeros(ny);
    let mut j = DMatrix::zeros(ny, nq);
    let mut best = f64::INFINITY;
    let damp = DMatrix::<f64>::identity(ny, ny) * (o.damping * o.damping);
    for k in 0..=o.max_iterations {
        map.output(&q, &mut y)?;
        let mut e = DVector::from_column_slice(target) - &y;
        for &a in &o.angles {
            e[a] = wrap_angle(e[a]);
        }
        let r = e.norm();
        if !r.is_finite() {
            break;
        }
        best = best.min(r);
        if r <= o.tolerance {
            return Ok(IkOutcome::Converged(DlsPose {
                q,
                residual: r,
                iterations: k,
            }));
        }
        if k == o.max_iterations {
            break;
        }
        map.jacobian(&q, &mut j)?;
        let a = &j * j.transpose() + &damp;
        let Some(s) = a.cholesky().map(|c| c.solve(&e)) else {
            break;
        };
        let dq = j.transpose() * s;
        for (qi, d) in q.iter_mut().zip(dq.iter()) {
            *qi += d;
        }
    }
    Ok(IkOutcome::NotConverged {
        residual: best,
        iterations: o.max_iterations,
    })
}

/// Where an arm run's reference ends and the joint configuration there.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmTargetPose {
    /// The reference's final point (task coordinates `y_d`, or joint angles `q_d`
    /// for a joint-space law).
    pub target: Vec<f64>,
    /// Whether `target` is in joint space (then `outcome` is `q_d` itself).
    pub joint_space: bool,
    /// The target's world position (m), when the output map's first three
    /// coordinates are the tip's position (a chain's own map, not the crank's).
    pub position: Option<[f64; 3]>,
    /// The run's final joint configuration, where the iteration starts.
    pub start: Vec<f64>,
    /// The pose.
    pub outcome: IkOutcome,
}

/// The target pose of an arm setup: the reference's final point (at `t = duration`;
/// for a joint-space law its `q_d`, taken as it is), and for a task-space law the
/// joint configuration reaching it by [`damped_least_squares`] on the setup's output
/// map from the final `q` of the run `run` (the angle components wrapped: `phi_4` of
/// the [TA81] map, `phi` and `phi_4` of the crank's).
///
/// # Errors
/// As [`damped_least_squares`]; a run without samples.
pub fn arm_target_pose(setup: &crate::ArmSetup, run: &crate::ArmRun) -> Result<ArmTargetPose> {
    let last = run
        .samples
        .last()
        .ok_or_else(|| VerifyError::InvalidOption {
            what: "arm run".into(),
            reason: "no samples: the target pose starts from the run's final q".into(),
        })?;
    let mut point = agon_synth::ReferencePoint::zeros(setup.reference.dim());
    setup.reference.at_into(setup.duration, &mut point);
    let target = point.q.clone();
    if matches!(
        setup.law.reference_space(),
        agon_synth::Space::Configuration
    ) {
        return Ok(ArmTargetPose {
            outcome: IkOutcome::Converged(DlsPose {
                q: target.clone(),
                residual: 0.0,
                iterations: 0,
            }),
            target,
            joint_space: true,
            position: None,
            start: last.q.clone(),
        });
    }
    let angles = match &setup.output {
        crate::ArmOutput::Crank(_) => vec![1, 3],
        crate::ArmOutput::Chain(agon_plant::ChainOutput::Ta81(_)) => vec![3],
        crate::ArmOutput::Chain(_) => Vec::new(),
    };
    let o = DlsOptions {
        angles,
        ..DlsOptions::default()
    };
    let outcome = damped_least_squares(&setup.output, &target, &last.q, &o)?;
    let position = match (&setup.output, target.as_slice()) {
        (crate::ArmOutput::Chain(_), [x, y, z, ..]) => Some([*x, *y, *z]),
        _ => None,
    };
    Ok(ArmTargetPose {
        target,
        joint_space: false,
        position,
        start: last.q.clone(),
        outcome,
    })
}
