//! Controllers `u = k(t, x)` and the ways a simulation applies them.

use serde::{Deserialize, Serialize};

use crate::error::Result;

/// A feedback law writing the command `u` for the state `x` at time `t`.
///
/// In [`ControlMode::Continuous`] it is called at every RHS stage (including stages of
/// rejected steps and at output times), so it must then be a function of `(t, x)`
/// only. In [`ControlMode::Sampled`] it is called exactly once per sample instant and
/// may keep state (a discrete-time controller).
pub trait Controller {
    /// Command dimension.
    fn nu(&self) -> usize;

    /// Writes the command for `(t, x)` into `u` (length `nu`).
    ///
    /// # Errors
    /// Any [`crate::PlantError`]; it ends the simulation as an `Err`.
    fn control(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> Result<()>;

    /// The command recorded at an output time (continuous mode): by default
    /// [`Controller::control`]. A controller that records what it computed on the
    /// way (a wrench, a baseline) overrides this, so that a record of the run needs
    /// no second evaluation of the law.
    ///
    /// # Errors
    /// As [`Controller::control`].
    fn control_at_output(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> Result<()> {
        self.control(t, x, u)
    }
}

/// A [`Controller`] from a closure `f(t, x, u)`.
pub struct FnController<F> {
    nu: usize,
    f: F,
}

impl<F> FnController<F>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<()>,
{
    /// Wraps `f` as an `nu`-command controller.
    pub fn new(nu: usize, f: F) -> Self {
        Self { nu, f }
    }
}

impl<F> std::fmt::Debug for FnController<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FnController")
            .field("nu", &self.nu)
            .finish_non_exhaustive()
    }
}

impl<F> Controller for FnController<F>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<()>,
{
    fn nu(&self) -> usize {
        self.nu
    }
    fn control(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> Result<()> {
        (self.f)(t, x, u)
    }
}

/// The controller `u = 0` (an unforced system).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ZeroController {
    /// Command dimension.
    pub nu: usize,
}

impl ZeroController {
    /// `u = 0` with `nu` components.
    pub fn new(nu: usize) -> Self {
        Self { nu }
    }
}

impl Controller for ZeroController {
    fn nu(&self) -> usize {
        self.nu
    }
    fn control(&mut self, _t: f64, _x: &[f64], u: &mut [f64]) -> Result<()> {
        u.fill(0.0);
        Ok(())
    }
}

/// How the controller's command reaches the plant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ControlMode {
    /// `u(t) = k(t, x(t))`, evaluated at every RHS stage.
    Continuous,
    /// Zero-order hold: `u(t) = k(t_j, x(t_j))` for `t_j <= t < t_j + period`, with
    /// sample instants `t_j = t0 + j period`. The integrator never steps across a
    /// sample instant.
    Sampled {
        /// Sample period `Ts` in seconds (> 0).
        period: f64,
    },
}
