//! The search for a witness of `G_f(i) ∩ D(j)`.
//!
//! A point of the intersection is an apex `X* = (y*, z*, yd*)` reached by `i` and falling onto
//! `j`'s section. For a given `(yd*, z*)` the two sets constrain `y*` to intervals in closed form:
//! with `s = sqrt(2 g (z* - z_v,i))` and `t_d = sqrt(2 (z* - z_v,j) / g)`,
//! ```text
//! y_lo = y* - yd* s / g           in the liftoff range of i   [b_i + dy_lo, a_i + dy_hi]
//! y_td = y* + yd* t_d             on j's section              [a_j, b_j]
//! ```
//! Each policy `i` first lists the nodes of a grid over its goal box in `(yd*, z*)` whose liftoff
//! velocity is feasible from all of `D(i)` ([`GoalNodes`], the part of `G_f` that does not depend
//! on `y*`). For a pair, the search takes each node inside `j`'s speed and height ranges, the `y*`
//! that centres the touchdown on `j` (clamped into both intervals), keeps the candidates passing
//! both exact tests and returns the safest (`hop_regions::handover_safety`: the landing's depth and
//! the flight's clearance to the terrain), refined on a finer grid around it.
//! Every returned point is exact by construction; a pair whose intersection falls between the
//! nodes can be missed (an edge lost costs coverage, never soundness).

use hop_dynamics::{Apex, Interval, Real};
use hop_regions::{Model, Policy};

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
    /// Nodes per axis of the refinement in the cell around the best node.
    pub refine: usize,
    /// Nodes per axis of the scan of a pair's shared box, when no node of the goal grid hits.
    pub pair: usize,
}

impl Default for SearchGrid {
    fn default() -> Self {
        Self {
            nodes: 24,
            refine: 5,
            pair: 12,
        }
    }
}

/// The `(yd*, z*)` grid nodes of a policy's goal box whose liftoff velocity is feasible.
#[derive(Debug, Clone, PartialEq)]
pub struct GoalNodes {
    nodes: Vec<(Real, Real)>,
    /// Grid spacing in `yd*` and `z*`.
    cell: (Real, Real),
}

impl GoalNodes {
    /// Lists the feasible nodes of an `n x n` grid (cell centres) over the part of `policy`'s goal
    /// box where a first `n x n` scan found feasible velocities, grown by one scan cell.
    pub fn new(model: &Model, policy: &Policy, n: usize) -> Self {
        let n = n.max(2);
        let empty = Self {
            nodes: Vec::new(),
            cell: (0.0, 0.0),
        };
        let Some(b) = policy.goal_box() else {
            return empty;
        };
        let scan = Self::scan(model, policy, b.yd, b.z, n);
        let Some((yd, z)) = scan.extent() else {
            return empty;
        };
        let grow = |i: Interval, d: Real, whole: Interval| {
            Interval::new(i.lo - d, i.hi + d)
                .intersect(&whole)
                .unwrap_or(i)
        };
        Self::scan(
            model,
            policy,
            grow(yd, scan.cell.0, b.yd),
            grow(z, scan.cell.1, b.z),
            n,
        )
    }

    fn scan(
        model: &Model,
        policy: &Policy,
        yd_range: Interval,
        z_range: Interval,
        n: usize,
    ) -> Self {
        let mut nodes = Vec::new();
        for a in 0..n {
            let yd = yd_range.lerp((a as Real + 0.5) / n as Real);
            for c in 0..n {
                let z = z_range.lerp((c as Real + 0.5) / n as Real);
                if policy.goal_velocity_contains(model, yd, z) {
                    nodes.push((yd, z));
                }
            }
        }
        Self {
            nodes,
            cell: (yd_range.width() / n as Real, z_range.width() / n as Real),
        }
    }

    fn extent(&self) -> Option<(Interval, Interval)> {
        let first = self.nodes.first()?;
        let init = (
            Interval::new(first.0, first.0),
            Interval::new(first.1, first.1),
        );
        Some(self.nodes.iter().fold(init, |(a, b), &(yd, z)| {
            (a.hull(&Interval::new(yd, yd)), b.hull(&Interval::new(z, z)))
        }))
    }

    /// Number of feasible nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// `true` when no node is feasible.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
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

/// The candidate at `(yd*, z*)` if it lies in both sets, with its depth in `D(to)`.
fn try_node(model: &Model, from: &Policy, to: &Policy, yd: Real, z: Real) -> Option<Witness> {
    let x = candidate(model, from, to, yd, z)?;
    // A witness on the boundary of D(to) (depth 0, e.g. the slice yd* = 0 where a forward goal
    // set meets a backward domain) has no volume around it: no safe hand-over, no edge.
    (to.domain_contains(model, &x) && from.goal_contains(model, &x))
        .then(|| Witness {
            state: x,
            depth: hop_regions::handover_safety(model, from, to, &x),
        })
        .filter(|w| w.depth > 0.0)
}

/// Searches `G_f(from) ∩ D(to)` for its deepest point in `D(to)`; `None` when none was found.
/// `nodes` are `from`'s [`GoalNodes`].
pub fn witness(
    model: &Model,
    from: &Policy,
    to: &Policy,
    nodes: &GoalNodes,
    grid: &SearchGrid,
) -> Option<Witness> {
    let domain_box = to.domain_box()?;
    let speed = to.speed_in();
    let mut best: Option<Witness> = None;
    for &(yd, z) in &nodes.nodes {
        if !(speed.contains(yd) && domain_box.z.contains(z)) {
            continue;
        }
        if let Some(w) = try_node(model, from, to, yd, z) {
            if best.is_none_or(|b| w.depth > b.depth) {
                best = Some(w);
            }
        }
    }
    let found = best.or_else(|| {
        // No node of i fell in the intersection: scan the shared box itself.
        let area = from.goal_box()?.intersect(&domain_box)?;
        let m = grid.pair;
        let mut best: Option<Witness> = None;
        for a in 0..m {
            let yd = area.yd.lerp((a as Real + 0.5) / m as Real);
            for c in 0..m {
                let z = area.z.lerp((c as Real + 0.5) / m as Real);
                if let Some(w) = try_node(model, from, to, yd, z) {
                    if best.is_none_or(|b| w.depth > b.depth) {
                        best = Some(w);
                    }
                }
            }
        }
        best
    })?;
    // Refine on a finer grid over the cell around the best node.
    let m = grid.refine.max(2);
    let (d_yd, d_z) = nodes.cell;
    let mut best = found;
    for a in 0..m {
        let yd = found.state.yd + d_yd * ((a as Real + 0.5) / m as Real - 0.5);
        for c in 0..m {
            let z = found.state.z + d_z * ((c as Real + 0.5) / m as Real - 0.5);
            if let Some(w) = try_node(model, from, to, yd, z) {
                if w.depth > best.depth {
                    best = w;
                }
            }
        }
    }
    Some(best)
}
