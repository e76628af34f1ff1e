//! Heat maps: PNG output, not-available cells, contours, bad input.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::PathBuf;

use agon_reports::{contour_segments, ColorMap, HeatMap, ReportError, NOT_AVAILABLE};

/// A margin-like field on a 40 x 30 grid: positive inside an ellipse, negative
/// outside, NaN in one corner (e.g. singular configurations).
fn margin_field() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let x: Vec<f64> = (0..40).map(|i| -1.0 + 2.0 * f64::from(i) / 39.0).collect();
    let y: Vec<f64> = (0..30).map(|j| -0.8 + 1.6 * f64::from(j) / 29.0).collect();
    let mut z = Vec::new();
    for &yj in &y {
        for &xi in &x {
            if xi > 0.7 && yj > 0.5 {
                z.push(f64::NAN);
            } else {
                z.push(10.0 * (0.6 - xi * xi - 2.0 * yj * yj));
            }
        }
    }
    (x, y, z)
}

#[test]
fn heat_map_png_with_contour_and_missing_cells() {
    let (x, y, z) = margin_field();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("agon-reports-heatmap");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("margin.png");
    HeatMap::new("Wrench-feasible margin", x, y, z)
        .x_label("x [m]")
        .y_label("y [m]")
        .colorbar_label("margin [N]")
        .colormap(ColorMap::Diverging)
        .contour_zero("margin = 0")
        .size(640, 420)
        .write_png(&path)
        .unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn missing_cells_are_light_grey() {
    // One NaN cell covering half of a 2 x 1 map.
    let map = HeatMap::new("", vec![0.0, 1.0], vec![0.0], vec![f64::NAN, 1.0]).size(300, 200);
    let rgb = map.render_rgb().unwrap();
    let grey = rgb
        .chunks(3)
        .filter(|p| p == &[NOT_AVAILABLE.0, NOT_AVAILABLE.1, NOT_AVAILABLE.2])
        .count();
    assert!(grey > 1000, "only {grey} grey pixels");
}

#[test]
fn zero_contour_of_a_linear_field_is_the_line_x_equals_zero() {
    let x = [-1.0, -0.25, 0.5, 2.0];
    let y = [0.0, 1.0, 3.0];
    let z: Vec<f64> = y.iter().flat_map(|_| x.iter().copied()).collect();
    let segs = contour_segments(&x, &y, &z, 0.0).unwrap();
    assert_eq!(segs.len(), 2);
    for s in &segs {
        for p in s {
            assert!(p.0.abs() < 1e-12, "{p:?}");
        }
    }
    // A circle's zero contour: every end point at radius 1 up to the grid error.
    let g: Vec<f64> = (0..21).map(|i| -2.0 + 0.2 * f64::from(i)).collect();
    let z: Vec<f64> = g
        .iter()
        .flat_map(|y| g.iter().map(move |x| x * x + y * y - 1.0))
        .collect();
    let segs = contour_segments(&g, &g, &z, 0.0).unwrap();
    assert!(segs.len() > 20);
    for p in segs.iter().flatten() {
        assert!((p.0.hypot(p.1) - 1.0).abs() < 0.03, "{p:?}");
    }
}

#[test]
fn contour_stops_at_missing_data_and_handles_saddles() {
    let segs =
        contour_segments(&[0.0, 1.0], &[0.0, 1.0], &[f64::NAN, 1.0, -1.0, 1.0], 0.0).unwrap();
    assert!(segs.is_empty());
    // Saddle: corners (0,0) and (1,1) positive, the others negative.
    let segs = contour_segments(&[0.0, 1.0], &[0.0, 1.0], &[1.0, -1.0, -1.0, 1.0], 0.0).unwrap();
    assert_eq!(segs.len(), 2);
}

#[test]
fn bad_heat_map_input() {
    let err = HeatMap::new("", vec![0.0, 1.0], vec![0.0, 1.0], vec![0.0; 3])
        .render_rgb()
        .unwrap_err();
    assert!(
        matches!(
            err,
            ReportError::DimensionMismatch {
                expected: 4,
                got: 3,
                ..
            }
        ),
        "{err:?}"
    );
    let err = HeatMap::new("", vec![0.0, 1.0], vec![0.0], vec![f64::NAN; 2])
        .render_rgb()
        .unwrap_err();
    assert!(matches!(err, ReportError::NoFiniteData { .. }), "{err:?}");
    let err = HeatMap::new("", vec![1.0, 0.0], vec![0.0], vec![1.0; 2])
        .render_rgb()
        .unwrap_err();
    assert!(matches!(err, ReportError::InvalidInput { .. }), "{err:?}");
    let err = HeatMap::new("", vec![], vec![0.0], vec![])
        .render_rgb()
        .unwrap_err();
    assert!(matches!(err, ReportError::InvalidInput { .. }), "{err:?}");
}

#[test]
fn constant_single_cell_map_renders() {
    HeatMap::new("one", vec![0.0], vec![0.0], vec![3.0])
        .size(200, 150)
        .render_rgb()
        .unwrap();
}
