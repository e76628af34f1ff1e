//! What `agon allocate` prints of an allocation: the README's status words, one case's
//! JSON object, and the tally of a batch.

use serde::Serialize;

use agon_synth::allocation::{Allocation, AllocationStatus, BoundActivity};

/// The status word of the README's contract.
pub(super) fn status_word(a: &Allocation) -> &'static str {
    match a.status {
        AllocationStatus::Ok if a.bound_violations.is_empty() => "ok",
        AllocationStatus::Ok => "bounds violated",
        AllocationStatus::Infeasible { .. } => "infeasible",
        AllocationStatus::Unpolished { .. } => "unpolished",
        AllocationStatus::NotSolved { .. } => "not solved",
        _ => "unknown",
    }
}

pub(super) fn activity_word(b: BoundActivity) -> &'static str {
    match b {
        BoundActivity::Free => "Free",
        BoundActivity::AtLower => "AtLower",
        BoundActivity::AtUpper => "AtUpper",
    }
}

#[derive(Serialize)]
struct ViolationOut {
    motor: usize,
    torque: f64,
    bound: f64,
}

/// One case's output (keys of the README's contract).
#[derive(Serialize)]
pub(super) struct CaseOut<'a> {
    #[serde(skip_serializing_if = "Option::is_none")]
    case: Option<usize>,
    #[serde(rename = "T")]
    t: &'a [f64],
    tensions: &'a [f64],
    status: &'static str,
    active: Vec<&'static str>,
    residual: f64,
    solver_iterations: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    kkt_residual: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    solver_status: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) nearest_force: Option<[f64; 2]>,
    #[serde(rename = "nearest_T", skip_serializing_if = "Option::is_none")]
    nearest_t: Option<&'a [f64]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    nearest_tensions: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    violation_force_norm: Option<f64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    bound_violations: Vec<ViolationOut>,
}

pub(super) fn case_out(a: &Allocation, r: f64, case: Option<usize>) -> CaseOut<'_> {
    let mut c = CaseOut {
        case,
        t: &a.torques,
        tensions: &a.tensions,
        status: status_word(a),
        active: a.active.iter().map(|b| activity_word(*b)).collect(),
        residual: a.residual,
        solver_iterations: a.solver_iterations,
        kkt_residual: None,
        solver_status: None,
        nearest_force: None,
        nearest_t: None,
        nearest_tensions: None,
        violation_force_norm: None,
        bound_violations: a
            .bound_violations
            .iter()
            .map(|b| ViolationOut {
                motor: b.motor + 1,
                torque: b.torque,
                bound: b.bound,
            })
            .collect(),
    };
    match &a.status {
        AllocationStatus::Infeasible {
            nearest_wrench,
            nearest_torques,
            violation_norm,
        } => {
            // w = r W T = r^2 F: the nearest producible net force is w* / r^2.
            c.nearest_force = Some([nearest_wrench[0] / (r * r), nearest_wrench[1] / (r * r)]);
            c.nearest_t = Some(nearest_torques);
            c.nearest_tensions = Some(nearest_torques.iter().map(|t| t / r).collect());
            c.violation_force_norm = Some(violation_norm / (r * r));
        }
        AllocationStatus::Unpolished { kkt_residual } => c.kkt_residual = Some(*kkt_residual),
        AllocationStatus::NotSolved { solver_status } => {
            c.solver_status = Some(solver_status.to_string());
        }
        _ => {}
    }
    c
}

/// Counts per status and the 0-based indices of the cases that are not ok.
#[derive(Default, Serialize)]
pub(super) struct Tally {
    pub(super) ok: usize,
    infeasible: usize,
    pub(super) infeasible_cases: Vec<usize>,
    pub(super) unpolished_cases: Vec<usize>,
    pub(super) not_solved_cases: Vec<usize>,
    pub(super) bounds_violated_cases: Vec<usize>,
}

impl Tally {
    pub(super) fn add(&mut self, i: usize, a: &Allocation) {
        match status_word(a) {
            "ok" => self.ok += 1,
            "infeasible" => {
                self.infeasible += 1;
                self.infeasible_cases.push(i);
            }
            "unpolished" => self.unpolished_cases.push(i),
            "bounds violated" => self.bounds_violated_cases.push(i),
            _ => self.not_solved_cases.push(i),
        }
    }

    pub(super) fn all_ok(&self, cases: usize) -> bool {
        self.ok == cases
    }
}
