//! The terrain map and its exact free-space queries.

use hop_dynamics::{Real, Vector2};

use crate::{Error, Result};

/// How deep a hole is, below its lower neighbour, when its floor is not given (gaps, off the map).
pub const HOLE_DEPTH: Real = 1.0;

/// What a piece of terrain offers the foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Surface {
    /// Flat ground: a foothold.
    Ground,
    /// A hole: no foothold; touching its floor is a crash.
    Hole,
}

/// A piece as given by the user (a scenario file): `[start, end]` at `height`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PieceSpec {
    /// Left end, m.
    pub start: Real,
    /// Right end, m.
    pub end: Real,
    /// Height of the ground (or of the hole's floor), m.
    pub height: Real,
    /// Ground or hole.
    pub surface: Surface,
}

impl PieceSpec {
    /// A ground piece (a foothold) `[start, end]` at `height`.
    pub const fn ground(start: Real, end: Real, height: Real) -> Self {
        Self {
            start,
            end,
            height,
            surface: Surface::Ground,
        }
    }

    /// A hole `[start, end]` whose floor is at `floor`.
    pub const fn hole(start: Real, end: Real, floor: Real) -> Self {
        Self {
            start,
            end,
            height: floor,
            surface: Surface::Hole,
        }
    }
}

/// One flat piece of a validated terrain: `[start, end]` at `height`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Left end, m (`-inf` for the region off the map on the left).
    pub start: Real,
    /// Right end, m (`+inf` for the region off the map on the right).
    pub end: Real,
    /// Height of the top (ground) or floor (hole), m.
    pub height: Real,
    /// Ground or hole.
    pub surface: Surface,
}

impl Piece {
    /// Length `end - start`.
    #[inline]
    pub fn length(&self) -> Real {
        self.end - self.start
    }

    /// Centre `(start + end) / 2`.
    #[inline]
    pub fn centre(&self) -> Real {
        0.5 * (self.start + self.end)
    }
}

impl From<Piece> for PieceSpec {
    /// The piece as it would be given (a map piece, or a piece to write back).
    fn from(p: Piece) -> Self {
        Self {
            start: p.start,
            end: p.end,
            height: p.height,
            surface: p.surface,
        }
    }
}

/// What a descending arc meets first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactKind {
    /// The top of a ground piece: a touchdown. Holds the piece index.
    Ground(usize),
    /// The floor of a hole: a crash. Holds the piece index.
    Hole(usize),
    /// The vertical face of a higher piece: a crash. Holds the index of the piece whose face it is.
    Wall(usize),
    /// The ground off the map: a crash.
    OffMap,
    /// The arc starts below the surface: a crash.
    Inside,
}

/// The first point where an arc meets the terrain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Where, `(y, z)`.
    pub point: Vector2,
    /// What it is.
    pub kind: ContactKind,
}

/// A validated, contiguous, piecewise flat terrain.
///
/// Internally the pieces are bracketed by two unbounded holes for the regions off the map.
#[derive(Debug, Clone, PartialEq)]
pub struct Terrain {
    /// `[off-map left, piece 0, ..., piece n-1, off-map right]`.
    all: Vec<Piece>,
}

impl Terrain {
    /// Validates the given pieces (sorted, non-overlapping, positive length, finite) and fills gaps
    /// between them with holes [`HOLE_DEPTH`] below the lower neighbour.
    pub fn new(specs: &[PieceSpec]) -> Result<Self> {
        if specs.is_empty() {
            return Err(Error::Empty);
        }
        for (index, p) in specs.iter().enumerate() {
            for (field, value) in [("start", p.start), ("end", p.end), ("height", p.height)] {
                if !value.is_finite() {
                    return Err(Error::NonFinite {
                        index,
                        field,
                        value,
                    });
                }
            }
            // Both ends are finite here, so `<=` is the negation of `>`.
            if p.end <= p.start {
                return Err(Error::NonPositiveLength {
                    index,
                    start: p.start,
                    end: p.end,
                });
            }
            if index > 0 {
                let prev = specs[index - 1];
                if p.start < prev.start {
                    return Err(Error::Unsorted {
                        index,
                        start: p.start,
                        previous_start: prev.start,
                    });
                }
                if p.start < prev.end {
                    return Err(Error::Overlap {
                        index,
                        start: p.start,
                        previous_end: prev.end,
                    });
                }
            }
        }
        if !specs.iter().any(|p| p.surface == Surface::Ground) {
            return Err(Error::NoGround);
        }
        let lowest = specs
            .iter()
            .map(|p| p.height)
            .fold(Real::INFINITY, Real::min);
        let floor = lowest - HOLE_DEPTH;
        let mut all = Vec::with_capacity(specs.len() * 2 + 2);
        all.push(Piece {
            start: Real::NEG_INFINITY,
            end: specs[0].start,
            height: floor,
            surface: Surface::Hole,
        });
        for (index, p) in specs.iter().enumerate() {
            if index > 0 {
                let prev = specs[index - 1];
                if p.start > prev.end {
                    all.push(Piece {
                        start: prev.end,
                        end: p.start,
                        height: prev.height.min(p.height) - HOLE_DEPTH,
                        surface: Surface::Hole,
                    });
                }
            }
            all.push(Piece {
                start: p.start,
                end: p.end,
                height: p.height,
                surface: p.surface,
            });
        }
        let last_end = specs[specs.len() - 1].end;
        all.push(Piece {
            start: last_end,
            end: Real::INFINITY,
            height: floor,
            surface: Surface::Hole,
        });
        Ok(Self { all })
    }

    /// The same terrain with neighbouring pieces of the same surface and height joined into one:
    /// the same geometry (every query answers the same), fewer pieces to walk.
    pub fn joined(&self) -> Terrain {
        // The off-map holes stay as they are (they bracket the map's extent).
        let n = self.all.len();
        let mut all: Vec<Piece> = Vec::with_capacity(n);
        for (i, p) in self.all.iter().enumerate() {
            match all.last_mut() {
                Some(last)
                    if i > 1
                        && i + 1 < n
                        && last.surface == p.surface
                        && last.height == p.height =>
                {
                    last.end = p.end;
                }
                _ => all.push(*p),
            }
        }
        Terrain { all }
    }

    /// The same terrain with every height raised by `offset` (the virtual terrain for `offset = l0`).
    pub fn raised(&self, offset: Real) -> Terrain {
        let all = self
            .all
            .iter()
            .map(|p| Piece {
                height: p.height + offset,
                ..*p
            })
            .collect();
        Terrain { all }
    }

    /// The same terrain moved by `(dy, dz)`: a piece `[a, b]` at `h` becomes `[a + dy, b + dy]` at
    /// `h + dz` (a point `(y, z)` is free in it iff `(y - dy, z - dz)` is free here). The SLIP's
    /// foot, held at a fixed offset `o` from the body, meets this terrain where the body meets
    /// `shifted(-o.y, -o.z)`.
    pub fn shifted(&self, dy: Real, dz: Real) -> Terrain {
        let all = self
            .all
            .iter()
            .map(|p| Piece {
                start: p.start + dy,
                end: p.end + dy,
                height: p.height + dz,
                ..*p
            })
            .collect();
        Terrain { all }
    }

    /// The pieces of the map, gaps filled, in order (the off-map regions excluded).
    #[inline]
    pub fn pieces(&self) -> &[Piece] {
        &self.all[1..self.all.len() - 1]
    }

    /// Horizontal extent of the map `[first start, last end]`.
    pub fn extent(&self) -> (Real, Real) {
        (self.all[0].end, self.all[self.all.len() - 1].start)
    }

    /// Height of the floor off the map.
    pub fn off_map_height(&self) -> Real {
        self.all[0].height
    }

    /// Lowest and highest height of the map's pieces.
    pub fn height_range(&self) -> (Real, Real) {
        self.pieces()
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.height), hi.max(p.height))
            })
    }

    /// Internal index (into `all`) of the piece holding `y`; at a boundary the right piece.
    fn internal_index(&self, y: Real) -> usize {
        // First piece whose end is > y; the off-map right piece ends at +inf so this always exists.
        let i = self.all.partition_point(|p| p.end <= y);
        i.min(self.all.len() - 1)
    }

    /// Converts an internal index to the public one (`None` off the map).
    fn public(&self, internal: usize) -> Option<usize> {
        (internal > 0 && internal < self.all.len() - 1).then(|| internal - 1)
    }

    /// Index into [`Terrain::pieces`] of the piece holding `y` (at a boundary, the right one);
    /// `None` off the map.
    pub fn piece_index_at(&self, y: Real) -> Option<usize> {
        self.public(self.internal_index(y))
    }

    /// Height of the surface at `y`, upper semicontinuous: at a boundary the higher neighbour.
    pub fn height_at(&self, y: Real) -> Real {
        let i = self.internal_index(y);
        let p = self.all[i];
        if y == p.start && i > 0 {
            p.height.max(self.all[i - 1].height)
        } else {
            p.height
        }
    }

    /// `(y, z)` is in free space: `z >= h(y)`.
    #[inline]
    pub fn is_free(&self, y: Real, z: Real) -> bool {
        z >= self.height_at(y)
    }

    /// Highest surface over the closed interval `[min(a, b), max(a, b)]`.
    pub fn max_height_over(&self, a: Real, b: Real) -> Real {
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        self.max_height_between(lo, hi, true, true)
    }

    /// Highest surface over the interval from `lo` to `hi` (`lo <= hi`), each end included or not.
    ///
    /// A piece that meets the interval only at an excluded end does not count, so the open
    /// interval `(a, b)` of a section sees only the section's own ground even where a wall stands
    /// at `b`.
    pub fn max_height_between(
        &self,
        lo: Real,
        hi: Real,
        include_lo: bool,
        include_hi: bool,
    ) -> Real {
        let first = self.all.partition_point(|p| p.end < lo);
        self.all[first..]
            .iter()
            .take_while(|p| p.start < hi || (include_hi && p.start == hi))
            .filter(|p| p.end > lo || (include_lo && p.end == lo))
            .map(|p| p.height)
            .fold(Real::NEG_INFINITY, Real::max)
    }

    /// The straight segment from `a` to `b` is in free space (the SLIP's leg from foot to body).
    ///
    /// Exact: over each piece the segment is linear in `y`, so it is lowest at one end of its
    /// overlap with the piece (closed: at a boundary both neighbours count, as in
    /// [`Terrain::height_at`]); every such end must be at or above the piece's height.
    pub fn segment_is_free(&self, a: Vector2, b: Vector2) -> bool {
        if !(a.is_finite() && b.is_finite()) {
            return false;
        }
        let (lo, hi) = if a.x <= b.x { (a.x, b.x) } else { (b.x, a.x) };
        let z_at = |y: Real| {
            if b.x == a.x {
                a.y.min(b.y)
            } else {
                a.y + (b.y - a.y) * (y - a.x) / (b.x - a.x)
            }
        };
        let first = self.all.partition_point(|p| p.end < lo);
        self.all[first..]
            .iter()
            .take_while(|p| p.start <= hi)
            .all(|p| {
                let (s, e) = (p.start.max(lo), p.end.min(hi));
                z_at(s) >= p.height && z_at(e) >= p.height
            })
    }

    /// The horizontal stretch `[a, b]` at height `z` is in free space (the stance shift's path).
    #[inline]
    pub fn stretch_is_free(&self, a: Real, b: Real, z: Real) -> bool {
        self.max_height_over(a, b) <= z
    }

    /// The ballistic half-arc from the apex `(y, z)` with horizontal speed `yd`, down to the level
    /// `z_end <= z`, stays in free space (gravity `g`).
    ///
    /// The arc is `z(y') = z - g (y' - y)^2 / (2 yd^2)` for `y'` between `y` and
    /// `y_end = y + yd sqrt(2 (z - z_end) / g)`; it falls monotonically towards `y_end`, so over each
    /// piece it is lowest at the point of the piece nearest `y_end`, where it is compared to the
    /// piece's height. Exact; `O(pieces crossed)`. For an ascent, pass the apex it reaches and
    /// the negated speed.
    ///
    /// Non-finite inputs or a gravity that is not finite and positive give `false`.
    pub fn arc_is_free(&self, y: Real, z: Real, yd: Real, z_end: Real, gravity: Real) -> bool {
        self.arc_clears(y, z, yd, z_end, gravity, 0.0)
    }

    /// [`Terrain::arc_is_free`] with room to spare: the half-arc keeps at least `margin` from
    /// every piece higher than `z_end`, in each coordinate (it stays out of the piece grown by
    /// `margin` on every side: above its top by `margin`, beside its faces by `margin`).
    /// `margin = 0` is `arc_is_free`, bit for bit; a positive margin refuses the arcs that graze
    /// a corner or end at a face, which a rounding error puts on either side.
    pub fn arc_clears(
        &self,
        y: Real,
        z: Real,
        yd: Real,
        z_end: Real,
        gravity: Real,
        margin: Real,
    ) -> bool {
        if let Some(answer) = self.arc_answer_without_pieces(y, z, yd, z_end, gravity) {
            return answer;
        }
        arc_clears_over(&self.all, y, z, yd, z_end, gravity, margin)
    }

    /// The answer of [`Terrain::arc_is_free`] that needs no walk over the pieces: `false` for
    /// invalid input (`z < z_end`, non-finite values, a gravity that is not finite and positive),
    /// the height under a vertical drop (`yd = 0`); `None` when the pieces must be walked.
    fn arc_answer_without_pieces(
        &self,
        y: Real,
        z: Real,
        yd: Real,
        z_end: Real,
        gravity: Real,
    ) -> Option<bool> {
        if !(z >= z_end
            && hop_dynamics::math::all_finite(&[y, z, yd, z_end])
            && valid_gravity(gravity))
        {
            return Some(false);
        }
        (yd == 0.0).then(|| self.height_at(y) <= z_end)
    }

    /// The pieces near `[lo, hi]`, for many queries there (see [`Window::arc_is_free`]): a query
    /// then searches those pieces instead of the whole map (`O(log pieces)` each).
    pub fn window(&self, lo: Real, hi: Real) -> Window<'_> {
        let first = self.all.partition_point(|p| p.end < lo);
        let last = first + self.all[first..].partition_point(|p| p.start <= hi);
        Window {
            terrain: self,
            pieces: &self.all[first..last],
            lo,
            hi,
        }
    }

    /// Where the ballistic descent from the apex `(y, z)` with horizontal speed `yd` first meets the
    /// surface (exact, gravity `g`): the top of a ground piece (a touchdown), a hole's floor, a
    /// wall's face, the ground off the map, or `Inside` when the apex is already below the surface
    /// (also the answer for non-finite inputs or a gravity that is not finite and positive).
    pub fn first_contact(&self, y: Real, z: Real, yd: Real, gravity: Real) -> Contact {
        let here = Vector2::new(y, z);
        let valid = hop_dynamics::math::all_finite(&[y, z, yd]) && valid_gravity(gravity);
        if !valid || !self.is_free(y, z) {
            return Contact {
                point: here,
                kind: ContactKind::Inside,
            };
        }
        let mut i = self.internal_index(y);
        // At a boundary: travelling left the arc is over the left piece; falling straight down
        // (`yd = 0`) it meets the higher of the two (the surface is upper semicontinuous).
        if y == self.all[i].start
            && i > 0
            && (yd < 0.0 || (yd == 0.0 && self.all[i - 1].height > self.all[i].height))
        {
            i -= 1;
        }
        loop {
            let p = self.all[i];
            // Where the arc reaches this piece's height (p.height <= z is guaranteed here).
            let reach = yd * (2.0 * (z - p.height) / gravity).sqrt();
            let land_y = y + reach;
            let inside = if yd >= 0.0 {
                land_y <= p.end
            } else {
                land_y >= p.start
            };
            if inside {
                let point = Vector2::new(land_y, p.height);
                return Contact {
                    point,
                    kind: self.kind_on(i),
                };
            }
            // Cross into the next piece in the direction of travel.
            let (edge, next) = if yd > 0.0 {
                (p.end, i + 1)
            } else {
                (p.start, i - 1)
            };
            let t = (edge - y) / yd;
            let arc_z = z - 0.5 * gravity * t * t;
            let q = self.all[next];
            if arc_z < q.height {
                return Contact {
                    point: Vector2::new(edge, arc_z),
                    kind: match self.public(next) {
                        Some(j) => ContactKind::Wall(j),
                        None => ContactKind::OffMap,
                    },
                };
            }
            i = next;
        }
    }

    fn kind_on(&self, internal: usize) -> ContactKind {
        match self.public(internal) {
            None => ContactKind::OffMap,
            Some(j) => match self.all[internal].surface {
                Surface::Ground => ContactKind::Ground(j),
                Surface::Hole => ContactKind::Hole(j),
            },
        }
    }
}

/// `gravity` is finite and positive (the arc queries divide by it).
#[inline]
fn valid_gravity(gravity: Real) -> bool {
    gravity.is_finite() && gravity > 0.0
}

/// The pieces of a [`Terrain`] near a stretch `[lo, hi]` ([`Terrain::window`]).
#[derive(Debug, Clone, Copy)]
pub struct Window<'a> {
    terrain: &'a Terrain,
    /// Every piece of the terrain that meets `[lo, hi]`.
    pieces: &'a [Piece],
    lo: Real,
    hi: Real,
}

impl Window<'_> {
    /// Exactly [`Terrain::arc_is_free`]: over the window's pieces when the arc stays within
    /// `[lo, hi]` (every piece the arc passes over is one of them), over the whole map otherwise.
    pub fn arc_is_free(&self, y: Real, z: Real, yd: Real, z_end: Real, gravity: Real) -> bool {
        self.arc_clears(y, z, yd, z_end, gravity, 0.0)
    }

    /// Exactly [`Terrain::arc_clears`], over the window's pieces when the arc, widened by the
    /// margin, stays within `[lo, hi]`.
    pub fn arc_clears(
        &self,
        y: Real,
        z: Real,
        yd: Real,
        z_end: Real,
        gravity: Real,
        margin: Real,
    ) -> bool {
        if let Some(answer) = self
            .terrain
            .arc_answer_without_pieces(y, z, yd, z_end, gravity)
        {
            return answer;
        }
        let t_end = (2.0 * (z - z_end) / gravity).sqrt();
        let y_end = y + yd * t_end;
        let (lo, hi) = if y <= y_end { (y, y_end) } else { (y_end, y) };
        if self.lo <= lo - margin && hi + margin <= self.hi {
            arc_clears_over(self.pieces, y, z, yd, z_end, gravity, margin)
        } else {
            arc_clears_over(&self.terrain.all, y, z, yd, z_end, gravity, margin)
        }
    }
}

/// [`Terrain::arc_clears`] for valid inputs and `yd != 0` over `pieces` (sorted): every piece
/// the arc passes over must be among them.
#[inline]
fn arc_clears_over(
    pieces: &[Piece],
    y: Real,
    z: Real,
    yd: Real,
    z_end: Real,
    gravity: Real,
    margin: Real,
) -> bool {
    let t_end = (2.0 * (z - z_end) / gravity).sqrt();
    let y_end = y + yd * t_end;
    let (lo, hi) = if y <= y_end { (y, y_end) } else { (y_end, y) };
    // Each piece higher than `z_end` grown by the margin on every side (`margin = 0`: the
    // piece itself, the same comparisons bit for bit).
    let first = pieces.partition_point(|p| p.end + margin < lo);
    for p in pieces[first..]
        .iter()
        .take_while(|p| p.start - margin <= hi)
    {
        if p.height <= z_end {
            continue;
        }
        // Point of the grown piece (within the span) nearest the end of the arc.
        let nearest = y_end.clamp((p.start - margin).max(lo), (p.end + margin).min(hi));
        let t = (nearest - y) / yd;
        let arc_z = z - 0.5 * gravity * t * t;
        if arc_z < p.height + margin {
            return false;
        }
    }
    true
}
