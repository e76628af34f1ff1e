//! The result of a simulation.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::system::check_out_mat;

use super::dynamics::EventAction;

/// How a run ended. Every status but `Completed` names the time `t` of the last
/// state in the trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SimStatus {
    /// Reached `tf`.
    Completed,
    /// A [`EventAction::Stop`] event fired at `t` (located to `event_tol`).
    StoppedByEvent {
        /// Event name.
        name: String,
        /// Event index (model events first, then built-in ones).
        index: usize,
        /// Located time.
        t: f64,
    },
    /// The error control asked for a step below `h_min` (or `16 eps |t|`) at `t`.
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
    },
    /// The step budget `max_steps` was used up at `t`.
    MaxStepsReached {
        /// Time reached.
        t: f64,
    },
    /// The state (or its derivative, or the command) became NaN or infinite just
    /// after `t`, the time of the last finite state (for the adaptive method: for
    /// every step size down to the underflow limit).
    NonFinite {
        /// Time of the last finite state.
        t: f64,
    },
}

impl SimStatus {
    /// Whether the run reached `tf`.
    pub fn is_completed(&self) -> bool {
        matches!(self, SimStatus::Completed)
    }
}

/// One located event crossing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EventRecord {
    /// Located time.
    pub t: f64,
    /// Event name.
    pub name: String,
    /// Event index: `k < n_events()` for the model's events, `n_events()` for the
    /// built-in non-finite-state event.
    pub index: usize,
    /// What the event did.
    pub action: EventAction,
}

/// Counters of one run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SimStats {
    /// Calls of [`super::Dynamics::rhs`].
    pub rhs_evals: usize,
    /// Calls of [`super::Controller::control`].
    pub control_calls: usize,
    /// Accepted steps.
    pub steps_accepted: usize,
    /// Rejected steps (adaptive method only).
    pub steps_rejected: usize,
}

/// A simulated trajectory on the output grid.
///
/// States and commands are stored row-major: sample `i` is
/// `x[i * nx..(i + 1) * nx]` (see [`Trajectory::x_at`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Output times: the grid `t0, t0 + dt_out, ..., tf` up to where the run ended,
    /// plus the final time of a run that ended early.
    pub t: Vec<f64>,
    /// State dimension.
    pub nx: usize,
    /// Command dimension.
    pub nu: usize,
    /// States, row-major, `t.len() * nx`.
    pub x: Vec<f64>,
    /// Commands in effect at the output times (for sampled control, the command
    /// computed at a sample instant is in effect from that instant on), `t.len() * nu`.
    pub u: Vec<f64>,
    /// Located events in time order.
    pub events: Vec<EventRecord>,
    /// How the run ended.
    pub status: SimStatus,
    /// Counters.
    pub stats: SimStats,
}

impl Trajectory {
    /// Number of output samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// State at sample `i`, or `None` past the end.
    pub fn x_at(&self, i: usize) -> Option<&[f64]> {
        self.x.get(i * self.nx..(i + 1) * self.nx)
    }

    /// Command at sample `i`, or `None` past the end.
    pub fn u_at(&self, i: usize) -> Option<&[f64]> {
        self.u.get(i * self.nu..(i + 1) * self.nu)
    }

    /// The last state.
    pub fn x_final(&self) -> Option<&[f64]> {
        self.len().checked_sub(1).and_then(|i| self.x_at(i))
    }

    /// The last time.
    pub fn t_final(&self) -> Option<f64> {
        self.t.last().copied()
    }

    /// Copies the states into `out` (`len() x nx`, one sample per row).
    ///
    /// # Errors
    /// [`crate::PlantError::DimensionMismatch`] if `out` has the wrong shape.
    pub fn state_matrix(&self, out: &mut DMatrix<f64>) -> Result<()> {
        check_out_mat("state matrix", out, self.len(), self.nx)?;
        for (i, row) in self.x.chunks_exact(self.nx.max(1)).enumerate() {
            for (j, &v) in row.iter().enumerate() {
                out[(i, j)] = v;
            }
        }
        Ok(())
    }
}
