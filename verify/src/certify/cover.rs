//! Whether leaf boxes cover a box: a box is covered when one leaf contains it;
//! otherwise it is cut at a face of a leaf meeting its interior (nearest its middle,
//! along its widest coordinate) and both halves are checked. Every cut is at a leaf
//! face, so the recursion ends; a box that no leaf meets is a gap.

use super::Leaf;

/// Whether the leaf boxes cover the box `[lo, hi]` (see the module docs).
pub fn covers(lo: &[f64], hi: &[f64], leaves: &[Leaf]) -> bool {
    let n = lo.len();
    let meets = |l: &Leaf, a: &[f64], b: &[f64]| {
        (0..n).all(|k| {
            if b[k] > a[k] {
                l.lo[k] < b[k] && l.hi[k] > a[k]
            } else {
                l.lo[k] <= a[k] && a[k] <= l.hi[k]
            }
        })
    };
    let contains =
        |l: &Leaf, a: &[f64], b: &[f64]| (0..n).all(|k| l.lo[k] <= a[k] && b[k] <= l.hi[k]);
    let mut stack = vec![(
        lo.to_vec(),
        hi.to_vec(),
        (0..leaves.len()).collect::<Vec<_>>(),
    )];
    while let Some((a, b, ids)) = stack.pop() {
        let ids: Vec<usize> = ids
            .into_iter()
            .filter(|&i| meets(&leaves[i], &a, &b))
            .collect();
        if ids.is_empty() {
            return false;
        }
        if ids.iter().any(|&i| contains(&leaves[i], &a, &b)) {
            continue;
        }
        // A face strictly inside, nearest the middle of the widest coordinate.
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&x, &y| (b[y] - a[y]).total_cmp(&(b[x] - a[x])));
        let cut = order.iter().find_map(|&k| {
            let mid = a[k] + 0.5 * (b[k] - a[k]);
            ids.iter()
                .flat_map(|&i| [leaves[i].lo[k], leaves[i].hi[k]])
                .filter(|&v| a[k] < v && v < b[k])
                .min_by(|x, y| (x - mid).abs().total_cmp(&(y - mid).abs()))
                .map(|v| (k, v))
        });
        let Some((k, v)) = cut else {
            // Leaves meet the box but none contains it and none has a face inside
            // it: impossible for boxes; treat as a gap.
            return false;
        };
        let (mut b1, mut a2) = (b.clone(), a.clone());
        b1[k] = v;
        a2[k] = v;
        stack.push((a, b1, ids.clone()));
        stack.push((a2, b, ids));
    }
    true
}
