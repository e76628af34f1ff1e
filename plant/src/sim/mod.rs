//! Simulation of controlled ODEs `xd = f(t, x, u)`: fixed-step RK4 and adaptive
//! Dormand-Prince 5(4), continuous or sampled (zero-order-hold) control, output on a
//! fixed grid, and located events.
//!
//! - [`Dynamics`] (with [`EventSpec`]s), [`Controller`] ([`FnController`],
//!   [`ZeroController`]), [`NaturalSystemDynamics`] for any [`crate::NaturalSystem`].
//! - [`simulate`] with [`SimOptions`] ([`Method::Rk4`] or [`Method::Dopri5`],
//!   [`ControlMode`]) returns a [`Trajectory`] whose [`SimStatus`] says how the run
//!   ended: a run that cannot continue (stop event, step-size underflow, step budget,
//!   non-finite state) is an outcome, not an error.
//!
//! # References
//! \[HNW93\] E. Hairer, S. P. Norsett, G. Wanner, "Solving Ordinary Differential
//! Equations I: Nonstiff Problems", 2nd ed., Springer 1993, sec. II.1 (RK4), II.4
//! (step-size control), II.5 (DOPRI5), II.6 (dense output).

mod controller;
mod dopri;
mod dynamics;
mod events;
mod options;
mod rk4;
mod run;
mod trajectory;

pub use controller::{ControlMode, Controller, FnController, ZeroController};
pub use dynamics::{
    total_energy, Direction, Dynamics, EventAction, EventSpec, FnDynamics, NaturalSystemDynamics,
};
pub use options::{Dopri5Options, Method, SimOptions, StepControl, Tolerance};
pub use trajectory::{EventRecord, SimStats, SimStatus, Trajectory};

use crate::error::{check_vec, PlantError, Result};

/// Name of the built-in event recorded when the state becomes non-finite.
pub const NON_FINITE_EVENT: &str = run::NON_FINITE_EVENT;

/// Simulates `xd = f(t, x, u)`, `x(t0) = x0`, under `ctrl` from `opts.t0` to
/// `opts.tf`, reporting the state and command at `t0, t0 + dt_out, ..., tf`.
///
/// The integrator is [`Method::Rk4`] (classical Runge-Kutta, \[HNW93\] II.1) or
/// [`Method::Dopri5`] (Dormand-Prince 5(4) with PI step control and fourth-order
/// dense output, \[HNW93\] II.4-II.6). With [`ControlMode::Sampled`] the command is
/// computed at `t0 + j Ts` and held; no step crosses a sample instant.
///
/// After every accepted step the model's event functions are compared at the step
/// ends; a crossing in the event's direction is located on the step's continuous
/// extension by the Illinois method to `opts.event_tol`. A [`EventAction::Flag`]
/// event is recorded and the run continues; the earliest [`EventAction::Stop`]
/// event ends the run at its located time (recorded, with a final trajectory
/// sample there). Two crossings of one event within one step cancel and are not
/// seen; an event whose value is exactly zero at `t0` does not fire there. A
/// non-finite state or derivative stops the run with [`SimStatus::NonFinite`] and
/// the built-in event [`NON_FINITE_EVENT`] (index `n_events()`).
///
/// Scratch memory is allocated once per run.
///
/// # Errors
/// Malformed input: [`PlantError::DimensionMismatch`] (`x0`, controller or
/// per-component tolerance length), [`PlantError::NonFinite`] (`x0`, times,
/// options), [`PlantError::Negative`] (`tf < t0`, negative `atol` or `h_min`),
/// [`PlantError::NonPositive`] (`dt_out`, `h`, `rtol`, `Ts`, `event_tol`,
/// `h_init`, `h_max`), [`PlantError::InvalidOptions`] (an RK4 step that does not
/// divide `dt_out`, `h_min > h_max`, `max_steps = 0`); and any error the model or
/// the controller returns.
///
/// # Examples
/// ```
/// use agon_plant::sim::{simulate, FnDynamics, Method, SimOptions, ZeroController};
/// // xd = -x, x(0) = 1: x(1) = exp(-1).
/// let dynamics = FnDynamics::new(1, 0, |_t, x: &[f64], _u: &[f64], xd: &mut [f64]| {
///     xd[0] = -x[0];
///     Ok(())
/// });
/// let opts = SimOptions::new(0.0, 1.0, 0.5, Method::Rk4 { h: 0.01 });
/// let traj = simulate(&dynamics, &mut ZeroController::new(0), &[1.0], &opts).unwrap();
/// assert!(traj.status.is_completed());
/// assert_eq!(traj.t, vec![0.0, 0.5, 1.0]);
/// assert!((traj.x_final().unwrap()[0] - (-1.0f64).exp()).abs() < 1e-9);
/// ```
///
/// # References
/// \[HNW93\] II.1, II.4-II.6.
pub fn simulate(
    dynamics: &dyn Dynamics,
    ctrl: &mut dyn Controller,
    x0: &[f64],
    opts: &SimOptions,
) -> Result<Trajectory> {
    let checked = options::check_options(opts)?;
    check_vec("x0", x0, dynamics.nx())?;
    if ctrl.nu() != dynamics.nu() {
        return Err(PlantError::DimensionMismatch {
            what: "controller nu".into(),
            expected: dynamics.nu(),
            got: ctrl.nu(),
        });
    }
    if let Method::Rk4 { h } = opts.method {
        options::check_rk4(opts, h)?;
    }
    let mut rec = run::Recorder::new(dynamics, opts, &checked);
    let mut rhs = run::Rhs::new(dynamics, ctrl, opts);
    let run = run::Run {
        rhs: &mut rhs,
        rec: &mut rec,
        t0: opts.t0,
        tf: opts.tf,
    };
    let status = match &opts.method {
        Method::Rk4 { h } => rk4::integrate(*h, x0, run)?,
        Method::Dopri5(d) => dopri::integrate(d, x0, run)?,
    };
    let stats = rhs.stats;
    Ok(rec.into_trajectory(status, stats))
}
