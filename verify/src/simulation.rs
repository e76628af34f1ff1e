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

    /// Appends a column after the existing ones (a table's columns are an interface:
    /// new ones go last), one value per row.
    ///
    /// # Errors
    /// [`VerifyError::InvalidOption`] for a name the table has, or a length that is
    /// not the number of rows.
    pub fn push_column(&mut self, name: &str, values: &[f64]) -> Result<()> {
        if self.columns.iter().any(|c| c == name) {
            return Err(VerifyError::InvalidOption {
                what: "timeseries column".into(),
                reason: format!("the table already has a column \"{name}\""),
            });
        }
        if values.len() != self.rows.len() {
            return Err(VerifyError::InvalidOption {
                what: "timeseries column".into(),
                reason: format!(
                    "column \"{name}\": expected {} values (one per row), got {}",
                    self.rows.len(),
                    values.len()
                ),
            });
        }
        self.columns.push(name.into());
        for (r, v) in self.rows.iter_mut().zip(values) {
            r.push(*v);
        }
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
    /// The caption under the figure in the report (`None`: its title).
    pub caption: Option<String>,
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
            caption: None,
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

    /// With the caption `text` under it in the report.
    #[must_use]
    pub fn caption(mut self, text: &str) -> Self {
        self.caption = Some(text.into());
        self
    }

    /// The caption under it in the report: [`FigureSpec::caption`], else the title.
    pub fn caption_text(&self) -> &str {
        self.caption.as_deref().unwrap_or(&self.title)
    }

    /// With a horizontal line.
    pub fn hline(mut self, y: f64, label: &str) -> Self {
        self.hlines.push((y, label.into()));
        self
    }

    /// The values this figure's lines draw from `ts` (`y`, or `y - minus`), all series
    /// together; `None` when a column is missing.
    fn drawn_values(&self, ts: &Timeseries) -> Option<Vec<f64>> {
        let mut out = Vec::new();
        for sp in &self.series {
            let mut y = ts.column(&sp.y)?;
            if let Some(m) = &sp.minus {
                let m = ts.column(m)?;
                y.iter_mut().zip(m).for_each(|(a, b)| *a -= b);
            }
            out.extend(y);
        }
        Some(out)
    }

    /// Decides log or linear scale from the data by [`spans_decades`] (the one rule):
    /// when the lines' `|y|` spans more than [`LOG_SPAN`], the figure draws
    /// `log10 |y|`, `(log scale)` is added to its title and its y label becomes
    /// `log10 |quantity| [unit]` (`label` is `quantity [unit]`); else it stays linear
    /// with `label`.
    #[must_use]
    pub fn scaled_by(mut self, ts: &Timeseries, quantity: &str, unit: &str) -> Self {
        let log = self
            .drawn_values(ts)
            .is_some_and(|v| spans_decades(v.iter().copied()));
        self.log_abs = log;
        if log {
            self.title.push_str(" (log scale)");
            self.y_label = format!("log10 |{quantity}| [{unit}]");
            // A line at zero has no logarithm.
            self.hlines.retain(|(y, _)| *y != 0.0);
        } else {
            self.y_label = format!("{quantity} [{unit}]");
        }
        self
    }
}

/// The span of `|y|` (largest over smallest positive finite value) above which a
/// figure is drawn on a log scale: two decades.
pub const LOG_SPAN: f64 = 100.0;

/// Whether the positive finite values of `|y|` span more than [`LOG_SPAN`] (largest
/// over smallest): the one rule every simulation figure of an error or a Lyapunov
/// function uses to pick a log scale. Fewer than two positive values: `false`.
pub fn spans_decades(values: impl IntoIterator<Item = f64>) -> bool {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for v in values {
        let a = v.abs();
        if a.is_finite() && a > 0.0 {
            lo = lo.min(a);
            hi = hi.max(a);
        }
    }
    lo.is_finite() && hi / lo > LOG_SPAN
}

/// The figure `lyapunov.png`: `V` along the run from the columns `(column, legend)`,
/// log or linear by [`FigureSpec::scaled_by`], `V` in `unit`, its caption the function
/// with its equation reference (`function`).
pub fn lyapunov_figure(
    ts: &Timeseries,
    function: &str,
    unit: &str,
    columns: &[(&str, &str)],
) -> FigureSpec {
    let f = FigureSpec::over_time(
        "lyapunov.png",
        "Lyapunov function V along the run",
        "",
        columns,
    )
    .scaled_by(ts, "V", unit);
    let scale = if f.log_abs {
        "log10 V (V spans more than two decades)"
    } else {
        "V on a linear scale"
    };
    let columns: Vec<&str> = columns.iter().map(|c| c.0).collect();
    f.caption(&format!(
        "The Lyapunov function along the run, {scale}: {function}. timeseries.csv column(s) {}.",
        columns.join(", ")
    ))
}

/// The unit of a law's Lyapunov function: an energy (J) when it is weighted by the
/// mass matrix `M(q)`, else the squared rate of the coordinates, `(coord/s)^2`.
pub fn lyapunov_unit(function: &str, coord: &str) -> String {
    if function.contains("M(q)") {
        "J".into()
    } else {
        format!("({coord}/s)^2")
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

impl Simulation {
    /// Draws the bounds `[T_min, T_max]` (N m) on the figure `torques.png`, labelled
    /// with `what` (e.g. "design bound, not enforced"), for a runner whose own setup
    /// has no bounds (decentralized control) while the design states them.
    #[must_use]
    pub fn with_torque_bounds(mut self, bounds: [f64; 2], what: &str) -> Self {
        if let Some(f) = self.figures.iter_mut().find(|f| f.file == "torques.png") {
            for (y, name) in [(bounds[0], "T_min"), (bounds[1], "T_max")] {
                if y.is_finite() {
                    f.hlines.push((y, format!("{name} ({what})")));
                }
            }
        }
        self
    }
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

/// The figures of a tendon-rig run: path, radial error (log or linear by
/// [`FigureSpec::scaled_by`] on `ts`'s `radial_error` column), torques with their
/// bounds, tensions, voltages with the supply limit.
pub fn tendon_figures(
    ts: &Timeseries,
    n: usize,
    torque_bounds: [f64; 2],
    voltage_limit: f64,
) -> Vec<FigureSpec> {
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
    let radial = FigureSpec::over_time(
        "radial-error.png",
        "Radial error |q - c| - R",
        "",
        &[("radial_error", "radial error")],
    )
    .scaled_by(ts, "radial error", "m");
    vec![
        path,
        radial,
        FigureSpec::per_component("torques.png", "Motor torques", "T [N m]", "T", "motor", n)
            .hline(torque_bounds[0], "T_min")
            .hline(torque_bounds[1], "T_max"),
        FigureSpec::per_component("tensions.png", "Tendon tensions", "f [N]", "f", "tendon", n)
            .hline(0.0, "slack"),
        FigureSpec::per_component("voltages.png", "Motor voltages", "u [V]", "V", "motor", n)
            .hline(voltage_limit, &format!("+{voltage_limit} V limit"))
            .hline(-voltage_limit, &format!("-{voltage_limit} V limit")),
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
    let mut ts = stiff_timeseries(&run)?;
    let lyap = lyapunov_series(setup, &run)?;
    ts.push_column("lyapunov", &lyap.values)?;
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
    m.insert("lyapunov".into(), lyapunov_summary(&lyap));
    m.insert("positivity".into(), positivity(setup, &run, &t)?);
    m.insert("allocation_calls".into(), run.allocation_calls.into());
    m.insert(
        "allocation_out_of_bounds".into(),
        run.allocation_violations.into(),
    );
    let n = setup.n_motors();
    let mut figures = tendon_figures(&ts, n, run.torque_bounds, run.voltage_limit);
    figures.push(lyapunov_figure(
        &ts,
        &lyap.function,
        &lyapunov_unit(&lyap.function, "m"),
        &[("lyapunov", "V")],
    ));
    Ok(Simulation {
        kind: "tendon-stiff",
        timeseries: ts,
        summary: m,
        figures,
    })
}

fn allocation_key(a: agon_synth::AllocationKind) -> &'static str {
    match a {
        agon_synth::AllocationKind::Bias { .. } => "bias",
        agon_synth::AllocationKind::Qp { fast: true, .. } => "fast",
        agon_synth::AllocationKind::Qp { fast: false, .. } => "clarabel",
    }
}

/// A law's Lyapunov function along a run.
#[derive(Debug, Clone, PartialEq)]
pub struct LyapunovSeries {
    /// The law's name ([`agon_synth::ControlLaw::name`]).
    pub law: String,
    /// The function with its equation reference
    /// ([`agon_synth::ControlLaw::lyapunov_function`]).
    pub function: String,
    /// `V` at every sample.
    pub values: Vec<f64>,
}

/// The stiff-rig law's Lyapunov function `V` at every sample of `run` (the law's
/// [`agon_synth::ControlLaw::lyapunov`] at the sample's state and reference point).
///
/// # Errors
/// The law's build or evaluation errors.
pub fn lyapunov_series(setup: &Setup, run: &ClosedLoopRun) -> Result<LyapunovSeries> {
    let sys = setup.plant.system();
    let c = &setup.controller;
    let law = c.law.build(sys, &c.gains, &setup.reference)?;
    let mut ws = agon_synth::LawWorkspace::for_system(sys);
    let mut point = agon_synth::ReferencePoint::zeros(sys.nq());
    let mut out = Vec::with_capacity(run.samples.len());
    for s in &run.samples {
        setup.reference.at_into(s.t, &mut point);
        let at = agon_synth::LawInput {
            sys,
            q: &s.q,
            qd: &s.qd,
            r: &point,
        };
        out.push(law.lyapunov(&at, &mut ws)?.v);
    }
    Ok(LyapunovSeries {
        law: law.name().into(),
        function: law.lyapunov_function().into(),
        values: out,
    })
}

/// A Lyapunov function along a run as JSON: the law's name (`function`), the
/// function's formula, its range, and the largest rise between consecutive samples
/// (zero or below for a decreasing `V`).
fn lyapunov_summary(l: &LyapunovSeries) -> Value {
    let v = &l.values;
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let rise = v
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::NEG_INFINITY, f64::max);
    let mut m = Map::new();
    m.insert("function".into(), l.law.clone().into());
    m.insert("range".into(), Value::Array(vec![num(lo), num(hi)]));
    m.insert("max_rise".into(), num(rise));
    m.insert("formula".into(), l.function.clone().into());
    Value::Object(m)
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
/// columns, then the disturbance estimates `dfhat1..n` (N); after them the true
/// tension variations `df1..n` (N, `f_i - T_base,i / r`) and each motor's Lyapunov
/// function `lyapunov1..n` (`V_i = z_i^T P z_i`, [Y97 (3.37)-(3.39)]); and its summary.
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
    let per_motor = |f: &dyn Fn(&crate::DecentralizedSample) -> &Vec<f64>, i: usize| -> Vec<f64> {
        run.samples
            .iter()
            .map(|s| f(s).get(i).copied().unwrap_or(f64::NAN))
            .collect()
    };
    for i in 0..n {
        ts.push_column(
            &format!("df{}", i + 1),
            &per_motor(&|s| &s.disturbance_true, i),
        )?;
    }
    for i in 0..n {
        ts.push_column(
            &format!("lyapunov{}", i + 1),
            &per_motor(&|s| &s.lyapunov, i),
        )?;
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
    let mut figures = tendon_figures(&ts, n, [f64::NAN, f64::NAN], setup.motor.voltage_limit);
    for f in &mut figures {
        f.hlines.retain(|(y, _)| y.is_finite());
    }
    let mut dist = FigureSpec::over_time(
        "disturbance.png",
        "Tension variations: observer estimates (solid) against the truth (dashed)",
        "delta f [N]",
        &[],
    );
    for i in 1..=n {
        dist.series.push(
            SeriesSpec::new("t", &format!("dfhat{i}"), &format!("delta f hat {i}")).color(i - 1),
        );
        dist.series.push(
            SeriesSpec::new("t", &format!("df{i}"), &format!("delta f {i} (true)"))
                .dashed()
                .color(i - 1),
        );
    }
    figures.push(dist);
    let cols: Vec<(String, String)> = (1..=n)
        .map(|i| (format!("lyapunov{i}"), format!("V motor {i}")))
        .collect();
    let cols: Vec<(&str, &str)> = cols.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect();
    figures.push(lyapunov_figure(
        &ts,
        "per motor V_i = z_i^T P z_i, F^T P + P F = -I [Y97 (3.37)-(3.39)]",
        "z_i in rad, rad/s, N",
        &cols,
    ));
    Ok(Simulation {
        kind: "tendon-stiff",
        timeseries: ts,
        summary: m,
        figures,
    })
}

/// Simulates the composite law on an elastic rig (docs/models.md 4.4): the tendon
/// columns of [`crate::ElasticRun::columns`], after them `radial_error` (m, `|q - c| -
/// R` for a circle, else `|q - q_ref|`) and the composite Lyapunov function
/// `lyapunov = V_s + V_f`, `lyapunov_slow = V_s`, `lyapunov_fast = V_f`
/// ([`agon_synth::CompositeLyapunov`], [Y97] 3.1.2); and its summary.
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
    let col = |f: &dyn Fn(&crate::ElasticSample) -> f64| -> Vec<f64> {
        run.samples.iter().map(f).collect()
    };
    ts.push_column("radial_error", &col(&|s| s.radial_error))?;
    ts.push_column("lyapunov", &col(&|s| s.lyapunov.v))?;
    ts.push_column("lyapunov_slow", &col(&|s| s.lyapunov.v_slow))?;
    ts.push_column("lyapunov_fast", &col(&|s| s.lyapunov.v_fast))?;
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
    // The slow law's allocation bounds: the bias method never clips to them, the run
    // counts the calls whose torques leave them (`bound_violations`).
    let mut figures = tendon_figures(&ts, n, setup.design.slow.torque_bounds, s.voltage_limit);
    if let Some(f) = figures.iter_mut().find(|f| f.file == "torques.png") {
        f.title =
            "Motor torques with the slow law's allocation bounds (checked, not enforced)".into();
    }
    if run.has_estimates() {
        figures.push(observer_estimates_figure(n));
    }
    let mut lyap = lyapunov_figure(
        &ts,
        "V = V_s + V_f, V_s = 1/2 |edot|^2 + 1/2 k_p' |e|^2 (in (m/s)^2), V_f = 1/2 eps^2 |etad|^2 + 1/2 eta^T (A(q) + K_1 I) eta (eta in N) ([Y97] 3.1.2; docs/models.md 4.4)",
        "mixed units, see caption",
        &[
            ("lyapunov_slow", "V_s (slow)"),
            ("lyapunov_fast", "V_f (boundary layer)"),
            ("lyapunov", "V = V_s + V_f (dashed)"),
        ],
    );
    if let Some(total) = lyap.series.last_mut() {
        total.dashed = true;
    }
    figures.push(lyap);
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
/// y1..ym, yd1..ydm, tau1..taun`, after them the task error `task_error = |y - y_d|`
/// (Euclidean, in the task coordinates' units) and the law's Lyapunov function
/// `lyapunov` ([`crate::ArmSample::v`]); and the summary.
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
    let task_error: Vec<f64> = run
        .samples
        .iter()
        .map(|x| {
            x.y.iter()
                .zip(&x.y_d)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    ts.push_column("task_error", &task_error)?;
    let v: Vec<f64> = run.samples.iter().map(|x| x.v).collect();
    ts.push_column("lyapunov", &v)?;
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
    lyap.insert("formula".into(), setup.law.lyapunov_function().into());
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
    let task_err = FigureSpec::over_time(
        "task-error.png",
        "Task error |y - y_d|",
        "",
        &[("task_error", "|y - y_d|")],
    )
    .hline(setup.settle_band, "settling band")
    .scaled_by(&ts, "task error", "m and rad of y");
    let function = setup.law.lyapunov_function();
    let lyap_fig = lyapunov_figure(
        &ts,
        function,
        &lyapunov_unit(function, "y"),
        &[("lyapunov", "V")],
    );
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
            arm_torque_figure(&setup.chain, n),
            task_err,
            lyap_fig,
        ],
    })
}

/// The joint torques of a chain run, with each joint's effort limit `+-effort` of the
/// model (URDF `<limit effort>`) where it gives one; the title says when it gives none.
fn arm_torque_figure(chain: &agon_plant::SerialChain, n: usize) -> FigureSpec {
    let mut f = FigureSpec::per_component(
        "torques.png",
        "Joint torques",
        "tau [N m or N]",
        "tau",
        "joint",
        n,
    );
    let mut any = false;
    for (i, j) in chain.joints().iter().enumerate() {
        if let Some(e) = j.limits.and_then(|l| l.effort).filter(|e| e.is_finite()) {
            f = f
                .hline(e, &format!("joint {} effort limit", i + 1))
                .hline(-e, &format!("joint {} -effort limit", i + 1));
            any = true;
        }
    }
    if !any {
        f.title = "Joint torques (the model gives no effort limits)".into();
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The log rule: more than two decades of `|y|` among the positive finite values;
    /// zeros, NaN and infinities do not count, signs do not matter.
    #[test]
    fn the_log_rule_counts_decades_of_the_magnitude() {
        assert!(spans_decades([1e-3, -0.5, 0.0, f64::NAN]));
        assert!(!spans_decades([1.0, -100.0, 0.0, f64::INFINITY]));
        assert!(!spans_decades([2e-9]));
        assert!(!spans_decades([0.0, f64::NAN]));
    }

    /// A column goes after the others; a duplicate name or a wrong length is refused.
    #[test]
    fn a_pushed_column_goes_last_or_is_refused() {
        let mut ts = Timeseries::new(vec!["t".into(), "x".into()]);
        ts.push(vec![0.0, 1.0]).unwrap();
        ts.push(vec![1.0, 2.0]).unwrap();
        ts.push_column("v", &[3.0, 4.0]).unwrap();
        assert_eq!(ts.columns(), ["t", "x", "v"]);
        assert_eq!(ts.to_csv(), "t,x,v\n0,1,3\n1,2,4\n");
        assert!(ts.push_column("x", &[0.0, 0.0]).is_err());
        assert!(ts.push_column("w", &[0.0]).is_err());
        // A figure whose line spans three decades is drawn on a log scale.
        let f = FigureSpec::over_time("e.png", "E", "", &[("v", "v")]).scaled_by(&ts, "e", "m");
        assert!(!f.log_abs && f.y_label == "e [m]");
        ts.push_column("w", &[1e-3, 1.0]).unwrap();
        let f = FigureSpec::over_time("e.png", "E", "", &[("w", "w")]).scaled_by(&ts, "e", "m");
        assert!(f.log_abs && f.y_label == "log10 |e| [m]" && f.title == "E (log scale)");
    }
}
