//! Line plots and panel figures: PNG output, rendered text, bad input.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::PathBuf;

use agon_reports::{LinePlot, LineStyle, PanelPlot, ReportError, Rgb, Series};

fn out_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("agon-reports-plot")
        .join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn demo_plot(title: &str) -> LinePlot {
    let t: Vec<f64> = (0..200).map(|i| f64::from(i) * 0.01).collect();
    let u: Vec<f64> = t
        .iter()
        .map(|t| 30.0 * (-3.0 * t).exp() * (8.0 * t).cos())
        .collect();
    let v: Vec<f64> = t.iter().map(|t| 10.0 * (5.0 * t).sin()).collect();
    let pts: Vec<f64> = t.iter().step_by(20).map(|t| -5.0 + 2.0 * t).collect();
    LinePlot::new(title)
        .x_label("time t [s]")
        .y_label("voltage u [V]")
        .series(Series::new("u1 (motor 1)", t.clone(), u))
        .series(Series::new("u2", t.clone(), v).with_style(LineStyle::Dashed))
        .series(
            Series::new("samples", t.iter().step_by(20).copied().collect(), pts)
                .with_style(LineStyle::Points)
                .with_color(Rgb(0, 0, 0)),
        )
        .hline(24.0, "bound ±24 V")
        .hline(-24.0, "")
        .size(640, 400)
}

/// Width and height from the IHDR chunk, after checking the PNG signature.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert!(bytes.len() > 33, "too short for a PNG");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes([bytes[16], bytes[17], bytes[18], bytes[19]]);
    let h = u32::from_be_bytes([bytes[20], bytes[21], bytes[22], bytes[23]]);
    (w, h)
}

#[test]
fn line_plot_png_is_written_with_header_and_content() {
    let path = out_dir("line").join("voltage.png");
    demo_plot("Motor voltages").write_png(&path).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(png_size(&bytes), (640, 400));
    // A blank 640x400 image compresses to about 1-2 kB; lines and text make it larger.
    assert!(
        bytes.len() > 8_000,
        "suspiciously small PNG: {} bytes",
        bytes.len()
    );
    // No temporary files are left beside it.
    let names: Vec<_> = std::fs::read_dir(path.parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("voltage.png")]);
}

fn dark_pixels(rgb: &[u8], width: usize, rows: std::ops::Range<usize>) -> usize {
    rows.flat_map(|r| rgb[r * width * 3..(r + 1) * width * 3].chunks(3))
        .filter(|p| p.iter().all(|&c| c < 128))
        .count()
}

#[test]
fn title_text_is_rendered() {
    let plot = |title: &str| {
        LinePlot::new(title)
            .series(Series::new("", vec![0.0, 1.0], vec![0.0, 1.0]))
            .size(300, 200)
    };
    let with = plot("ABC").render_rgb().unwrap();
    let blank = plot("   ").render_rgb().unwrap();
    assert_eq!(with.len(), 300 * 200 * 3);
    assert_ne!(with, blank, "title text changed nothing");
    // The title band (same layout: a blank title of spaces reserves the same space)
    // has glyph pixels with "ABC" and none without.
    assert!(dark_pixels(&with, 300, 0..25) > 30);
    assert_eq!(dark_pixels(&blank, 300, 0..25), 0);
}

#[test]
fn axis_label_text_is_rendered() {
    let plot = |label: &str| {
        LinePlot::new("")
            .x_label(label)
            .series(Series::new("", vec![0.0, 1.0], vec![0.0, 1.0]))
            .size(300, 200)
    };
    assert_ne!(
        plot("time [s]").render_rgb().unwrap(),
        plot("").render_rgb().unwrap()
    );
}

#[test]
fn mismatched_lengths_are_a_dimension_mismatch() {
    let err = LinePlot::new("bad")
        .series(Series::new("s", vec![0.0, 1.0, 2.0], vec![0.0, 1.0]))
        .render_rgb()
        .unwrap_err();
    match err {
        ReportError::DimensionMismatch { expected, got, .. } => assert_eq!((expected, got), (3, 2)),
        other => panic!("expected DimensionMismatch, got {other:?}"),
    }
}

#[test]
fn all_nan_is_no_finite_data() {
    let nan = f64::NAN;
    let err = LinePlot::new("nan")
        .series(Series::new("s", vec![0.0, 1.0], vec![nan, f64::INFINITY]))
        .render_rgb()
        .unwrap_err();
    assert!(matches!(err, ReportError::NoFiniteData { .. }), "{err:?}");
    let err = LinePlot::new("empty").render_rgb().unwrap_err();
    assert!(matches!(err, ReportError::NoFiniteData { .. }), "{err:?}");
}

#[test]
fn constant_and_partly_non_finite_data_plot() {
    let plot = LinePlot::new("constant")
        .series(Series::new(
            "c",
            vec![1.0, 2.0, 3.0, 4.0],
            vec![5.0, f64::NAN, 5.0, 5.0],
        ))
        .series(Series::new("single", vec![2.0], vec![5.0]).with_style(LineStyle::Points))
        .size(200, 150);
    plot.render_rgb().unwrap();
    let zero = LinePlot::new("zero")
        .series(Series::new("z", vec![0.0, 0.0], vec![0.0, 0.0]))
        .size(200, 150);
    zero.render_rgb().unwrap();
}

#[test]
fn missing_directory_is_an_io_error() {
    let path = out_dir("missing").join("no such dir").join("p.png");
    let err = LinePlot::new("")
        .series(Series::new("", vec![0.0, 1.0], vec![0.0, 1.0]))
        .size(100, 100)
        .write_png(&path)
        .unwrap_err();
    assert!(matches!(err, ReportError::Io { .. }), "{err:?}");
}

#[test]
fn bad_size_and_range_are_invalid_input() {
    let s = || Series::new("", vec![0.0, 1.0], vec![0.0, 1.0]);
    let err = LinePlot::new("")
        .series(s())
        .size(0, 100)
        .render_rgb()
        .unwrap_err();
    assert!(matches!(err, ReportError::InvalidInput { .. }), "{err:?}");
    let err = LinePlot::new("")
        .series(s())
        .x_range(1.0, 1.0)
        .size(100, 100)
        .render_rgb()
        .unwrap_err();
    assert!(matches!(err, ReportError::InvalidInput { .. }), "{err:?}");
}

#[test]
fn equal_aspect_trajectory_plots() {
    let th: Vec<f64> = (0..=100)
        .map(|i| f64::from(i) * std::f64::consts::TAU / 100.0)
        .collect();
    let path = out_dir("aspect").join("circle.png");
    LinePlot::new("End-effector path")
        .x_label("x [m]")
        .y_label("y [m]")
        .series(Series::new(
            "path",
            th.iter().map(|t| t.cos()).collect(),
            th.iter().map(|t| 0.5 * t.sin()).collect(),
        ))
        .equal_aspect(true)
        .size(500, 300)
        .write_png(&path)
        .unwrap();
    assert_eq!(png_size(&std::fs::read(&path).unwrap()), (500, 300));
}

#[test]
fn stacked_panels_share_x() {
    let t: Vec<f64> = (0..100).map(|i| f64::from(i) * 0.02).collect();
    let panels = (1..=4)
        .map(|k| {
            let tau: Vec<f64> = t
                .iter()
                .map(|t| f64::from(k) * (f64::from(k) * t).sin())
                .collect();
            LinePlot::new(format!("motor {k}"))
                .y_label("τ [N m]")
                .series(Series::new("τ", t.clone(), tau))
                .hline(3.0, "limit")
        })
        .collect();
    let path = out_dir("panels").join("torques.png");
    PanelPlot::stacked("Motor torques", panels)
        .x_label("time [s]")
        .size(600, 800)
        .write_png(&path)
        .unwrap();
    assert_eq!(png_size(&std::fs::read(&path).unwrap()), (600, 800));
}

#[test]
fn panel_grid_too_many_plots_is_dimension_mismatch() {
    let p = || LinePlot::new("").series(Series::new("", vec![0.0, 1.0], vec![0.0, 1.0]));
    let err = PanelPlot::grid("", 1, 2, vec![p(), p(), p()])
        .render_rgb()
        .unwrap_err();
    assert!(
        matches!(
            err,
            ReportError::DimensionMismatch {
                expected: 2,
                got: 3,
                ..
            }
        ),
        "{err:?}"
    );
    let err = PanelPlot::grid("", 1, 2, vec![]).render_rgb().unwrap_err();
    assert!(matches!(err, ReportError::InvalidInput { .. }), "{err:?}");
    PanelPlot::grid("grid", 2, 2, vec![p(), p(), p()])
        .size(400, 300)
        .render_rgb()
        .unwrap();
}
