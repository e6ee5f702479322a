//! A seeded generator of long rough terrains: flat ground cut by steps, holes and walls.
//!
//! The terrain starts and ends with a flat stretch of 2 m at height 0 (room for a start and a
//! goal). In between, pieces follow one another, each a whole number of sections long; for each
//! the generator draws (ChaCha8 from `seed`):
//! ```text
//! u < holes            a hole of 2 sections (floor 1 m below), then ground of 4..=8 sections
//! u < holes + walls    a wall: ground of 2..=3 sections raised by 0.3..=0.5 m, then ground back
//!                      near the height before it
//! otherwise            ground of 3..=8 sections whose height changes by up to +-steps
//! ```
//! Heights are rounded to the centimetre and kept within `[-0.5, 0.5]` m (a step that would leave
//! it is mirrored); two neighbouring grounds always differ in height.

use hop_dynamics::Real;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::terrain::PieceSpec;

/// Parameters of [`TerrainGenerator::pieces`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerrainGenerator {
    /// Seed of the random draws.
    pub seed: u64,
    /// Length of the terrain, m (at least 4 m: the flat start and goal stretches).
    pub length: Real,
    /// Section length: every piece is a whole number of sections long, m.
    pub section: Real,
    /// Largest height change between neighbouring grounds, m.
    pub steps: Real,
    /// Probability that a piece is a hole, in `[0, 1]`.
    pub holes: Real,
    /// Probability that a piece is a wall, in `[0, 1 - holes]`.
    pub walls: Real,
}

/// The largest terrain the generator makes, m.
pub const MAX_GENERATED_LENGTH: Real = 100_000.0;

/// The most sections a generated terrain may have (`length / section`): a million, about 10^7
/// policies, beyond any machine's graph.
pub const MAX_GENERATED_SECTIONS: Real = 1e6;

/// Height of a generated hole's floor below its lower neighbour, m.
const HOLE_FLOOR: Real = 1.0;
/// Heights stay within `[-LIMIT, LIMIT]`, m.
const LIMIT: Real = 0.5;

impl TerrainGenerator {
    /// The problem with the parameters, as `(field, reason)`, or `None` when they are valid.
    pub fn check(&self) -> Option<(&'static str, &'static str)> {
        let l = self.section;
        if !(l.is_finite() && l > 0.0) {
            return Some(("section", "must be a positive length"));
        }
        if !(self.length.is_finite() && self.length >= 16.0 * l && self.length >= 4.0) {
            return Some(("length", "must be at least 4 m and 16 sections"));
        }
        if !(self.length <= MAX_GENERATED_LENGTH) {
            return Some(("length", "must be at most 100 km"));
        }
        if !(self.length / l <= MAX_GENERATED_SECTIONS) {
            return Some((
                "section",
                "must be at least length / 1,000,000 (at most a million sections)",
            ));
        }
        if !(self.steps.is_finite() && (0.0..=LIMIT).contains(&self.steps)) {
            return Some(("steps", "must lie in [0, 0.5] m"));
        }
        if !(self.holes.is_finite() && (0.0..=1.0).contains(&self.holes)) {
            return Some(("holes", "must be a probability in [0, 1]"));
        }
        if !(self.walls.is_finite() && self.walls >= 0.0 && self.holes + self.walls <= 1.0) {
            return Some(("walls", "must be a probability in [0, 1 - holes]"));
        }
        None
    }

    /// The pieces, from `start` to `start + length` (rounded up to whole sections); `None` when
    /// the parameters are invalid ([`TerrainGenerator::check`]).
    pub fn pieces(&self, start: Real) -> Option<Vec<PieceSpec>> {
        if self.check().is_some() || !start.is_finite() {
            return None;
        }
        let l = self.section;
        let total = (self.length / l - 1e-9).ceil() as usize;
        let flat = ((2.0 / l) - 1e-9).ceil() as usize;
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut out = Vec::new();
        // Sections laid so far, and the height of the last ground.
        let mut at = 0usize;
        let mut height: Real = 0.0;
        let position = |sections: usize| start + sections as Real * l;
        let ground = |out: &mut Vec<PieceSpec>, at: &mut usize, n: usize, h: Real| {
            out.push(PieceSpec::ground(position(*at), position(*at + n), h));
            *at += n;
        };
        ground(&mut out, &mut at, flat, 0.0);
        let round = |h: Real| (h * 100.0).round() / 100.0;
        // A new ground height near `from`, different from `last`, within the limits.
        let next_height = |rng: &mut ChaCha8Rng, from: Real, change: Real, last: Real| {
            let mut h = from + rng.random_range(-1.0..=1.0) * change;
            if h.abs() > LIMIT {
                h = h.signum() * (2.0 * LIMIT - h.abs());
            }
            let mut h = round(h.clamp(-LIMIT, LIMIT));
            if h == last {
                h = round(if h + 0.05 <= LIMIT {
                    h + 0.05
                } else {
                    h - 0.05
                });
            }
            h
        };
        while at + flat + 8 < total {
            let u: Real = rng.random();
            if u < self.holes {
                out.push(PieceSpec::hole(
                    position(at),
                    position(at + 2),
                    height - HOLE_FLOOR,
                ));
                at += 2;
                let n = rng.random_range(4..=8);
                let h = next_height(&mut rng, height, 0.5 * self.steps, Real::NAN);
                ground(&mut out, &mut at, n, h);
                height = h;
            } else if u < self.holes + self.walls {
                let n = rng.random_range(2..=3);
                let top = round(height + rng.random_range(0.3..=0.5));
                ground(&mut out, &mut at, n, top);
                let n = rng.random_range(3..=8);
                let h = next_height(&mut rng, height, 0.5 * self.steps, top);
                ground(&mut out, &mut at, n, h);
                height = h;
            } else {
                let n = rng.random_range(3..=8);
                let h = next_height(&mut rng, height, self.steps, height);
                ground(&mut out, &mut at, n, h);
                height = h;
            }
        }
        // The goal stretch at height 0 (after a last step if needed), up to the full length.
        let rest = total.saturating_sub(at).max(flat);
        if height == 0.0 {
            if let Some(last) = out.last_mut() {
                last.end = position(at + rest);
            }
        } else {
            ground(&mut out, &mut at, rest, 0.0);
        }
        Some(out)
    }
}
