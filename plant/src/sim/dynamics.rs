//! The controlled ODE `xd = f(t, x, u)` a simulation integrates, with its events.

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use crate::error::{check_vec, PlantError, Result};
use crate::system::NaturalSystem;

/// Which zero crossings of an event function count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Direction {
    /// From negative to zero or positive.
    Rising,
    /// From positive to zero or negative.
    Falling,
    /// Either way.
    Either,
}

impl Direction {
    /// Whether the step from value `before` to value `after` is a crossing in this
    /// direction: `before < 0 <= after` (rising) or `before > 0 >= after` (falling).
    ///
    /// A value that is exactly zero at the start of a step does not fire again, so an
    /// event located at a step end is recorded once.
    pub fn crosses(self, before: f64, after: f64) -> bool {
        let rising = before < 0.0 && after >= 0.0;
        let falling = before > 0.0 && after <= 0.0;
        match self {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Either => rising || falling,
        }
    }
}

/// What a simulation does when an event fires.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum EventAction {
    /// End the run at the located time (status [`super::SimStatus::StoppedByEvent`]).
    Stop,
    /// Record the crossing and continue integrating.
    Flag,
}

/// The description of one event function of a [`Dynamics`].
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct EventSpec {
    /// Name reported in [`super::EventRecord`] (e.g. `"tendon 2 slack"`).
    pub name: String,
    /// Which crossings count.
    pub direction: Direction,
    /// Stop or flag.
    pub action: EventAction,
}

/// A controlled ODE `xd = f(t, x, u)` with optional event functions `g_k(t, x)`.
///
/// Event `k` fires when `g_k(t, x(t))` crosses zero in the direction given by
/// [`Dynamics::event_info`]; the simulator locates the crossing on the integrator's
/// continuous extension (see [`super::simulate`]). The default has no events.
pub trait Dynamics {
    /// State dimension.
    fn nx(&self) -> usize;

    /// Input dimension.
    fn nu(&self) -> usize;

    /// The right-hand side: writes `f(t, x, u)` into `xd` (length `nx`).
    ///
    /// # Errors
    /// Any [`PlantError`] of the model; it ends the simulation as an `Err`.
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], xd: &mut [f64]) -> Result<()>;

    /// Number of event functions.
    fn n_events(&self) -> usize {
        0
    }

    /// Writes the event values `g_k(t, x)`, `k < n_events()`, into `out`.
    ///
    /// # Errors
    /// Any [`PlantError`] of the model.
    fn event_values(&self, _t: f64, _x: &[f64], _out: &mut [f64]) -> Result<()> {
        Ok(())
    }

    /// Name, direction and action of event `k` (called once per run and event).
    fn event_info(&self, k: usize) -> EventSpec {
        EventSpec {
            name: format!("event {k}"),
            direction: Direction::Either,
            action: EventAction::Flag,
        }
    }
}

/// A [`Dynamics`] without events from a closure `f(t, x, u, xd)`.
pub struct FnDynamics<F> {
    nx: usize,
    nu: usize,
    f: F,
}

impl<F> FnDynamics<F>
where
    F: Fn(f64, &[f64], &[f64], &mut [f64]) -> Result<()>,
{
    /// Wraps `f` as the right-hand side of an `nx`-state, `nu`-input system.
    pub fn new(nx: usize, nu: usize, f: F) -> Self {
        Self { nx, nu, f }
    }
}

impl<F> std::fmt::Debug for FnDynamics<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FnDynamics")
            .field("nx", &self.nx)
            .field("nu", &self.nu)
            .finish_non_exhaustive()
    }
}

impl<F> Dynamics for FnDynamics<F>
where
    F: Fn(f64, &[f64], &[f64], &mut [f64]) -> Result<()>,
{
    fn nx(&self) -> usize {
        self.nx
    }
    fn nu(&self) -> usize {
        self.nu
    }
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], xd: &mut [f64]) -> Result<()> {
        (self.f)(t, x, u, xd)
    }
}

/// A [`NaturalSystem`] as a first-order [`Dynamics`]: `x = (q, qd)`, `u = tau`,
///
/// ```text
/// d/dt (q, qd) = (qd, M(q)^-1 (tau - C(q, qd) qd - g(q)))
/// ```
///
/// using [`NaturalSystem::forward_dynamics`]; `nx = 2 nq`, `nu = nq`, no events.
///
/// Note that a model error (e.g. [`PlantError::OutsideWorkspace`]) at any RHS stage,
/// including a stage of a step the integrator would reject, ends the run as an `Err`.
#[derive(Debug, Clone, Copy)]
pub struct NaturalSystemDynamics<'a, S: NaturalSystem + ?Sized> {
    sys: &'a S,
}

impl<'a, S: NaturalSystem + ?Sized> NaturalSystemDynamics<'a, S> {
    /// Wraps `sys`.
    pub fn new(sys: &'a S) -> Self {
        Self { sys }
    }

    /// The wrapped system.
    pub fn system(&self) -> &'a S {
        self.sys
    }
}

impl<S: NaturalSystem + ?Sized> Dynamics for NaturalSystemDynamics<'_, S> {
    fn nx(&self) -> usize {
        2 * self.sys.nq()
    }
    fn nu(&self) -> usize {
        self.sys.nq()
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xd: &mut [f64]) -> Result<()> {
        let n = self.sys.nq();
        check_vec("x", x, 2 * n)?;
        if xd.len() != 2 * n {
            return Err(PlantError::DimensionMismatch {
                what: "xd (output buffer)".into(),
                expected: 2 * n,
                got: xd.len(),
            });
        }
        let (q, qd) = x.split_at(n);
        let mut qdd = DVector::zeros(n);
        self.sys.forward_dynamics(q, qd, u, &mut qdd)?;
        xd[..n].copy_from_slice(qd);
        xd[n..].copy_from_slice(qdd.as_slice());
        Ok(())
    }
}

/// The total mechanical energy `E = T(q, qd) + V(q)` of a natural system, with `T`
/// from [`NaturalSystem::kinetic_energy`] and `V` from
/// [`NaturalSystem::potential_energy`]. Conserved when `tau = 0` (no friction).
///
/// # Errors
/// As [`NaturalSystem::check_state`].
pub fn total_energy<S: NaturalSystem + ?Sized>(sys: &S, q: &[f64], qd: &[f64]) -> Result<f64> {
    Ok(sys.kinetic_energy(q, qd)? + sys.potential_energy(q)?)
}
