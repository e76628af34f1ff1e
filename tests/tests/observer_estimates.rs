//! Experiment Y7 with the observer's estimates against the truth (issue 11): the shipped
//! designs y7-observer (the thesis's Kalman gain at q = 0) and y7-observer-lmi (the LMI
//! gain, `observer = "lmi"`), their timeseries columns, the `observer-estimates.png`
//! figure of `agon simulate` and `agon report`, and elastic designs without an observer
//! keeping their columns and figures.

use std::path::Path;

use agon_design::{Design, Plan};
use agon_reports::{render_simulation_figure, PALETTE};
use agon_tests::cli::{run_in, scratch, shipped_design};
use agon_tests::report_check::Png;
use agon_verify::ObserverGain;

fn design_path(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../designs")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

/// The columns every elastic run writes (an interface: unchanged by the observer's).
const TENDON_COLUMNS: &str = "t,x,y,xd,yd,T1,T2,T3,T4,f1,f2,f3,f4,V1,V2,V3,V4";
/// The columns `agon_verify::simulate_elastic` appends after the run's own (issue 12:
/// new columns go last, the old ones keep their names and order).
const ELASTIC_EXTRA: &str = "radial_error,lyapunov,lyapunov_slow,lyapunov_fast";

/// `observer = "lmi"` in a design file designs the LMI gain when the file is read (a
/// given gain in the plan, 12 x 6, with what certifies it), and `agon simulate` and
/// `agon report` on it write the estimate columns and the figure.
#[test]
fn lmi_design_writes_the_estimates_and_their_figure() {
    let design = Design::from_file(Path::new(&design_path("y7-observer-lmi.toml"))).unwrap();
    let Plan::Elastic(s) = &design.plan else {
        panic!("an elastic plan")
    };
    let Some(ObserverGain::Given { l, about, .. }) = &s.observer else {
        panic!("a given (LMI) gain: {:?}", s.observer)
    };
    assert_eq!(l.shape(), (12, 6));
    assert!(
        about.starts_with("lmi:") && about.contains("20 1/s"),
        "{about}"
    );
    let cwd = scratch("observer-estimates", "lmi");
    for (cmd, out) in [("simulate", "sim"), ("report", "rep")] {
        let mut args: Vec<String> = vec![cmd.into()];
        if cmd == "report" {
            args.push("--design".into());
        }
        args.extend([
            design_path("y7-observer-lmi.toml"),
            "--out".into(),
            out.into(),
        ]);
        let o = run_in(&cwd, &args, None);
        assert_eq!(
            o.status.code(),
            Some(0),
            "agon {cmd}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let dir = cwd.join(out);
        let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
        assert_eq!(
            csv.lines().next().unwrap(),
            format!(
                "{TENDON_COLUMNS},vx,vy,vx_hat,vy_hat,f1_hat,f2_hat,f3_hat,f4_hat,{ELASTIC_EXTRA}"
            )
        );
        let png = std::fs::read(dir.join("observer-estimates.png")).unwrap();
        // Four stacked panels of 220 px under a 40 px title, 800 px wide.
        let decoded = Png::decode(&png[..]).unwrap();
        assert_eq!((decoded.width, decoded.height), (800, 920));
        // A blank image of that size compresses to a few kB; 18 lines, axes and text
        // make it far larger.
        assert!(
            png.len() > 40_000,
            "suspiciously small PNG: {} bytes",
            png.len()
        );
        let index = std::fs::read_to_string(dir.join("index.md")).unwrap();
        assert!(index.contains("observer-estimates.png"), "{index}");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap())
                .unwrap();
        let e = &summary["estimation_error"];
        assert!(e["velocity_settled"].as_f64().unwrap() < 2e-3, "{e}");
        assert!(summary["observer"].as_str().unwrap().starts_with("lmi:"));
    }
}

/// Palette colour `k`'s pixels in rows `rows` of an RGB image `w` pixels wide.
fn colour_pixels(rgb: &[u8], w: usize, rows: std::ops::Range<usize>, k: usize) -> usize {
    let c = PALETTE[k];
    rgb[rows.start * w * 3..rows.end * w * 3]
        .chunks(3)
        .filter(|p| p[0] == c.0 && p[1] == c.1 && p[2] == c.2)
        .count()
}

/// The figure of the thesis's observer (y7-observer) draws in every panel: the x and y
/// lines (palette colours 0 and 1) in the two velocity panels, all four tendons'
/// colours in the two tension panels; an elastic design without an observer
/// (y6-sliding-mode) keeps its columns and figures.
#[test]
fn observer_figure_is_drawn_and_absent_without_an_observer() {
    let design = Design::from_file(Path::new(&design_path("y7-observer.toml"))).unwrap();
    let sim = agon_design::simulate(&design).unwrap();
    let cols = sim.timeseries.columns().join(",");
    assert!(
        cols.starts_with(TENDON_COLUMNS) && cols.ends_with(&format!("f4_hat,{ELASTIC_EXTRA}")),
        "{cols}"
    );
    let (w, h, rgb) = render_simulation_figure(&sim, "observer-estimates.png").unwrap();
    assert_eq!((w, h), (800, 920));
    let (w, panel) = (w as usize, (h as usize - 40) / 4);
    for p in 0..4 {
        let rows = 40 + p * panel..40 + (p + 1) * panel;
        let colours = if p < 2 { 2 } else { 4 };
        for k in 0..colours {
            let n = colour_pixels(&rgb, w, rows.clone(), k);
            assert!(n > 200, "panel {p}: {n} pixels of colour {k}");
        }
    }
    let text = shipped_design("y6-sliding-mode.toml").replace("duration = 3.0", "duration = 0.1");
    let y6 = Design::from_toml_str(&text, "y6.toml", Path::new(".")).unwrap();
    let sim = agon_design::simulate(&y6).unwrap();
    assert_eq!(
        sim.timeseries.columns().join(","),
        format!("{TENDON_COLUMNS},{ELASTIC_EXTRA}")
    );
    let files: Vec<&str> = sim.figures.iter().map(|f| f.file.as_str()).collect();
    assert_eq!(
        files,
        [
            "path.png",
            "radial-error.png",
            "torques.png",
            "tensions.png",
            "voltages.png",
            "lyapunov.png"
        ]
    );
    assert!(sim.summary["estimation_error"].is_null());
}
