//! Simulation options and their validation.

use serde::{Deserialize, Serialize};

use crate::error::{check_finite, check_nonnegative, check_positive, PlantError, Result};

use super::controller::ControlMode;

/// A tolerance given for all components at once or per state component.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Tolerance {
    /// The same value for every component.
    Scalar(f64),
    /// One value per state component (length `nx`).
    PerComponent(Vec<f64>),
}

impl From<f64> for Tolerance {
    fn from(v: f64) -> Self {
        Tolerance::Scalar(v)
    }
}

impl From<Vec<f64>> for Tolerance {
    fn from(v: Vec<f64>) -> Self {
        Tolerance::PerComponent(v)
    }
}

impl Tolerance {
    /// Expands to `nx` values, checking each with `check`.
    pub(crate) fn expand(
        &self,
        what: &str,
        nx: usize,
        check: fn(&str, f64) -> Result<()>,
    ) -> Result<Vec<f64>> {
        let v = match self {
            Tolerance::Scalar(s) => vec![*s; nx],
            Tolerance::PerComponent(v) => {
                if v.len() != nx {
                    return Err(PlantError::DimensionMismatch {
                        what: what.to_string(),
                        expected: nx,
                        got: v.len(),
                    });
                }
                v.clone()
            }
        };
        for &c in &v {
            check(what, c)?;
        }
        Ok(v)
    }
}

/// Step-size controller of the adaptive integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StepControl {
    /// `h_new = h * min(10, max(0.2, 0.9 * err^-1/5))` \[HNW93 II.4 (4.13)\]
    /// (on rejection the step shrinks by at most 5 and does not grow).
    Standard,
    /// The PI (Lund-stabilized) controller of `dopri5.f`:
    /// `h_new = h * 0.9 * err^-(0.2 - 0.75 beta) * err_old^beta`, `beta = 0.04`,
    /// same limits (Gustafsson's PI control with Hairer's stabilization; \[HNW93\]
    /// II.4 and the code `DOPRI5`; Hairer, Wanner, "Solving ODEs II", 1996, IV.2).
    Pi,
}

/// Options of the adaptive Dormand-Prince 5(4) integrator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Dopri5Options {
    /// Relative tolerance (> 0).
    pub rtol: Tolerance,
    /// Absolute tolerance (>= 0).
    pub atol: Tolerance,
    /// Initial step; `None` picks one by \[HNW93 II.4\] "Starting step size".
    pub h_init: Option<f64>,
    /// Smallest step the error control may ask for (>= 0); below it the run ends with
    /// [`super::SimStatus::StepSizeUnderflow`]. Steps are also never shorter than
    /// `16 eps |t|`.
    pub h_min: f64,
    /// Largest step; `None` means `tf - t0`.
    pub h_max: Option<f64>,
    /// Largest number of attempted (accepted + rejected) steps.
    pub max_steps: usize,
    /// Step-size controller.
    pub step_control: StepControl,
}

impl Dopri5Options {
    /// The given tolerances with `h_init = None`, `h_min = 0`, `h_max = None`,
    /// `max_steps = 100_000` and the PI controller.
    pub fn new(rtol: impl Into<Tolerance>, atol: impl Into<Tolerance>) -> Self {
        Self {
            rtol: rtol.into(),
            atol: atol.into(),
            h_init: None,
            h_min: 0.0,
            h_max: None,
            max_steps: 100_000,
            step_control: StepControl::Pi,
        }
    }
}

/// Integration method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Method {
    /// Classical fixed-step fourth-order Runge-Kutta with step `h`; `h` must divide
    /// `dt_out` (steps are shortened only to land on sample instants and on `tf`).
    Rk4 {
        /// Step size (> 0).
        h: f64,
    },
    /// Adaptive Dormand-Prince 5(4) with dense output.
    Dopri5(Dopri5Options),
}

impl Method {
    /// [`Method::Dopri5`] with [`Dopri5Options::new`]`(rtol, atol)`.
    pub fn dopri5(rtol: impl Into<Tolerance>, atol: impl Into<Tolerance>) -> Self {
        Method::Dopri5(Dopri5Options::new(rtol, atol))
    }
}

/// Options of [`super::simulate`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimOptions {
    /// Initial time.
    pub t0: f64,
    /// Final time (`>= t0`).
    pub tf: f64,
    /// Output interval: the trajectory is reported at `t0, t0 + dt_out, ..., tf` (the
    /// last interval may be shorter), plus the time of a stop.
    pub dt_out: f64,
    /// Integration method.
    pub method: Method,
    /// How the controller is applied.
    pub control: ControlMode,
    /// Absolute time tolerance to which event crossings are located (> 0).
    pub event_tol: f64,
}

impl SimOptions {
    /// Options with continuous control and `event_tol = 1e-10`.
    pub fn new(t0: f64, tf: f64, dt_out: f64, method: Method) -> Self {
        Self {
            t0,
            tf,
            dt_out,
            method,
            control: ControlMode::Continuous,
            event_tol: 1e-10,
        }
    }

    /// The same options with the controller sampled (zero-order hold) at `period`.
    pub fn sampled(mut self, period: f64) -> Self {
        self.control = ControlMode::Sampled { period };
        self
    }
}

/// Validated, expanded options.
#[derive(Debug, Clone)]
pub(crate) struct Checked {
    pub n_out: usize,
    pub t_coincide: f64,
}

/// Checks the method-independent options.
pub(crate) fn check_options(opts: &SimOptions) -> Result<Checked> {
    check_finite("t0", &[opts.t0])?;
    check_finite("tf", &[opts.tf])?;
    check_nonnegative("tf - t0", opts.tf - opts.t0)?;
    check_positive("dt_out", opts.dt_out)?;
    check_positive("event_tol", opts.event_tol)?;
    if let ControlMode::Sampled { period } = opts.control {
        check_positive("sample period", period)?;
    }
    let r = (opts.tf - opts.t0) / opts.dt_out;
    let n_out = if (r - r.round()).abs() <= 1e-9 * r.max(1.0) {
        r.round()
    } else {
        r.ceil()
    };
    if n_out > 1e8 {
        return Err(PlantError::InvalidOptions {
            what: "dt_out".into(),
            reason: format!("{n_out} output intervals (more than 1e8)"),
        });
    }
    let scale = opts.t0.abs().max(opts.tf.abs()).max(opts.dt_out);
    Ok(Checked {
        n_out: n_out as usize,
        t_coincide: 64.0 * f64::EPSILON * scale,
    })
}

/// Checks a fixed RK4 step against the output grid.
pub(crate) fn check_rk4(opts: &SimOptions, h: f64) -> Result<()> {
    check_positive("h", h)?;
    let k = opts.dt_out / h;
    if k < 1.0 - 1e-9 || (k - k.round()).abs() > 1e-9 * k.max(1.0) {
        return Err(PlantError::InvalidOptions {
            what: "h".into(),
            reason: format!(
                "step {h} does not divide the output interval {} (ratio {k})",
                opts.dt_out
            ),
        });
    }
    Ok(())
}
