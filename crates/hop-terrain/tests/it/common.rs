//! Shared helpers: piece builders, hand-made terrains, float neighbours and a small seeded RNG.

use hop_dynamics::Real;
use hop_terrain::{PieceSpec, Surface, Terrain};

pub const G: Real = 9.81;

pub fn ground(start: Real, end: Real, height: Real) -> PieceSpec {
    PieceSpec::ground(start, end, height)
}

pub fn hole(start: Real, end: Real, height: Real) -> PieceSpec {
    PieceSpec::hole(start, end, height)
}

/// The next representable float above `x` (finite `x`).
pub fn next_up(x: Real) -> Real {
    if x == 0.0 {
        return Real::from_bits(1);
    }
    let b = x.to_bits();
    Real::from_bits(if x > 0.0 { b + 1 } else { b - 1 })
}

/// The next representable float below `x` (finite `x`).
pub fn next_down(x: Real) -> Real {
    -next_up(-x)
}

/// A terrain with every kind of edge (heights are virtual heights; no `l0` here):
/// ```text
///  public  0       1       2       3          4        5(gap)  6       7(hole) 8       9       10      11
///  span    [0,2]   [2,4]   [4,6]   [6,6.05]   [6.05,8] [8,9]   [9,10]  [10,11] [11,12] [12,13] [13,15] [15,16]
///  height  0       0.5     0.2     1.5        0.2      -0.8    0.3     -0.5    0.3     3.0     0.0     0.0
/// ```
/// step up at 2, step down at 4, a thin wall 6..6.05, a gap hole 8..9 (floor 0.2 - 1), a given
/// hole 10..11, a tall wall 12..13, an edge between equal heights at 15; off the map the floor is
/// `-0.5 - 1 = -1.5`.
pub fn showcase() -> Terrain {
    Terrain::new(&[
        ground(0.0, 2.0, 0.0),
        ground(2.0, 4.0, 0.5),
        ground(4.0, 6.0, 0.2),
        ground(6.0, 6.05, 1.5),
        ground(6.05, 8.0, 0.2),
        ground(9.0, 10.0, 0.3),
        hole(10.0, 11.0, -0.5),
        ground(11.0, 12.0, 0.3),
        ground(12.0, 13.0, 3.0),
        ground(13.0, 15.0, 0.0),
        ground(15.0, 16.0, 0.0),
    ])
    .expect("valid terrain")
}

/// SplitMix64: a tiny deterministic generator for seeded loops.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> Real {
        (self.next_u64() >> 11) as Real / (1u64 << 53) as Real
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: Real, hi: Real) -> Real {
        lo + (hi - lo) * self.unit()
    }

    /// `true` with probability `p`.
    pub fn chance(&mut self, p: Real) -> bool {
        self.unit() < p
    }
}

/// A random valid terrain: 2..12 pieces of length 0.05..2, heights in [-1, 2] (some repeated),
/// a quarter of them holes, random gaps.
pub fn random_terrain(rng: &mut Rng) -> Terrain {
    let n = 2 + (rng.next_u64() % 11) as usize;
    let mut specs = Vec::with_capacity(n);
    let mut y = rng.range(-3.0, 3.0);
    let mut h: Real = rng.range(-1.0, 2.0);
    for i in 0..n {
        if i > 0 && rng.chance(0.25) {
            y += rng.range(0.05, 1.0);
        }
        let len = rng.range(0.05, 2.0);
        if !rng.chance(0.15) {
            h = rng.range(-1.0, 2.0);
        }
        let surface = if i > 0 && rng.chance(0.25) {
            Surface::Hole
        } else {
            Surface::Ground
        };
        specs.push(PieceSpec {
            start: y,
            end: y + len,
            height: h,
            surface,
        });
        y += len;
    }
    Terrain::new(&specs).expect("valid random terrain")
}

/// Every piece of the terrain including the two off-map regions, as
/// `(start, end, height, kind)` with `kind = Some(public index)` on the map.
pub fn all_pieces(t: &Terrain) -> Vec<(Real, Real, Real, Option<usize>)> {
    let (lo, hi) = t.extent();
    let floor = t.off_map_height();
    let mut out = vec![(Real::NEG_INFINITY, lo, floor, None)];
    out.extend(
        t.pieces()
            .iter()
            .enumerate()
            .map(|(j, p)| (p.start, p.end, p.height, Some(j))),
    );
    out.push((hi, Real::INFINITY, floor, None));
    out
}
