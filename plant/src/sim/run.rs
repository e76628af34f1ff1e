//! What both integrators share: the RHS with its controller, the sample schedule,
//! output on the grid, and event detection after each accepted step.

use crate::error::{PlantError, Result};

use super::controller::{ControlMode, Controller};
use super::dynamics::{Dynamics, EventAction, EventSpec};
use super::events::{locate, Dense, LocateScratch};
use super::options::{Checked, SimOptions};
use super::trajectory::{EventRecord, SimStats, SimStatus, Trajectory};

/// Name of the built-in event that stops a run on a non-finite state.
pub(crate) const NON_FINITE_EVENT: &str = "non-finite state";

pub(crate) fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The closed-loop right-hand side `f(t, x, u)` with `u` continuous or held.
/// What an integrator drives from `t0` to `tf`: the right-hand side (with the
/// controller) and the recorder.
pub(crate) struct Run<'r, 'a> {
    pub rhs: &'r mut Rhs<'a>,
    pub rec: &'r mut Recorder,
    pub t0: f64,
    pub tf: f64,
}

pub(crate) struct Rhs<'a> {
    pub dynamics: &'a dyn Dynamics,
    ctrl: &'a mut dyn Controller,
    /// The command in effect (held between samples, or the last one computed).
    pub u: Vec<f64>,
    /// `(t0, period, index of the next sample)` for sampled control.
    sampler: Option<(f64, f64, u64)>,
    pub stats: SimStats,
}

impl<'a> Rhs<'a> {
    pub fn new(
        dynamics: &'a dyn Dynamics,
        ctrl: &'a mut dyn Controller,
        opts: &SimOptions,
    ) -> Self {
        let sampler = match opts.control {
            ControlMode::Continuous => None,
            ControlMode::Sampled { period } => Some((opts.t0, period, 0)),
        };
        Self {
            u: vec![0.0; dynamics.nu()],
            dynamics,
            ctrl,
            sampler,
            stats: SimStats::default(),
        }
    }

    /// `xd = f(t, x, u)`, calling the controller first in continuous mode.
    ///
    /// A stage state or command that is no longer finite, or a model that reports
    /// a non-finite value while evaluating one (the inputs were checked before the
    /// run, so this is the run diverging), gives a NaN derivative: the integrator
    /// then ends the run with [`SimStatus::NonFinite`](super::SimStatus) at the last
    /// finite state, an outcome rather than an error.
    pub fn eval(&mut self, t: f64, x: &[f64], xd: &mut [f64]) -> Result<()> {
        self.stats.rhs_evals += 1;
        if !all_finite(x) {
            self.u.fill(f64::NAN);
            xd.fill(f64::NAN);
            return Ok(());
        }
        if self.sampler.is_none() {
            self.ctrl.control(t, x, &mut self.u)?;
            self.stats.control_calls += 1;
        }
        if !all_finite(&self.u) {
            xd.fill(f64::NAN);
            return Ok(());
        }
        match self.dynamics.rhs(t, x, &self.u, xd) {
            Err(PlantError::NonFinite { .. }) => {
                xd.fill(f64::NAN);
                Ok(())
            }
            other => other,
        }
    }

    /// The command to report at an output time.
    pub fn command_at(&mut self, t: f64, x: &[f64], out: &mut [f64]) -> Result<()> {
        if self.sampler.is_none() {
            self.stats.control_calls += 1;
            self.ctrl.control_at_output(t, x, out)
        } else {
            out.copy_from_slice(&self.u);
            Ok(())
        }
    }

    /// The next sample instant (infinite for continuous control).
    pub fn next_sample(&self) -> f64 {
        match self.sampler {
            Some((t0, ts, j)) => t0 + j as f64 * ts,
            None => f64::INFINITY,
        }
    }

    /// Samples the controller if a sample instant lies within `tc` of `t`; returns
    /// whether the command changed (the caller then re-evaluates `f` at `t`).
    pub fn sample_if_due(&mut self, t: f64, x: &[f64], tc: f64) -> Result<bool> {
        let Some((t0, ts, j)) = self.sampler else {
            return Ok(false);
        };
        if t0 + j as f64 * ts > t + tc {
            return Ok(false);
        }
        let mut next = j;
        while t0 + next as f64 * ts <= t + tc {
            next += 1;
        }
        self.sampler = Some((t0, ts, next));
        self.stats.control_calls += 1;
        self.ctrl.control(t, x, &mut self.u)?;
        Ok(true)
    }
}

/// Output on the grid and event bookkeeping.
pub(crate) struct Recorder {
    t0: f64,
    tf: f64,
    dt_out: f64,
    n_out: usize,
    next_out: usize,
    /// Times closer than this coincide (a few ulps of the time scale).
    pub tc: f64,
    event_tol: f64,
    specs: Vec<EventSpec>,
    g_prev: Vec<f64>,
    g_new: Vec<f64>,
    hits: Vec<(f64, usize)>,
    scratch: LocateScratch,
    u_out: Vec<f64>,
    traj: Trajectory,
}

impl Recorder {
    pub fn new(dynamics: &dyn Dynamics, opts: &SimOptions, checked: &Checked) -> Self {
        let nx = dynamics.nx();
        let nu = dynamics.nu();
        let ne = dynamics.n_events();
        let cap = checked.n_out + 2;
        Self {
            t0: opts.t0,
            tf: opts.tf,
            dt_out: opts.dt_out,
            n_out: checked.n_out,
            next_out: 0,
            tc: checked.t_coincide,
            event_tol: opts.event_tol,
            specs: (0..ne).map(|k| dynamics.event_info(k)).collect(),
            g_prev: vec![0.0; ne],
            g_new: vec![0.0; ne],
            hits: Vec::with_capacity(ne),
            scratch: LocateScratch {
                x: vec![0.0; nx],
                g: vec![0.0; ne],
            },
            u_out: vec![0.0; nu],
            traj: Trajectory {
                t: Vec::with_capacity(cap),
                nx,
                nu,
                x: Vec::with_capacity(cap * nx),
                u: Vec::with_capacity(cap * nu),
                events: Vec::new(),
                status: SimStatus::Completed,
                stats: SimStats::default(),
            },
        }
    }

    fn grid(&self, k: usize) -> f64 {
        if k >= self.n_out {
            self.tf
        } else {
            self.t0 + k as f64 * self.dt_out
        }
    }

    /// The next output time not yet written (infinite when the grid is done).
    pub fn next_out_time(&self) -> f64 {
        if self.next_out > self.n_out {
            f64::INFINITY
        } else {
            self.grid(self.next_out)
        }
    }

    fn push(&mut self, t: f64, x: &[f64], rhs: &mut Rhs<'_>) -> Result<()> {
        rhs.command_at(t, x, &mut self.u_out)?;
        self.traj.t.push(t);
        self.traj.x.extend_from_slice(x);
        self.traj.u.extend_from_slice(&self.u_out);
        Ok(())
    }

    /// Event values at the initial state.
    pub fn init_events(&mut self, dynamics: &dyn Dynamics, t: f64, x: &[f64]) -> Result<()> {
        dynamics.event_values(t, x, &mut self.g_prev)
    }

    /// Writes the grid points up to `t + tc` with the state `x` at `t`.
    pub fn emit_at(&mut self, t: f64, x: &[f64], rhs: &mut Rhs<'_>) -> Result<()> {
        while self.next_out <= self.n_out && self.grid(self.next_out) <= t + self.tc {
            let tk = self.grid(self.next_out);
            self.push(tk, x, rhs)?;
            self.next_out += 1;
        }
        Ok(())
    }

    /// Ends a run early at `(t, x)`: writes the final sample unless the last one is
    /// already at `t`, and records the non-finite event if that is the cause.
    pub fn finish_early(
        &mut self,
        t: f64,
        x: &[f64],
        rhs: &mut Rhs<'_>,
        status: SimStatus,
    ) -> Result<SimStatus> {
        let last = self.traj.t.last().copied();
        if !matches!(last, Some(tl) if t <= tl + self.tc) {
            self.push(t, x, rhs)?;
        }
        if matches!(status, SimStatus::NonFinite { .. }) {
            self.traj.events.push(EventRecord {
                t,
                name: NON_FINITE_EVENT.into(),
                index: self.specs.len(),
                action: EventAction::Stop,
            });
        }
        Ok(status)
    }

    /// After an accepted step `[t_a, t_b]` ending in `x_b`: locates the crossings,
    /// writes the grid points strictly inside the step (up to a stop), records the
    /// events and returns the stop status if a Stop event fired.
    pub fn after_step(
        &mut self,
        rhs: &mut Rhs<'_>,
        dense: &dyn Dense,
        t_a: f64,
        t_b: f64,
        x_b: &[f64],
    ) -> Result<Option<SimStatus>> {
        let dynamics = rhs.dynamics;
        self.hits.clear();
        if !self.specs.is_empty() {
            dynamics.event_values(t_b, x_b, &mut self.g_new)?;
            for k in 0..self.specs.len() {
                let (ga, gb) = (self.g_prev[k], self.g_new[k]);
                if self.specs[k].direction.crosses(ga, gb) {
                    let tk = locate(
                        dynamics,
                        dense,
                        k,
                        (t_a, ga),
                        (t_b, gb),
                        self.event_tol,
                        &mut self.scratch,
                    )?;
                    self.hits.push((tk, k));
                }
            }
            self.hits.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        let stop = self
            .hits
            .iter()
            .find(|&&(_, k)| self.specs[k].action == EventAction::Stop)
            .copied();
        let t_end = stop.map_or(t_b, |(ts, _)| ts);
        while self.next_out <= self.n_out && self.grid(self.next_out) < t_end - self.tc {
            let tk = self.grid(self.next_out);
            dense.eval(tk, &mut self.scratch.x);
            let x = std::mem::take(&mut self.scratch.x);
            let pushed = self.push(tk, &x, rhs);
            self.scratch.x = x;
            pushed?;
            self.next_out += 1;
        }
        for &(tk, k) in &self.hits {
            if tk > t_end {
                break;
            }
            self.traj.events.push(EventRecord {
                t: tk,
                name: self.specs[k].name.clone(),
                index: k,
                action: self.specs[k].action,
            });
        }
        std::mem::swap(&mut self.g_prev, &mut self.g_new);
        if let Some((ts, k)) = stop {
            dense.eval(ts, &mut self.scratch.x);
            let x = std::mem::take(&mut self.scratch.x);
            let pushed = self.push(ts, &x, rhs);
            self.scratch.x = x;
            pushed?;
            return Ok(Some(SimStatus::StoppedByEvent {
                name: self.specs[k].name.clone(),
                index: k,
                t: ts,
            }));
        }
        Ok(None)
    }

    /// The finished trajectory.
    pub fn into_trajectory(mut self, status: SimStatus, stats: SimStats) -> Trajectory {
        self.traj.status = status;
        self.traj.stats = stats;
        self.traj
    }
}
