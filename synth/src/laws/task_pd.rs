//! Task-space PD with gravity compensation through `J^T` [TA81 (32)], its tracking
//! form [TA81 5], and the joint-damping variant for redundant or singular `J` [TA81 (38)].

use std::sync::Arc;

use agon_plant::OutputMap;
use nalgebra::DMatrix;

use super::task::{check_gain, check_task, need_output, quad, setup_gain, task_kinematics};
use super::{ControlLaw, LawEntry, LawInput, LawSetup, LawWorkspace, LyapunovValue};
use crate::error::Result;

/// `controller.law = "task-pd"`: [`TaskPd`] with `K_p = k_p I`, `K_d = k_v I` in task space.
pub(crate) const ENTRY: LawEntry = LawEntry {
    key: "task-pd",
    build: |s: &LawSetup<'_>| {
        let out = need_output("task-space PD [TA81 (32)]", s.output)?;
        let ny = out.ny();
        Ok(Box::new(TaskPd::new(
            Arc::new(out.clone()),
            setup_gain(s, false, ny)?,
            TaskDamping::Task(setup_gain(s, true, ny)?),
        )?))
    },
};

/// `controller.law = "task-pd-joint-damping"`: [`TaskPd`] with `K_p = k_p I` in task
/// space and joint damping `K_d = k_v I` [TA81 (38)].
pub(crate) const ENTRY_JOINT_DAMPING: LawEntry = LawEntry {
    key: "task-pd-joint-damping",
    build: |s: &LawSetup<'_>| {
        let out = need_output("task-space PD with joint damping [TA81 (38)]", s.output)?;
        Ok(Box::new(TaskPd::new(
            Arc::new(out.clone()),
            setup_gain(s, false, out.ny())?,
            TaskDamping::Joint(setup_gain(s, true, s.sys.nq())?),
        )?))
    },
};

/// Where a [`TaskPd`] law damps.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskDamping {
    /// In task space, `K_d` (`ny x ny`) on `edot = ydot - yd_d` [TA81 (32)].
    Task(DMatrix<f64>),
    /// In joint space, `K_d` (`nq x nq`) on `qd` [TA81 (38)]: for a redundant `J`
    /// (`ny < nq`, whose task damping leaves the self-motion undamped) or near a
    /// singular one.
    Joint(DMatrix<f64>),
}

/// Task-space PD with gravity compensation (energy shaping and damping):
///
/// ```text
/// tau = g(q) - J(q)^T (K_p e + K_d edot)          [TA81 (32)], damping in task space
/// tau = g(q) - J(q)^T K_p e - K_d qd               [TA81 (38)], damping in joint space
/// e = h(q) - y_d(t),  edot = J qd - yd_d(t)
/// ```
///
/// For a set point `y_d` it is [TA81 (32)]; with `y_d(t)` it is the tracking form of
/// [TA81] section 5 (the damping acts on the velocity error).
///
/// **Lyapunov function** [TA81 (33)-(35)]: the total energy of the arm and the
/// feedback spring,
///
/// ```text
/// H = 1/2 qd^T M(q) qd + 1/2 e^T K_p e
/// Hdot = -ydot^T K_d edot - e^T K_p yd_d            (task damping)
/// Hdot = -qd^T K_d qd     - e^T K_p yd_d            (joint damping)
/// ```
///
/// because `Hdot = qd^T (tau - g) + 1/2 qd^T (Mdot - 2C) qd + e^T K_p (ydot - yd_d)` and
/// `Mdot - 2C` is skew (docs/models.md 1). For a set point (`yd_d = 0`) `Hdot <= 0`,
/// zero only where `ydot = 0` (or `qd = 0`), and LaSalle's principle gives `e -> 0`
/// wherever `J^T K_p e = 0` only at `e = 0` (a nonsingular `J`); for a moving `y_d` the
/// last term can be positive and `H` certifies nothing by itself.
///
/// # References
/// [TA81] eqs. (32), (38), sec. 5; docs/models.md 4.1.
#[derive(Debug, Clone)]
pub struct TaskPd {
    output: Arc<dyn OutputMap>,
    kp: DMatrix<f64>,
    damping: TaskDamping,
}

impl TaskPd {
    /// The law for the output map `output`, task stiffness `kp` (`ny x ny`,
    /// symmetric) and damping `damping` (symmetric, `ny x ny` or `nq x nq`).
    ///
    /// # Errors
    /// [`crate::SynthError::DimensionMismatch`], `NonFinite` or `NotSymmetric` gains.
    pub fn new(output: Arc<dyn OutputMap>, kp: DMatrix<f64>, damping: TaskDamping) -> Result<Self> {
        let (ny, nq) = (output.ny(), output.nq_out());
        check_gain("K_p (task stiffness)", &kp, ny)?;
        match &damping {
            TaskDamping::Task(kd) => check_gain("K_d (task damping)", kd, ny)?,
            TaskDamping::Joint(kd) => check_gain("K_d (joint damping)", kd, nq)?,
        }
        Ok(Self {
            output,
            kp,
            damping,
        })
    }

    /// The task stiffness `K_p`.
    pub fn kp(&self) -> &DMatrix<f64> {
        &self.kp
    }

    /// The damping.
    pub fn damping(&self) -> &TaskDamping {
        &self.damping
    }

    /// The output map.
    pub fn output(&self) -> &Arc<dyn OutputMap> {
        &self.output
    }
}

fn diag_row(name: &str, k: &DMatrix<f64>) -> (String, String) {
    let d: Vec<String> = k.diagonal().iter().map(|v| format!("{v}")).collect();
    let off = k
        .iter()
        .enumerate()
        .any(|(i, v)| i % (k.nrows() + 1) != 0 && *v != 0.0);
    let shape = if off {
        " (full matrix; diagonal shown)"
    } else {
        ""
    };
    (name.into(), format!("diag({}){shape}", d.join(", ")))
}

impl ControlLaw for TaskPd {
    fn name(&self) -> &'static str {
        match self.damping {
            TaskDamping::Task(_) => "task-space PD + gravity",
            TaskDamping::Joint(_) => "task-space PD + gravity, joint damping",
        }
    }

    fn equation(&self) -> &'static str {
        match self.damping {
            TaskDamping::Task(_) => "[TA81 (32)]",
            TaskDamping::Joint(_) => "[TA81 (38)]",
        }
    }

    fn lyapunov_function(&self) -> &'static str {
        "H = 1/2 qd^T M(q) qd + 1/2 e^T K_p e [TA81 (33)-(35)]"
    }

    fn gain_rows(&self) -> Vec<(String, String)> {
        let kd = match &self.damping {
            TaskDamping::Task(k) => diag_row("K_d (task)", k),
            TaskDamping::Joint(k) => diag_row("K_d (joint)", k),
        };
        vec![diag_row("K_p (task)", &self.kp), kd]
    }

    fn nq(&self) -> usize {
        self.output.nq_out()
    }

    fn reference_space(&self) -> crate::reference::Space {
        crate::reference::Space::Task
    }

    fn wrench(&self, at: &LawInput<'_>, ws: &mut LawWorkspace, w: &mut [f64]) -> Result<()> {
        let (ny, nq) = check_task(at, ws, &*self.output, Some(w))?;
        let p = ws.task_parts(ny, nq);
        at.sys.gravity_with(p.data, at.q, &mut p.terms.g)?;
        let tb = p.tb;
        task_kinematics(&*self.output, at, tb, false)?;
        // f = K_p e (+ K_d edot)
        self.kp.mul_to(&tb.e, &mut tb.u);
        if let TaskDamping::Task(kd) = &self.damping {
            kd.mul_to(&tb.ed, &mut tb.b);
            tb.u += &tb.b;
        }
        tb.j.tr_mul_to(&tb.u, &mut tb.tq);
        for ((w, g), jf) in w.iter_mut().zip(&p.terms.g).zip(&tb.tq) {
            *w = g - jf;
        }
        if let TaskDamping::Joint(kd) = &self.damping {
            tb.xi.copy_from_slice(at.qd);
            kd.mul_to(&tb.xi, &mut tb.tq);
            for (w, kq) in w.iter_mut().zip(&tb.tq) {
                *w -= kq;
            }
        }
        Ok(())
    }

    fn lyapunov(&self, at: &LawInput<'_>, ws: &mut LawWorkspace) -> Result<LyapunovValue> {
        let (ny, nq) = check_task(at, ws, &*self.output, None)?;
        let p = ws.task_parts(ny, nq);
        at.sys.mass_matrix_with(p.data, at.q, &mut p.terms.m)?;
        let tb = p.tb;
        task_kinematics(&*self.output, at, tb, false)?;
        tb.xi.copy_from_slice(at.qd);
        let kinetic = 0.5 * quad(&p.terms.m, &tb.xi, &tb.xi);
        let spring = 0.5 * quad(&self.kp, &tb.e, &tb.e);
        for i in 0..ny {
            tb.s[i] = at.r.qd[i];
        }
        let moving = quad(&self.kp, &tb.e, &tb.s);
        let damping = match &self.damping {
            TaskDamping::Task(kd) => quad(kd, &tb.ydot, &tb.ed),
            TaskDamping::Joint(kd) => quad(kd, &tb.xi, &tb.xi),
        };
        Ok(LyapunovValue {
            v: kinetic + spring,
            vdot: -damping - moving,
        })
    }
}
