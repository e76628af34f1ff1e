//! Tests of the wrench-feasible workspace (`agon_synth::workspace_map`).

use agon_plant::{PlantError, TendonGeometry};
use agon_synth::allocation::{Allocator, Method, TorqueBounds};
use agon_synth::workspace_map::{wrench_feasible_map, wrench_margin, WrenchSet};
use agon_synth::{BoundsError, SynthError};

/// Thesis rig [Y97 5.1]: a = 0.08 m, r = 0.01 m; T in [0.01, 0.2] N m (the brief's case).
const A: f64 = 0.08;
const R: f64 = 0.01;
const LO: [f64; 4] = [0.01; 4];
const HI: [f64; 4] = [0.2; 4];

fn rig() -> TendonGeometry {
    TendonGeometry::square(A).unwrap()
}

fn bounds() -> TorqueBounds {
    TorqueBounds::new(&LO, &HI).unwrap()
}

/// Brute force: a net force F is producible at q iff the allocation of
/// w = r^2 F (w = r W T, T = r f) is feasible.
fn producible(al: &mut Allocator, g: &TendonGeometry, q: [f64; 2], f: [f64; 2]) -> bool {
    let mut out = agon_synth::Allocation::empty();
    al.allocate_at_into(Method::Fast, g, &q, &[R * R * f[0], R * R * f[1]], &mut out)
        .unwrap();
    out.is_feasible()
}

#[test]
fn box_map_sign_agrees_with_allocation_at_the_vertices() {
    let g = rig();
    let set = WrenchSet::Box {
        fx: [-1.0, 1.0],
        fy: [-1.0, 1.0],
    };
    let map = wrench_feasible_map(&g, R, &bounds(), &set, 41, 41).unwrap();
    assert_eq!(map.margin.dim(), (41, 41));
    // Centre (index 20 is q = 0): 19 N of reach minus 1 N (analytic, see the doctest).
    assert!((map.margin[[20, 20]] - 18.0).abs() < 1e-12);
    assert!(map.feasible[[20, 20]]);
    let mut al = Allocator::new(R, bounds(), agon_synth::Objective::MinNorm).unwrap();
    let (mut checked, mut infeasible) = (0, 0);
    for (iy, &y) in map.y.iter().enumerate() {
        for (ix, &x) in map.x.iter().enumerate() {
            let m = map.margin[[iy, ix]];
            if !g.contains(&[x, y]) {
                assert!(m.is_nan() && !map.feasible[[iy, ix]]);
                continue;
            }
            if m.abs() < 1e-6 {
                continue; // on the boundary: either answer is right to rounding
            }
            let all = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]
                .iter()
                .all(|f| producible(&mut al, &g, [x, y], *f));
            assert_eq!(all, m > 0.0, "q = ({x}, {y}), margin {m}");
            checked += 1;
            infeasible += usize::from(!all);
        }
    }
    assert!(checked > 700 && infeasible > 20, "{checked} {infeasible}");
}

#[test]
fn near_the_diamond_boundary_the_box_is_not_feasible() {
    // On the edge x + y = a, tendons 3 and 4 pull along the edge and tendons 1,
    // 2 pull inward with at least 1 N each: no outward force can be made.
    let g = rig();
    let set = WrenchSet::Box {
        fx: [-1.0, 1.0],
        fy: [-1.0, 1.0],
    };
    let m = wrench_margin(&g, R, &bounds(), &set, &[0.0399, 0.0399]).unwrap();
    assert!(m < 0.0, "{m}");
    let m0 = wrench_margin(&g, R, &bounds(), &set, &[0.0, 0.0]).unwrap();
    assert!(m0 > 0.0);
}

#[test]
fn disk_margin_is_the_inradius_minus_the_radius() {
    let g = rig();
    let mut al = Allocator::new(R, bounds(), agon_synth::Objective::MinNorm).unwrap();
    for q in [[0.0, 0.0], [0.02, -0.01], [-0.03, 0.025]] {
        let rho = 0.5;
        let c = [0.3, -0.2];
        let set = WrenchSet::Disk {
            center: c,
            radius: rho,
        };
        let m = wrench_margin(&g, R, &bounds(), &set, &q).unwrap();
        assert!(m > 0.0);
        // Every force on the circle of radius rho + m (less a hair) is producible ...
        let inside = (0..72).all(|k| {
            let a = std::f64::consts::TAU * k as f64 / 72.0;
            let s = (rho + m) * (1.0 - 1e-7);
            producible(&mut al, &g, q, [c[0] + s * a.cos(), c[1] + s * a.sin()])
        });
        assert!(inside, "q = {q:?}");
        // ... and some force just beyond it is not (the closest facet's normal).
        let beyond = (0..3600).any(|k| {
            let a = std::f64::consts::TAU * k as f64 / 3600.0;
            let s = (rho + m) * (1.0 + 1e-3);
            !producible(&mut al, &g, q, [c[0] + s * a.cos(), c[1] + s * a.sin()])
        });
        assert!(beyond, "q = {q:?}");
    }
}

#[test]
fn list_margin_is_set_by_the_hardest_force() {
    let g = rig();
    let one = WrenchSet::List(vec![[1.0, 0.0]]);
    let two = WrenchSet::List(vec![[1.0, 0.0], [5.0, 0.0]]);
    let m1 = wrench_margin(&g, R, &bounds(), &one, &[0.0, 0.0]).unwrap();
    let m2 = wrench_margin(&g, R, &bounds(), &two, &[0.0, 0.0]).unwrap();
    // At q = 0 the x facets are at +-19 N (analytic): 18 and 14 N of slack.
    assert!((m1 - 18.0).abs() < 1e-12 && (m2 - 14.0).abs() < 1e-12);
}

#[test]
fn csv_has_the_documented_columns() {
    let g = rig();
    let set = WrenchSet::Disk {
        center: [0.0, 0.0],
        radius: 1.0,
    };
    let map = wrench_feasible_map(&g, R, &bounds(), &set, 3, 4).unwrap();
    let csv = map.to_csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "x,y,margin,feasible");
    assert_eq!(lines.len(), 1 + 12);
}

#[test]
fn bad_input_is_an_error() {
    let g = rig();
    let set = WrenchSet::Disk {
        center: [0.0, 0.0],
        radius: 1.0,
    };
    assert!(matches!(
        wrench_margin(&g, R, &bounds(), &set, &[0.07, 0.07]),
        Err(SynthError::Plant(PlantError::OutsideWorkspace { .. }))
    ));
    // Bounds are checked where they are built (TorqueBounds); the map adds its
    // own needs: one pair per tendon and a finite T_max.
    assert!(matches!(
        TorqueBounds::new(&[0.3; 4], &HI),
        Err(BoundsError::Crossed { motor: 0, .. })
    ));
    let open = TorqueBounds::new(&LO, &[f64::INFINITY; 4]).unwrap();
    assert!(matches!(
        wrench_margin(&g, R, &open, &set, &[0.0, 0.0]),
        Err(SynthError::TorqueBounds(BoundsError::Unbounded {
            motor: 0
        }))
    ));
    let three = TorqueBounds::new(&LO[..3], &HI[..3]).unwrap();
    assert!(matches!(
        wrench_margin(&g, R, &three, &set, &[0.0, 0.0]),
        Err(SynthError::TorqueBounds(BoundsError::Length {
            expected: 4,
            got: 3,
            ..
        }))
    ));
    let bad = WrenchSet::Disk {
        center: [0.0, 0.0],
        radius: -1.0,
    };
    assert!(matches!(
        wrench_margin(&g, R, &bounds(), &bad, &[0.0, 0.0]),
        Err(SynthError::OutOfRange { .. })
    ));
    assert!(matches!(
        wrench_feasible_map(&g, R, &bounds(), &set, 1, 5),
        Err(SynthError::DimensionMismatch { .. })
    ));
}
