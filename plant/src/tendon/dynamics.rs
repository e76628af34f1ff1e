//! The tendon positioners as controlled ODEs for [`crate::sim::simulate`].

use crate::error::{check_vec, PlantError, Result};
use crate::sim::{Direction, Dynamics, EventAction, EventSpec};
use crate::system::NaturalSystem;

use super::{ElasticTendonPositioner, StiffTendonPositioner};

/// Name of the event raised when the workpiece leaves the workspace.
pub const LEFT_WORKSPACE: &str = "left the workspace";

fn write_nan_on_outside(e: PlantError, xd: &mut [f64]) -> Result<()> {
    match e {
        // Leaving the workspace is an outcome of the run, not bad input: the
        // non-finite derivative stops the simulation, and the workspace-margin
        // event (located on the continuous extension) says why.
        PlantError::OutsideWorkspace { .. } => {
            xd.fill(f64::NAN);
            Ok(())
        }
        other => Err(other),
    }
}

/// `xd = (qd, qdd)` at `x = (q, qd)` (`n` coordinates each), the accelerations
/// written by `accel(q, qd, qdd)` straight into `xd`: no allocation.
fn second_order(
    n: usize,
    x: &[f64],
    xd: &mut [f64],
    accel: impl FnOnce(&[f64], &[f64], &mut [f64]) -> Result<()>,
) -> Result<()> {
    check_vec("x", x, 2 * n)?;
    let (q, qd) = x.split_at(n);
    let (xd_q, xd_qd) = xd.split_at_mut(n);
    match accel(q, qd, xd_qd) {
        Ok(()) => {
            xd_q.copy_from_slice(qd);
            Ok(())
        }
        Err(e) => write_nan_on_outside(e, xd),
    }
}

/// Stiff rig: `x = (q, qd)` (4 states), `u = T` (motor torques),
/// `qd' = M^-1 (r W (T + tau_fric) - C qd)` (docs/models.md 2.1). Event: the
/// workspace margin falling through zero (stop).
#[derive(Debug, Clone, Copy)]
pub struct StiffTendonDynamics<'a> {
    /// The model.
    pub model: &'a StiffTendonPositioner,
}

impl Dynamics for StiffTendonDynamics<'_> {
    fn nx(&self) -> usize {
        4
    }

    fn nu(&self) -> usize {
        self.model.n_tendons()
    }

    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xd: &mut [f64]) -> Result<()> {
        second_order(2, x, xd, |q, qd, qdd| {
            self.model.acceleration_into(q, qd, u, qdd)
        })
    }

    fn n_events(&self) -> usize {
        1
    }

    fn event_values(&self, _t: f64, x: &[f64], out: &mut [f64]) -> Result<()> {
        out[0] = self.model.geometry.workspace_margin(&x[..2])?;
        Ok(())
    }

    fn event_info(&self, _k: usize) -> EventSpec {
        EventSpec {
            name: LEFT_WORKSPACE.into(),
            direction: Direction::Falling,
            action: EventAction::Stop,
        }
    }
}

/// Elastic rig: `x = (q, theta, qd, thetad)` (`4 + 2 n_t` states), `u = T`.
/// Events: tendon `i` going slack (`e_i` falling through zero, flagged) and
/// becoming taut again (flagged), and leaving the workspace (stop) (docs/models.md 2.2).
#[derive(Debug, Clone, Copy)]
pub struct ElasticTendonDynamics<'a> {
    /// The model.
    pub model: &'a ElasticTendonPositioner,
}

impl Dynamics for ElasticTendonDynamics<'_> {
    fn nx(&self) -> usize {
        2 * self.model.nq()
    }

    fn nu(&self) -> usize {
        self.model.n_tendons()
    }

    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xd: &mut [f64]) -> Result<()> {
        second_order(self.model.nq(), x, xd, |q, qd, qdd| {
            self.model.acceleration_into(q, qd, u, qdd)
        })
    }

    fn n_events(&self) -> usize {
        2 * self.model.n_tendons() + 1
    }

    fn event_values(&self, _t: f64, x: &[f64], out: &mut [f64]) -> Result<()> {
        let nt = self.model.n_tendons();
        let n = self.model.nq();
        let margin = self.model.geometry.workspace_margin(&x[..2])?;
        out[2 * nt] = margin;
        if margin <= 0.0 {
            out[..2 * nt].fill(0.0);
            return Ok(());
        }
        let (slack, taut) = out[..2 * nt].split_at_mut(nt);
        self.model.extensions_into(&x[..n], slack)?;
        taut.copy_from_slice(slack);
        Ok(())
    }

    fn event_info(&self, k: usize) -> EventSpec {
        let nt = self.model.n_tendons();
        if k < nt {
            EventSpec {
                name: format!("tendon {} slack", k + 1),
                direction: Direction::Falling,
                action: EventAction::Flag,
            }
        } else if k < 2 * nt {
            EventSpec {
                name: format!("tendon {} taut", k - nt + 1),
                direction: Direction::Rising,
                action: EventAction::Flag,
            }
        } else {
            EventSpec {
                name: LEFT_WORKSPACE.into(),
                direction: Direction::Falling,
                action: EventAction::Stop,
            }
        }
    }
}
