//! Incremental repair of the policies and the prepares graph after a map change.
//!
//! A policy is a function of its specification (section, kind, level, generation parameters) and
//! of the terrain it reads. Its exact tests read the terrain only along
//! - the descent of its domain: from an apex in its domain box to a touchdown on `[a, b]`;
//! - the ascent of its goal set and the stance shift: from the liftoff range `[b + dy_lo, a + dy_hi]`
//!   to an apex at most `d_G = max|yd*| max(1, k_hi) min|v| / g` away ([`reach`]);
//!
//! and there only pieces higher than its own surface matter (every free-space test compares the
//! arc with heights above the section's virtual surface). So after a change, with `(span, h_max)`
//! the stretches where the terrain differs and the higher of the old and new heights there:
//! ```text
//! regenerate p  <=>  p's section is new (span, height or flat ground changed)
//!                    or some changed span meets p's reach with h_max > p's ground height
//! ```
//! where a leaving policy that has no goal under `shift_sign: Needed` (its travel-signed shift
//! meets a wall ahead, and so did either sign) counts with the reach of its either-sign version,
//! since whether generation widens it reads there (the shift range of a policy depends on the
//! heights of the sections around it). Policies are made by the very code
//! [`hop_regions::generate`] uses ([`GenerationParams::policy`]).
//! Every other policy is kept (renumbered into the new table).
//!
//! An edge depends only on the model, its two policies and the options; its search reads, of the
//! source, the goal side (goal box, liftoff range, outgoing speeds, touchdown velocities,
//! controls), of the target the domain side (domain box, speeds, energy, minimum height,
//! touchdown range, and the flat ground for the landing depth), and of the terrain only the
//! flights it scores: every candidate lifts off in the source's liftoff range and touches down
//! on the target's section, the flight between is monotone in `y`, and the clearance counts only
//! up to [`CLEARANCE_SCALE`]. So an old edge (or the absence of one) stands when
//! - the source's goal side is bit for bit the old one (kept, or regenerated to the same),
//! - the target's domain side is the old one and its flat ground did not move within two
//!   section lengths ("reground"),
//! - no changed stretch higher than the lower of the two sections lies within
//!   [`CLEARANCE_SCALE`] of the hull of the source's section and liftoff range and the target's
//!   section;
//!
//! and every other pair is searched again ([`hop_graph::edges_between`]). The result equals a
//! construction from scratch on the new map, edge for edge (tested).

use std::collections::HashMap;
use std::time::{Duration, Instant};

use hop_dynamics::{Interval, Real};
use hop_graph::{Edge, GraphOptions, GraphStats, PreparesGraph, edges_between_with_stats};
use hop_regions::{
    CLEARANCE_SCALE, Generated, GenerationParams, Kind, Model, Policy, Section, sections,
};
use hop_terrain::Terrain;

use crate::map::differences;
use crate::{Error, Result};

/// Widening of every reach interval, m (round-off of the arc end points).
const REACH_MARGIN: Real = 1e-6;

/// The policies and graph over one map.
#[derive(Debug, Clone)]
pub struct Network {
    /// The planner's model of this map.
    pub model: Model,
    /// The sections and policies.
    pub generated: Generated,
    /// The prepares graph.
    pub graph: PreparesGraph,
}

impl Network {
    /// Generates the policies and builds the graph from scratch.
    pub fn build(model: Model, params: &GenerationParams, options: &GraphOptions) -> Result<Self> {
        let generated = hop_regions::generate(&model, params)?;
        let graph = hop_graph::build(&model, &generated.policies, options, &|| {});
        Ok(Self {
            model,
            generated,
            graph,
        })
    }
}

/// What one repair did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RepairStats {
    /// Stretches where the terrain differs.
    pub changed_spans: usize,
    /// Policies generated again.
    pub regenerated: usize,
    /// Regenerated policies whose regions came out bit for bit as before (their edges are kept
    /// where the terrain the pair's search reads did not change).
    pub identical: usize,
    /// Policies with the old regions whose flat ground changed near them (their incoming edges
    /// are searched again).
    pub reground: usize,
    /// Policies kept without regeneration (renumbered).
    pub kept: usize,
    /// Pairs handed to the witness search.
    pub pairs_searched: usize,
    /// Edges found by the searches of the repair.
    pub edges_recomputed: usize,
    /// Edges copied from the old graph.
    pub edges_kept: usize,
    /// Wall-clock time of the repair.
    pub time: Duration,
    /// Of which the witness searches.
    pub search_time: Duration,
}

/// Widening of a pair's flights for the terrain its search reads, m: the clearance counts only up
/// to [`CLEARANCE_SCALE`] (a piece farther from every flight cannot change the score), plus the
/// round-off margin.
const PAIR_MARGIN: Real = CLEARANCE_SCALE + REACH_MARGIN;

/// Where the witness search of an edge leaving `p` reads the terrain, before the target's
/// section is added: `p`'s section (the stance shifts) and its liftoff range. Every candidate the
/// search scores lifts off in the liftoff range of `p` and touches down on the target's section
/// (`hop_graph`'s candidates are clamped into both), and the flight between is monotone in `y`,
/// so the pair's exact tests and flight clearances read the terrain only over the hull of the two
/// plus the clearance scale, and only pieces higher than the lower of the two surfaces.
/// `None` for a policy without goal (it prepares nothing).
fn source_reads(p: &Policy) -> Option<Interval> {
    p.goal_box()?;
    let liftoff = p.liftoff_range()?;
    Some(p.section().span().hull(&liftoff))
}

/// Domain boxes sorted by their lower `y` end, to find the targets whose box can meet a goal box.
struct ByY {
    boxes: Vec<(Real, Real, usize)>,
    max_width: Real,
}

impl ByY {
    /// The ids whose domain box meets `[y.lo, y.hi]` in `y`, by the boxes' lower ends.
    fn near(&self, y: Interval) -> impl Iterator<Item = usize> + '_ {
        let start = self
            .boxes
            .partition_point(|&(lo, _, _)| lo < y.lo - self.max_width);
        let end = self.boxes.partition_point(|&(lo, _, _)| lo <= y.hi);
        self.boxes[start..end.max(start)]
            .iter()
            .filter(move |&&(_, hi, _)| hi >= y.lo)
            .map(|&(_, _, id)| id)
    }
}

/// The domain boxes of `ids`, sorted by their lower `y` end.
fn y_sorted_domains(policies: &[Policy], ids: &[usize]) -> ByY {
    let mut boxes: Vec<(Real, Real, usize)> = ids
        .iter()
        .filter_map(|&id| {
            let b = policies.get(id)?.domain_box()?;
            Some((b.y.lo, b.y.hi, id))
        })
        .collect();
    boxes.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
    let max_width = boxes
        .iter()
        .map(|&(lo, hi, _)| hi - lo)
        .fold(0.0, Real::max);
    ByY { boxes, max_width }
}

/// What the search of an edge reads of its source policy besides the section's span and the
/// terrain: the goal side (goal box, liftoff range, outgoing speeds, touchdown velocities and
/// controls for the velocity part of `G_f`, the virtual surface).
fn same_source(a: &Policy, b: &Policy) -> bool {
    a.goal_box() == b.goal_box()
        && a.liftoff_range() == b.liftoff_range()
        && a.speed_out() == b.speed_out()
        && a.touchdowns() == b.touchdowns()
        && a.controls() == b.controls()
        && a.surface_height() == b.surface_height()
        && a.section().span() == b.section().span()
}

/// What the search of an edge reads of its target policy besides the terrain: the domain side
/// (domain box, incoming speeds, energy range, minimum height, the virtual surface) and the
/// section (its touchdown range; its flat ground, for the landing depth, is checked apart).
fn same_target(a: &Policy, b: &Policy) -> bool {
    a.domain_box() == b.domain_box()
        && a.speed_in() == b.speed_in()
        && a.energy() == b.energy()
        && a.min_height() == b.min_height()
        && a.surface_height() == b.surface_height()
        && a.section().touchdown_range() == b.section().touchdown_range()
}

/// `(start, end, height)` as bits: a section's geometry.
fn key(s: &Section) -> (u64, u64, u64) {
    (s.start.to_bits(), s.end.to_bits(), s.height.to_bits())
}

/// The interval of `y` over which `policy`'s exact tests read the terrain: its section, the
/// domain box (every descent starts in it and ends on the section), and the liftoff range widened
/// by the longest ascent, `max|yd*| s_hi / g` with `s_hi = max(1, k_hi) min|v|` over the touchdown
/// velocities (a necessary condition of `G_f`, the bound of the goal box, which is terrain-free).
pub fn reach(policy: &Policy, gravity: Real) -> Interval {
    let mut r = policy.section().span();
    if let Some(b) = policy.domain_box() {
        r = r.hull(&b.y);
    }
    if let (Some(liftoff), Some(norms)) = (policy.liftoff_range(), policy.touchdowns().norm_range())
    {
        let speed_out = policy.speed_out().lo.abs().max(policy.speed_out().hi.abs());
        let s_hi = policy.controls().k.hi.max(1.0) * norms.lo;
        let d_goal = speed_out * s_hi / gravity;
        r = r.hull(&Interval::new(liftoff.lo - d_goal, liftoff.hi + d_goal));
    }
    if let Some(b) = policy.goal_box() {
        r = r.hull(&b.y);
    }
    Interval::new(r.lo - REACH_MARGIN, r.hi + REACH_MARGIN)
}

/// Whether the safety depth of a touchdown on `new` can differ from that on `old` (same span):
/// its landing term `min(y - G.lo, G.hi - y) / (4 w)` is capped at `1/2`, so an end of the flat
/// ground `G` that moved matters only when it was or is within `2 w` of the section.
fn depth_may_change(old: &Section, new: &Section) -> bool {
    let w = new.span().width();
    let near = 2.0 * w * (1.0 + 1e-9) + REACH_MARGIN;
    let lo_matters = |g: &Interval| new.start - g.lo < near;
    let hi_matters = |g: &Interval| g.hi - new.end < near;
    (old.ground.lo != new.ground.lo && (lo_matters(&old.ground) || lo_matters(&new.ground)))
        || (old.ground.hi != new.ground.hi && (hi_matters(&old.ground) || hi_matters(&new.ground)))
}

/// Repairs `old` (built with `params` and `options`) for the map `new_ground`.
pub fn repair(
    old: &Network,
    new_ground: &Terrain,
    params: &GenerationParams,
    options: &GraphOptions,
) -> Result<(Network, RepairStats)> {
    let started = Instant::now();
    params.validate()?;
    if params.energy_levels.is_empty() {
        return Err(Error::Regions(hop_regions::Error::InvalidParameter {
            field: "energy_levels",
            value: "[]".into(),
        }));
    }
    let model = Model::new(*old.model.params(), new_ground);
    let gravity = model.gravity();
    let changed = differences(old.model.ground(), new_ground);
    let (new_sections, skipped) = sections(&model, params);
    let per_section = Kind::ALL.len() * params.energy_levels.len();
    let envelope = params.envelope();

    let old_by_key: HashMap<(u64, u64, u64), &Section> =
        old.generated.sections.iter().map(|s| (key(s), s)).collect();
    let mut policies = Vec::with_capacity(new_sections.len() * per_section);
    // Old id -> new id of kept policies; the new ids whose incoming or all edges are redone.
    let mut old_to_new: Vec<Option<usize>> = vec![None; old.generated.policies.len()];
    let (mut regenerated, mut reground) = (Vec::new(), Vec::new());
    let mut identical_regenerated = 0;
    let (mut redo_out_ids, mut redo_in_ids) = (Vec::new(), Vec::new());
    for section in &new_sections {
        let old_section = old_by_key.get(&key(section)).copied();
        let first = policies.len();
        for (offset, (kind, level)) in Kind::ALL
            .iter()
            .flat_map(|&k| (0..params.energy_levels.len()).map(move |l| (k, l)))
            .enumerate()
        {
            let new_id = first + offset;
            let kept = old_section.and_then(|s| {
                let old_id = s.index * per_section + offset;
                let p = old.generated.policies.get(old_id)?;
                debug_assert!(p.kind() == kind && p.level() == level);
                let mut r = reach(p, gravity);
                // A leaving policy left travel-signed for want of a goal is widened once the map
                // gives the widened one a goal: what decides reads the widened policy's reach.
                if params.may_widen(kind) && p.goal_box().is_none() {
                    let widened = Policy::new(
                        &old.model,
                        params.policy_spec(envelope, old_id, *p.section(), kind, level, true),
                    );
                    r = r.hull(&reach(&widened, gravity));
                }
                let touched = changed.iter().any(|(span, high)| {
                    span.lo <= r.hi && span.hi >= r.lo && *high > section.height
                });
                // A flat-ground end that moved onto or off the section's end moves the touchdown
                // range (`Section::touchdown_range`, the edge margin), so the domain and the
                // liftoff range change: regenerate it, edges in and out.
                let same_range = p.section().touchdown_range() == section.touchdown_range();
                (!touched && same_range).then_some((old_id, p))
            });
            match kept {
                Some((old_id, p)) => {
                    if depth_may_change(p.section(), section) {
                        reground.push(new_id);
                    }
                    old_to_new[old_id] = Some(new_id);
                    policies.push(p.renumbered(new_id, *section));
                }
                None => {
                    regenerated.push(new_id);
                    let fresh = params.policy(&model, envelope, new_id, *section, kind, level);
                    // The old policy as it would be on this section: the searches of its edges
                    // read, of the source, the goal side of the policy and, of the target, the
                    // domain side (`same_source`, `same_target`); a side that came out bit for
                    // bit as before keeps its edges but where the terrain the pair's search
                    // reads changed (below). The old edges were searched with the old touchdown
                    // and liftoff ranges: the range must be the same.
                    let previous = old_section.and_then(|s| {
                        let old_id = s.index * per_section + offset;
                        let p = old.generated.policies.get(old_id)?;
                        (p.section().touchdown_range() == section.touchdown_range())
                            .then(|| (old_id, s, p.renumbered(new_id, *section)))
                    });
                    if let Some((old_id, old_section, p)) = previous {
                        let (source, target) = (same_source(&p, &fresh), same_target(&p, &fresh));
                        if source || target {
                            old_to_new[old_id] = Some(new_id);
                            if source && target {
                                identical_regenerated += 1;
                            }
                            if target && depth_may_change(old_section, section) {
                                reground.push(new_id);
                            }
                        }
                        if !source {
                            redo_out_ids.push(new_id);
                        }
                        if !target {
                            redo_in_ids.push(new_id);
                        }
                    } else {
                        redo_out_ids.push(new_id);
                        redo_in_ids.push(new_id);
                    }
                    policies.push(fresh);
                }
            }
        }
    }
    let n = policies.len();
    // Policies with a new goal side: every edge leaving them is searched; with a new domain side
    // or whose flat ground moved near them (the landing depth reads it): every edge entering.
    let mut redo_out = vec![false; n];
    for &i in &redo_out_ids {
        redo_out[i] = true;
    }
    let mut redo_in = vec![false; n];
    for &i in redo_in_ids.iter().chain(&reground) {
        redo_in[i] = true;
    }
    let fresh: Vec<usize> = (0..n).filter(|&i| redo_out[i]).collect();
    let search_started = Instant::now();
    // When most sources have a new goal side (a map mostly guessed wrong), the searches are a
    // construction from scratch: build it so (same edges, by the invariant above), in parallel.
    let (graph, edges_kept, edges_recomputed, pairs_searched) = if 2 * fresh.len() >= n {
        let graph = hop_graph::build(&model, &policies, options, &|| {});
        let (found, searched) = (graph.edges().len(), graph.stats().searched);
        (graph, 0, found, searched)
    } else {
        let (edges, kept, found, searched) = splice(
            old,
            &model,
            &policies,
            &old_to_new,
            &redo_out,
            &redo_in,
            &changed,
            options,
        );
        let stats = GraphStats {
            pairs: n * n,
            ..GraphStats::default()
        };
        (
            PreparesGraph::from_edges(n, edges, stats),
            kept,
            found,
            searched,
        )
    };
    let search_time = search_started.elapsed();
    let repaired = Network {
        model,
        generated: Generated {
            sections: new_sections,
            policies,
            skipped,
        },
        graph,
    };
    let stats = RepairStats {
        changed_spans: changed.len(),
        regenerated: regenerated.len(),
        identical: identical_regenerated,
        reground: reground.len(),
        kept: n - regenerated.len(),
        pairs_searched,
        edges_recomputed,
        edges_kept,
        time: started.elapsed(),
        search_time,
    };
    Ok((repaired, stats))
}

/// The repaired edges when most sources keep their goal side: the old edges that stand (see the
/// module docs), and the searches of the other pairs. Returns the edges, how many were kept, how
/// many found, and the pairs searched.
#[allow(clippy::too_many_arguments)]
fn splice(
    old: &Network,
    model: &Model,
    policies: &[Policy],
    old_to_new: &[Option<usize>],
    redo_out: &[bool],
    redo_in: &[bool],
    changed: &[(Interval, Real)],
    options: &GraphOptions,
) -> (Vec<Edge>, usize, usize, usize) {
    let n = policies.len();
    // Between a source with its old goal side and a target with its old domain side the edge
    // depends on the terrain only through the searched flights (`source_reads` and the target's
    // section, widened by the clearance scale): copied unless a change higher than the lower
    // section lies there.
    let reads: Vec<Option<Interval>> = policies.iter().map(source_reads).collect();
    let touched = |i: usize, j: usize| {
        let (Some(r), Some(q)) = (reads[i], policies.get(j)) else {
            return false;
        };
        let low = policies[i].section().height.min(q.section().height);
        let span = r.hull(&q.section().span());
        let (lo, hi) = (span.lo - PAIR_MARGIN, span.hi + PAIR_MARGIN);
        changed
            .iter()
            .any(|(c, high)| *high > low && c.lo <= hi && c.hi >= lo)
    };
    let mut edges: Vec<Edge> = Vec::with_capacity(old.graph.edges().len());
    for e in old.graph.edges() {
        if let (Some(Some(from)), Some(Some(to))) = (old_to_new.get(e.from), old_to_new.get(e.to)) {
            if !redo_out[*from] && !redo_in[*to] && !touched(*from, *to) {
                edges.push(Edge {
                    from: *from,
                    to: *to,
                    ..*e
                });
            }
        }
    }
    let edges_kept = edges.len();
    // The pairs to search. From a policy with new regions: every target. From the others: every
    // target whose incoming edges are redone, in one search over the sources whose goal box can
    // meet such a target's domain box; a source with touched pairs besides searches those and
    // its redone targets on its own (once, so that its goal grid is made once).
    let all: Vec<usize> = (0..n).collect();
    let fresh: Vec<usize> = (0..n).filter(|&i| redo_out[i]).collect();
    let redo_targets: Vec<usize> = (0..n).filter(|&j| redo_in[j]).collect();
    let by_y = y_sorted_domains(policies, &all);
    let redo_by_y = y_sorted_domains(policies, &redo_targets);
    let mut into: Vec<usize> = Vec::new();
    let mut alone: Vec<(usize, Vec<usize>)> = Vec::new();
    for i in (0..n).filter(|&i| !redo_out[i]) {
        let Some(goal) = policies[i].goal_box() else {
            continue;
        };
        let extra = by_y.near(goal.y).any(|j| !redo_in[j] && touched(i, j));
        if extra {
            let targets = by_y
                .near(goal.y)
                .filter(|&j| redo_in[j] || touched(i, j))
                .collect();
            alone.push((i, targets));
        } else if redo_by_y.near(goal.y).next().is_some() {
            into.push(i);
        }
    }
    let (mut fresh_edges, a) = edges_between_with_stats(model, policies, &fresh, &all, options);
    let (e, b) = edges_between_with_stats(model, policies, &into, &redo_targets, options);
    fresh_edges.extend(e);
    let mut searched = a.searched + b.searched;
    let single = GraphOptions {
        threads: None,
        ..*options
    };
    for (i, targets) in &alone {
        let (e, st) = edges_between_with_stats(model, policies, &[*i], targets, &single);
        searched += st.searched;
        fresh_edges.extend(e);
    }
    let found = fresh_edges.len();
    edges.extend(fresh_edges);
    (edges, edges_kept, found, searched)
}
