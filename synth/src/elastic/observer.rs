//! The elastic-case observer (docs/models.md 4.6, [Y97 4.3]) with a nominal-point LQG
//! gain (the thesis's fallback when the robust design fails) or a given constant gain
//! (the LMI route's).

use faer::Mat;
use nalgebra::{DMatrix, DVector, Vector2};

use agon_plant::ElasticTendonPositioner;

use super::lpv::ElasticLpv;
use crate::error::{Result, SynthError};
use crate::lqr::lqe;
use crate::riccati::RiccatiStatus;

/// Noise intensities of the LQE design, as standard deviations (diagonal
/// covariances, noise input `G_w = I`): `Q_N = diag(process^2)`, `R_N = diag(measurement^2)`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ObserverWeights {
    /// Process-noise intensity per state of `(q, qd, v, z)` (`4 + 2 n` entries).
    pub process: Vec<f64>,
    /// Measurement-noise intensity per output of `(q, z)` (`2 + n` entries).
    pub measurement: Vec<f64>,
}

impl ObserverWeights {
    /// The weights agon uses for the thesis rig's Y7 (the thesis does not print its
    /// own): positions measured to 1e-5 m and tensions to 1e-2 N (an encoder count and
    /// a load cell's resolution); process noise 1e-4 m/s on `q`, 1 m/s^2 on `qd`
    /// (a tenth of the circle's 1 m/s^2 centripetal acceleration, per sqrt(s)), 1 m/s
    /// on `v` and 10 N/s on `z`. On the thesis rig they give estimator poles between
    /// -124 and -880 rad/s at `q = 0` (docs/experiments.md Y7), fast against the 20 Hz
    /// slow loop and sampled well at 1e-4 s.
    pub fn thesis(n_tendons: usize) -> Self {
        let mut process = vec![1e-4, 1e-4, 1.0, 1.0];
        process.extend(std::iter::repeat_n(1.0, n_tendons));
        process.extend(std::iter::repeat_n(10.0, n_tendons));
        let mut measurement = vec![1e-5, 1e-5];
        measurement.extend(std::iter::repeat_n(1e-2, n_tendons));
        Self {
            process,
            measurement,
        }
    }
}

/// An observer design: the LQE noise weights and the nominal point of `F(q)`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ObserverDesign {
    /// The noise weights.
    pub weights: ObserverWeights,
    /// The workpiece position at which `F(q)` is frozen for the gain (the thesis: `q = 0`).
    pub nominal: [f64; 2],
}

impl ObserverDesign {
    /// [`ObserverWeights::thesis`] at `q = 0`.
    pub fn thesis(n_tendons: usize) -> Self {
        Self {
            weights: ObserverWeights::thesis(n_tendons),
            nominal: [0.0, 0.0],
        }
    }
}

/// The observer `xhat' = F(q) xhat + L (y - H xhat) + G T` of the LPV model
/// ([`ElasticLpv`], docs/models.md 2.3) with `y = (q, z)` and the constant gain
///
/// ```text
/// L = P H^T R_N^-1,   F0 P + P F0^T - P H^T R_N^-1 H P + Q_N = 0,   F0 = F(q_nominal)
/// ```
///
/// (the Kalman-Bucy gain [`lqe`] at the nominal point, [Y97 4.3]'s LQG fallback,
/// [`ElasticObserver::design`]), or a given constant gain ([`ElasticObserver::with_gain`],
/// e.g. the LMI gain of [`super::robust::design_lmi_observer`] with its certificate
/// `(F(q) - L H)^T P + P (F(q) - L H) <= -2 alpha P` over a region, docs/models.md 4.6).
/// With the LQE gain the error dynamics `e' = (F(q) - L H) e` are certified stable only
/// at `q = q_nominal` (the poles of the design).
///
/// **As a digital observer.** Between two controller calls at `t_k` and `t_{k+1}` it
/// integrates its ODE with `q`, `y` and `T` held at their `t_k` values (the zero-order
/// hold of the command, the last measurement), by RK4 substeps no longer than
/// `1.5 / |F(q_nominal) - L H|_inf` (inside RK4's real stability interval). The law at
/// `t_k` reads the estimate predicted from `t_{k-1}`.
///
/// # References
/// [Y97] 4.3; docs/models.md 2.3, 4.6, 5.3.
#[derive(Debug, Clone)]
pub struct ElasticObserver {
    lpv: ElasticLpv,
    stiffness: f64,
    l: DMatrix<f64>,
    g: DMatrix<f64>,
    lh: DMatrix<f64>,
    poles: Vec<(f64, f64)>,
    max_step: f64,
    xhat: DVector<f64>,
    a: DMatrix<f64>,
    b: DVector<f64>,
    k: [DVector<f64>; 4],
    tmp: DVector<f64>,
    y: DVector<f64>,
    u: DVector<f64>,
    q: [f64; 2],
    t: Option<f64>,
}

impl ElasticObserver {
    /// Designs the gain for `model` and starts the estimate at `xhat0` (the LPV state
    /// `(q, qd, v, z)`, e.g. [`ElasticLpv::state_of`] of the known initial state).
    ///
    /// # Errors
    /// Wrong weight or `xhat0` lengths, non-positive measurement noise;
    /// `q_nominal` outside the workspace; [`lqe`]'s errors; [`SynthError::OutOfRange`]
    /// when the Riccati equation has no stabilizing solution (with its status).
    pub fn design(
        model: &ElasticTendonPositioner,
        design: &ObserverDesign,
        xhat0: &[f64],
    ) -> Result<Self> {
        let lpv = ElasticLpv::new(model);
        let (nx, ny) = (lpv.nx(), lpv.ny());
        let w = &design.weights;
        for (what, v, len) in [
            ("observer process noise", &w.process, nx),
            ("observer measurement noise", &w.measurement, ny),
        ] {
            crate::error::check_len(what, v, len)?;
        }
        if let Some(&bad) = w.measurement.iter().find(|v| **v <= 0.0) {
            return Err(SynthError::OutOfRange {
                what: "observer measurement noise".into(),
                expected: "positive standard deviations".into(),
                got: bad,
            });
        }
        let f0 = lpv.f(&design.nominal)?;
        let h = lpv.h();
        let a = Mat::from_fn(nx, nx, |i, j| f0[(i, j)]);
        let gw = Mat::from_fn(nx, nx, |i, j| if i == j { 1.0 } else { 0.0 });
        let c = Mat::from_fn(ny, nx, |i, j| h[(i, j)]);
        let qn = Mat::from_fn(nx, nx, |i, j| {
            if i == j {
                w.process[i] * w.process[i]
            } else {
                0.0
            }
        });
        let rn = Mat::from_fn(ny, ny, |i, j| {
            if i == j {
                w.measurement[i] * w.measurement[i]
            } else {
                0.0
            }
        });
        let sol = lqe(
            a.as_ref(),
            gw.as_ref(),
            c.as_ref(),
            qn.as_ref(),
            rn.as_ref(),
            None,
        )?;
        if sol.status != RiccatiStatus::Ok {
            return Err(SynthError::OutOfRange {
                what: "elastic observer gain (LQE at the nominal point)".into(),
                expected: format!("a stabilizing Riccati solution, got {:?}", sol.status),
                got: sol.residual,
            });
        }
        let l = DMatrix::from_fn(nx, ny, |i, j| sol.l[(i, j)]);
        Self::assemble(model, lpv, l, design.nominal, Some(sol.poles), xhat0)
    }

    /// The observer of `model` with a given constant gain `L` (`nx x ny`, SI, state
    /// order `(q, qd, v, z)`, outputs `(q, z)`), e.g. the LMI gain of
    /// [`super::robust::design_lmi_observer`] (docs/models.md 4.6, route (b)), started at
    /// `xhat0`. Its [`ElasticObserver::poles`] are the eigenvalues of `F(0) - L H`
    /// (frozen at `q = 0`); what certifies the gain over a region is the design's
    /// business, not this constructor's.
    ///
    /// # Errors
    /// [`SynthError::DimensionMismatch`] for a gain of the wrong shape;
    /// [`SynthError::NonFinite`] for a NaN or infinite entry; a wrong `xhat0` length.
    pub fn with_gain(
        model: &ElasticTendonPositioner,
        gain: &DMatrix<f64>,
        xhat0: &[f64],
    ) -> Result<Self> {
        let lpv = ElasticLpv::new(model);
        super::lpv::check_shape("observer gain L", gain, lpv.nx(), lpv.ny())?;
        crate::error::check_len("observer gain L", gain.as_slice(), gain.len())?;
        Self::assemble(model, lpv, gain.clone(), [0.0, 0.0], None, xhat0)
    }

    /// The one construction of the observer from its gain `l`: `L H`, the poles at
    /// `nominal` (given, or the eigenvalues of `F(nominal) - L H`), the RK4 substep bound
    /// `1.5 / |F(nominal) - L H|_inf`, and the buffers.
    fn assemble(
        model: &ElasticTendonPositioner,
        lpv: ElasticLpv,
        l: DMatrix<f64>,
        nominal: [f64; 2],
        poles: Option<Vec<(f64, f64)>>,
        xhat0: &[f64],
    ) -> Result<Self> {
        let (nx, ny, n) = (lpv.nx(), lpv.ny(), lpv.n_tendons());
        debug_assert_eq!(nx, 4 + 2 * n);
        crate::error::check_len("observer initial estimate", xhat0, nx)?;
        let lh = &l * lpv.h();
        let closed = lpv.f(&nominal)? - &lh;
        let norm = (0..nx)
            .map(|i| closed.row(i).iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let poles = poles.unwrap_or_else(|| {
            closed
                .complex_eigenvalues()
                .iter()
                .map(|c| (c.re, c.im))
                .collect()
        });
        Ok(Self {
            stiffness: model.stiffness,
            g: lpv.g(),
            lpv,
            l,
            lh,
            poles,
            max_step: 1.5 / norm.max(f64::MIN_POSITIVE),
            xhat: DVector::from_column_slice(xhat0),
            a: DMatrix::zeros(nx, nx),
            b: DVector::zeros(nx),
            k: std::array::from_fn(|_| DVector::zeros(nx)),
            tmp: DVector::zeros(nx),
            y: DVector::zeros(ny),
            u: DVector::zeros(n),
            q: nominal,
            t: None,
        })
    }

    /// The gain `L` (`nx x ny`).
    pub fn gain(&self) -> &DMatrix<f64> {
        &self.l
    }

    /// Eigenvalues `(re, im)` of `F(q_nominal) - L H`.
    pub fn poles(&self) -> &[(f64, f64)] {
        &self.poles
    }

    /// The estimate `(q, qd, v, z)`.
    pub fn estimate(&self) -> &[f64] {
        self.xhat.as_slice()
    }

    /// The estimated workpiece velocity `qd_hat` (m/s).
    pub fn velocity(&self) -> [f64; 2] {
        [self.xhat[2], self.xhat[3]]
    }

    /// The estimated tensions `z_hat` (N), the last `n` states of `(q, qd, v, z)`
    /// (docs/models.md 2.3: the LPV state carries the tensions `z = f` themselves).
    pub fn tensions(&self) -> &[f64] {
        &self.xhat.as_slice()[4 + self.lpv.n_tendons()..]
    }

    /// The estimated tension rates `zd_hat = k (v_hat - W(q)^T qd_hat)` at the
    /// measured `q` (docs/models.md 2.3), into `out`.
    ///
    /// # Errors
    /// `q` outside the workspace; a wrong `out` length.
    pub fn tension_rates_into(&self, q: [f64; 2], out: &mut [f64]) -> Result<()> {
        let n = self.lpv.n_tendons();
        crate::error::check_len("zd (output buffer)", out, n)?;
        let geometry = self.lpv.geometry();
        geometry.check_configuration(&q)?;
        let qd = Vector2::new(self.xhat[2], self.xhat[3]);
        for (i, t) in geometry.tendons(Vector2::new(q[0], q[1])).enumerate() {
            out[i] = self.stiffness * (self.xhat[4 + i] - t.direction.dot(&qd));
        }
        Ok(())
    }

    /// Holds the measurement `y = (q, z)`, the position `q` for `F(q)` and the applied
    /// torques `T` from time `t` on.
    ///
    /// # Errors
    /// Wrong lengths.
    pub fn hold(&mut self, t: f64, y: &[f64], q: [f64; 2], torques: &[f64]) -> Result<()> {
        crate::error::check_len("observer measurement y", y, self.y.len())?;
        crate::error::check_len("observer input T", torques, self.u.len())?;
        self.y.copy_from_slice(y);
        self.u.copy_from_slice(torques);
        self.q = q;
        self.t = Some(t);
        Ok(())
    }

    /// Integrates the estimate from the last [`ElasticObserver::hold`] to `t` with the
    /// held `q`, `y` and `T` (nothing before the first hold). No allocation.
    ///
    /// # Errors
    /// `t` before the last hold; the held `q` outside the workspace.
    pub fn advance_to(&mut self, t: f64) -> Result<()> {
        let Some(t0) = self.t else {
            return Ok(());
        };
        let dt = t - t0;
        if dt.is_nan() || dt < 0.0 {
            return Err(SynthError::OutOfRange {
                what: "observer time (calls must move forward: sampled control)".into(),
                expected: format!("t >= {t0}"),
                got: t,
            });
        }
        if dt == 0.0 {
            return Ok(());
        }
        // a = F(q) - L H, b = L y + G T: xhat' = a xhat + b.
        self.lpv.f_into(&self.q, &mut self.a)?;
        self.a -= &self.lh;
        self.b.gemv(1.0, &self.l, &self.y, 0.0);
        self.b.gemv(1.0, &self.g, &self.u, 1.0);
        let steps = (dt / self.max_step).ceil().max(1.0);
        let h = dt / steps;
        for _ in 0..steps as usize {
            self.rk4_step(h);
        }
        self.t = Some(t);
        Ok(())
    }

    fn rk4_step(&mut self, h: f64) {
        let [k1, k2, k3, k4] = &mut self.k;
        let (a, b, x, tmp) = (&self.a, &self.b, &mut self.xhat, &mut self.tmp);
        let rate = |x: &DVector<f64>, out: &mut DVector<f64>| {
            out.copy_from(b);
            out.gemv(1.0, a, x, 1.0);
        };
        rate(x, k1);
        tmp.copy_from(x);
        tmp.axpy(0.5 * h, k1, 1.0);
        rate(tmp, k2);
        tmp.copy_from(x);
        tmp.axpy(0.5 * h, k2, 1.0);
        rate(tmp, k3);
        tmp.copy_from(x);
        tmp.axpy(h, k3, 1.0);
        rate(tmp, k4);
        x.axpy(h / 6.0, k1, 1.0);
        x.axpy(h / 3.0, k2, 1.0);
        x.axpy(h / 3.0, k3, 1.0);
        x.axpy(h / 6.0, k4, 1.0);
    }
}
