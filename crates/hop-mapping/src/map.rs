//! The planner's terrain map, corrected where what the hopper senses differs from it.
//!
//! The map is a contiguous list of flat pieces over the prior's extent (gaps are explicit holes).
//! An observation writes a stretch `[a, b]` at a sensed height `h~`; the map changes only where
//! it differs from the observation:
//! ```text
//! changed  <=>  surface differs,  or both ground and |h~ - h_map| > max(tolerance, 1e-9 m)
//! ```
//! (a hole seen where the map has a hole changes nothing, whatever its floor). A written ground
//! stretch that lies within the tolerance of a neighbouring ground piece takes the neighbour's
//! height, and neighbours of the same surface and height merge, so noise does not chop the map
//! into steps of a millimetre.
//!
//! **On the prior's section lattice** ([`Map::on_lattice`], what the mapping executive uses):
//! the prior's ground is cut at its foothold sections' ends into *cells*, one section each, and a
//! cell no observation has changed stays a piece of its own, so its section, and every policy on
//! it, stays bit for bit what it was. Without this, a correction merged with the guessed ground
//! beside it, so a scan ending between two section ends moved the start of the long guessed
//! piece beyond it, re-cut every section there and made every repair a rebuild. So:
//! - unchanged cells never merge, with each other or with a correction, except that a rest of a
//!   changed cell shorter than `min_piece` joins the unchanged cell beside it of its height (a
//!   scan that ends inside a cell and changes it re-cuts that cell and the next only);
//! - snapping applies to written ground only, comparing run lengths (a run: neighbours of the
//!   same surface and height), so that a cell beside a correction counts as the whole ground it
//!   belongs to, as the merged piece did.

use hop_dynamics::{Interval, Real};
use hop_regions::Section;
use hop_sim::Observation;
use hop_terrain::{PieceSpec, Surface, Terrain};

use crate::{Error, Result};

/// Shorter pieces than this are dropped when the map is rewritten, m.
const SLIVER: Real = 1e-9;

/// How far a correction must move the boundary between two mapped pieces to change the map, m:
/// a scan's end that creeps less than this from one apex to the next writes nothing, so a
/// boundary of the map can lie up to this far from where the ground changes.
pub const BOUNDARY_CREEP: Real = 1e-3;

/// The smallest height difference that counts as a change, m, whatever the tolerance: the felt
/// height `z_v - l0` of a touchdown is the ground's only to round-off (`0.1 + 0.4 - 0.4` is
/// `0.09999999999999998`), and with a tolerance of 0 every touchdown wrote a step of 1e-17 m,
/// which the model takes for a wall, and the next scan wrote it back.
pub const HEIGHT_ROUND_OFF: Real = 1e-9;

/// How the map is updated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapOptions {
    /// A sensed ground height that differs from the map by more than this (and more than
    /// [`HEIGHT_ROUND_OFF`]) changes it, m.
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
    /// Per piece: an unchanged cell of the prior's section lattice (always `false` off the
    /// lattice, [`Map::new`]).
    cells: Vec<bool>,
    terrain: Terrain,
    options: MapOptions,
    /// The stretches observed so far, sorted and disjoint.
    seen: Vec<Interval>,
}

impl Map {
    /// The map of a prior terrain (gaps become explicit holes).
    pub fn new(prior: &Terrain, options: MapOptions) -> Result<Self> {
        Self::validate(options)?;
        let pieces: Vec<PieceSpec> = prior.pieces().iter().map(|&p| p.into()).collect();
        Ok(Self {
            terrain: prior.clone(),
            cells: vec![false; pieces.len()],
            pieces,
            options,
            seen: Vec::new(),
        })
    }

    /// The map of a prior terrain kept on its section lattice (see the module docs): every ground
    /// piece cut at the ends of the `sections` (the prior's foothold sections) strictly inside
    /// it, each part an unchanged cell. The terrain has the same heights everywhere; each cell's
    /// section is the prior's section over it, bit for bit.
    pub fn on_lattice(prior: &Terrain, sections: &[Section], options: MapOptions) -> Result<Self> {
        Self::validate(options)?;
        let mut cuts: Vec<Real> = sections
            .iter()
            .flat_map(|s| [s.start, s.end])
            .filter(|c| c.is_finite())
            .collect();
        cuts.sort_by(Real::total_cmp);
        cuts.dedup();
        let mut pieces = Vec::with_capacity(prior.pieces().len() + cuts.len());
        let mut cells = Vec::with_capacity(pieces.capacity());
        for p in prior.pieces() {
            let is_ground = p.surface == Surface::Ground;
            let mut start = p.start;
            if is_ground {
                let first = cuts.partition_point(|&c| c <= p.start);
                for &cut in cuts[first..].iter().take_while(|&&c| c < p.end) {
                    pieces.push(PieceSpec::ground(start, cut, p.height));
                    cells.push(true);
                    start = cut;
                }
            }
            pieces.push(PieceSpec {
                start,
                ..PieceSpec::from(*p)
            });
            cells.push(is_ground);
        }
        let terrain = Terrain::new(&pieces)?;
        Ok(Self {
            terrain,
            pieces,
            cells,
            options,
            seen: Vec::new(),
        })
    }

    fn validate(options: MapOptions) -> Result<()> {
        if !(options.tolerance.is_finite() && options.tolerance >= 0.0) {
            return Err(Error::InvalidTolerance(options.tolerance));
        }
        if !(options.min_piece.is_finite() && options.min_piece >= 0.0) {
            return Err(Error::InvalidTolerance(options.min_piece));
        }
        Ok(())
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
        let (observed, writes): (Interval, Vec<PieceSpec>) = match observation {
            Observation::Touchdown { y, height } => {
                let span = footprint(*y);
                self.mark_seen(span);
                (span, vec![PieceSpec::ground(span.lo, span.hi, *height)])
            }
            Observation::Scan { span, pieces } => {
                self.mark_seen(*span);
                (*span, pieces.clone())
            }
        };
        let mut changes = Vec::new();
        for w in &writes {
            changes.extend(self.write(w, observed));
        }
        if !changes.is_empty() {
            self.rebuild();
        }
        changes
    }

    /// Writes one observed stretch where it differs from the map; `observed` is the whole
    /// observation's span. A short rest of a map piece joins the correction only outside it:
    /// inside, the observation's other pieces say what is there (a rest joined there was
    /// written over, and a hole seen whole could come out shortened or gone).
    fn write(&mut self, seen: &PieceSpec, observed: Interval) -> Vec<Change> {
        let Some((&first, &last)) = self.pieces.first().zip(self.pieces.last()) else {
            return Vec::new();
        };
        let (lo, hi) = (seen.start.max(first.start), seen.end.min(last.end));
        if !(hi - lo > SLIVER && seen.height.is_finite()) {
            return Vec::new();
        }
        let tolerance = self.tolerance();
        let differs = |p: &PieceSpec| match (p.surface, seen.surface) {
            (Surface::Ground, Surface::Ground) => (seen.height - p.height).abs() > tolerance,
            (Surface::Hole, Surface::Hole) => false,
            _ => true,
        };
        let mut out = Vec::with_capacity(self.pieces.len() + 2);
        let mut cells = Vec::with_capacity(out.capacity());
        let mut changes = Vec::new();
        let min_piece = self.options.min_piece;
        for (i, p) in self.pieces.iter().enumerate() {
            let (mut a, mut b) = (p.start.max(lo), p.end.min(hi));
            if b - a <= SLIVER || !differs(p) {
                out.push(*p);
                cells.push(self.cells[i]);
                continue;
            }
            // A short rest joins the correction; a rest of a cell only where its ground ends
            // (otherwise it joins the neighbouring cell of its height, in `rebuild`).
            let cell = self.cells[i];
            let before = i.checked_sub(1).and_then(|j| self.pieces.get(j));
            let after = self.pieces.get(i + 1);
            let (rest_before_unseen, rest_after_unseen) =
                (a <= observed.lo + SLIVER, b >= observed.hi - SLIVER);
            if rest_before_unseen
                && a - p.start < min_piece
                && !(cell && before.is_some_and(|q| level(p, q)))
            {
                a = p.start;
            }
            if rest_after_unseen
                && p.end - b < min_piece
                && !(cell && after.is_some_and(|q| level(p, q)))
            {
                b = p.end;
            }
            // A correction that only moves the boundary with a neighbour already at the seen
            // height, by less than `BOUNDARY_CREEP`, is no change: a scan whose end creeps a few
            // micrometres farther into a wrong prior at every apex made a repair and a replan of
            // each.
            let extends = |q: Option<&PieceSpec>| q.is_some_and(|q| !differs(q));
            if b - a < BOUNDARY_CREEP
                && ((a <= p.start + SLIVER && extends(before))
                    || (b >= p.end - SLIVER && extends(after)))
            {
                out.push(*p);
                cells.push(cell);
                continue;
            }
            if a - p.start > SLIVER {
                out.push(PieceSpec { end: a, ..*p });
                cells.push(false);
            }
            out.push(PieceSpec {
                start: a,
                end: b,
                height: seen.height,
                surface: seen.surface,
            });
            cells.push(false);
            changes.push(Change {
                span: Interval::new(a, b),
                before: p.height,
                after: seen.height,
                surfaces: (p.surface, seen.surface),
            });
            if p.end - b > SLIVER {
                out.push(PieceSpec { start: b, ..*p });
                cells.push(false);
            }
        }
        self.pieces = out;
        self.cells = cells;
        changes
    }

    /// The height difference a sensed height must exceed to change the map: the tolerance, at
    /// least [`HEIGHT_ROUND_OFF`].
    fn tolerance(&self) -> Real {
        self.options.tolerance.max(HEIGHT_ROUND_OFF)
    }

    /// Snaps written ground to neighbours within tolerance, merges equal neighbours, rebuilds the
    /// terrain.
    fn rebuild(&mut self) {
        let tolerance = self.tolerance();
        let n = self.pieces.len();
        for i in 0..n {
            if self.pieces[i].surface != Surface::Ground || self.cells[i] {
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
                    && self.run_length(j) >= self.run_length(i)
                {
                    self.pieces[i].height = nb.height;
                }
            }
        }
        let min_piece = self.options.min_piece;
        let mut merged: Vec<PieceSpec> = Vec::with_capacity(n);
        let mut cells: Vec<bool> = Vec::with_capacity(n);
        for (p, &cell) in self.pieces.iter().zip(&self.cells) {
            if let (Some(m), Some(m_cell)) = (merged.last_mut(), cells.last_mut()) {
                let short = |q: &PieceSpec| q.end - q.start < min_piece;
                // Unchanged cells stay apart; a short rest joins the cell beside it.
                let joins = match (*m_cell, cell) {
                    (false, false) => true,
                    (true, false) => short(p),
                    (false, true) => short(m),
                    (true, true) => false,
                };
                if joins && level(m, p) {
                    m.end = p.end;
                    *m_cell = false;
                    continue;
                }
            }
            merged.push(*p);
            cells.push(cell);
        }
        self.pieces = merged;
        self.cells = cells;
        if let Ok(t) = Terrain::new(&self.pieces) {
            self.terrain = t;
        }
    }

    /// The length of the run of pieces of piece `i`'s surface and height around it.
    fn run_length(&self, i: usize) -> Real {
        let p = &self.pieces[i];
        let first = self.pieces[..i]
            .iter()
            .rposition(|q| !level(p, q))
            .map_or(0, |j| j + 1);
        let last = self.pieces[i + 1..]
            .iter()
            .position(|q| !level(p, q))
            .map_or(self.pieces.len(), |j| i + 1 + j);
        self.pieces[last - 1].end - self.pieces[first].start
    }
}

/// Two pieces of the same surface and height (neighbours of one run; they merge).
fn level(a: &PieceSpec, b: &PieceSpec) -> bool {
    a.surface == b.surface && a.height == b.height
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
