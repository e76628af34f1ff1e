//! What a closed-loop run needs: the plant, its motors, the controller, the reference, the
//! initial state and the simulation settings, as typed values (never a file).

use agon_plant::{DcMotor, PlantModel};
use agon_synth::{ControllerDesign, Reference};

/// Integrator of a design's simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegratorKind {
    /// Fixed-step RK4 with step `h` (s).
    Rk4 {
        /// Step (s).
        step: f64,
    },
    /// Adaptive Dormand-Prince 5(4).
    Dopri5 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
}

/// The control period of a digital controller when a design names none (s): 10 kHz,
/// the RK4 step of the shipped designs.
pub const DEFAULT_CONTROL_PERIOD: f64 = 1e-4;

/// A checked simulation setup.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationDesign {
    /// Simulated time (s).
    pub duration: f64,
    /// Output sample interval (s).
    pub output_step: f64,
    /// Integrator.
    pub integrator: IntegratorKind,
    /// How the controller reaches the plant: a digital controller with a zero-order
    /// hold at a control period (the default, 1e-4 s), or continuously at every
    /// integrator stage (for comparison).
    pub control: agon_plant::sim::ControlMode,
}

/// One closed-loop run to simulate: everything [`crate::run_closed_loop`] needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Setup {
    /// The plant: the model the controller is designed with (and the simulated plant
    /// unless [`Setup::truth`] is given).
    pub plant: PlantModel,
    /// The simulated plant when it differs from the controller's model (a parameter
    /// error, docs/experiments.md Y2); `None`: the model is exact.
    pub truth: Option<PlantModel>,
    /// The motors (one per tendon).
    pub motor: DcMotor,
    /// The controller.
    pub controller: ControllerDesign,
    /// The reference the law tracks.
    pub reference: Reference,
    /// Initial position.
    pub q0: Vec<f64>,
    /// Initial velocity.
    pub qd0: Vec<f64>,
    /// Simulation.
    pub simulation: SimulationDesign,
}

impl Setup {
    /// Number of actuators (motors of a tendon rig, joints of a chain).
    pub fn n_motors(&self) -> usize {
        self.plant.n_actuators()
    }
}
