//! The planner's terrain map, corrected where what the hopper senses differs from it.
//!
//! The map is a contiguous list of flat pieces over the prior's extent (gaps are explicit holes).
//! An observation writes a stretch `[a, b]` at a sensed height `h~`; the map changes only where
//! it differs from the observation:
//! ```text
//! changed  <=>  surface differs,  or both ground and |h~ - h_map| > tolerance
//! ```
//! (a hole seen where the map has a hole changes nothing, whatever its floor). A written ground
//! stretch that lies within the tolerance of a neighbouring ground piece takes the neighbour's
//! height, and neighbours of the same surface and height merge, so noise does not chop the map
//! into steps of a millimetre.

use hop_dynamics::{Interval, Real};
use hop_sim::Observation;
use hop_terrain::{PieceSpec, Surface, Terrain};

use crate::{Error, Result};

/// Shorter pieces than this are dropped when the map is rewritten, m.
const SLIVER: Real = 1e-9;

/// How the map is updated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapOptions {
    /// A sensed ground height that differs from the map by more than this changes it, m.
    pub tolerance: Real,
    /// A rest of a map piece shorter than this left beside a correction joins the correction, m
    /// (it could hold no foothold section of its own; the executive uses the section length).
    pub min_piece: Real,
}

impl Default for MapOptions {
    fn default() -> Self {
        Self {
            tolerance: 0.05,
            min_piece: 0.0,
        }
    }
}

/// A stretch of the map that changed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Change {
    /// `[start, end]`.
    pub span: Interval,
    /// Ground height (or hole floor) before, m.
    pub before: Real,
    /// Ground height (or hole floor) after, m.
    pub after: Real,
    /// Surface before and after.
    pub surfaces: (Surface, Surface),
}

/// The map the planner works on.
#[derive(Debug, Clone, PartialEq)]
pub struct Map {
    pieces: Vec<PieceSpec>,
    terrain: Terrain,
    options: MapOptions,
    /// The stretches observed so far, sorted and disjoint.
    seen: Vec<Interval>,
}

impl Map {
    /// The map of a prior terrain (gaps become explicit holes).
    pub fn new(prior: &Terrain, options: MapOptions) -> Result<Self> {
        if !(options.tolerance.is_finite() && options.tolerance >= 0.0) {
            return Err(Error::InvalidTolerance(options.tolerance));
        }
        if !(options.min_piece.is_finite() && options.min_piece >= 0.0) {
            return Err(Error::InvalidTolerance(options.min_piece));
        }
        let pieces: Vec<PieceSpec> = prior
            .pieces()
            .iter()
            .map(|p| PieceSpec {
                start: p.start,
                end: p.end,
                height: p.height,
                surface: p.surface,
            })
            .collect();
        Ok(Self {
            terrain: prior.clone(),
            pieces,
            options,
            seen: Vec::new(),
        })
    }

    /// `true` when `[a, b]` lies in what was observed (scans and touchdown footprints).
    pub fn is_seen(&self, span: Interval) -> bool {
        let i = self.seen.partition_point(|s| s.hi < span.lo);
        self.seen
            .get(i)
            .is_some_and(|s| s.lo <= span.lo + SLIVER && s.hi >= span.hi - SLIVER)
    }

    /// Adds `span` to the observed stretches.
    fn mark_seen(&mut self, span: Interval) {
        let mut all = std::mem::take(&mut self.seen);
        all.push(span);
        all.sort_by(|a, b| a.lo.total_cmp(&b.lo));
        for s in all {
            match self.seen.last_mut() {
                Some(last) if s.lo <= last.hi + SLIVER => last.hi = last.hi.max(s.hi),
                _ => self.seen.push(s),
            }
        }
    }

    /// The map as a terrain.
    #[inline]
    pub fn terrain(&self) -> &Terrain {
        &self.terrain
    }

    /// The pieces of the map, contiguous.
    #[inline]
    pub fn pieces(&self) -> &[PieceSpec] {
        &self.pieces
    }

    /// The update options.
    #[inline]
    pub fn options(&self) -> MapOptions {
        self.options
    }

    /// Writes what `observation` saw; `footprint` is the stretch a touchdown at `y` stands for
    /// (the foothold section under the foot). Returns the stretches that changed.
    pub fn observe(
        &mut self,
        observation: &Observation,
        footprint: impl Fn(Real) -> Interval,
    ) -> Vec<Change> {
        let writes: Vec<PieceSpec> = match observation {
            Observation::Touchdown { y, height } => {
                let span = footprint(*y);
                self.mark_seen(span);
                vec![PieceSpec::ground(span.lo, span.hi, *height)]
            }
            Observation::Scan { span, pieces } => {
                self.mark_seen(*span);
                pieces.clone()
            }
        };
        let mut changes = Vec::new();
        for w in &writes {
            changes.extend(self.write(w));
        }
        if !changes.is_empty() {
            self.rebuild();
        }
        changes
    }

    /// Writes one observed stretch where it differs from the map.
    fn write(&mut self, seen: &PieceSpec) -> Vec<Change> {
        let Some((&first, &last)) = self.pieces.first().zip(self.pieces.last()) else {
            return Vec::new();
        };
        let (lo, hi) = (seen.start.max(first.start), seen.end.min(last.end));
        if !(hi - lo > SLIVER && seen.height.is_finite()) {
            return Vec::new();
        }
        let tolerance = self.options.tolerance;
        let differs = |p: &PieceSpec| match (p.surface, seen.surface) {
            (Surface::Ground, Surface::Ground) => (seen.height - p.height).abs() > tolerance,
            (Surface::Hole, Surface::Hole) => false,
            _ => true,
        };
        let mut out = Vec::with_capacity(self.pieces.len() + 2);
        let mut changes = Vec::new();
        let min_piece = self.options.min_piece;
        for p in &self.pieces {
            let (mut a, mut b) = (p.start.max(lo), p.end.min(hi));
            if b - a <= SLIVER || !differs(p) {
                out.push(*p);
                continue;
            }
            if a - p.start < min_piece {
                a = p.start;
            }
            if p.end - b < min_piece {
                b = p.end;
            }
            if a - p.start > SLIVER {
                out.push(PieceSpec { end: a, ..*p });
            }
            out.push(PieceSpec {
                start: a,
                end: b,
                height: seen.height,
                surface: seen.surface,
            });
            changes.push(Change {
                span: Interval::new(a, b),
                before: p.height,
                after: seen.height,
                surfaces: (p.surface, seen.surface),
            });
            if p.end - b > SLIVER {
                out.push(PieceSpec { start: b, ..*p });
            }
        }
        self.pieces = out;
        changes
    }

    /// Snaps written ground to neighbours within tolerance, merges equal neighbours, rebuilds the
    /// terrain.
    fn rebuild(&mut self) {
        let tolerance = self.options.tolerance;
        let n = self.pieces.len();
        for i in 0..n {
            if self.pieces[i].surface != Surface::Ground {
                continue;
            }
            for j in [i.wrapping_sub(1), i + 1] {
                let Some(&nb) = self.pieces.get(j) else {
                    continue;
                };
                let here = self.pieces[i].height;
                if nb.surface == Surface::Ground
                    && nb.height != here
                    && (nb.height - here).abs() <= tolerance
                    && nb.end - nb.start >= self.pieces[i].end - self.pieces[i].start
                {
                    self.pieces[i].height = nb.height;
                }
            }
        }
        let mut merged: Vec<PieceSpec> = Vec::with_capacity(n);
        for p in &self.pieces {
            match merged.last_mut() {
                Some(m) if m.surface == p.surface && m.height == p.height => m.end = p.end,
                _ => merged.push(*p),
            }
        }
        self.pieces = merged;
        if let Ok(t) = Terrain::new(&self.pieces) {
            self.terrain = t;
        }
    }
}

/// The stretches where two terrains differ in height or surface (off the map included), each
/// with the higher of the two heights there: `(span, max height)`.
pub fn differences(old: &Terrain, new: &Terrain) -> Vec<(Interval, Real)> {
    let profile = |t: &Terrain| {
        let (first, last) = t.extent();
        let off = t.off_map_height();
        let mut v = vec![(Real::NEG_INFINITY, first, off, Surface::Hole)];
        v.extend(
            t.pieces()
                .iter()
                .map(|p| (p.start, p.end, p.height, p.surface)),
        );
        v.push((last, Real::INFINITY, off, Surface::Hole));
        v
    };
    let (a, b) = (profile(old), profile(new));
    let (mut i, mut j) = (0, 0);
    let mut start = Real::NEG_INFINITY;
    let mut out: Vec<(Interval, Real)> = Vec::new();
    while i < a.len() && j < b.len() {
        let end = a[i].1.min(b[j].1);
        if a[i].2 != b[j].2 || a[i].3 != b[j].3 {
            let high = a[i].2.max(b[j].2);
            match out.last_mut() {
                Some((span, h)) if span.hi == start => {
                    span.hi = end;
                    *h = h.max(high);
                }
                _ => out.push((Interval::new(start, end), high)),
            }
        }
        start = end;
        if a[i].1 == end {
            i += 1;
        }
        if b[j].1 == end {
            j += 1;
        }
    }
    out
}

/// The map a hopper starts with when nothing is known: flat ground at `height` over `extent`.
pub fn unknown_map(extent: (Real, Real), height: Real) -> Result<Terrain> {
    Terrain::new(&[PieceSpec::ground(extent.0, extent.1, height)]).map_err(Error::Terrain)
}
