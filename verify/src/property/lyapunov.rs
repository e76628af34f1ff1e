//! `lyapunov`: the law's Lyapunov function decreases along the *true* closed loop
//! (plant, allocation with its bounds), at sampled times and states.

use agon_plant::sim::{Controller, Dynamics};
use agon_plant::tendon::StiffTendonDynamics;
use agon_plant::StiffTendonPositioner;
use agon_synth::{
    ControllerDesign, LawInput, LawWorkspace, Reference, ReferencePoint, StiffTendonController,
};

use super::{Eval, Property};
use crate::error::Result;
use crate::sampling::{Block, Domain};

/// At every sampled `(t, q, qd)`: `dV/dt <= slack` along the true closed-loop vector
/// field `f(t, x)` (the law's wrench, allocated within the torque bounds, applied to the
/// plant), where `V` is the law's own Lyapunov function and `dV/dt` is the central
/// difference `(V(t + h, x + h f) - V(t - h, x - h f)) / 2h` with `h = 1e-3 / k_v`.
/// Where the allocation produces the law's wrench, `dV/dt` equals the law's analytic
/// decrease (e.g. `-k_v |edot|^2` for computed torque); where the bounds cut it, `dV/dt`
/// may turn positive, and this property finds it.
///
/// `slack = 1e-4 (|Vdot_analytic| + k_v V)` covers the difference quotient's error
/// (`O(h^2)`, about `1e-6` of that scale).
#[derive(Debug)]
pub struct Lyapunov<'a> {
    plant: &'a StiffTendonPositioner,
    /// The simulated plant (the controller's model unless a parameter error is given).
    truth: &'a StiffTendonPositioner,
    controller: &'a ControllerDesign,
    reference: &'a Reference,
    domain: Domain,
}

impl<'a> Lyapunov<'a> {
    /// The property for `controller` on `plant` tracking `reference`, over times
    /// `[0, duration]`, positions `q` and velocities `qd`.
    pub fn new(
        plant: &'a StiffTendonPositioner,
        controller: &'a ControllerDesign,
        reference: &'a Reference,
        duration: f64,
        q: Block,
        qd: Block,
    ) -> Self {
        Self {
            plant,
            truth: plant,
            controller,
            reference,
            domain: Domain::new(vec![Block::new("t", vec![0.0], vec![duration]), q, qd]),
        }
    }
}

impl<'a> Lyapunov<'a> {
    /// The same property with the closed loop's plant `truth` apart from the
    /// controller's model (a parameter error, docs/experiments.md Y2).
    pub fn with_truth(mut self, truth: &'a StiffTendonPositioner) -> Self {
        self.truth = truth;
        self
    }
}

/// Scratch: the controller (law and allocator) and the vectors of one evaluation.
#[derive(Debug)]
pub struct LyapunovWorkspace<'a> {
    ctrl: Option<StiffTendonController<'a>>,
    law: Option<LawWorkspace>,
    point: ReferencePoint,
    u: Vec<f64>,
    xd: [f64; 4],
}

impl<'a> Lyapunov<'a> {
    fn v(&self, ws: &mut LyapunovWorkspace<'a>, t: f64, x: &[f64]) -> Result<(f64, f64)> {
        let (Some(ctrl), Some(law)) = (ws.ctrl.as_ref(), ws.law.as_mut()) else {
            return Err(crate::VerifyError::InvalidOption {
                what: "controller".into(),
                reason: "the law could not be built for this setup".into(),
            });
        };
        self.reference.at_into(t, &mut ws.point);
        let input = LawInput {
            sys: self.plant,
            q: &x[..2],
            qd: &x[2..4],
            r: &ws.point,
        };
        let l = ctrl.law().lyapunov(&input, law)?;
        Ok((l.v, l.vdot))
    }

    fn field(&self, ws: &mut LyapunovWorkspace<'a>, t: f64, x: &[f64]) -> Result<()> {
        let Some(ctrl) = ws.ctrl.as_mut() else {
            return Ok(());
        };
        ctrl.control(t, x, &mut ws.u)?;
        StiffTendonDynamics { model: self.truth }.rhs(t, x, &ws.u, &mut ws.xd)?;
        Ok(())
    }
}

impl<'a> Property for Lyapunov<'a> {
    type Workspace = LyapunovWorkspace<'a>;

    fn name(&self) -> &'static str {
        "lyapunov"
    }

    fn statement(&self) -> String {
        format!(
            "the {} law's Lyapunov function V does not increase along the true closed loop (allocation within the torque bounds, the plant as simulated, with its parameter error when the design gives one): dV/dt <= 1e-4 (|Vdot_analytic| + k_v V) at every sampled (t, q, qd)",
            self.controller.law.key()
        )
    }

    fn domain(&self) -> &Domain {
        &self.domain
    }

    fn workspace(&self) -> LyapunovWorkspace<'a> {
        let ctrl = StiffTendonController::new(self.plant, self.controller, self.reference).ok();
        let law = ctrl.as_ref().map(|c| c.law().workspace());
        LyapunovWorkspace {
            ctrl,
            law,
            point: ReferencePoint::zeros(2),
            u: vec![0.0; self.plant.n_tendons()],
            xd: [0.0; 4],
        }
    }

    fn evaluate(&self, p: &[f64], ws: &mut LyapunovWorkspace<'a>) -> Result<Eval> {
        let (t, x) = (p[0], &p[1..5]);
        let (v, vdot_analytic) = self.v(ws, t, x)?;
        self.field(ws, t, x)?;
        let h = 1e-3 / self.controller.gains.kv;
        let f = ws.xd;
        let mut y = [0.0; 4];
        for k in 0..4 {
            y[k] = x[k] + h * f[k];
        }
        let (v_plus, _) = self.v(ws, t + h, &y)?;
        for k in 0..4 {
            y[k] = x[k] - h * f[k];
        }
        let (v_minus, _) = self.v(ws, t - h, &y)?;
        let vdot = (v_plus - v_minus) / (2.0 * h);
        let slack = 1e-4 * (vdot_analytic.abs() + self.controller.gains.kv * v);
        Ok(Eval::new(slack - vdot, vdot))
    }
}
