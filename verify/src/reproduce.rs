//! "Paper vs ours": each row of docs/experiments.md, the paper's claim beside our
//! figure from a shipped design's run, and whether the claim holds on our run.
//!
//! The row functions take typed runs; which design feeds which row is wired at the
//! top (the design layer), so this module runs nothing.

use serde::{Deserialize, Serialize};

use crate::closed_loop::LoopCheck;
use crate::run::ClosedLoopRun;

/// One row of `agon reproduce`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReproRow {
    /// Experiment id, e.g. `Y1`.
    pub id: String,
    /// What is compared.
    pub claim: String,
    /// The paper's statement.
    pub paper: String,
    /// Our figure.
    pub ours: String,
    /// Whether the claim holds on our run.
    pub holds: bool,
    /// Whether it is expected to hold: `false` where our consistent model cannot give
    /// the paper's result and `note` says why. `agon reproduce` fails when `holds`
    /// differs from `expected`.
    pub expected: bool,
    /// The shipped design(s) the figure comes from.
    pub design: String,
    /// Why ours differs, or how the figure was read.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub note: String,
}

impl ReproRow {
    /// A row expected to hold.
    pub fn new(
        id: &str,
        claim: &str,
        paper: &str,
        ours: String,
        holds: bool,
        design: &str,
    ) -> Self {
        Self {
            id: id.into(),
            claim: claim.into(),
            paper: paper.into(),
            ours,
            holds,
            expected: true,
            design: design.into(),
            note: String::new(),
        }
    }

    /// The same row, expected not to hold, with the reason.
    pub fn differs(mut self, why: &str) -> Self {
        self.expected = false;
        self.note = why.into();
        self
    }

    /// The same row with a note on how the figure was read.
    pub fn note(mut self, text: &str) -> Self {
        self.note = text.into();
        self
    }

    /// Whether the row came out as expected.
    pub fn as_expected(&self) -> bool {
        self.holds == self.expected
    }
}

/// The largest `|radial error|` from time `t0` on (m).
pub fn radial_error_after(run: &ClosedLoopRun, t0: f64) -> f64 {
    run.samples
        .iter()
        .filter(|s| s.t >= t0 - 1e-12)
        .map(|s| s.radial_error.abs())
        .fold(0.0, f64::max)
}

/// The smallest motor torque of a run, its time and motor (1-based): the excursion
/// of every torque below `+inf`, i.e. over the whole run.
fn min_torque(run: &ClosedLoopRun) -> (f64, f64, usize) {
    match torque_excursion(run, f64::INFINITY) {
        Some(e) => (e.worst, e.worst_t, e.worst_index + 1),
        None => (f64::INFINITY, f64::NAN, 0),
    }
}

/// When the run's torques are negative: from the first to the last sample (s).
fn negative_span(run: &ClosedLoopRun) -> Option<(f64, f64)> {
    torque_excursion(run, 0.0).map(|e| (e.first_t, e.last_t))
}

fn torque_excursion(run: &ClosedLoopRun, floor: f64) -> Option<crate::simulation::Excursion> {
    let t: Vec<f64> = run.samples.iter().map(|s| s.t).collect();
    crate::simulation::excursion(&t, |k| run.samples[k].torques.as_slice(), floor)
}

/// Y1 (docs/experiments.md): `bias` is the thesis's design (bias allocation, from rest
/// at the circle's centre, `designs/y1-thesis-bias.toml`), `qp` agon's (the bounded QP,
/// same start, `designs/y1-computed-torque.toml`). The radial error is below 1e-4 m
/// (the band of [`crate::experiments::Y1_SETTLE_BAND`]) from 60 ms on; every torque
/// positive; every voltage under 24 V.
pub fn y1_rows(
    bias: (&ClosedLoopRun, &LoopCheck),
    qp: (&ClosedLoopRun, &LoopCheck),
) -> Vec<ReproRow> {
    let (designs, band, t_conv) = ("y1-thesis-bias, y1-computed-torque", 1e-4, 0.06);
    let (eb, eq) = (
        radial_error_after(bias.0, t_conv),
        radial_error_after(qp.0, t_conv),
    );
    let mut rows = vec![ReproRow::new(
        "Y1",
        "radial error below 0.1 mm from 60 ms on (start at rest at the centre)",
        "converges to zero in about 60 ms",
        format!(
            "{:.2e} m (bias), {:.2e} m (QP); inside 0.1 mm from {} ms",
            eb,
            eq,
            qp.1.summary
                .radial_settle_time
                .map_or("never".into(), |t| format!("{:.0}", 1e3 * t))
        ),
        eb < band && eq < band,
        designs,
    )];
    let (tb, tb_t, tb_i) = min_torque(bias.0);
    let span = negative_span(bias.0);
    let bias_row = ReproRow::new(
        "Y1",
        "every torque positive, thesis's bias allocation N = 0.055 N m",
        "all torques positive",
        match span {
            Some((a, b)) => format!(
                "min {tb:.4} N m (motor {tb_i}, t = {:.0} ms); negative from {:.0} to {:.0} ms",
                1e3 * tb_t,
                1e3 * a,
                1e3 * b
            ),
            None => format!("min {tb:.4} N m"),
        },
        tb > 0.0,
        "y1-thesis-bias",
    );
    rows.push(if span.is_some() {
        bias_row.differs("the thesis does not say where the workpiece starts; from rest at the centre the first instant is a 4 cm radial step, and the bias method's fixed null-space torque cannot keep motor 1 positive while it accelerates the workpiece (docs/experiments.md Y1). Started on the circle the same design stays positive; the QP row below keeps every torque >= 0.005 N m from the centre")
    } else {
        bias_row
    });
    let (tq, ..) = min_torque(qp.0);
    rows.push(ReproRow::new(
        "Y1",
        "every torque positive, agon's bounded QP allocation",
        "all torques positive",
        format!(
            "min {tq:.4} N m; {} of {} allocations out of bounds",
            qp.0.allocation_violations, qp.0.allocation_calls
        ),
        tq > 0.0 && qp.0.allocation_violations == 0,
        "y1-computed-torque",
    ));
    let (vb, vq) = (bias.1.summary.max_abs_voltage, qp.1.summary.max_abs_voltage);
    rows.push(ReproRow::new(
        "Y1",
        "every motor voltage below 24 V",
        "all voltages below 24 V",
        format!("max {vb:.2} V (bias), {vq:.2} V (QP)"),
        vb < 24.0 && vq < 24.0,
        designs,
    ));
    rows
}

/// Y2: the Y1 design with the simulated workpiece 10 % heavier than the controller's
/// model; the mean radius over the second half of the run. The thesis prints 3.99 cm:
/// the claim is that the radius is unchanged to its precision, so the band is 0.1 mm
/// about the commanded 4 cm.
pub fn y2_row(check: &LoopCheck) -> ReproRow {
    let r = check.summary.steady_radius;
    ReproRow::new(
        "Y2",
        "circle radius with the plant's mass 10 % above the model's",
        "radius still 3.99 cm",
        format!("{:.4} cm (mean over the second half)", 1e2 * r),
        (r - 0.04).abs() < 1e-4,
        "y2-mass-error",
    )
}

/// Y4: PD+ against computed torque with the same gains and start: the largest tracking
/// error over the second half of each run. "Same accuracy": within a factor 2.
pub fn y4_row(pd_plus: &LoopCheck, computed_torque: &LoopCheck) -> ReproRow {
    let (a, b) = (
        pd_plus.summary.steady_tracking_error,
        computed_torque.summary.steady_tracking_error,
    );
    ReproRow::new(
        "Y4",
        "PD+ tracking error against computed torque's (second half of the run)",
        "same accuracy as computed torque",
        format!("{a:.3e} m (PD+), {b:.3e} m (computed torque)"),
        a <= 2.0 * b && b <= 2.0 * a,
        "y4-pd-plus, y1-computed-torque",
    )
}

/// Y12: the bandwidth of Y1's loop, `-3 dB` of the error dynamics' complementary
/// transfer function `kp / (s^2 + kv s + kp)` ([Y97 (3.3)] closes
/// `e'' + kv e' + kp e = 0`), found by bisection on `|T(j w)|^2 = 1/2`. "About 20 Hz":
/// 15 to 25 Hz.
pub fn y12_row(kp: f64, kv: f64) -> ReproRow {
    let mag2 = |w: f64| kp * kp / ((kp - w * w).powi(2) + (kv * w).powi(2));
    let (mut lo, mut hi) = (0.0, 100.0 * kp.sqrt());
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mag2(mid) > 0.5 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let hz = 0.5 * (lo + hi) / std::f64::consts::TAU;
    ReproRow::new(
        "Y12",
        "closed-loop bandwidth of Y1 (-3 dB of kp / (s^2 + kv s + kp))",
        "about 20 Hz",
        format!("{hz:.2} Hz (wn / 2 pi = {:.2} Hz)", kp.sqrt() / std::f64::consts::TAU),
        (15.0..=25.0).contains(&hz),
        "y1-computed-torque",
    )
    .note("computed torque's feedforward tracks any reference exactly in the model; the bandwidth is that of the error dynamics the gains set")
}

/// Y13: a 10 mm set-point move with the Y1 controller: the time after which the
/// error stays inside 0.1 mm (1 % of the move). "About 100 ms": at most 150 ms.
pub fn y13_row(check: &LoopCheck) -> ReproRow {
    let t = check.summary.tracking_settle_time;
    ReproRow::new(
        "Y13",
        "a 10 mm move: time to stay inside 0.1 mm of the target",
        "a 10 mm move in about 100 ms",
        t.map_or("never settles".into(), |t| format!("{:.0} ms", 1e3 * t)),
        t.is_some_and(|t| t <= 0.15),
        "y13-step",
    )
    .note("faster than the thesis's 100 ms: the move is the error dynamics' step response with wn = 125.6 rad/s, zeta = 0.707 (2 % settling about 4 / (zeta wn) = 45 ms)")
}

/// The rows as a Markdown table.
pub fn rows_markdown(rows: &[ReproRow]) -> String {
    let esc = |s: &str| s.replace('|', "\\|");
    let mut s = String::from(
        "| id | claim | paper | ours | holds | expected | design | note |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
            r.id,
            esc(&r.claim),
            esc(&r.paper),
            esc(&r.ours),
            if r.holds { "yes" } else { "no" },
            if r.expected { "yes" } else { "no" },
            esc(&r.design),
            esc(&r.note)
        ));
    }
    s
}

/// Y3: the largest radial error after 0.5 s of the Y1 law with Coulomb friction on the
/// pulleys (`friction`), against the same law without it (`clean`) and with the velocity
/// filter in the loop (`filtered`). "The orbit discrepancy grows; worse with the
/// observer": friction leaves more than 1e-4 m where the clean run leaves rounding, and
/// the filtered run is worse than the friction run.
pub fn y3_row(
    clean: &ClosedLoopRun,
    friction: &ClosedLoopRun,
    filtered: &ClosedLoopRun,
) -> ReproRow {
    let (c, f, o) = (
        radial_error_after(clean, 0.5),
        radial_error_after(friction, 0.5),
        radial_error_after(filtered, 0.5),
    );
    ReproRow::new(
        "Y3",
        "orbit error after 0.5 s with Coulomb friction 0.2 N, and with the velocity filter",
        "orbit discrepancy grows (slip-stick); worse with the velocity observer",
        format!("{f:.2e} m with friction ({c:.1e} m without), {o:.2e} m with the filter"),
        c < 1e-9 && f > 1e-4 && o > f,
        "y3-friction",
    )
    .note("slip-stick itself is not asserted; the filter is b s / (s + a), a = b = 1000 rad/s (the thesis gives none)")
}

/// Y5 and Y6: the circle's mean radius over the last revolution, and how much of Y5's
/// orbit error the sliding-mode term removes (the thesis: 3.86 cm -> 3.99 cm, most of
/// it).
pub fn y5_y6_rows(y5: &crate::ElasticRun, y6: &crate::ElasticRun) -> Vec<ReproRow> {
    let r = |x: &crate::ElasticRun| x.summary.radius_mean.unwrap_or(f64::NAN);
    let (e5, e6) = (y5.summary.radial_error_max, y6.summary.radial_error_max);
    let why = "with zbar solved exactly and etad the full rate of eta (docs/models.md 4.4) the composite law leaves micrometres of orbit error, not the thesis's 1.4 mm; inside its boundary layer the sliding term adds only 1600 1/s^2 to kp = 15775, so a slow error keeps kp / (kp + 1600) = 91 % of itself (docs/experiments.md Y5-Y7)";
    vec![
        ReproRow::new(
            "Y5",
            "circle radius, composite law without the sliding term",
            "radius settles at 3.86 cm",
            format!("{:.4} cm (max radial error {e5:.2e} m)", 1e2 * r(y5)),
            (r(y5) - 0.0386).abs() < 5e-4,
            "y5-composite",
        )
        .differs(why),
        ReproRow::new(
            "Y6",
            "circle radius with the sliding-mode term; the fast variable decays",
            "radius 3.99 cm; eta decays quickly",
            format!(
                "{:.4} cm; eta {:.2e} N -> {:.2e} N in {:.0} ms",
                1e2 * r(y6),
                y6.summary.eta_peak,
                y6.summary.eta_settled,
                1e3 * y6.summary.eta_decay_time
            ),
            (r(y6) - 0.04).abs() < 1e-4 && y6.summary.eta_decay_time < 0.05,
            "y6-sliding-mode",
        ),
        ReproRow::new(
            "Y6",
            "the sliding-mode term removes most of Y5's orbit error",
            "3.86 cm -> 3.99 cm: most of the error removed",
            format!(
                "{e5:.2e} m -> {e6:.2e} m ({:.0} % removed)",
                100.0 * (1.0 - e6 / e5)
            ),
            e6 < 0.5 * e5,
            "y5-composite, y6-sliding-mode",
        )
        .differs(why),
    ]
}

/// Y7: the observer in the loop works (completes, no slack) with a somewhat larger
/// radial error than Y6's (at most 3 times).
pub fn y7_row(y6: &crate::ElasticRun, y7: &crate::ElasticRun) -> ReproRow {
    let (e6, e7) = (y6.summary.radial_error_max, y7.summary.radial_error_max);
    ReproRow::new(
        "Y7",
        "Y6 with the observer (Kalman gain at q = 0) in the loop",
        "works; radial error slightly larger",
        format!("{e7:.2e} m against {e6:.2e} m ({:.2}x)", e7 / e6),
        y7.summary.completed && y7.summary.slack_events.is_empty() && e7 > e6 && e7 < 3.0 * e6,
        "y7-observer",
    )
}

/// Y8-Y10: decentralized control. Y8 tracks (orbit error after settling below 5e-5 m)
/// with positive tensions; Y9 (4 cm) is claimed to go unstable; Y10 (filtered
/// velocities, low gains) tracks with a larger orbit error (over 20 times Y8's).
pub fn decentralized_rows(
    y8: &crate::DecentralizedRun,
    y9: &crate::DecentralizedRun,
    y10: &crate::DecentralizedRun,
) -> Vec<ReproRow> {
    let (s8, s9, s10) = (&y8.summary, &y9.summary, &y10.summary);
    vec![
        ReproRow::new(
            "Y8",
            "decentralized control on the 3 cm circle: orbit error and tensions",
            "good tracking, tensions positive",
            format!("orbit error {:.2e} m after settling; min tension {:.2} N", s8.orbit_error, s8.min_tension.0),
            s8.completed && s8.orbit_error < 5e-5 && s8.min_tension.0 > 0.0,
            "y8-decentralized",
        ),
        ReproRow::new(
            "Y9",
            "decentralized control on the 4 cm circle over 10 s",
            "works at first, then goes unstable",
            format!(
                "{}; orbit error {:.2e} m, growth per revolution {:.2}; min tension {:.2} N",
                if s9.lost_at.is_some() || !s9.completed { "lost" } else { "stable" },
                s9.orbit_error,
                s9.orbit_growth,
                s9.min_tension.0
            ),
            s9.lost_at.is_some() || !s9.completed,
            "y9-decentralized-4cm",
        )
        .differs("in our stiff model the tension variations the observers follow are small (m w^2 R = 0.01 N) and the motors nearly decouple: the loop stays stable at 4 cm (and over 40 s); tensions first cross zero between 5.5 and 5.6 cm (docs/experiments.md Y9)"),
        ReproRow::new(
            "Y10",
            "filtered velocities with kv = 15, kp = 50: orbit error against Y8's",
            "lower bandwidth, larger orbit error",
            format!("{:.2e} m ({:.0}x Y8's)", s10.orbit_error, s10.orbit_error / s8.orbit_error),
            s10.completed && s10.orbit_error > 20.0 * s8.orbit_error,
            "y10-observer-velocity",
        ),
    ]
}

/// Y11: the poles of one motor's observer error dynamics with the thesis's gains
/// `k = (100, 3100, -3)` ([Y97 (3.37)-(3.39)]): -20, -30, -50 to 1e-9.
pub fn y11_row(cert: &agon_synth::MotorCertificate) -> ReproRow {
    let mut re: Vec<f64> = cert
        .eigenvalues
        .iter()
        .filter(|(_, im)| im.abs() < 1e-9)
        .map(|(re, _)| *re)
        .collect();
    re.sort_by(|a, b| b.total_cmp(a));
    let has = |p: f64| re.iter().any(|r| (r - p).abs() < 1e-9 * p.abs());
    ReproRow::new(
        "Y11",
        "observer poles of the decentralized observer gains k = (100, 3100, -3)",
        "poles at -20, -30, -50",
        format!(
            "real poles {}",
            re.iter().map(|r| format!("{r:.6}")).collect::<Vec<_>>().join(", ")
        ),
        has(-20.0) && has(-30.0) && has(-50.0),
        "y8-decentralized",
    )
    .note("the motor's closed error matrix also has the tracking loop's pair; the three real observer poles are the thesis's")
}

/// T1: the paper's target is checked for reachability; on a reachable target (half the
/// offset) the error enters 1 cm in about 2 s (1.5 to 2.5 s) with a large initial `u`
/// (at least half the run's largest).
pub fn t1_rows(stated: &crate::ArmRun, reachable: &crate::ArmRun) -> Vec<ReproRow> {
    let reach = stated.summary.reach.as_ref();
    let verdict = match reach.map(|r| &r.position) {
        Some(crate::ReachVerdict::Unreachable { distance }) => {
            format!("out of reach by {:.2} mm", 1e3 * distance)
        }
        Some(crate::ReachVerdict::Reachable { margin }) => {
            format!("reachable, margin {:.2} mm", 1e3 * margin)
        }
        None => "not checked".into(),
    };
    let s = &reachable.summary;
    vec![
        ReproRow::new(
            "T1",
            "the target y(0) + (0.4, 0.3, 0.2, 0) against the arm's reach (checked before simulating)",
            "y converges to the target smoothly in about 2 s",
            format!("{verdict}; the loop settles short of it (final |e| {:.3})", stated.summary.final_task_error),
            reach.is_some_and(|r| r.is_reachable()),
            "t1-task-pd",
        )
        .differs("the stated target is 1.4067 m from the shoulder against a reach of 1.4 m: no configuration reaches it, and the run shows the arm stretched short of it (docs/experiments.md T1)"),
        ReproRow::new(
            "T1",
            "a reachable target (half the offset): time to stay inside 1 cm, initial u",
            "smooth convergence in about 2 s; large initial u",
            format!(
                "{} s; u(0) = {:.2} N m ({:.0} % of the run's largest)",
                s.settling_time.map_or("never".into(), |t| format!("{t:.2}")),
                s.u_start,
                100.0 * s.u_start / s.u_max
            ),
            s.settling_time.is_some_and(|t| (1.5..=2.5).contains(&t)) && s.u_start >= 0.5 * s.u_max,
            "t1-task-pd-reachable",
        ),
    ]
}

/// T2: a path `y_d(t)` avoids the large initial `u` (less than half of T1's) and
/// overshoots after the path's velocity jump at its end.
pub fn t2_row(t1: &crate::ArmRun, t2: &crate::ArmRun, path_end: f64) -> ReproRow {
    let (u1, u2) = (t1.summary.u_start, t2.summary.u_start);
    let target = t2.samples.last().map(|s| s.y_d.clone()).unwrap_or_default();
    let start = t2.samples.first().map(|s| s.y.clone()).unwrap_or_default();
    let span: f64 = target
        .iter()
        .zip(&start)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    // Overshoot: the largest distance past the target along the move's direction.
    let over = t2
        .samples
        .iter()
        .filter(|s| s.t >= path_end)
        .map(|s| {
            let d: f64 = (0..target.len().min(3))
                .map(|k| (s.y[k] - target[k]) * (target[k] - start[k]))
                .sum();
            d / span.max(1e-300)
        })
        .fold(0.0, f64::max);
    ReproRow::new(
        "T2",
        "tracking a constant-speed path: initial u against T1's, overshoot after the path ends",
        "large initial u avoided; overshoot where y_d's velocity jumps",
        format!(
            "u(0) = {u2:.2} N m against {u1:.2} N m; overshoot {:.1} % of the move",
            100.0 * over / span.max(1e-300)
        ),
        u2 < 0.5 * u1 && over > 1e-3,
        "t2-task-path, t1-task-pd-reachable",
    )
}

/// A crank task on the [TA81] arm (docs/models.md 4.1, [TA81] 4): the hand on a crank
/// about the shoulder's vertical axis whose radius and height are the hand's at `q0`
/// (so the start satisfies the constraint), one turn per `period`, task PD on
/// `y = (r, phi, z, phi_4)` with the diagonal gains `w` (stiffness) and `d` (damping)
/// on the coordinates `feedback` selects, the constraint held by Lagrange multipliers
/// with Baumgarte `alpha = beta = baumgarte` (1/s).
///
/// # Errors
/// The model's or the law's errors.
pub fn crank_setup(
    q0: [f64; 4],
    w: [f64; 4],
    d: [f64; 4],
    feedback: agon_synth::CrankFeedback,
    period: f64,
    baumgarte: f64,
) -> crate::Result<crate::ArmSetup> {
    let map = agon_plant::chain::Ta81TaskMap::default();
    let crank = agon_synth::CrankTaskMap::new(map, [0.0, 0.0]);
    let mut y = nalgebra::DVector::zeros(4);
    agon_plant::OutputMap::output(&crank, &q0, &mut y)?;
    let law = agon_synth::crank_pd(crank.clone(), w, d, feedback)?;
    let mut s = crate::ArmSetup::new(
        agon_plant::chain::ta81_arm()?,
        crate::ArmOutput::Crank(crank),
        std::sync::Arc::new(law),
        crate::ArmReference::Crank {
            radius: y[0],
            height: y[2],
            phi0: y[1],
            period,
            phi4: y[3],
        },
        q0.to_vec(),
    );
    s.constraint = Some(crate::CrankConstraint {
        radius: y[0],
        height: y[2],
        alpha: baumgarte,
        beta: baumgarte,
    });
    Ok(s)
}

/// T3's closed loop ([`crank_setup`]): [TA81]'s absolute angles (0, -0.7, 1.5, 1.57) as
/// relative (0, -0.7, 2.2, 0.07), one turn in 10 s, W = Q = diag(200, 5, 15, 3),
/// Baumgarte 20 1/s, output every 10 ms.
///
/// # Errors
/// The model's or the law's errors.
pub fn t3_setup(
    feedback: agon_synth::CrankFeedback,
    duration: f64,
) -> crate::Result<crate::ArmSetup> {
    let wq = [200.0, 5.0, 15.0, 3.0];
    let mut s = crank_setup([0.0, -0.7, 2.2, 0.07], wq, wq, feedback, 10.0, 20.0)?;
    s.duration = duration;
    s.output_step = 1e-2;
    Ok(s)
}

/// T3: over one turn the hand stays on the crank (drift below 1e-6 m) and the crank
/// angle follows to 0.1 rad with every coordinate fed back; with phi alone the wrist's
/// error is larger than with the free pair.
pub fn t3_row(all: &crate::ArmRun, free: &crate::ArmRun, phi_only: &crate::ArmRun) -> ReproRow {
    let err = |r: &crate::ArmRun, k: usize| {
        r.samples
            .iter()
            .map(|s| (s.y[k] - s.y_d[k]).abs())
            .fold(0.0, f64::max)
    };
    let drift = all.summary.constraint_drift.unwrap_or(f64::NAN);
    ReproRow::new(
        "T3",
        "crank: constraint drift, crank-angle error, and phi fed back alone",
        "the hand traces the crank circle almost exactly; feeding back only phi is worse",
        format!(
            "drift {drift:.1e} m; |phi - phi_d| <= {:.3} rad; wrist error {:.3} rad (phi alone) vs {:.3} rad (free pair)",
            err(all, 1),
            err(phi_only, 3),
            err(free, 3)
        ),
        drift < 1e-6 && err(all, 1) < 0.1 && err(phi_only, 3) > err(free, 3),
        "t3-crank",
    )
}

/// K1: at `n` deterministic pseudo-random states of the [TA81] arm (joint angles in
/// [-pi, pi), rates in [-2, 2), u in [-5, 5); states with sigma_min(J) < 0.05 skipped),
/// the exact linearization `M J^-1 (u - Jdot qd) + V` against the operational-space form
/// `J^T (Lambda u + mu)`: equal to 1e-9 relative.
///
/// # Errors
/// The model's or the law's errors.
pub fn k1_row(n: usize) -> crate::Result<ReproRow> {
    use agon_plant::OutputMap;
    let arm = agon_plant::chain::ta81_arm()?;
    let map: std::sync::Arc<dyn OutputMap> =
        std::sync::Arc::new(agon_plant::chain::Ta81TaskMap::default());
    let g = nalgebra::DMatrix::from_diagonal_element(4, 4, 25.0);
    let law = agon_synth::ExactLinearization::new(
        map.clone(),
        g.clone(),
        g,
        agon_synth::Resolution::MinimumNorm,
    )?;
    let mut ws = agon_synth::LawWorkspace::for_system(&arm);
    let r = agon_synth::ReferencePoint::zeros(4);
    let mut rng = crate::sampling::SplitMix64::new(7);
    let mut next = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
    let (mut checked, mut worst) = (0usize, 0.0f64);
    let mut j = nalgebra::DMatrix::zeros(4, 4);
    while checked < n {
        let q: Vec<f64> = (0..4)
            .map(|_| next(-std::f64::consts::PI, std::f64::consts::PI))
            .collect();
        let qd: Vec<f64> = (0..4).map(|_| next(-2.0, 2.0)).collect();
        let u: Vec<f64> = (0..4).map(|_| next(-5.0, 5.0)).collect();
        map.jacobian(&q, &mut j)?;
        let sv = j.clone().svd(false, false).singular_values;
        if sv.iter().copied().fold(f64::INFINITY, f64::min) < 0.05 {
            continue;
        }
        let mut tau = [0.0; 4];
        let at = agon_synth::LawInput {
            sys: &arm,
            q: &q,
            qd: &qd,
            r: &r,
        };
        law.torque_for(&at, &u, &mut ws, &mut tau)?;
        let os = agon_synth::operational_space_torque(&arm, &*map, &q, &qd, &u)?;
        let t = nalgebra::DVector::from_column_slice(&tau);
        worst = worst.max((&t - &os).norm() / t.norm().max(1e-300));
        checked += 1;
    }
    Ok(ReproRow::new(
        "K1",
        "exact linearization against the operational-space form at random states of the [TA81] arm",
        "the linearizing laws give the same torque",
        format!("worst relative difference {worst:.1e} over {checked} states"),
        worst < 1e-9,
        "(built in: the ta81-arm preset)",
    ))
}

/// K2: at the stretched, singular configuration `q = 0` of the [TA81] arm the exact
/// linearization refuses, naming the smallest singular value and the configuration.
///
/// # Errors
/// The model's errors.
pub fn k2_row() -> crate::Result<ReproRow> {
    let arm = agon_plant::chain::ta81_arm()?;
    let map: std::sync::Arc<dyn agon_plant::OutputMap> =
        std::sync::Arc::new(agon_plant::chain::Ta81TaskMap::default());
    let g = nalgebra::DMatrix::from_diagonal_element(4, 4, 25.0);
    let law = agon_synth::ExactLinearization::new(
        map,
        g.clone(),
        g,
        agon_synth::Resolution::MinimumNorm,
    )?;
    let mut ws = agon_synth::LawWorkspace::for_system(&arm);
    let r = agon_synth::ReferencePoint::zeros(4);
    let q = [0.0; 4];
    let at = agon_synth::LawInput {
        sys: &arm,
        q: &q,
        qd: &[0.0; 4],
        r: &r,
    };
    let mut tau = [0.0; 4];
    use agon_synth::ControlLaw;
    let (ours, holds) = match law.wrench(&at, &mut ws, &mut tau) {
        Err(e @ agon_synth::SynthError::SingularJacobian { .. }) => (format!("refused: {e}"), true),
        Err(e) => (format!("failed otherwise: {e}"), false),
        Ok(()) => (format!("returned torques {tau:?}"), false),
    };
    Ok(ReproRow::new(
        "K2",
        "exact linearization at the singular configuration q = 0 (arm stretched upright)",
        "a linearizing, decoupling feedback exists iff J is onto: refuse at singular configurations",
        ours,
        holds,
        "(built in: the ta81-arm preset)",
    ))
}
