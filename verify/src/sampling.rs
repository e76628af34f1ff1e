//! Where properties are sampled: domains (boxes, optionally cut by the tendon workspace
//! polygon) and the point sequences that cover them (grids, seeded uniform random, a
//! scrambled Sobol sequence).

use agon_plant::TendonGeometry;
use serde::{Deserialize, Serialize};

/// One block of a sampled point: `lo[k] <= x[k] <= hi[k]`, optionally restricted to the
/// workspace of a tendon rig (a block of two coordinates `q = (x, y)`).
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    /// Name of the block in a counterexample, e.g. `q`, `qd`, `t`.
    pub name: &'static str,
    /// Lower corner.
    pub lo: Vec<f64>,
    /// Upper corner.
    pub hi: Vec<f64>,
    /// Only points inside this rig's workspace (strictly inside its polygon).
    pub workspace: Option<TendonGeometry>,
}

impl Block {
    /// The box `[lo, hi]`.
    pub fn new(name: &'static str, lo: Vec<f64>, hi: Vec<f64>) -> Self {
        Self {
            name,
            lo,
            hi,
            workspace: None,
        }
    }

    /// The tendon rig's workspace, sampled over its polygon's bounding box, shrunk by
    /// `inset` (m) from the polygon so that every point has a defined model.
    pub fn tendon_workspace(name: &'static str, geometry: &TendonGeometry, inset: f64) -> Self {
        let poly = geometry.workspace_polygon();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in poly {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k] + inset);
                hi[k] = hi[k].max(p[k] - inset);
            }
        }
        Self {
            name,
            lo: lo.to_vec(),
            hi: hi.to_vec(),
            workspace: Some(geometry.clone()),
        }
    }

    fn dim(&self) -> usize {
        self.lo.len()
    }
}

/// A sampled domain: the blocks of a point, in order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Domain {
    /// The blocks.
    pub blocks: Vec<Block>,
    /// Points closer than this to a workspace polygon's edge are outside (m).
    pub workspace_inset: f64,
}

impl Domain {
    /// A domain of the given blocks.
    pub fn new(blocks: Vec<Block>) -> Self {
        Self {
            blocks,
            workspace_inset: 1e-6,
        }
    }

    /// Total coordinates of a point.
    pub fn dim(&self) -> usize {
        self.blocks.iter().map(Block::dim).sum()
    }

    /// Maps `u` in the unit cube to a point of the domain's boxes, into `x`.
    pub fn map_unit(&self, u: &[f64], x: &mut [f64]) {
        let mut k = 0;
        for b in &self.blocks {
            for j in 0..b.dim() {
                x[k] = b.lo[j] + u[k] * (b.hi[j] - b.lo[j]);
                k += 1;
            }
        }
    }

    /// Whether `x` lies in the domain: in every box and inside every workspace.
    pub fn contains(&self, x: &[f64]) -> bool {
        let mut k = 0;
        for b in &self.blocks {
            let xs = &x[k..k + b.dim()];
            if xs
                .iter()
                .zip(b.lo.iter().zip(&b.hi))
                .any(|(v, (l, h))| !(v >= l && v <= h))
            {
                return false;
            }
            if let Some(g) = &b.workspace {
                // The rig's position (x, y) leads the block; an elastic rig's motor
                // angles follow it and are not cut by the polygon.
                match g.workspace_margin(&xs[..xs.len().min(2)]) {
                    Ok(m) if m > self.workspace_inset => {}
                    _ => return false,
                }
            }
            k += b.dim();
        }
        true
    }

    /// The slice of block `name` in the point `x`.
    pub fn block<'x>(&self, name: &str, x: &'x [f64]) -> Option<&'x [f64]> {
        let mut k = 0;
        for b in &self.blocks {
            if b.name == name {
                return Some(&x[k..k + b.dim()]);
            }
            k += b.dim();
        }
        None
    }

    /// The widths `hi - lo` of every coordinate.
    pub fn widths(&self) -> Vec<f64> {
        self.blocks
            .iter()
            .flat_map(|b| b.lo.iter().zip(&b.hi).map(|(l, h)| h - l))
            .collect()
    }
}

/// How points are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sampler {
    /// A full grid, `k` points per coordinate with `k^d` the largest not above the
    /// sample count (cell centres, so no point lies on a box face).
    Grid,
    /// Independent uniform points from a seeded SplitMix64 stream.
    Uniform,
    /// The Owen-scrambled Sobol sequence of Burley (2020), seeded (crate `sobol_burley`).
    Sobol,
}

impl Sampler {
    /// The design-file and command-line name.
    pub fn key(self) -> &'static str {
        match self {
            Self::Grid => "grid",
            Self::Uniform => "uniform",
            Self::Sobol => "sobol",
        }
    }

    /// The sampler named `key`.
    pub fn from_key(key: &str) -> Option<Self> {
        [Self::Grid, Self::Uniform, Self::Sobol]
            .into_iter()
            .find(|s| s.key() == key)
    }

    /// The `i`-th point of `n` in the unit cube of dimension `u.len()`, into `u`.
    pub fn unit_point(self, i: u64, n: u64, seed: u64, u: &mut [f64]) {
        let d = u.len();
        match self {
            Self::Grid => {
                let k = grid_side(n, d);
                let mut rest = i;
                for v in u.iter_mut() {
                    let j = rest % k;
                    rest /= k;
                    *v = (j as f64 + 0.5) / k as f64;
                }
            }
            Self::Uniform => {
                let mut s = SplitMix64::new(seed ^ i.wrapping_mul(0x9e37_79b9_7f4a_7c15));
                for v in u.iter_mut() {
                    *v = s.next_f64();
                }
            }
            Self::Sobol => {
                // sobol_burley::sample takes indices below 2^16 (past that it panics
                // with debug assertions and returns unspecified points without), so
                // every block of 2^16 points is its own Owen-scrambled Sobol net on a
                // new seed: still a randomized quasi-Monte Carlo sample (Burley, "Practical
                // Hash-based Owen Scrambling", JCGT 2020: differently seeded sequences are
                // statistically independent).
                // The first 2^16 points are those of the seed itself.
                let (idx, hi) = ((i & 0xffff) as u32, (i >> 16) as u32);
                let s = (seed as u32) ^ (seed >> 32) as u32 ^ hi.wrapping_mul(0x85eb_ca6b);
                // The crate gives 24-bit coordinates (f32): spacing 6e-8 of a box's
                // width, far finer than any sample count here resolves.
                for (dim, v) in u.iter_mut().enumerate() {
                    *v = f64::from(sobol_burley::sample(idx, dim as u32, s));
                }
            }
        }
    }

    /// How many points a run of `n` samples visits (a grid rounds down to `k^d`).
    pub fn count(self, n: u64, d: usize) -> u64 {
        match self {
            Self::Grid => grid_side(n, d).saturating_pow(d as u32),
            _ => n,
        }
    }
}

/// Points per coordinate of a grid of at most `n` points in `d` dimensions (at least 1).
fn grid_side(n: u64, d: usize) -> u64 {
    if d == 0 {
        return 1;
    }
    let mut k = (n as f64).powf(1.0 / d as f64).floor().max(1.0) as u64;
    while k > 1 && k.saturating_pow(d as u32) > n {
        k -= 1;
    }
    while (k + 1).saturating_pow(d as u32) <= n {
        k += 1;
    }
    k
}

/// SplitMix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number generators",
/// OOPSLA 2014): a tiny, seedable, well-mixed stream for sample points.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A stream from `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A uniform number in `[0, 1)` with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_matches_the_published_reference_stream() {
        // Reference values of SplitMix64 from seed 0 (as in the reference C code
        // by Vigna, prng.di.unimi.it/splitmix64.c): the first output is
        // 0xe220a8397b1dcdaf.
        let mut s = SplitMix64::new(0);
        assert_eq!(s.next_u64(), 0xe220_a839_7b1d_cdaf);
        assert_eq!(s.next_u64(), 0x6e78_9e6a_a1b9_65f4);
    }

    #[test]
    fn grids_have_k_to_the_d_cell_centres() {
        assert_eq!(grid_side(100, 2), 10);
        assert_eq!(grid_side(99, 2), 9);
        assert_eq!(grid_side(1000, 3), 10);
        assert_eq!(Sampler::Grid.count(1000, 3), 1000);
        let mut u = [0.0; 2];
        Sampler::Grid.unit_point(0, 100, 0, &mut u);
        assert_eq!(u, [0.05, 0.05]);
        Sampler::Grid.unit_point(99, 100, 0, &mut u);
        assert_eq!(u, [0.95, 0.95]);
    }

    #[test]
    fn sobol_points_are_in_the_cube_and_spread_evenly() {
        // The first 1024 points in 2-D: every quarter of the square holds 256 of them
        // (a (0, m, 2)-net property of Sobol points, kept by Owen scrambling).
        let mut counts = [0usize; 4];
        let mut u = [0.0; 2];
        for i in 0..1024 {
            Sampler::Sobol.unit_point(i, 1024, 7, &mut u);
            assert!(u.iter().all(|v| (0.0..1.0).contains(v)), "{u:?}");
            counts[usize::from(u[0] >= 0.5) + 2 * usize::from(u[1] >= 0.5)] += 1;
        }
        assert_eq!(counts, [256; 4]);
    }

    #[test]
    fn sobol_points_past_two_to_the_sixteen_are_a_new_net() {
        // sobol_burley takes indices below 2^16; `agon verify --samples 100000` used to
        // panic there. The second block of 2^16 points is a net of its own (the same
        // quarter counts as its first 1024 points show) and not a copy of the first.
        let base = 1u64 << 16;
        let mut counts = [0usize; 4];
        let (mut u, mut w) = ([0.0; 2], [0.0; 2]);
        let mut same = 0;
        for i in 0..1024 {
            Sampler::Sobol.unit_point(base + i, 2 * base, 7, &mut u);
            Sampler::Sobol.unit_point(i, 2 * base, 7, &mut w);
            assert!(u.iter().all(|v| (0.0..1.0).contains(v)), "{u:?}");
            counts[usize::from(u[0] >= 0.5) + 2 * usize::from(u[1] >= 0.5)] += 1;
            same += usize::from(u == w);
        }
        assert_eq!(counts, [256; 4]);
        assert!(same < 4, "{same} of 1024 points repeat the first block");
    }
}
