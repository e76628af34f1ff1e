//! What `agon simulate` writes, for every plant kind: a table of samples over time
//! (named columns), a summary of figures of merit (JSON), and the figures to draw from
//! the table. Each closed-loop runner turns its typed run into a [`Simulation`]; the
//! report layer renders it and runs nothing.

use serde_json::{Map, Value};

use crate::closed_loop::check_run;
use crate::error::{Result, VerifyError};
use crate::experiments::Y1_SETTLE_BAND;
use crate::run::{run_closed_loop, ClosedLoopRun};
use crate::setup::Setup;

/// Samples over time: named columns, one row per output instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Timeseries {
    columns: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Timeseries {
    /// An empty table with these columns (the first is the time `t`).
    pub fn new(columns: Vec<String>) -> Self {
        Self {
            columns,
            rows: Vec::new(),
        }
    }

    /// Appends a row.
    ///
    /// # Errors
    /// [`VerifyError::InvalidOption`] for a row of the wrong length.
    pub fn push(&mut self, row: Vec<f64>) -> Result<()> {
        if row.len() != self.columns.len() {
            return Err(VerifyError::InvalidOption {
                what: "timeseries row".into(),
                reason: format!(
                    "expected {} values ({}), got {}",
                    self.columns.len(),
                    self.columns.join(", "),
                    row.len()
                ),
            });
        }
        self.rows.push(row);
        Ok(())
    }

    /// The column names.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// The rows.
    pub fn rows(&self) -> &[Vec<f64>] {
        &self.rows
    }

    /// One column's values, if the table has it.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }

    /// The table as CSV: a header line, then one line per row, every number in the
    /// shortest form that reads back to the same `f64` (Rust's `{}`), NaN as `NaN`.
    pub fn to_csv(&self) -> String {
        let mut s = self.columns.join(",");
        s.push('\n');
        for r in &self.rows {
            let line: Vec<String> = r.iter().map(|v| format!("{v}")).collect();
            s.push_str(&line.join(","));
            s.push('\n');
        }
        s
    }
}

/// One line of a figure: column `y` against column `x`, with its legend.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesSpec {
    /// The x column (usually `t`).
    pub x: String,
    /// The y column.
    pub y: String,
    /// Its legend.
    pub name: String,
    /// A column subtracted from `y` (the line is `y - minus`, e.g. an estimation error).
    pub minus: Option<String>,
    /// A dashed line (e.g. an estimate beside the solid truth).
    pub dashed: bool,
    /// A fixed colour, by index into the report's palette (so that a quantity and its
    /// estimate share one); `None`: the next colour.
    pub color: Option<usize>,
}

impl SeriesSpec {
    /// Column `y` against column `x`, legend `name`, a solid line in the next colour.
    pub fn new(x: &str, y: &str, name: &str) -> Self {
        Self {
            x: x.into(),
            y: y.into(),
            name: name.into(),
            minus: None,
            dashed: false,
            color: None,
        }
    }

    /// Draws `y - minus` instead of `y`.
    #[must_use]
    pub fn minus(mut self, column: &str) -> Self {
        self.minus = Some(column.into());
        self
    }

    /// As a dashed line.
    #[must_use]
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }

    /// In palette colour `k`.
    #[must_use]
    pub fn color(mut self, k: usize) -> Self {
        self.color = Some(k);
        self
    }
}

/// A figure drawn from a [`Timeseries`].
#[derive(Debug, Clone, PartialEq)]
pub struct FigureSpec {
    /// File name, e.g. `torques.png`.
    pub file: String,
    /// Title.
    pub title: String,
    /// The x axis label, with its unit.
    pub x_label: String,
    /// The y axis label, with its unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<SeriesSpec>,
    /// Horizontal reference lines (value, legend), e.g. a 24 V limit.
    pub hlines: Vec<(f64, String)>,
    /// Equal scales on both axes (a path in the plane).
    pub equal_aspect: bool,
    /// Plot `log10 |y|` (an error that spans decades).
    pub log_abs: bool,
    /// Non-empty: the figure is these panels stacked over one time axis, each drawn as
    /// a figure of its own (title, y label, lines, reference lines; their `file` unused),
    /// under this figure's title; this figure's own `series` and `hlines` are then empty.
    pub panels: Vec<FigureSpec>,
}

impl FigureSpec {
    /// A figure of columns `(y, legend)` against `t`.
    pub fn over_time(file: &str, title: &str, y_label: &str, series: &[(&str, &str)]) -> Self {
        Self {
            file: file.into(),
            title: title.into(),
            x_label: "t [s]".into(),
            y_label: y_label.into(),
            series: series
                .iter()
                .map(|(c, n)| SeriesSpec::new("t", c, n))
                .collect(),
            hlines: Vec::new(),
            equal_aspect: false,
            log_abs: false,
            panels: Vec::new(),
        }
    }

    /// A figure of `panels` stacked over one time axis, titled `title`.
    pub fn stacked(file: &str, title: &str, panels: Vec<FigureSpec>) -> Self {
        let mut f = Self::over_time(file, title, "", &[]);
        f.panels = panels;
        f
    }

    /// One line per component `prefix1..prefixn` against `t`, legends `what 1..n`.
    pub fn per_component(
        file: &str,
        title: &str,
        y_label: &str,
        prefix: &str,
        what: &str,
        n: usize,
    ) -> Self {
        let mut f = Self::over_time(file, title, y_label, &[]);
        f.series = (1..=n)
            .map(|i| SeriesSpec::new("t", &format!("{prefix}{i}"), &format!("{what} {i}")))
            .collect();
        f
    }

    /// With a horizontal line.
    pub fn hline(mut self, y: f64, label: &str) -> Self {
        self.hlines.push((y, label.into()));
        self
    }
}

/// One simulated design: its samples, summary and figures.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// The plant kind, e.g. `tendon-stiff`.
    pub kind: &'static str,
    /// The samples (`timeseries.csv`).
    pub timeseries: Timeseries,
    /// Figures of merit (`summary.json`).
    pub summary: Map<String, Value>,
    /// What to draw.
    pub figures: Vec<FigureSpec>,
}

fn num(v: f64) -> Value {
    serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number)
}

/// Where a sequence of `(t, value)` goes below `floor`: the first and last time, the
/// time spent below (s, by the sample spacing), the lowest value, its time and index.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Excursion {
    /// First sample time below the floor (s).
    pub first_t: f64,
    /// Last sample time below the floor (s).
    pub last_t: f64,
    /// Samples below the floor times the sample spacing (s).
    pub duration: f64,
    /// The lowest value.
    pub worst: f64,
    /// Its time (s).
    pub worst_t: f64,
    /// Its component (motor or tendon), 0-based.
    pub worst_index: usize,
}

/// The excursion below `floor` of the components `values(i)` of every sample, if any.
pub fn excursion<'a>(
    t: &[f64],
    values: impl Fn(usize) -> &'a [f64],
    floor: f64,
) -> Option<Excursion> {
    let dt = if t.len() > 1 { t[1] - t[0] } else { 0.0 };
    let mut out: Option<Excursion> = None;
    for (k, &tk) in t.iter().enumerate() {
        let v = values(k);
        let (i, lo) = v
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |a, (i, x)| if x < a.1 { (i, x) } else { a },
            );
        if lo < floor {
            let e = out.get_or_insert(Excursion {
                first_t: tk,
                last_t: tk,
                duration: 0.0,
                worst: lo,
                worst_t: tk,
                worst_index: i,
            });
            e.last_t = tk;
            e.duration += dt;
            if lo < e.worst {
                (e.worst, e.worst_t, e.worst_index) = (lo, tk, i);
            }
        }
    }
    out
}

/// An excursion as JSON (`null` when there is none).
pub fn excursion_json(e: Option<Excursion>, component: &str) -> Value {
    match e {
        None => Value::Null,
        Some(e) => {
            let mut m = Map::new();
            m.insert("first_t".into(), num(e.first_t));
            m.insert("last_t".into(), num(e.last_t));
            m.insert("duration_s".into(), num(e.duration));
            m.insert("worst".into(), num(e.worst));
            m.insert("worst_t".into(), num(e.worst_t));
            m.insert(component.into(), (e.worst_index + 1).into());
            Value::Object(m)
        }
    }
}

/// The table of a tendon-rig run: `t, x, y, xd, yd` (the workpiece and the reference
/// `(x_d, y_d)`, m), `T1..Tn, f1..fn, V1..Vn`, then the velocity `vx, vy` (m/s),
/// `radial_error, tracking_error` (m) and one more column per motor, `{extra}1..n`.
fn tendon_table(n: usize, extra: &str) -> Timeseries {
    let mut cols: Vec<String> = ["t", "x", "y", "xd", "yd"].map(String::from).to_vec();
    for p in ["T", "f", "V"] {
        cols.extend((1..=n).map(|i| format!("{p}{i}")));
    }
    cols.extend(["vx", "vy", "radial_error", "tracking_error"].map(String::from));
    cols.extend((1..=n).map(|i| format!("{extra}{i}")));
    Timeseries::new(cols)
}

/// One row of [`tendon_table`].
struct TendonRow<'a> {
    t: f64,
    q: [f64; 2],
    q_ref: [f64; 2],
    qd: [f64; 2],
    errors: [f64; 2],
    per_motor: [&'a [f64]; 4],
}

impl TendonRow<'_> {
    fn values(&self, n: usize) -> Vec<f64> {
        let mut row = vec![self.t, self.q[0], self.q[1], self.q_ref[0], self.q_ref[1]];
        for (k, v) in self.per_motor.iter().enumerate() {
            if k == 3 {
                row.extend([self.qd[0], self.qd[1], self.errors[0], self.errors[1]]);
            }
            // A missing column (e.g. no baseline at a sample) is NaN, not a short row.
            if v.len() == n {
                row.extend(*v);
            } else {
                row.resize(row.len() + n, f64::NAN);
            }
        }
        row
    }
}

/// The samples of a stiff-rig run ([`tendon_table`], the extra columns the bias
/// baseline `Tb1..Tbn`, N m).
pub fn stiff_timeseries(run: &ClosedLoopRun) -> Result<Timeseries> {
    let n = run.samples.first().map_or(0, |s| s.torques.len());
    let mut ts = tendon_table(n, "Tb");
    for s in &run.samples {
        let row = TendonRow {
            t: s.t,
            q: s.q,
            q_ref: s.q_ref,
            qd: s.qd,
            errors: [s.radial_error, s.tracking_error],
            per_motor: [&s.torques, &s.tensions, &s.voltages, &s.bias_torques],
        };
        ts.push(row.values(n))?;
    }
    Ok(ts)
}

/// The figures of a tendon-rig run: path, radial error, torques, tensions, voltages.
pub fn tendon_figures(n: usize, torque_bounds: [f64; 2], voltage_limit: f64) -> Vec<FigureSpec> {
    let mut path = FigureSpec::over_time(
        "path.png",
        "Workpiece path against the reference",
        "y [m]",
        &[],
    );
    path.x_label = "x [m]".into();
    path.equal_aspect = true;
    path.series = vec![
        SeriesSpec::new("x", "y", "workpiece"),
        SeriesSpec::new("xd", "yd", "reference"),
    ];
    let mut radial = FigureSpec::over_time(
        "radial-error.png",
        "Radial error |q - c| - R (log scale)",
        "log10 |radial error| [m]",
        &[("radial_error", "radial error")],
    );
    radial.log_abs = true;
    vec![
        path,
        radial,
        FigureSpec::per_component("torques.png", "Motor torques", "T [N m]", "T", "motor", n)
            .hline(torque_bounds[0], "T_min")
            .hline(torque_bounds[1], "T_max"),
        FigureSpec::per_component("tensions.png", "Tendon tensions", "f [N]", "f", "tendon", n)
            .hline(0.0, "slack"),
        FigureSpec::per_component("voltages.png", "Motor voltages", "u [V]", "V", "motor", n)
            .hline(voltage_limit, "+limit")
            .hline(-voltage_limit, "-limit"),
    ]
}

/// Simulates a stiff-rig setup and summarizes it: settling, radial error after
/// settling, tensions, torques, voltages, slack, the law's Lyapunov function along
/// the run, and the bias allocation's positivity (when it is the design's allocation,
/// the same design is also run with the Clarabel allocation, for comparison).
///
/// # Errors
/// The run's errors.
pub fn simulate_stiff(setup: &Setup) -> Result<Simulation> {
    let run = run_closed_loop(setup)?;
    let check = check_run(&run, Y1_SETTLE_BAND);
    let s = &check.summary;
    let ts = stiff_timeseries(&run)?;
    let t: Vec<f64> = run.samples.iter().map(|x| x.t).collect();
    let mut m = Map::new();
    m.insert("plant".into(), "tendon-stiff".into());
    m.insert("law".into(), setup.controller.law.key().into());
    m.insert(
        "allocation".into(),
        allocation_key(setup.controller.allocation).into(),
    );
    m.insert("run_end".into(), run.end.reason.clone().into());
    m.insert("completed".into(), run.end.completed.into());
    m.insert("samples".into(), run.samples.len().into());
    m.insert("settle_band_m".into(), num(s.settle_band));
    m.insert(
        "settling_time_s".into(),
        s.radial_settle_time.map_or(Value::Null, num),
    );
    // The radial (orbit) error after settling: the largest |radial error| from the
    // settling time on.
    let after = s
        .radial_settle_time
        .map(|ts| crate::reproduce::radial_error_after(&run, ts));
    m.insert(
        "radial_error_after_settling_m".into(),
        after.map_or(Value::Null, num),
    );
    m.insert("max_radial_error_m".into(), num(s.max_radial_error));
    m.insert("steady_radius_m".into(), num(s.steady_radius));
    m.insert(
        "steady_tracking_error_m".into(),
        num(s.steady_tracking_error),
    );
    m.insert("min_tension_n".into(), num(s.min_tension));
    m.insert(
        "torque_range_nm".into(),
        Value::Array(vec![num(s.torque_range[0]), num(s.torque_range[1])]),
    );
    m.insert("max_abs_voltage_v".into(), num(s.max_abs_voltage));
    m.insert("voltage_limit_v".into(), num(run.voltage_limit));
    let slack = excursion(&t, |k| run.samples[k].tensions.as_slice(), 0.0);
    m.insert("slack_events".into(), excursion_json(slack, "tendon"));
    // A stiff rig has no constraint to drift from.
    m.insert("constraint_drift".into(), Value::Null);
    m.insert("lyapunov".into(), lyapunov_along(setup, &run)?);
    m.insert("positivity".into(), positivity(setup, &run, &t)?);
    m.insert("allocation_calls".into(), run.allocation_calls.into());
    m.insert(
        "allocation_out_of_bounds".into(),
        run.allocation_violations.into(),
    );
    let n = setup.n_motors();
    Ok(Simulation {
        kind: "tendon-stiff",
        timeseries: ts,
        summary: m,
        figures: tendon_figures(n, run.torque_bounds, run.voltage_limit),
    })
}

fn allocation_key(a: agon_synth::AllocationKind) -> &'static str {
    match a {
        agon_synth::AllocationKind::Bias { .. } => "bias",
        agon_synth::AllocationKind::Qp { fast: true, .. } => "fast",
        agon_synth::AllocationKind::Qp { fast: false, .. } => "clarabel",
    }
}

/// The law's Lyapunov function along the run: its range, and the largest rise
/// between consecutive samples (zero or below for a decreasing `V`).
fn lyapunov_along(setup: &Setup, run: &ClosedLoopRun) -> Result<Value> {
    let sys = setup.plant.system();
    let c = &setup.controller;
    let law = c.law.build(sys, &c.gains, &setup.reference)?;
    let mut ws = agon_synth::LawWorkspace::for_system(sys);
    let mut point = agon_synth::ReferencePoint::zeros(sys.nq());
    let (mut lo, mut hi, mut rise) = (f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    let mut prev: Option<f64> = None;
    for s in &run.samples {
        setup.reference.at_into(s.t, &mut point);
        let at = agon_synth::LawInput {
            sys,
            q: &s.q,
            qd: &s.qd,
            r: &point,
        };
        let v = law.lyapunov(&at, &mut ws)?.v;
        lo = lo.min(v);
        hi = hi.max(v);
        if let Some(p) = prev {
            rise = rise.max(v - p);
        }
        prev = Some(v);
    }
    let mut m = Map::new();
    m.insert("function".into(), law.name().into());
    m.insert("range".into(), Value::Array(vec![num(lo), num(hi)]));
    m.insert("max_rise".into(), num(rise));
    Ok(Value::Object(m))
}

/// Where the run's torques go below `T = 0` (a tendon can only pull): for the design's
/// allocation, and for the other method on the same run (the bias baseline of the
/// same wrenches for a QP design; a Clarabel run of the same design for a bias one).
fn positivity(setup: &Setup, run: &ClosedLoopRun, t: &[f64]) -> Result<Value> {
    let mut m = Map::new();
    let own = excursion(t, |k| run.samples[k].torques.as_slice(), 0.0);
    m.insert(
        "allocation".into(),
        allocation_key(setup.controller.allocation).into(),
    );
    m.insert("negative_torque".into(), excursion_json(own, "motor"));
    match setup.controller.allocation {
        agon_synth::AllocationKind::Qp { .. } => {
            let bias = excursion(t, |k| run.samples[k].bias_torques.as_slice(), 0.0);
            m.insert("bias_same_wrenches".into(), excursion_json(bias, "motor"));
        }
        agon_synth::AllocationKind::Bias { .. } => {
            let mut other = setup.clone();
            other.controller.allocation = agon_synth::AllocationKind::Qp {
                fast: false,
                torque_ref: None,
            };
            let mut c = Map::new();
            match run_closed_loop(&other) {
                Ok(r) => {
                    let tt: Vec<f64> = r.samples.iter().map(|x| x.t).collect();
                    let ex = excursion(&tt, |k| r.samples[k].torques.as_slice(), 0.0);
                    let chk = check_run(&r, Y1_SETTLE_BAND);
                    c.insert("run_end".into(), r.end.reason.clone().into());
                    c.insert("negative_torque".into(), excursion_json(ex, "motor"));
                    c.insert(
                        "torque_range_nm".into(),
                        Value::Array(vec![
                            num(chk.summary.torque_range[0]),
                            num(chk.summary.torque_range[1]),
                        ]),
                    );
                    c.insert(
                        "allocation_out_of_bounds".into(),
                        r.allocation_violations.into(),
                    );
                    c.insert("allocation_calls".into(), r.allocation_calls.into());
                    c.insert(
                        "settling_time_s".into(),
                        chk.summary.radial_settle_time.map_or(Value::Null, num),
                    );
                }
                Err(e) => {
                    c.insert("error".into(), e.to_string().into());
                }
            }
            m.insert("clarabel_same_design".into(), Value::Object(c));
        }
    }
    Ok(Value::Object(m))
}

/// A serializable summary as a JSON object (an empty one if it is not an object).
fn as_object<T: serde::Serialize>(v: &T) -> Map<String, Value> {
    match serde_json::to_value(v) {
        Ok(Value::Object(m)) => m,
        _ => Map::new(),
    }
}

/// Simulates decentralized control of a stiff rig (docs/models.md 4.5): the tendon
/// columns, then the disturbance estimates `dfhat1..n` (N), and its summary.
///
/// # Errors
/// The run's errors.
pub fn simulate_decentralized(setup: &crate::DecentralizedSetup) -> Result<Simulation> {
    let run = crate::run_decentralized(setup)?;
    let n = run.samples.first().map_or(0, |s| s.torques.len());
    let mut ts = tendon_table(n, "dfhat");
    for s in &run.samples {
        let row = TendonRow {
            t: s.t,
            q: s.q,
            q_ref: s.q_ref,
            qd: s.qd,
            errors: [s.radial_error, s.tracking_error],
            per_motor: [&s.torques, &s.tensions, &s.voltages, &s.disturbance],
        };
        ts.push(row.values(n))?;
    }
    let mut m = as_object(&run.summary);
    m.insert("plant".into(), "tendon-stiff".into());
    m.insert("law".into(), "decentralized".into());
    let t: Vec<f64> = run.samples.iter().map(|x| x.t).collect();
    let slack = excursion(&t, |k| run.samples[k].tensions.as_slice(), 0.0);
    m.insert("slack_events".into(), excursion_json(slack, "tendon"));
    m.insert("constraint_drift".into(), Value::Null);
    m.insert(
        "radial_error_after_settling_m".into(),
        num(run.summary.orbit_error),
    );
    m.insert("min_tension_n".into(), num(run.summary.min_tension.0));
    m.insert("max_abs_voltage_v".into(), num(run.summary.max_abs_voltage));
    m.insert(
        "torque_range_nm".into(),
        Value::Array(vec![
            num(run.summary.torque_range[0]),
            num(run.summary.torque_range[1]),
        ]),
    );
    let mut lyap = Map::new();
    lyap.insert(
        "function".into(),
        "per-motor V = z^T P z, F^T P + P F = -I".into(),
    );
    lyap.insert("max_rise".into(), num(run.summary.lyapunov_max_rise));
    m.insert("lyapunov".into(), Value::Object(lyap));
    let mut figures = tendon_figures(n, [f64::NAN, f64::NAN], setup.motor.voltage_limit);
    for f in &mut figures {
        f.hlines.retain(|(y, _)| y.is_finite());
    }
    figures.push(FigureSpec::per_component(
        "disturbance.png",
        "Tension variation estimates (disturbance observers)",
        "delta f hat [N]",
        "dfhat",
        "motor",
        n,
    ));
    Ok(Simulation {
        kind: "tendon-stiff",
        timeseries: ts,
        summary: m,
        figures,
    })
}

/// Simulates the composite law on an elastic rig (docs/models.md 4.4): the tendon
/// columns of [`crate::ElasticRun::columns`] and its summary.
///
/// # Errors
/// The run's errors.
pub fn simulate_elastic(setup: &crate::ElasticSetup) -> Result<Simulation> {
    let run = crate::run_elastic(setup)?;
    let n = run.samples.first().map_or(0, |s| s.torques.len());
    let mut ts = Timeseries::new(run.columns());
    for i in 0..run.samples.len() {
        if let Some(r) = run.row(i) {
            ts.push(r)?;
        }
    }
    let s = &run.summary;
    let mut m = as_object(s);
    m.insert("plant".into(), "tendon-elastic".into());
    m.insert("law".into(), "composite".into());
    m.insert(
        "radial_error_after_settling_m".into(),
        num(s.radial_error_max),
    );
    m.insert("min_tension_n".into(), num(s.min_tension.0));
    m.insert("max_abs_voltage_v".into(), num(s.max_voltage.0));
    m.insert(
        "torque_range_nm".into(),
        Value::Array(vec![num(s.torque_range[0]), num(s.torque_range[1])]),
    );
    m.insert("constraint_drift".into(), Value::Null);
    let mut lyap = Map::new();
    lyap.insert("function".into(), "slow V_s + boundary-layer V_f".into());
    lyap.insert(
        "range".into(),
        Value::Array(vec![num(s.lyapunov_range[0]), num(s.lyapunov_range[1])]),
    );
    lyap.insert("vdot_max_certified".into(), num(s.lyapunov_vdot_max));
    lyap.insert(
        "certified_fraction".into(),
        num(s.lyapunov_certified_fraction),
    );
    m.insert("lyapunov".into(), Value::Object(lyap));
    let mut figures = tendon_figures(n, s.torque_range, s.voltage_limit);
    // The torque figure shows the run's range, not bounds the composite law has none of.
    if let Some(f) = figures.iter_mut().find(|f| f.file == "torques.png") {
        f.hlines.clear();
    }
    figures.retain(|f| f.file != "radial-error.png");
    if run.has_estimates() {
        figures.push(observer_estimates_figure(n));
    }
    Ok(Simulation {
        kind: "tendon-elastic",
        timeseries: ts,
        summary: m,
        figures,
    })
}

/// The figure of an elastic run with an observer in the loop: the true workpiece
/// velocity (solid) against the observer's estimate (dashed, same colour), the
/// velocity estimation error `qd_hat - qd`, the true tensions against the estimated
/// `z_hat`, and the tension estimation error `z_hat - f` (columns of
/// [`crate::ElasticRun::columns`]).
pub fn observer_estimates_figure(n: usize) -> FigureSpec {
    let mut vel = FigureSpec::over_time(
        "",
        "Workpiece velocity: true (solid) and estimated (dashed)",
        "velocity [m/s]",
        &[],
    );
    let mut vel_err = FigureSpec::over_time(
        "",
        "Velocity estimation error qd_hat - qd",
        "error [m/s]",
        &[],
    );
    for (k, c) in ["vx", "vy"].iter().enumerate() {
        let hat = format!("{c}_hat");
        vel.series.push(SeriesSpec::new("t", c, c).color(k));
        vel.series
            .push(SeriesSpec::new("t", &hat, &hat).dashed().color(k));
        vel_err.series.push(
            SeriesSpec::new("t", &hat, &format!("{hat} - {c}"))
                .minus(c)
                .color(k),
        );
    }
    let mut ten = FigureSpec::over_time(
        "",
        "Tendon tensions: true (solid) and estimated (dashed)",
        "tension [N]",
        &[],
    );
    let mut ten_err =
        FigureSpec::over_time("", "Tension estimation error z_hat - f", "error [N]", &[]);
    for i in 1..=n {
        let (f, hat) = (format!("f{i}"), format!("f{i}_hat"));
        ten.series.push(SeriesSpec::new("t", &f, &f).color(i - 1));
        ten.series
            .push(SeriesSpec::new("t", &hat, &hat).dashed().color(i - 1));
        ten_err.series.push(
            SeriesSpec::new("t", &hat, &format!("{hat} - {f}"))
                .minus(&f)
                .color(i - 1),
        );
    }
    FigureSpec::stacked(
        "observer-estimates.png",
        "Observer estimates against the truth",
        vec![vel, vel_err, ten, ten_err],
    )
}

/// Simulates a law on a serial chain (docs/models.md 4.1-4.2): `t, q1..qn, qd1..qdn,
/// y1..ym, yd1..ydm, tau1..taun` and the summary.
///
/// # Errors
/// The run's errors.
pub fn simulate_arm(setup: &crate::ArmSetup) -> Result<Simulation> {
    let run = crate::run_arm(setup)?;
    let mut ts = Timeseries::new(run.csv_header());
    for i in 0..run.samples.len() {
        if let Some(r) = run.csv_row(i) {
            ts.push(r)?;
        }
    }
    let s = &run.summary;
    let mut m = as_object(s);
    m.insert("plant".into(), "chain".into());
    m.insert("law".into(), setup.law.name().into());
    m.insert(
        "constraint_drift".into(),
        s.constraint_drift.map_or(Value::Null, num),
    );
    m.insert(
        "settling_time_s".into(),
        s.settling_time.map_or(Value::Null, num),
    );
    let mut lyap = Map::new();
    lyap.insert("function".into(), setup.law.name().into());
    lyap.insert(
        "range".into(),
        Value::Array(vec![num(s.v_range[0]), num(s.v_range[1])]),
    );
    lyap.insert("max_rise".into(), num(s.v_max_increase));
    lyap.insert("non_increasing".into(), s.v_non_increasing.into());
    m.insert("lyapunov".into(), Value::Object(lyap));
    let (n, ny) = run
        .samples
        .first()
        .map_or((0, 0), |x| (x.q.len(), x.y.len()));
    let mut task = FigureSpec::per_component(
        "task.png",
        "Task coordinates y against y_d",
        "y",
        "y",
        "y",
        ny,
    );
    task.series
        .extend((1..=ny).map(|i| SeriesSpec::new("t", &format!("yd{i}"), &format!("y_d {i}"))));
    Ok(Simulation {
        kind: "chain",
        timeseries: ts,
        summary: m,
        figures: vec![
            task,
            FigureSpec::per_component(
                "joints.png",
                "Joint angles",
                "q [rad or m]",
                "q",
                "joint",
                n,
            ),
            FigureSpec::per_component(
                "torques.png",
                "Joint torques",
                "tau [N m or N]",
                "tau",
                "joint",
                n,
            ),
        ],
    })
}
