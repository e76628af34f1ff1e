//! A plant and a controller with the velocity filter of [Y97 (4.9)-(4.13)] between
//! them: the filter's states are integrated with the plant, and the controller sees the
//! measured positions with the filtered velocities (docs/models.md 4.6).

use agon_plant::sim::{Controller, Dynamics, EventSpec};
use agon_synth::VelocityFilter;

/// `x = (q, qd, xi)`: the inner plant's state `(q, qd)` (`nq` entries each) and one
/// filter state per coordinate, `xi' = a (b q - xi)`.
pub(crate) struct FilteredDynamics<'a> {
    pub inner: &'a dyn Dynamics,
    pub nq: usize,
    pub filter: VelocityFilter,
}

impl Dynamics for FilteredDynamics<'_> {
    fn nx(&self) -> usize {
        self.inner.nx() + self.nq
    }

    fn nu(&self) -> usize {
        self.inner.nu()
    }

    fn rhs(&self, t: f64, x: &[f64], u: &[f64], xd: &mut [f64]) -> agon_plant::Result<()> {
        let ni = self.inner.nx();
        let (xp, xi) = x.split_at(ni);
        let (xdp, xid) = xd.split_at_mut(ni);
        self.inner.rhs(t, xp, u, xdp)?;
        for k in 0..self.nq {
            xid[k] = self.filter.rate(xp[k], xi[k]);
        }
        Ok(())
    }

    fn n_events(&self) -> usize {
        self.inner.n_events()
    }

    fn event_values(&self, t: f64, x: &[f64], out: &mut [f64]) -> agon_plant::Result<()> {
        self.inner.event_values(t, &x[..self.inner.nx()], out)
    }

    fn event_info(&self, k: usize) -> EventSpec {
        self.inner.event_info(k)
    }
}

/// The inner controller called with `(q, vhat)`, `vhat = b q - xi`, in place of `(q, qd)`.
pub(crate) struct FilteredController<'c, C: Controller> {
    pub inner: &'c mut C,
    pub nq: usize,
    pub filter: VelocityFilter,
    /// `(q, vhat)`, rebuilt at every call (no allocation).
    pub seen: Vec<f64>,
}

impl<C: Controller> FilteredController<'_, C> {
    fn observe(&mut self, x: &[f64]) {
        let n = self.nq;
        for k in 0..n {
            self.seen[k] = x[k];
            self.seen[n + k] = self.filter.estimate(x[k], x[2 * n + k]);
        }
    }
}

impl<C: Controller> Controller for FilteredController<'_, C> {
    fn nu(&self) -> usize {
        self.inner.nu()
    }

    fn control(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> agon_plant::Result<()> {
        self.observe(x);
        self.inner.control(t, &self.seen, u)
    }

    fn control_at_output(&mut self, t: f64, x: &[f64], u: &mut [f64]) -> agon_plant::Result<()> {
        self.observe(x);
        self.inner.control_at_output(t, &self.seen, u)
    }
}
