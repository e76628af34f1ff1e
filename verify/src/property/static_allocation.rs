//! `torque-bounds`, `tension-positivity` (static: over the workspace for a force set) and
//! `feasibility` (the reference's required wrenches in the wrench-feasible set).

use agon_plant::{NaturalSystem, StiffTendonPositioner, TendonKinematics};
use agon_synth::allocation::{Allocation, AllocationStatus, Allocator, Method, Objective};
use agon_synth::{wrench_margin_with, Reference, ReferencePoint, TorqueBounds, WrenchSet};
use nalgebra::DVector;

use super::{Eval, Property};
use crate::error::Result;
use crate::sampling::{Block, Domain};

/// Which bound a static allocation property checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StaticBound {
    /// `T_min <= T_i <= T_max` for every motor, and the force produced.
    Torque,
    /// `f_i = T_i / r >= 0` for every tendon, and the force produced.
    Tension,
    /// `|u_V| = |(R / k_t) T_i| <= u_max` for every motor, held at rest (`thetad = 0`:
    /// no back EMF, docs/models.md 2.4), and the force produced.
    Voltage(agon_plant::DcMotor),
}

/// Every force `F` of a set, at every workpiece position `q` of the workspace, allocated
/// by one method (the design's QP or the bias baseline): the torques within their bounds
/// (or the tensions positive) and `F` produced (docs/models.md 6; [Y97 (3.6)] for the bias).
///
/// The force is sampled on the set: a box whole, a disk on its boundary circle (the
/// torques of the bias method are affine in `F`, and the feasible forces at `q` form a
/// convex set, so the boundary decides), a list by index.
#[derive(Debug)]
pub struct StaticAllocation<'a> {
    plant: &'a StiffTendonPositioner,
    bounds: TorqueBounds,
    method: Method,
    objective: Objective,
    set: WrenchSet,
    bound: StaticBound,
    domain: Domain,
}

impl<'a> StaticAllocation<'a> {
    /// The property for `plant` with `bounds`, allocating by `method` (with the QP's
    /// `objective`), over `q` and the force set `set` (N).
    pub fn new(
        plant: &'a StiffTendonPositioner,
        bounds: TorqueBounds,
        method: Method,
        objective: Objective,
        set: WrenchSet,
        bound: StaticBound,
        q: Block,
    ) -> Self {
        let force = match &set {
            WrenchSet::Box { fx, fy } => {
                Block::new("force", vec![fx[0], fy[0]], vec![fx[1], fy[1]])
            }
            WrenchSet::Disk { .. } => {
                Block::new("force_angle", vec![0.0], vec![std::f64::consts::TAU])
            }
            WrenchSet::List(l) => Block::new("force_index", vec![0.0], vec![l.len() as f64]),
        };
        Self {
            plant,
            bounds,
            method,
            objective,
            set,
            bound,
            domain: Domain::new(vec![q, force]),
        }
    }

    /// The method in words, for the report: `clarabel`, `fast` or `bias`.
    pub fn method_key(&self) -> &'static str {
        match self.method {
            Method::Clarabel => "clarabel",
            Method::Fast => "fast",
            Method::Bias { .. } => "bias",
        }
    }

    /// The force (N) of the set at the force coordinates `p`.
    fn force(&self, p: &[f64]) -> [f64; 2] {
        match &self.set {
            WrenchSet::Box { .. } => [p[0], p[1]],
            WrenchSet::Disk { center, radius } => {
                let (s, c) = p[0].sin_cos();
                [center[0] + radius * c, center[1] + radius * s]
            }
            WrenchSet::List(l) => {
                let i = (p[0].floor().max(0.0) as usize).min(l.len().saturating_sub(1));
                l.get(i).copied().unwrap_or([0.0; 2])
            }
        }
    }
}

/// Scratch: the allocator and its output.
#[derive(Debug)]
pub struct AllocationWorkspace {
    allocator: Option<Allocator>,
    out: Allocation,
}

impl Property for StaticAllocation<'_> {
    type Workspace = AllocationWorkspace;

    fn name(&self) -> &'static str {
        match self.bound {
            StaticBound::Torque => "torque-bounds",
            StaticBound::Tension => "tension-positivity",
            StaticBound::Voltage(_) => "voltage",
        }
    }

    fn statement(&self) -> String {
        let what = match self.bound {
            StaticBound::Torque => format!(
                "every motor torque within [T_min, T_max] = [{}, {}] N m",
                self.bounds.lower()[0],
                self.bounds.upper()[0]
            ),
            StaticBound::Tension => "every tendon tension f_i = T_i / r >= 0".into(),
            StaticBound::Voltage(m) => format!(
                "every motor voltage at rest |u_V| = |(R / k_t) T_i| <= {} V",
                m.voltage_limit
            ),
        };
        format!(
            "{what}, and the force produced (a force the torques cannot produce counts with its shortfall in N as the worst value), for every force of the set at every workspace position, by the {} allocation (docs/models.md 6)",
            self.method_key()
        )
    }

    fn domain(&self) -> &Domain {
        &self.domain
    }

    fn workspace(&self) -> AllocationWorkspace {
        AllocationWorkspace {
            allocator: Allocator::new(
                self.plant.params.pulley_radius,
                self.bounds.clone(),
                self.objective.clone(),
            )
            .ok(),
            out: Allocation::empty(),
        }
    }

    fn component(&self, e: &Eval) -> Option<String> {
        Some(match e.index {
            Some(i) => match self.bound {
                StaticBound::Tension => format!("tendon {}", i + 1),
                _ => format!("motor {}", i + 1),
            },
            None => "force shortfall (N)".into(),
        })
    }

    fn describe_point(&self, x: &[f64], point: &mut serde_json::Map<String, serde_json::Value>) {
        let fp = &x[2..];
        if let WrenchSet::List(l) = &self.set {
            let i = (fp[0].floor().max(0.0) as usize).min(l.len().saturating_sub(1));
            point.insert("force_index".into(), i.into());
        }
        point.insert("force".into(), self.force(fp).to_vec().into());
    }

    fn evaluate(&self, p: &[f64], ws: &mut AllocationWorkspace) -> Result<Eval> {
        let r = self.plant.params.pulley_radius;
        let (q, fp) = (&p[..2], &p[2..]);
        let f = self.force(fp);
        let Some(allocator) = ws.allocator.as_mut() else {
            return Err(crate::VerifyError::InvalidOption {
                what: "torque bounds".into(),
                reason: "the allocator could not be built for these bounds".into(),
            });
        };
        // The allocation's generalized force is w = r^2 F (tensions f = T / r).
        allocator.allocate_at_into(
            self.method,
            &self.plant.geometry,
            q,
            &[r * r * f[0], r * r * f[1]],
            &mut ws.out,
        )?;
        let shortfall = match &ws.out.status {
            AllocationStatus::Infeasible { violation_norm, .. } => Some(*violation_norm / (r * r)),
            _ => None,
        };
        let (lo, hi) = (self.bounds.lower(), self.bounds.upper());
        let mut worst = Eval::new(f64::INFINITY, f64::NAN);
        for (i, &t) in ws.out.torques.iter().enumerate() {
            let (m, v) = match self.bound {
                StaticBound::Torque => {
                    let (a, b) = (t - lo[i], hi[i] - t);
                    (a.min(b), t)
                }
                StaticBound::Tension => (t / r, t / r),
                StaticBound::Voltage(motor) => {
                    let v = motor.voltage(t, 0.0);
                    (motor.voltage_limit - v.abs(), v)
                }
            };
            if m < worst.margin || m.is_nan() {
                worst = Eval {
                    margin: if m.is_nan() { f64::NEG_INFINITY } else { m },
                    value: v,
                    range: None,
                    index: Some(i),
                };
            }
        }
        // A force the torques cannot produce fails by its shortfall (N), whatever
        // the torques are.
        if let Some(s) = shortfall {
            if -s < worst.margin {
                // The force is the violation: report its shortfall (N), no motor.
                worst = Eval::new(-s, s);
            }
        }
        Ok(worst)
    }
}

/// `feasibility`: along the reference, the generalized force it requires,
/// `w_d = M(q_d) qdd_d + C(q_d, qd_d) qd_d + g(q_d)`, lies in the wrench-feasible set at
/// `q_d` with the torque bounds (margin: how far inside, N; docs/models.md 6).
#[derive(Debug)]
pub struct Feasibility<'a> {
    plant: &'a StiffTendonPositioner,
    bounds: TorqueBounds,
    reference: &'a Reference,
    domain: Domain,
}

impl<'a> Feasibility<'a> {
    /// The property for `plant` with `bounds` over `t` in `[0, duration]`.
    pub fn new(
        plant: &'a StiffTendonPositioner,
        bounds: TorqueBounds,
        reference: &'a Reference,
        duration: f64,
    ) -> Self {
        Self {
            plant,
            bounds,
            reference,
            domain: Domain::new(vec![Block::new("t", vec![0.0], vec![duration])]),
        }
    }
}

/// Scratch: the reference point and the required force.
#[derive(Debug)]
pub struct FeasibilityWorkspace {
    point: ReferencePoint,
    w: DVector<f64>,
    kinematics: TendonKinematics,
}

impl Property for Feasibility<'_> {
    type Workspace = FeasibilityWorkspace;

    fn name(&self) -> &'static str {
        "feasibility"
    }

    fn statement(&self) -> String {
        "the generalized force the reference requires, M(q_d) qdd_d + C qd_d + g, is producible with torques within [T_min, T_max] at every instant (docs/models.md 6)".into()
    }

    fn domain(&self) -> &Domain {
        &self.domain
    }

    fn workspace(&self) -> FeasibilityWorkspace {
        FeasibilityWorkspace {
            point: ReferencePoint::zeros(2),
            w: DVector::zeros(2),
            kinematics: TendonKinematics::new(self.plant.n_tendons()),
        }
    }

    fn evaluate(&self, p: &[f64], ws: &mut FeasibilityWorkspace) -> Result<Eval> {
        self.reference.at_into(p[0], &mut ws.point);
        let pt = &ws.point;
        self.plant
            .inverse_dynamics(&pt.q, &pt.qd, &pt.qdd, &mut ws.w)?;
        let r = self.plant.params.pulley_radius;
        let set = WrenchSet::Disk {
            center: [ws.w[0] / (r * r), ws.w[1] / (r * r)],
            radius: 0.0,
        };
        let m = wrench_margin_with(
            &self.plant.geometry,
            r,
            &self.bounds,
            &set,
            &pt.q,
            &mut ws.kinematics,
        )?;
        Ok(Eval::new(m, m))
    }
}
