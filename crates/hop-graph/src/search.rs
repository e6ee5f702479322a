//! The search for a witness of `G_f(i) ∩ D(j)`.
//!
//! A point of the intersection is an apex `X* = (y*, z*, yd*)` reached by `i` and falling onto
//! `j`'s section. For a given `(yd*, z*)` the two sets constrain `y*` to intervals in closed form:
//! with `s = sqrt(2 g (z* - z_v,i))` and `t_d = sqrt(2 (z* - z_v,j) / g)`,
//! ```text
//! y_lo = y* - yd* s / g           in the liftoff range of i   [b_i + dy_lo, a_i + dy_hi]
//! y_td = y* + yd* t_d             on j's section              [a_j, b_j]
//! ```
//! so the two meet exactly when the horizontal travel from liftoff to touchdown falls in a band,
//! ```text
//! yd* T(z*) in [a_j - (a_i + dy_hi), b_j - (b_i + dy_lo)],    T(z*) = s / g + t_d.
//! ```
//! The candidate of a node `(yd*, z*)` is the `y*` that centres the touchdown on `j` (clamped into
//! both intervals); [`try_node`] scores it: both exact membership tests, then its safety
//! (`hop_regions::handover_safety`: the landing's depth in `D(j)` and the flight's clearance to
//! the terrain, the smaller of the two).
//! The fast search scores grid nodes through the same function with the goal test split
//! (`goal_velocity_contains`, a function of the node only, remembered in the source's
//! [`GoalGrid`]; `goal_position_contains` computed), which answers exactly `goal_contains`.
//!
//! **The nodes.** Each policy `i` has an `n x n` grid of `(yd*, z*)` nodes (cell centres) over its
//! goal box, [`GoalGrid`]; a node whose liftoff velocity is infeasible from some state of `D(i)`
//! is left unmarked (the part of `G_f` that depends on `(yd*, z*)` only). The marks are certified
//! cell by cell: `Policy::goal_velocity_margin` is 1-Lipschitz in the liftoff velocity, so one
//! evaluation at a cell's centre decides the whole cell unless the margin is within the cell's
//! half diagonal (plus 1e-9, far above round-off); only those cells are subdivided, down to
//! single nodes; a node the margin does not decide stays marked (possibly feasible: the exact test
//! comes when it is scored). A decided node's mark answers the velocity part of the goal test.
//! The marks depend on the policy only through its kind and level (`MarkKey`: the same
//! touchdown-velocity set and goal box in `(yd*, s)` on every section, the nodes differing by the
//! round-off of `s` only, far inside the 1e-9): the graph certifies one policy per key and shares
//! its marks with the others.
//!
//! **The reference** ([`witness_reference`]) tries every node of `i`'s grid inside `j`'s domain
//! box exactly, keeps the deepest (first in `(yd*, z*)` index order among equals), then refines on
//! an `m x m` grid over the cell around it.
//!
//! **The fast search** ([`witness`]) finds an edge exactly when the reference does, with a
//! witness at most [`DEPTH_TOLERANCE`] shallower than the reference's deepest node, while trying
//! few nodes: a depth-first branch and bound over rectangles of nodes. For a rectangle it bounds,
//! in closed form (interval arithmetic over the nodes' `yd*` and `z*`), the conditions of `D(j)`
//! that do not involve `y*` (speed, minimum height, energy), the travel band above, and the safety
//! depth (`depth_bound`: each of its terms at its best point, the candidate's touchdown range
//! included), and counts the velocity-feasible nodes (prefix sums). A rectangle that fails one of
//! them holds no node that passes [`try_node`] (it is *certified empty*); the others are split,
//! the more promising half first, down to single nodes, which are scored exactly; a rectangle is
//! dropped once the best node found is within the tolerance of its bound. The refinement is pruned
//! the same way. Every returned point passes both exact tests by construction.
//!
//! **What can be missed.** Exactly what the reference misses: an intersection whose `(yd*, z*)`
//! projection (where the centred candidate is free of the terrain) contains no node. A projection
//! that holds an axis-aligned rectangle of `2 w_yd / n` by `2 w_z / n` (twice the cell of `i`'s
//! grid, `w` the goal box's widths) holds a node, so such an intersection is never missed.

use std::cell::{Ref, RefCell};
use std::sync::Arc;

use hop_dynamics::{Apex, Interval, Real, Vector2};
use hop_regions::{EDGE_MARGIN, Model, Policy};

/// A point of `G_f(i) ∩ D(j)` and its depth inside `D(j)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Witness {
    /// The apex state, in both sets.
    pub state: Apex,
    /// `hop_regions::handover_safety` at `state` (depth in `D(j)` and clearance), in `(0, 0.5]`.
    pub depth: Real,
}

/// Grid sizes of the search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SearchGrid {
    /// Nodes per axis of the grid over a policy's goal box in `(yd*, z*)`.
    pub nodes: usize,
    /// Nodes per axis of the refinement in the cell around the best node (0: no refinement).
    pub refine: usize,
}

impl Default for SearchGrid {
    fn default() -> Self {
        Self {
            nodes: 64,
            refine: 5,
        }
    }
}

/// The work of one pair's search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PairWork {
    /// The closed-form bounds over all the pair's nodes rejected it before any node was tried.
    pub rejected_closed_form: bool,
    /// Candidate points scored exactly ([`try_node`] calls).
    pub exact_tests: usize,
    /// Rectangles of nodes (or refinement points) bounded in closed form.
    pub bounded: usize,
}

/// Slack of the closed-form bounds against round-off (they are compared with exact tests of
/// single points computed in another order).
const SLACK: Real = 1e-9;

/// Slack of the bound's liftoff point against the exact test's, in units of `EPSILON` times
/// `1 +` the largest position involved: the two are the same point computed in another order
/// (a clamp, a product and two sums each), a few units apart at most.
const LIFT_ULPS: Real = 256.0;

/// How much shallower than the deepest node of the grid the fast search's witness may be (before
/// the refinement): the depth has plateaus (where the landing term binds, every centred candidate
/// is as deep, up to round-off), on which the branch and bound stops at the first node found.
pub const DEPTH_TOLERANCE: Real = 1e-3;

/// A rectangle of grid nodes `[a0, a1) x [c0, c1)` (`a` indexes `yd*`, `c` indexes `z*`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Rect {
    a0: usize,
    a1: usize,
    c0: usize,
    c1: usize,
}

impl Rect {
    fn is_node(&self) -> bool {
        self.a1 - self.a0 == 1 && self.c1 - self.c0 == 1
    }

    /// The two halves along the longer side.
    fn split(&self) -> [Rect; 2] {
        if self.a1 - self.a0 >= self.c1 - self.c0 {
            let m = (self.a0 + self.a1) / 2;
            [Rect { a1: m, ..*self }, Rect { a0: m, ..*self }]
        } else {
            let m = (self.c0 + self.c1) / 2;
            [Rect { c1: m, ..*self }, Rect { c0: m, ..*self }]
        }
    }
}

/// The liftoff points `l` whose stance shift from `policy`'s section is free
/// (`Policy::goal_contains`: no piece higher than the policy's surface over the stretch from the
/// section to `l`, [`EDGE_MARGIN`] beyond it): from the end of the nearest higher piece left of
/// the section to the start of the nearest one right of it, each less the margin. The searches
/// compare with it grown by the round-off of a computed liftoff point only (`LIFT_ULPS`), far
/// below the margin.
fn free_liftoff(model: &Model, policy: &Policy) -> Interval {
    let section = policy.section();
    let (a, b) = (section.start, section.end);
    let z_v = policy.surface_height();
    let pieces = model.surface().pieces();
    // The first piece reaching past a: pieces from there on the right, before it on the left.
    let first = pieces.partition_point(|p| p.end <= a);
    let right = pieces[first..]
        .iter()
        .find(|p| p.height > z_v)
        .map_or(Real::INFINITY, |p| p.start);
    let left = pieces[..first]
        .iter()
        .rev()
        .find(|p| p.height > z_v)
        .map_or(Real::NEG_INFINITY, |p| p.end);
    if !(left <= a && b <= right) {
        // A higher piece over the section itself (not generated): no narrowing.
        return Interval::new(Real::NEG_INFINITY, Real::INFINITY);
    }
    Interval::new(left + EDGE_MARGIN, right - EDGE_MARGIN)
}

/// A node's velocity part of `G_f` not known yet (possibly feasible).
const UNKNOWN: u8 = 0;
/// A node whose liftoff velocity is infeasible.
const NO: u8 = 1;
/// A node whose liftoff velocity is feasible.
const YES: u8 = 2;

/// [`YES`] or [`NO`].
#[inline]
fn known(inside: bool) -> u8 {
    if inside { YES } else { NO }
}

/// The `(yd*, z*)` grid over a policy's goal box and which of its nodes have a feasible liftoff
/// velocity (`Policy::goal_velocity_contains`).
#[derive(Debug, Clone, PartialEq)]
pub struct GoalGrid {
    yd: Interval,
    z: Interval,
    n: usize,
    /// Node coordinates: `yd*` of column `a`, `z*` of row `c` (cell centres).
    yd_nodes: Vec<Real>,
    z_nodes: Vec<Real>,
    /// The liftoff points whose stance shift is free (`Policy`'s stance-shift test), grown by a
    /// margin: between the nearest pieces higher than the policy's surface on either side.
    free_liftoff: Interval,
    /// Prefix sums of the feasibility marks, `(n + 1) x (n + 1)`, row `a`, column `c` (shared by
    /// the policies of a [`MarkKey`]).
    prefix: Arc<[u32]>,
    /// The travel times `T(z*)` of the grid's rows, per target surface height (its bits).
    times: RefCell<Vec<(u64, Box<[Real]>)>>,
    /// `Policy::goal_velocity_contains` of each node once known ([`UNKNOWN`], [`NO`], [`YES`]):
    /// it depends on the node only, and the searches towards every target score the same nodes.
    /// The certification fills it where it decides (a cell or node whose margin exceeds its
    /// radius by far more than round-off); the rest is computed when first scored.
    velocity: RefCell<Vec<u8>>,
}

/// What the certified marks of a policy's grid depend on (bits): the grid size, the speed ranges,
/// the energy range, the minimum height and the gain and angle bounds. Policies with the same key
/// (the same kind and level on any section and height) have the same touchdown-velocity set and
/// the same goal box in `(yd*, s)`: their grids' nodes differ only by the round-off of
/// `s = sqrt(2 g (z* - z_v))`, far below the margin a certified mark keeps.
pub(crate) type MarkKey = [u64; 13];

/// The key of `policy`'s marks on an `n x n` grid.
pub(crate) fn mark_key(policy: &Policy, n: usize) -> MarkKey {
    let (v, o, e, u) = (
        policy.speed_in(),
        policy.speed_out(),
        policy.energy(),
        policy.controls(),
    );
    [
        n as u64,
        v.lo.to_bits(),
        v.hi.to_bits(),
        o.lo.to_bits(),
        o.hi.to_bits(),
        e.lo.to_bits(),
        e.hi.to_bits(),
        policy.min_height().to_bits(),
        u.k.lo.to_bits(),
        u.k.hi.to_bits(),
        u.theta.lo.to_bits(),
        u.theta.hi.to_bits(),
        u64::from(policy.goal_box().is_some()),
    ]
}

/// Certified marks and their prefix sums, shared by the grids of one [`MarkKey`].
#[derive(Debug, Clone)]
pub(crate) struct SharedMarks {
    marks: Arc<[u8]>,
    prefix: Arc<[u32]>,
}

impl SharedMarks {
    /// The certified marks of `policy`'s grid (`None` without a goal box).
    pub(crate) fn of(model: &Model, policy: &Policy, n: usize) -> Option<Self> {
        let grid = GoalGrid::new(model, policy, n)?;
        Some(Self {
            marks: grid.velocity.into_inner().into(),
            prefix: grid.prefix,
        })
    }
}

impl GoalGrid {
    /// The grid of `policy` with `n` nodes per axis, its marks certified by cells (see the module
    /// docs): every feasible node is marked, and so are the nodes that the margin does not decide
    /// (at the boundary of the feasible set, within 1e-9); `None` without a goal box.
    pub fn new(model: &Model, policy: &Policy, n: usize) -> Option<Self> {
        Self::with_marks(model, policy, n, true)
    }

    /// The grid of `policy` with the certified marks of a policy of the same [`MarkKey`].
    pub(crate) fn with_shared(
        model: &Model,
        policy: &Policy,
        n: usize,
        shared: &SharedMarks,
    ) -> Option<Self> {
        let mut grid = Self::bare(policy, n)?;
        grid.free_liftoff = free_liftoff(model, policy);
        grid.prefix = Arc::clone(&shared.prefix);
        grid.velocity = RefCell::new(shared.marks.to_vec());
        Some(grid)
    }

    /// The grid's nodes, no marks yet.
    fn bare(policy: &Policy, n: usize) -> Option<Self> {
        let n = n.max(2);
        let b = policy.goal_box()?;
        Some(Self {
            yd: b.yd,
            z: b.z,
            n,
            yd_nodes: (0..n)
                .map(|a| b.yd.lerp((a as Real + 0.5) / n as Real))
                .collect(),
            z_nodes: (0..n)
                .map(|c| b.z.lerp((c as Real + 0.5) / n as Real))
                .collect(),
            free_liftoff: Interval::new(Real::NEG_INFINITY, Real::INFINITY),
            prefix: Arc::from(Vec::new()),
            times: RefCell::new(Vec::new()),
            velocity: RefCell::new(Vec::new()),
        })
    }

    /// The same grid, every node tested exactly: exactly the feasible nodes are marked.
    pub fn exhaustive(model: &Model, policy: &Policy, n: usize) -> Option<Self> {
        Self::with_marks(model, policy, n, false)
    }

    fn with_marks(model: &Model, policy: &Policy, n: usize, certify: bool) -> Option<Self> {
        let mut grid = Self::bare(policy, n)?;
        grid.free_liftoff = free_liftoff(model, policy);
        let n = grid.n;
        let mut marks = vec![UNKNOWN; n * n];
        let all = Rect {
            a0: 0,
            a1: n,
            c0: 0,
            c1: n,
        };
        if certify {
            grid.certify(model, policy, all, &mut marks);
        } else {
            for a in 0..n {
                for c in 0..n {
                    marks[a * n + c] = known(grid.exact_mark(model, policy, a, c));
                }
            }
        }
        // prefix[a + 1][c + 1] = prefix[a][c + 1] + (marks of row a up to column c), row by row.
        let w = n + 1;
        let mut prefix = vec![0u32; w * w];
        for (a, row) in marks.chunks_exact(n).enumerate() {
            let (done, rest) = prefix.split_at_mut((a + 1) * w);
            let above = &done[a * w + 1..(a + 1) * w];
            let mut running = 0u32;
            for ((out, &up), &mark) in rest[1..w].iter_mut().zip(above).zip(row) {
                running += u32::from(mark != NO);
                *out = up + running;
            }
        }
        grid.prefix = prefix.into();
        grid.velocity = RefCell::new(marks);
        Some(grid)
    }

    fn exact_mark(&self, model: &Model, policy: &Policy, a: usize, c: usize) -> bool {
        let (yd, z) = self.node(a, c);
        policy.goal_velocity_contains(model, yd, z)
    }

    /// Marks the nodes of `rect` ([`NO`], [`YES`] or [`UNKNOWN`], possibly feasible): whole cells
    /// decided by the Lipschitz margin; a node that the margin does not decide is left
    /// [`UNKNOWN`] (the exact test of every node scored comes later, in [`try_node`]). A cell is
    /// decided only when its margin exceeds its half diagonal by `SLACK` (1e-9, a million times
    /// the round-off of the margin, of `Policy::goal_velocity_contains` and of the nodes' `s`
    /// between policies of one [`MarkKey`]), so the exact test gives the mark at each of its nodes.
    fn certify(&self, model: &Model, policy: &Policy, rect: Rect, marks: &mut [u8]) {
        let (yd, z) = self.hull(rect);
        let g = model.gravity();
        let drop_lo = z.lo - policy.surface_height();
        let out = policy.speed_out();
        let decided = if yd.hi < out.lo || yd.lo > out.hi {
            Some(false)
        } else if drop_lo > 0.0 {
            let s = Interval::new(
                (2.0 * g * drop_lo).sqrt(),
                (2.0 * g * (z.hi - policy.surface_height())).sqrt(),
            );
            let radius = 0.5 * yd.width().hypot(s.width());
            let slack = radius * (1.0 + SLACK) + SLACK;
            match policy.goal_velocity_margin(Vector2::new(yd.mid(), s.mid())) {
                None => Some(false),
                Some(m) if m < -slack => Some(false),
                Some(m) if m > slack && out.lo <= yd.lo && yd.hi <= out.hi => Some(true),
                Some(_) => None,
            }
        } else {
            None
        };
        let mark = match decided {
            Some(inside) => Some(known(inside)),
            None => rect.is_node().then_some(UNKNOWN),
        };
        match mark {
            Some(mark) => {
                for a in rect.a0..rect.a1 {
                    marks[a * self.n + rect.c0..a * self.n + rect.c1].fill(mark);
                }
            }
            None => {
                for half in rect.split() {
                    self.certify(model, policy, half, marks);
                }
            }
        }
    }

    /// `policy.goal_contains(model, x)` for `x` the candidate of node `(a, c)` (`x.yd`, `x.z` the
    /// node's), `policy` the grid's: the velocity part (`goal_velocity_contains`, which depends on
    /// the node only) remembered, the position part (`goal_position_contains`) computed.
    fn goal_contains_at(
        &self,
        model: &Model,
        policy: &Policy,
        a: usize,
        c: usize,
        x: &Apex,
    ) -> bool {
        let index = a * self.n + c;
        let known = self.velocity.borrow().get(index).copied();
        let velocity = match known {
            Some(YES) => true,
            Some(NO) => false,
            _ => {
                let inside = policy.goal_velocity_contains(model, x.yd, x.z);
                if let Some(v) = self.velocity.borrow_mut().get_mut(index) {
                    *v = self::known(inside);
                }
                inside
            }
        };
        velocity && policy.goal_position_contains(model, x)
    }

    /// Node `(a, c)`: the centre of cell `a` in `yd*` and cell `c` in `z*`.
    #[inline]
    fn node(&self, a: usize, c: usize) -> (Real, Real) {
        (self.yd_nodes[a], self.z_nodes[c])
    }

    /// The hull of the nodes of `rect` in `yd*` and `z*`.
    fn hull(&self, rect: Rect) -> (Interval, Interval) {
        let (yd_lo, z_lo) = self.node(rect.a0, rect.c0);
        let (yd_hi, z_hi) = self.node(rect.a1 - 1, rect.c1 - 1);
        (Interval::new(yd_lo, yd_hi), Interval::new(z_lo, z_hi))
    }

    /// The travel times `T(z*)` of the rows towards `bounds`' target surface (tabulated once
    /// per surface height, then borrowed).
    fn travel_times(&self, bounds: &Bounds) -> Ref<'_, [Real]> {
        let key = bounds.to_surface.to_bits();
        let known = self.times.borrow().iter().position(|(k, _)| *k == key);
        let index = known.unwrap_or_else(|| {
            let t = self
                .z_nodes
                .iter()
                .map(|&z| bounds.travel_time(z))
                .collect();
            let mut cache = self.times.borrow_mut();
            cache.push((key, t));
            cache.len() - 1
        });
        Ref::map(self.times.borrow(), |cache| &*cache[index].1)
    }

    /// `z*` of the first and the last row of `rect`.
    fn row_ends(&self, rect: Rect) -> [Real; 2] {
        [self.z_nodes[rect.c0], self.z_nodes[rect.c1 - 1]]
    }

    /// Grid spacing in `yd*` and `z*`.
    fn cell(&self) -> (Real, Real) {
        (
            self.yd.width() / self.n as Real,
            self.z.width() / self.n as Real,
        )
    }

    /// Number of velocity-feasible nodes in `rect`.
    #[inline(always)]
    fn count(&self, r: Rect) -> u32 {
        let w = self.n + 1;
        self.prefix[r.a1 * w + r.c1] + self.prefix[r.a0 * w + r.c0]
            - self.prefix[r.a0 * w + r.c1]
            - self.prefix[r.a1 * w + r.c0]
    }

    /// Whether node `(a, c)` is marked (possibly) velocity-feasible.
    pub fn is_marked(&self, a: usize, c: usize) -> bool {
        a < self.n
            && c < self.n
            && self.count(Rect {
                a0: a,
                a1: a + 1,
                c0: c,
                c1: c + 1,
            }) > 0
    }

    /// Number of marked nodes.
    pub fn feasible_count(&self) -> usize {
        self.prefix.last().map_or(0, |&c| c as usize)
    }

    /// Nodes per axis.
    pub fn nodes_per_axis(&self) -> usize {
        self.n
    }

    /// The node indices whose coordinate on an axis over `range` may lie in `want` (one node of
    /// slack on each side).
    fn index_range(&self, range: Interval, want: Interval) -> Option<(usize, usize)> {
        let n = self.n as Real;
        let w = range.width();
        if !(w > 0.0) {
            return want.contains(range.lo).then_some((0, self.n));
        }
        let lo = ((want.lo - range.lo) / w * n - 0.5).floor() - 1.0;
        let hi = ((want.hi - range.lo) / w * n - 0.5).ceil() + 2.0;
        let lo = lo.clamp(0.0, n) as usize;
        let hi = hi.clamp(0.0, n) as usize;
        (lo < hi).then_some((lo, hi))
    }
}

/// The candidate apex for `(yd*, z*)`, or `None` when the `y*` intervals do not meet.
fn candidate(model: &Model, from: &Policy, to: &Policy, yd: Real, z: Real) -> Option<Apex> {
    let g = model.gravity();
    let rise = z - from.surface_height();
    let fall = z - to.surface_height();
    if !(rise > 0.0 && fall >= 0.0) {
        return None;
    }
    let s = (2.0 * g * rise).sqrt();
    let t_d = (2.0 * fall / g).sqrt();
    let liftoff = from.liftoff_range()?;
    let section = to.section().span();
    // y* ranges allowed by each set.
    let from_i = Interval::new(liftoff.lo + yd * s / g, liftoff.hi + yd * s / g);
    let onto_j = Interval::new(section.lo - yd * t_d, section.hi - yd * t_d);
    let both = from_i.intersect(&onto_j)?;
    let centred = (section.mid() - yd * t_d).clamp(both.lo, both.hi);
    Some(Apex::new(centred, z, yd))
}

/// The score of one candidate point: the candidate at `(yd*, z*)` if it lies in both sets, with
/// its depth in `D(to)`. Every search path scores candidates here and nowhere else.
///
/// If the score changes, `depth_bound` must stay an upper bound of it (the fast search prunes
/// with that bound; the test against the reference catches a bound that is not one).
pub fn try_node(model: &Model, from: &Policy, to: &Policy, yd: Real, z: Real) -> Option<Witness> {
    let x = candidate(model, from, to, yd, z)?;
    (to.domain_contains(model, &x) && from.goal_contains(model, &x))
        .then(|| Witness {
            state: x,
            depth: hop_regions::handover_safety(model, from, to, &x),
        })
        .filter(|w| w.depth > 0.0)
}

/// [`try_node`] with the test `x in G_f(from)` given, for the candidates that can be at least
/// `floor` deep: `goal` must answer exactly `from.goal_contains(model, x)` (the fast search passes
/// one that remembers the velocity part per node, [`GoalGrid::goal_contains_at`]). Returns what
/// [`try_node`] returns when that is a witness at least `floor` deep, `None` otherwise (the
/// searches pass the depth a node must reach to count; `Real::NEG_INFINITY` gives [`try_node`]).
fn try_node_with(
    model: &Model,
    from: &Policy,
    to: &Policy,
    yd: Real,
    z: Real,
    floor: Real,
    mut goal: impl FnMut(&Apex) -> bool,
) -> Option<Witness> {
    let x = candidate(model, from, to, yd, z)?;
    // A witness on the boundary of D(to) (depth 0, e.g. the slice yd* = 0 where a forward goal
    // set meets a backward domain) has no volume around it: no safe hand-over, no edge.
    // The goal test first: it fails on about half of the candidates that pass the domain's, the
    // domain's on about one in six (the same answer in either order).
    if !(goal(&x) && to.domain_contains(model, &x)) {
        return None;
    }
    // Both arcs are free (the two tests checked them): the safety skips them, and its clearance
    // stops where it cannot matter; the value is `handover_safety`'s bit for bit.
    hop_regions::handover_safety_at_least(model, from, to, &x, floor)
        .map(|depth| Witness { state: x, depth })
        .filter(|w| w.depth > 0.0)
}

/// The closed-form part of a pair's search: the constants of the bounds.
#[derive(Debug, Clone, Copy)]
struct Bounds {
    g: Real,
    /// `0.5 / g`.
    inv_two_g: Real,
    from_surface: Real,
    to_surface: Real,
    /// `yd*` allowed by both sets (grown by the slack).
    speed: Interval,
    /// `h_min` of `j` (less the slack).
    min_height: Real,
    /// `j`'s energy range (grown by the slack).
    energy_near: Interval,
    /// The allowed travel `yd* T(z*)` (into which the candidate's touchdown is computed).
    band: Interval,
    /// The travel of a point whose liftoff's stance shift is free (within `band`), grown by the
    /// slack: a node outside it fails the goal test.
    band_near: Interval,
    /// The liftoff points of `liftoff` whose stance shift is free, grown by the slack.
    lifts_near: Interval,
    /// `i`'s liftoff range.
    liftoff: Interval,
    /// The middle of `j`'s section.
    section_mid: Real,
    span: Interval,
    /// The terms of the depth: speed in `R_V` (when it has a width), equivalent height in `R_E`,
    /// flight height, touchdown on the section, touchdown on the flat ground (over 4 sections).
    speed_term: Option<Tent>,
    energy_term: Tent,
    height_term: Tent,
    section_term: Tent,
    landing_term: Tent,
}

/// `min(x - lo, hi - x) / width` (`Interval::normalised_depth` with a given scale) and its
/// largest value over a range.
#[derive(Debug, Clone, Copy)]
struct Tent {
    lo: Real,
    hi: Real,
    mid: Real,
    scale: Real,
}

impl Tent {
    fn new(of: Interval, width: Real) -> Self {
        Self {
            lo: of.lo,
            hi: of.hi,
            mid: of.mid(),
            scale: if width > 0.0 { 1.0 / width } else { 1.0 },
        }
    }

    /// The value at `x` (`best_over(x, x)`, bit for bit).
    #[inline(always)]
    fn at(&self, x: Real) -> Real {
        min(x - self.lo, self.hi - x) * self.scale
    }

    /// The largest value over `[lo, hi]`: at the point of the range nearest the middle.
    #[inline]
    fn best_over(&self, lo: Real, hi: Real) -> Real {
        let x = max(lo, min(self.mid, hi));
        min(x - self.lo, self.hi - x) * self.scale
    }
}

/// `a.min(b)` for numbers that are not NaN.
#[inline]
fn min(a: Real, b: Real) -> Real {
    if a < b { a } else { b }
}

/// `a.max(b)` for numbers that are not NaN.
#[inline]
fn max(a: Real, b: Real) -> Real {
    if a > b { a } else { b }
}

impl Bounds {
    /// The constants for the pair `from -> to`; `free` holds every liftoff point of `from` whose
    /// stance shift is free ([`GoalGrid`]'s `free_liftoff`).
    fn new(model: &Model, from: &Policy, to: &Policy, free: Interval) -> Option<Self> {
        let liftoff = from.liftoff_range()?;
        let section = to.section();
        let span = section.span();
        let energy = to.energy();
        let near = |i: Interval| Interval::new(i.lo - SLACK, i.hi + SLACK);
        let band = Interval::new(span.lo - liftoff.hi, span.hi - liftoff.lo);
        // A point of the intersection lifts off at a point of `liftoff` whose stance shift is
        // free and lands on the section: its travel lies in this narrower band (a necessary
        // condition only: the candidate is still centred over the whole liftoff range).
        // Grown by the round-off of a computed liftoff point only (`LIFT_ULPS` of the positions
        // involved), not by `SLACK`: `free` ends `EDGE_MARGIN` = 1e-9 short of a higher piece,
        // where the liftoff range often ends, and the candidates clamped onto that end have
        // their stance shift blocked; grown by 1e-9 the bound let every one of them through to
        // the exact test (a third of the exact scores at 960 policies, all failing).
        let scale = 1.0
            + liftoff
                .lo
                .abs()
                .max(liftoff.hi.abs())
                .max(span.lo.abs())
                .max(span.hi.abs());
        let lift_slack = LIFT_ULPS * Real::EPSILON * scale;
        let lifts = Interval::new(
            liftoff.lo.max(free.lo) - lift_slack,
            liftoff.hi.min(free.hi) + lift_slack,
        );
        if !(lifts.lo <= lifts.hi) {
            return None;
        }
        let free_band = Interval::new(span.lo - lifts.hi, span.hi - lifts.lo);
        let speed_in = to.speed_in();
        let heights = Interval::new(to.min_height(), energy.hi.max(to.min_height()));
        Some(Self {
            g: model.gravity(),
            inv_two_g: 0.5 / model.gravity(),
            from_surface: from.surface_height(),
            to_surface: to.surface_height(),
            speed: near(speed_in.intersect(&from.speed_out())?),
            min_height: to.min_height() - SLACK,
            energy_near: near(energy),
            band,
            band_near: near(free_band),
            lifts_near: lifts,
            liftoff,
            section_mid: span.mid(),
            span,
            speed_term: (speed_in.width() > 0.0).then(|| Tent::new(speed_in, speed_in.width())),
            energy_term: Tent::new(energy, energy.width()),
            height_term: Tent::new(heights, heights.width()),
            section_term: Tent::new(span, span.width()),
            landing_term: Tent::new(section.ground, 4.0 * span.width()),
        })
    }

    /// The travel time `T(z*) = s / g + t_d` (increasing in `z*`).
    #[inline]
    fn travel_time(&self, z: Real) -> Real {
        let g = self.g;
        (2.0 * g * (z - self.from_surface).max(0.0)).sqrt() / g
            + (2.0 * (z - self.to_surface).max(0.0) / g).sqrt()
    }

    /// An upper bound of [`try_node`]'s depth over the points with `yd*` in `yd` and `z*` in `z`,
    /// or `None` when no such point passes it.
    fn depth_bound(&self, yd: Interval, z: Interval) -> Option<Real> {
        let times = (self.travel_time(z.lo), self.travel_time(z.hi));
        self.depth_bound_with(yd, z, times)
    }

    /// [`Bounds::depth_bound`] with the travel times at both ends of `z` given: each condition of
    /// [`try_node`] that does not involve the terrain, in interval arithmetic over the ranges, then
    /// [`depth_bound`].
    #[inline(always)]
    fn depth_bound_with(&self, yd: Interval, z: Interval, times: (Real, Real)) -> Option<Real> {
        // yd* in both speed ranges.
        let (v_lo, v_hi) = (max(yd.lo, self.speed.lo), min(yd.hi, self.speed.hi));
        if !(v_lo <= v_hi) || !(z.hi - self.from_surface > 0.0) {
            return None;
        }
        // Flight height above j's surface at least h_min.
        let (h_lo, h_hi) = (z.lo - self.to_surface, z.hi - self.to_surface);
        if h_hi < self.min_height {
            return None;
        }
        // Equivalent height h + yd*^2 / 2g in R_E.
        let (sq_lo, sq_hi) = if yd.lo <= 0.0 && yd.hi >= 0.0 {
            (0.0, max(yd.lo * yd.lo, yd.hi * yd.hi))
        } else {
            let (a, b) = (yd.lo * yd.lo, yd.hi * yd.hi);
            (min(a, b), max(a, b))
        };
        let inv_two_g = self.inv_two_g;
        let (e_lo, e_hi) = (h_lo + sq_lo * inv_two_g, h_hi + sq_hi * inv_two_g);
        if e_hi < self.energy_near.lo || e_lo > self.energy_near.hi {
            return None;
        }
        // The travel yd* T(z*) in the band.
        let (t0, t1) = times;
        let (a, b, c, d) = (yd.lo * t0, yd.lo * t1, yd.hi * t0, yd.hi * t1);
        let p_lo = min(min(a, b), min(c, d));
        let p_hi = max(max(a, b), max(c, d));
        if p_hi < self.band_near.lo || p_lo > self.band_near.hi {
            return None;
        }
        let touchdown = (self.touchdown(p_lo), self.touchdown(p_hi));
        // The candidate lifts off at its touchdown less its travel (the touchdown is
        // nondecreasing in the travel): a stance shift that is free needs a liftoff in `lifts`.
        if touchdown.1 - p_lo < self.lifts_near.lo || touchdown.0 - p_hi > self.lifts_near.hi {
            return None;
        }
        depth_bound(self, (v_lo, v_hi), (h_lo, h_hi), (e_lo, e_hi), touchdown)
    }

    /// [`Bounds::depth_bound_with`] of the single point `(yd, z)` with travel time `t`, bit for
    /// bit: each interval is a point, so the four travel products, the two squares and the two
    /// touchdowns are one each, and each tent's best point is the point itself
    /// (`max(v, min(mid, v)) = v`).
    #[inline(always)]
    fn depth_bound_point(&self, yd: Real, z: Real, t: Real) -> Option<Real> {
        let (v_lo, v_hi) = (max(yd, self.speed.lo), min(yd, self.speed.hi));
        if !(v_lo <= v_hi) || !(z - self.from_surface > 0.0) {
            return None;
        }
        let h = z - self.to_surface;
        if h < self.min_height {
            return None;
        }
        // `yd * yd` is `+0` at `yd = 0`, as the interval form's `0.0`.
        let e = h + yd * yd * self.inv_two_g;
        if e < self.energy_near.lo || e > self.energy_near.hi {
            return None;
        }
        let p = yd * t;
        if p < self.band_near.lo || p > self.band_near.hi {
            return None;
        }
        let touchdown = self.touchdown(p);
        let lift = touchdown - p;
        if lift < self.lifts_near.lo || lift > self.lifts_near.hi {
            return None;
        }
        let mut bound = min(0.5, self.landing_term.at(touchdown));
        bound = min(bound, self.section_term.at(touchdown));
        bound = min(bound, self.energy_term.at(e));
        bound = min(bound, self.height_term.at(h));
        if let Some(t) = &self.speed_term {
            bound = min(bound, t.at(v_lo));
        }
        let bound = bound + SLACK;
        (bound > 0.0).then_some(bound)
    }

    /// The candidate's touchdown point for the travel `p = yd* T(z*)` (clamped into the band):
    /// the section's middle clamped into `[max(lift_lo + p, a), min(lift_hi + p, b)]`,
    /// nondecreasing in `p`.
    #[inline]
    fn touchdown(&self, p: Real) -> Real {
        let p = max(self.band.lo, min(p, self.band.hi));
        let lo = max(self.liftoff.lo + p, self.span.lo);
        let hi = min(self.liftoff.hi + p, self.span.hi);
        let (lo, hi) = (min(lo, hi), max(lo, hi));
        max(lo, min(self.section_mid, hi))
    }
}

/// An upper bound of [`try_node`]'s depth, `Policy::safety_depth`, over the candidates whose
/// speed, flight height, equivalent height above `j`'s surface and touchdown point lie in the
/// given ranges `(lo, hi)`: each term of the depth (a tent over its interval: speed in `R_V`,
/// equivalent height in `R_E`, flight height, touchdown on the section, touchdown on the flat
/// ground) at its best point of the range, the smallest of them, plus a round-off slack; `None`
/// when it is not positive.
#[inline(always)]
fn depth_bound(
    b: &Bounds,
    speed: (Real, Real),
    height: (Real, Real),
    equivalent: (Real, Real),
    touchdown: (Real, Real),
) -> Option<Real> {
    let mut bound = min(0.5, b.landing_term.best_over(touchdown.0, touchdown.1));
    bound = min(bound, b.section_term.best_over(touchdown.0, touchdown.1));
    bound = min(bound, b.energy_term.best_over(equivalent.0, equivalent.1));
    bound = min(bound, b.height_term.best_over(height.0, height.1));
    if let Some(t) = &b.speed_term {
        bound = min(bound, t.best_over(speed.0, speed.1));
    }
    let bound = bound + SLACK;
    (bound > 0.0).then_some(bound)
}

/// A rectangle waiting in the branch and bound, with its bound.
#[derive(Debug, Clone, Copy)]
struct Pending {
    bound: Real,
    rect: Rect,
    /// Every node of `rect` is marked (its halves need no count).
    full: bool,
}

/// `(w, index)` beats `best`: deeper, or as deep and earlier in index order.
fn beats(w: &Witness, index: usize, best: &Option<(Witness, usize)>) -> bool {
    best.is_none_or(|(b, i)| w.depth > b.depth || (w.depth == b.depth && index < i))
}

/// Searches `G_f(from) ∩ D(to)` for its deepest point in `D(to)` on `from`'s grid, then refines;
/// `None` when none was found. Returns what the reference returns ([`witness_reference`]).
pub fn witness(
    model: &Model,
    from: &Policy,
    to: &Policy,
    grid: &GoalGrid,
    options: &SearchGrid,
    work: &mut PairWork,
) -> Option<Witness> {
    witness_with(
        model,
        from,
        to,
        grid,
        options,
        work,
        &mut Scratch::default(),
    )
}

/// The buffers of the fast search, reused from pair to pair (no allocation per pair).
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    stack: Vec<Pending>,
    candidates: Vec<(Real, usize, Real, Real)>,
}

/// [`witness`] with its buffers given.
pub(crate) fn witness_with(
    model: &Model,
    from: &Policy,
    to: &Policy,
    grid: &GoalGrid,
    options: &SearchGrid,
    work: &mut PairWork,
    scratch: &mut Scratch,
) -> Option<Witness> {
    let bounds = to
        .domain_box()
        .and_then(|_| Bounds::new(model, from, to, grid.free_liftoff));
    let top = bounds
        .as_ref()
        .and_then(|bounds| top_rect(grid, bounds, to, work));
    let (Some(bounds), Some(top)) = (bounds, top) else {
        work.rejected_closed_form = true;
        return None;
    };
    let times = grid.travel_times(&bounds);
    let (found, _) = branch_and_bound(model, from, to, grid, &bounds, &times, top, work, scratch)?;
    // The refinement: the same candidates as the reference, the hopeless ones skipped (all of
    // them when the bound over the refined cell promises nothing deeper).
    let (d_yd, d_z) = grid.cell();
    let (yd0, z0) = (found.state.yd, found.state.z);
    work.bounded += 1;
    let cell = bounds.depth_bound(
        Interval::new(yd0 - 0.5 * d_yd, yd0 + 0.5 * d_yd),
        Interval::new(z0 - 0.5 * d_z, z0 + 0.5 * d_z),
    );
    if options.refine == 0 || cell.is_none_or(|b| b <= found.depth + DEPTH_TOLERANCE) {
        return Some(found);
    }
    // The refinement's candidates, the reference's (`refinement`) in its order: columns of one
    // yd*, rows of one z*. Up to `REFINE_ROWS` rows, each row's z* and travel time are computed
    // once (the candidates of a column share them) and a column whose bound promises nothing
    // deeper is skipped whole (the bound over a range is at least the bound at each point).
    let m = options.refine;
    let tabulated = m <= REFINE_ROWS;
    let (mut row_z, mut row_times) = ([0.0; REFINE_ROWS], [0.0; REFINE_ROWS]);
    if tabulated {
        for c in 0..m {
            row_z[c] = refinement_z(&found, d_z, m, c);
            row_times[c] = bounds.travel_time(row_z[c]);
        }
    }
    let promising = |bound: Option<Real>| bound.filter(|&b| b > found.depth + DEPTH_TOLERANCE);
    let candidates = &mut scratch.candidates;
    candidates.clear();
    for a in 0..m {
        let yd = refinement_yd(&found, d_yd, m, a);
        if tabulated {
            work.bounded += 1;
            let column = bounds.depth_bound_with(
                Interval::new(yd, yd),
                Interval::new(row_z[0], row_z[m - 1]),
                (row_times[0], row_times[m - 1]),
            );
            if promising(column).is_none() {
                continue;
            }
        }
        for c in 0..m {
            let (z, t) = if tabulated {
                (row_z[c], row_times[c])
            } else {
                let z = refinement_z(&found, d_z, m, c);
                (z, bounds.travel_time(z))
            };
            work.bounded += 1;
            if let Some(bound) = promising(bounds.depth_bound_point(yd, z, t)) {
                candidates.push((bound, a * m + c, yd, z));
            }
        }
    }
    candidates.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let mut top: Option<(Witness, usize)> = None;
    for &(bound, index, yd, z) in candidates.iter() {
        if top.is_some_and(|(t, _)| bound <= t.depth + DEPTH_TOLERANCE) {
            break;
        }
        work.exact_tests += 1;
        // Only a point deeper than `found` and beating `top` counts.
        let floor = top.map_or(found.depth, |(t, _)| t.depth.max(found.depth));
        let goal = |x: &Apex| from.goal_contains(model, x);
        if let Some(w) = try_node_with(model, from, to, yd, z, floor, goal) {
            if w.depth > found.depth && beats(&w, index, &top) {
                top = Some((w, index));
            }
        }
    }
    Some(top.map_or(found, |(w, _)| w))
}

/// The rectangle of `grid`'s nodes near `to`'s domain box (and its speed range) with its bound,
/// `None` when the bound excludes it (one rectangle bounded). The rows' travel times at its ends
/// are computed directly: the table of every row's comes only once this passes (`travel_time`
/// is a function: the table holds the same bits).
fn top_rect(grid: &GoalGrid, bounds: &Bounds, to: &Policy, work: &mut PairWork) -> Option<Pending> {
    let domain_box = to.domain_box()?;
    let (a0, a1) = grid.index_range(grid.yd, domain_box.yd.intersect(&bounds.speed)?)?;
    let (c0, c1) = grid.index_range(grid.z, domain_box.z)?;
    let rect = Rect { a0, a1, c0, c1 };
    work.bounded += 1;
    let ends = grid.row_ends(rect).map(|z| bounds.travel_time(z));
    let (bound, full) = rect_bound_with(grid, bounds, ends, rect, false)?;
    Some(Pending { bound, rect, full })
}

/// The branch and bound over the nodes of `from`'s grid in the rectangle `top` (those near
/// `to`'s domain box), `times` the rows' travel times: the best node (deepest, then first in
/// index order) and its index, `None` when no node passes [`try_node`]. Depth first, the more
/// promising half first; a rectangle is dropped when its bound is within the tolerance of the
/// best node found so far. A function of its own: inlined into [`witness_with`], the loop
/// compiled to more instructions.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn branch_and_bound(
    model: &Model,
    from: &Policy,
    to: &Policy,
    grid: &GoalGrid,
    bounds: &Bounds,
    times: &[Real],
    top: Pending,
    work: &mut PairWork,
    scratch: &mut Scratch,
) -> Option<(Witness, usize)> {
    let domain_box = to.domain_box()?;
    let stack = &mut scratch.stack;
    stack.clear();
    stack.push(top);
    let mut best: Option<(Witness, usize)> = None;
    // A rectangle whose bound is at most this holds nothing that counts: `best`'s depth plus
    // the tolerance (none while there is no best).
    let mut cut = Real::NEG_INFINITY;
    while let Some(Pending { bound, rect, full }) = stack.pop() {
        if bound <= cut {
            continue;
        }
        if rect.is_node() {
            let (yd, z) = grid.node(rect.a0, rect.c0);
            // The reference's nodes: those inside the domain box.
            if !(domain_box.yd.contains(yd) && domain_box.z.contains(z)) {
                continue;
            }
            work.exact_tests += 1;
            let (a, c) = (rect.a0, rect.c0);
            let goal = |x: &Apex| grid.goal_contains_at(model, from, a, c, x);
            // A node below the best's depth cannot beat it (`beats`).
            let floor = best.map_or(Real::NEG_INFINITY, |(b, _)| b.depth);
            if let Some(w) = try_node_with(model, from, to, yd, z, floor, goal) {
                let index = a * grid.n + c;
                if beats(&w, index, &best) {
                    best = Some((w, index));
                    cut = w.depth + DEPTH_TOLERANCE;
                }
            }
            continue;
        }
        let [h0, h1] = rect.split();
        work.bounded += 2;
        let pending = |half: Rect, (bound, full): (Real, bool)| Pending {
            bound,
            rect: half,
            full,
        };
        let first = rect_bound_full(grid, bounds, times, h0, full).map(|b| pending(h0, b));
        let second = rect_bound_full(grid, bounds, times, h1, full).map(|b| pending(h1, b));
        match (first, second) {
            (Some(x), Some(y)) if x.bound > y.bound => {
                stack.push(y);
                stack.push(x);
            }
            (Some(x), Some(y)) => {
                stack.push(x);
                stack.push(y);
            }
            (Some(x), None) | (None, Some(x)) => stack.push(x),
            (None, None) => {}
        }
    }
    best
}

/// The bound of a rectangle, `None` when it holds no velocity-feasible node or the closed forms
/// exclude it, and whether every node of `rect` is marked (`full` says so already: a half of a
/// full rectangle is full, no count needed).
#[inline(always)]
fn rect_bound_full(
    grid: &GoalGrid,
    bounds: &Bounds,
    times: &[Real],
    rect: Rect,
    full: bool,
) -> Option<(Real, bool)> {
    let ends = [times[rect.c0], times[rect.c1 - 1]];
    rect_bound_with(grid, bounds, ends, rect, full)
}

/// [`rect_bound_full`] with the travel times of `rect`'s first and last rows given.
#[inline(always)]
fn rect_bound_with(
    grid: &GoalGrid,
    bounds: &Bounds,
    ends: [Real; 2],
    rect: Rect,
    full: bool,
) -> Option<(Real, bool)> {
    let full = full || {
        let count = grid.count(rect) as usize;
        if count == 0 {
            return None;
        }
        count == (rect.a1 - rect.a0) * (rect.c1 - rect.c0)
    };
    if rect.is_node() {
        let (yd, z) = grid.node(rect.a0, rect.c0);
        return bounds
            .depth_bound_point(yd, z, ends[0])
            .map(|bound| (bound, full));
    }
    let (yd, z) = grid.hull(rect);
    bounds
        .depth_bound_with(yd, z, (ends[0], ends[1]))
        .map(|bound| (bound, full))
}

/// The refinement's candidates around `found`: an `m x m` grid over the grid cell centred on it.
fn refinement(
    grid: &GoalGrid,
    found: &Witness,
    options: &SearchGrid,
) -> impl Iterator<Item = (Real, Real)> {
    let m = options.refine;
    let (d_yd, d_z) = grid.cell();
    let found = *found;
    (0..m).flat_map(move |a| {
        let yd = refinement_yd(&found, d_yd, m, a);
        (0..m).map(move |c| (yd, refinement_z(&found, d_z, m, c)))
    })
}

/// The most refinement rows whose travel times the fast search tabulates on the stack.
const REFINE_ROWS: usize = 16;

/// `yd*` of refinement column `a` of `m` around `found` (grid spacing `d_yd`).
#[inline]
fn refinement_yd(found: &Witness, d_yd: Real, m: usize, a: usize) -> Real {
    found.state.yd + d_yd * ((a as Real + 0.5) / m as Real - 0.5)
}

/// `z*` of refinement row `c` of `m` around `found` (grid spacing `d_z`).
#[inline]
fn refinement_z(found: &Witness, d_z: Real, m: usize, c: usize) -> Real {
    found.state.z + d_z * ((c as Real + 0.5) / m as Real - 0.5)
}

/// The exhaustive reference: every node of `from`'s grid inside `to`'s domain box scored by
/// [`try_node`], the deepest kept (the first in index order among equals), then refined over all
/// the refinement's candidates. `grid` may be either kind of [`GoalGrid`] (only its nodes are used).
pub fn witness_reference(
    model: &Model,
    from: &Policy,
    to: &Policy,
    grid: &GoalGrid,
    options: &SearchGrid,
) -> Option<Witness> {
    let domain_box = to.domain_box()?;
    let mut best: Option<Witness> = None;
    for a in 0..grid.n {
        for c in 0..grid.n {
            let (yd, z) = grid.node(a, c);
            if !(domain_box.yd.contains(yd) && domain_box.z.contains(z)) {
                continue;
            }
            if let Some(w) = try_node(model, from, to, yd, z) {
                if best.is_none_or(|b| w.depth > b.depth) {
                    best = Some(w);
                }
            }
        }
    }
    let found = best?;
    let mut best = found;
    for (yd, z) in refinement(grid, &found, options) {
        if let Some(w) = try_node(model, from, to, yd, z) {
            if w.depth > best.depth {
                best = w;
            }
        }
    }
    Some(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use hop_dynamics::Params;
    use hop_regions::{GenerationParams, generate};

    /// The point form of the rectangle bound is the interval form at a point, bit for bit (the
    /// search's order, so its witnesses, depend on every bit of the bounds), over random points
    /// of the target's domain box (and around it) for pairs of the paper terrain's policies.
    #[test]
    fn point_bound_is_the_interval_bound_at_a_point() {
        use rand::{Rng, SeedableRng};
        let model = Model::new(Params::default(), &hop_fixtures::paper_terrain());
        let policies = generate(&model, &GenerationParams::paper_envelope())
            .unwrap()
            .policies;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let (mut compared, mut some) = (0, 0);
        for _ in 0..400 {
            // Targets a few sections ahead or behind (the policies are in section order), where
            // most pairs have points in both sets.
            let i = rng.random_range(0..policies.len());
            let j = (i + rng.random_range(0..192)).saturating_sub(96);
            let (from, to) = (&policies[i], &policies[j.min(policies.len() - 1)]);
            // The points the search bounds: in `to`'s domain box (and a little around it).
            let (Some(b), Some(grid)) = (to.domain_box(), GoalGrid::new(&model, from, 8)) else {
                continue;
            };
            let Some(bounds) = Bounds::new(&model, from, to, grid.free_liftoff) else {
                continue;
            };
            for _ in 0..200 {
                let yd = b.yd.lerp(rng.random_range(-0.2..1.2));
                let z = b.z.lerp(rng.random_range(-0.2..1.2));
                let t = bounds.travel_time(z);
                let point = bounds.depth_bound_point(yd, z, t);
                let interval =
                    bounds.depth_bound_with(Interval::new(yd, yd), Interval::new(z, z), (t, t));
                assert_eq!(
                    point.map(Real::to_bits),
                    interval.map(Real::to_bits),
                    "{} -> {} at yd* {yd} z* {z}",
                    from.name(),
                    to.name()
                );
                compared += 1;
                some += usize::from(point.is_some());
            }
        }
        assert!(
            compared > 20_000 && some > 1_000,
            "{compared} compared, {some} bounded"
        );
    }

    /// The marks certified on one policy of a key, given to every policy of the key, hold each
    /// one's feasible nodes (none marked `NO` is feasible) and decide only what its exact test
    /// says (a `YES` node is feasible), on the paper terrain with both envelopes.
    #[test]
    fn shared_marks_are_sound_for_every_policy_of_their_key() {
        let model = Model::new(Params::default(), &hop_fixtures::paper_terrain());
        let n = 32;
        for params in [
            GenerationParams::default(),
            GenerationParams::paper_envelope(),
        ] {
            let policies = generate(&model, &params).unwrap().policies;
            let mut shared: Vec<(MarkKey, SharedMarks)> = Vec::new();
            let (mut grids, mut decided) = (0, 0);
            for p in &policies {
                let key = mark_key(p, n);
                if !shared.iter().any(|(k, _)| *k == key) {
                    if let Some(m) = SharedMarks::of(&model, p, n) {
                        shared.push((key, m));
                    }
                }
                let Some((_, marks)) = shared.iter().find(|(k, _)| *k == key) else {
                    assert!(p.goal_box().is_none());
                    continue;
                };
                let grid = GoalGrid::with_shared(&model, p, n, marks).unwrap();
                grids += 1;
                for a in 0..n {
                    for c in 0..n {
                        let (yd, z) = grid.node(a, c);
                        let exact = p.goal_velocity_contains(&model, yd, z);
                        let mark = marks.marks[a * n + c];
                        assert!(mark != NO || !exact, "{} node {a} {c}", p.name());
                        assert!(mark != YES || exact, "{} node {a} {c}", p.name());
                        assert_eq!(grid.is_marked(a, c), mark != NO);
                        decided += usize::from(mark != UNKNOWN);
                    }
                }
            }
            assert!(
                shared.len() < grids / 10,
                "{} keys for {grids} grids",
                shared.len()
            );
            assert!(decided > grids * n * n * 9 / 10, "{decided} decided");
        }
    }
}
