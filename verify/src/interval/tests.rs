//! Soundness of the interval type: enclosures contain 50-digit values, the extrema of
//! sin and cos are kept, and without the widening the enclosures miss.

use super::reference_values::{COMPOUND, REFS};
use super::{next_down, next_up, Interval, WIDEN};

fn ops(a: f64, b: f64) -> [Interval; 8] {
    let (a, b) = (Interval::point(a), Interval::point(b));
    [
        a + b,
        a - b,
        a * b,
        a / b,
        a.abs().sqrt(),
        a.sin(),
        a.cos(),
        a.sqr(),
    ]
}

fn compound(x: f64, y: f64) -> Interval {
    let (x, y) = (Interval::point(x), Interval::point(y));
    x * y.sin() + (x.sqr() + y.sqr()).sqrt() / (y.sqr() + 1.0) - x.cos() * y
}

fn encloses(i: Interval, r: [f64; 2]) -> bool {
    i.lo <= r[0] && r[1] <= i.hi
}

#[test]
fn next_up_and_down_step_one_double() {
    assert_eq!(next_up(1.0), 1.0 + f64::EPSILON);
    assert_eq!(next_down(1.0), 1.0 - f64::EPSILON / 2.0);
    assert_eq!(next_up(0.0), f64::from_bits(1));
    assert_eq!(next_up(-0.0), f64::from_bits(1));
    assert_eq!(next_down(0.0), -f64::from_bits(1));
    assert_eq!(next_up(-f64::from_bits(1)), -0.0);
    assert_eq!(next_up(f64::MAX), f64::INFINITY);
    assert_eq!(next_up(f64::INFINITY), f64::INFINITY);
    assert_eq!(next_down(f64::NEG_INFINITY), f64::NEG_INFINITY);
    assert!(next_up(f64::NAN).is_nan());
    assert_eq!(next_up(-1.0), -1.0 + f64::EPSILON / 2.0);
}

#[test]
fn enclosures_contain_the_50_digit_values() {
    for (a, b, want) in REFS {
        for (k, (got, r)) in ops(*a, *b).iter().zip(want).enumerate() {
            assert!(encloses(*got, *r), "op {k} at ({a}, {b}): {got:?} vs {r:?}");
            // Tight: a few ulps, not a blanket.
            assert!(
                got.width() <= 64.0 * f64::EPSILON * r[1].abs().max(1e-300),
                "op {k}: {got:?}"
            );
        }
    }
    for (x, y, r) in COMPOUND {
        assert!(encloses(compound(*x, *y), *r), "({x}, {y})");
    }
}

#[test]
fn without_the_widening_enclosures_miss() {
    // The same evaluations in plain round-to-nearest (the widening switched off):
    // sin and cos of a double are never doubles, and most products and quotients are
    // not, so the degenerate results miss the exact values.
    WIDEN.with(|w| w.set(false));
    let mut missed = 0;
    let mut sin_missed = 0;
    for (a, b, want) in REFS {
        let got = ops(*a, *b);
        for (k, (g, r)) in got.iter().zip(want).enumerate() {
            if !encloses(*g, *r) {
                missed += 1;
                if k == 5 {
                    sin_missed += 1;
                }
            }
        }
    }
    let compound_missed = COMPOUND
        .iter()
        .filter(|(x, y, r)| !encloses(compound(*x, *y), *r))
        .count();
    WIDEN.with(|w| w.set(true));
    assert_eq!(
        sin_missed,
        REFS.len(),
        "sin of a nonzero double is irrational"
    );
    assert!(missed > REFS.len() * 3, "{missed}");
    assert!(compound_missed > COMPOUND.len() / 2, "{compound_missed}");
}

#[test]
fn sin_and_cos_keep_their_extrema() {
    let s = Interval::new(1.5, 1.7).sin();
    assert_eq!(s.hi, 1.0);
    assert!(s.lo <= 1.7f64.sin() && s.lo > 0.99);
    let c = Interval::new(-0.1, 0.2).cos();
    assert_eq!(c.hi, 1.0);
    let c = Interval::new(3.0, 3.3).cos();
    assert_eq!(c.lo, -1.0);
    // Both extrema: [-pi/2 - 0.1, pi/2 + 0.1].
    let s = Interval::new(-1.7, 1.7).sin();
    assert_eq!((s.lo, s.hi), (-1.0, 1.0));
    // No extremum inside: the libm ends, a few ulps wider.
    let s = Interval::new(0.1, 1.2).sin();
    assert!(s.lo < 0.1f64.sin() && s.hi > 1.2f64.sin() && s.hi < 1.0);
    // An interval ending just below pi/2 (PI / 2 < pi / 2) may hold the maximum:
    // the enclosure keeps it.
    let s = Interval::new(0.0, std::f64::consts::FRAC_PI_2).sin();
    assert_eq!(s.hi, 1.0);
    assert_eq!(Interval::new(-100.0, 100.0).cos(), Interval::new(-1.0, 1.0));
}

#[test]
fn sampled_points_lie_in_the_enclosure_of_a_box() {
    // Inclusion isotonicity on boxes: points of [x] x [y] evaluate into the box's
    // enclosure (within the point enclosure, itself checked against mpmath above).
    let bx = Interval::new(-0.7, 1.3);
    let by = Interval::new(0.4, 2.9);
    let e = bx * by.sin() + (bx.sqr() + by.sqr()).sqrt() / (by.sqr() + 1.0) - bx.cos() * by;
    for i in 0..=20 {
        for j in 0..=20 {
            let x = bx.lo + (bx.hi - bx.lo) * i as f64 / 20.0;
            let y = by.lo + (by.hi - by.lo) * j as f64 / 20.0;
            let p = compound(x, y);
            assert!(e.lo <= p.lo && p.hi <= e.hi, "({x}, {y})");
        }
    }
}

#[test]
fn division_by_an_interval_holding_zero_is_unbounded() {
    let q = Interval::new(1.0, 2.0) / Interval::new(-1.0, 1.0);
    assert_eq!(q, Interval::ENTIRE);
    assert_eq!(Interval::new(-2.0, 3.0).sqr().lo, 0.0);
    assert_eq!(Interval::new(-4.0, -1.0).sqrt(), Interval::ENTIRE);
}
