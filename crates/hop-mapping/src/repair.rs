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
//! regenerate p  <=>  p's section is new (span or height changed, or its touchdown range: a
//!                    flat-ground end moved onto or off its end)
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
//! - the target's domain side is the old one and, if its flat ground moved, the landing term of
//!   the depth reads nothing of the move at any touchdown on the section (otherwise
//!   "reground": `depth_may_change`),
//! - no changed stretch higher than the lower of the two sections lies within
//!   [`CLEARANCE_SCALE`] of the hull of the source's section and liftoff range and the target's
//!   section;
//!
//! and every other pair is searched again, all groups in one parallel search
//! ([`hop_graph::edges_between_groups`]) while the standing edges are copied, with the goal-grid
//! marks the network keeps ([`Network::marks`]: they do not depend on the terrain). The result
//! equals a construction from scratch on the new map, edge for edge (tested).

use std::collections::HashMap;
use std::time::{Duration, Instant};

use hop_dynamics::{Interval, Real};
use hop_graph::{
    Edge, GraphOptions, GraphStats, MarkCache, PairGroup, PreparesGraph, TargetsByY,
    edges_between_groups,
};
use hop_regions::{
    CLEARANCE_SCALE, DescentChecks, Generated, GenerationParams, Kind, Model, Policy, Section,
    sections,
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
    /// The witness search's certified goal-grid marks, kept for the next repair (they do not
    /// depend on the terrain; empty is valid, only slower once).
    pub marks: MarkCache,
}

impl Network {
    /// Generates the policies and builds the graph from scratch.
    pub fn build(model: Model, params: &GenerationParams, options: &GraphOptions) -> Result<Self> {
        let generated = hop_regions::generate(&model, params)?;
        let mut marks = MarkCache::default();
        let graph = hop_graph::build_keeping_marks(
            &model,
            &generated.policies,
            options,
            &mut marks,
            &|| {},
        );
        Ok(Self {
            model,
            generated,
            graph,
            marks,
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

/// Whether the safety depth of a touchdown on `new` can differ from that on `old` (same span,
/// perhaps another flat ground `G`).
///
/// The depth reads `G` only through the landing term `L(y) = min(1/2, f(y - G.lo), f(G.hi - y))`
/// at the touchdown `y`, with `f(d) = d / (4 w)` (`Policy::safety_depth`) or `d * (1 / (4 w))`
/// (the search's bounds), and every touchdown the search scores or bounds lies on the section's
/// span. `f(y - G.lo)` is nondecreasing and `f(G.hi - y)` nonincreasing in `y`, in floating
/// point too, so when only `G.lo` moved, `L` is the same function of `y` on both grounds if on
/// each `f(lo - G.lo) >= min(1/2, f(G.hi - lo))` at the span's lower end `lo` (the moved end
/// then decides nowhere on the span); the same mirrored when only `G.hi` moved; when both moved,
/// if `L` is `1/2` over the whole span on both. The bounds over a range of touchdowns `[t0, t1]`
/// of the span evaluate the term at `clamp(G.mid, t0, t1)`, and `G.mid` moves with the end; but
/// the term there is the same function of a point of the range, which is `t0` on both grounds
/// unless the middle lies inside it, and then the term is `1/2` on both (checked by the test,
/// bit for bit, for random ranges).
fn depth_may_change(old: &Section, new: &Section) -> bool {
    if old.ground == new.ground {
        return false;
    }
    let span = new.span();
    let width = 4.0 * span.width();
    let scale = if width > 0.0 { 1.0 / width } else { 1.0 };
    let (lo_moved, hi_moved) = (
        old.ground.lo != new.ground.lo,
        old.ground.hi != new.ground.hi,
    );
    let unread = |ground: &Interval, f: &dyn Fn(Real) -> Real| {
        let (after_lo_at_lo, before_hi_at_lo) = (f(span.lo - ground.lo), f(ground.hi - span.lo));
        let (after_lo_at_hi, before_hi_at_hi) = (f(span.hi - ground.lo), f(ground.hi - span.hi));
        match (lo_moved, hi_moved) {
            (true, false) => after_lo_at_lo >= before_hi_at_lo.min(0.5),
            (false, true) => before_hi_at_hi >= after_lo_at_hi.min(0.5),
            _ => after_lo_at_lo >= 0.5 && before_hi_at_hi >= 0.5,
        }
    };
    let divided = |d: Real| d / width;
    let multiplied = |d: Real| d * scale;
    ![&old.ground, &new.ground]
        .iter()
        .all(|g| unread(g, &divided) && unread(g, &multiplied))
}

/// One policy of the new map, before the bookkeeping.
enum Slot<'a> {
    /// Kept without regeneration: its old id and section, renumbered onto the new section.
    Kept {
        old_id: usize,
        old_section: &'a Section,
        policy: Policy,
    },
    /// Generated again; with the old policy renumbered onto the new section (its sides may come
    /// out as before; its domain side counts as the same only if its touchdown range is).
    Fresh {
        policy: Policy,
        previous: Option<(usize, &'a Section, Box<Policy>)>,
    },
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
    let levels = params.energy_levels.len();
    // Every policy slot of the new map, classified (in parallel: the classification and the
    // regeneration are independent per slot; the bookkeeping below is in slot order).
    let slots: Vec<(&Section, Option<&Section>, usize, Kind, usize)> = new_sections
        .iter()
        .flat_map(|section| {
            let old_section = old_by_key.get(&key(section)).copied();
            Kind::ALL
                .iter()
                .flat_map(move |&k| (0..levels).map(move |l| (k, l)))
                .enumerate()
                .map(move |(offset, (kind, level))| (section, old_section, offset, kind, level))
        })
        .collect();
    let classify = |new_id: usize, checks: &mut DescentChecks| {
        let (section, old_section, offset, kind, level) = slots[new_id];
        let old_policy = old_section.and_then(|s| {
            let old_id = s.index * per_section + offset;
            let p = old.generated.policies.get(old_id)?;
            debug_assert!(p.kind() == kind && p.level() == level);
            Some((old_id, s, p))
        });
        let kept = old_policy.filter(|&(old_id, _, p)| {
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
            let touched = changed
                .iter()
                .any(|(span, high)| span.lo <= r.hi && span.hi >= r.lo && *high > section.height);
            // A flat-ground end that moved onto or off the section's end moves the touchdown
            // range (`Section::touchdown_range`, the edge margin), so the domain changes:
            // regenerate it and search its incoming edges (its goal side, over the span, may
            // come out as before).
            !touched && p.section().touchdown_range() == section.touchdown_range()
        });
        match kept {
            Some((old_id, old_section, p)) => Slot::Kept {
                old_id,
                old_section,
                policy: p.renumbered(new_id, *section),
            },
            None => Slot::Fresh {
                policy: params
                    .policy_sharing(&model, envelope, new_id, *section, kind, level, checks),
                // The old policy as it would be on this section: the searches of its edges
                // read, of the source, the goal side of the policy and, of the target, the
                // domain side (`same_source`, `same_target`); a side that came out bit for bit
                // as before keeps its edges but where the terrain the pair's search reads
                // changed (below). The old edges into it were searched with the old touchdown
                // range: its domain side counts as the same only if that range is.
                previous: old_policy
                    .map(|(old_id, s, p)| (old_id, s, Box::new(p.renumbered(new_id, *section)))),
            },
        }
    };
    // Per section, the slots in order, sharing the descent checks of its kinds.
    let of_section = |s: usize| -> Vec<Slot<'_>> {
        let mut checks = DescentChecks::default();
        (s * per_section..((s + 1) * per_section).min(slots.len()))
            .map(|new_id| classify(new_id, &mut checks))
            .collect()
    };
    let section_count = slots.len().div_ceil(per_section.max(1));
    #[cfg(feature = "parallel")]
    let classified: Vec<Slot<'_>> = {
        use rayon::prelude::*;
        let chunks: Vec<Vec<Slot<'_>>> = (0..section_count)
            .into_par_iter()
            .with_max_len(1)
            .map(of_section)
            .collect();
        chunks.into_iter().flatten().collect()
    };
    #[cfg(not(feature = "parallel"))]
    let classified: Vec<Slot<'_>> = (0..section_count).flat_map(of_section).collect();
    let mut policies = Vec::with_capacity(classified.len());
    // Old id -> new id of kept policies; the new ids whose incoming or all edges are redone.
    let mut old_to_new: Vec<Option<usize>> = vec![None; old.generated.policies.len()];
    let (mut regenerated, mut reground) = (Vec::new(), Vec::new());
    let mut identical_regenerated = 0;
    let (mut redo_out_ids, mut redo_in_ids) = (Vec::new(), Vec::new());
    for (new_id, slot) in classified.into_iter().enumerate() {
        let section = slots[new_id].0;
        match slot {
            Slot::Kept {
                old_id,
                old_section,
                policy,
            } => {
                if depth_may_change(old_section, section) {
                    reground.push(new_id);
                }
                old_to_new[old_id] = Some(new_id);
                policies.push(policy);
            }
            Slot::Fresh { policy, previous } => {
                regenerated.push(new_id);
                if let Some((old_id, old_section, p)) = previous {
                    let (source, target) = (
                        same_source(&p, &policy),
                        same_target(&p, &policy)
                            && old_section.touchdown_range() == section.touchdown_range(),
                    );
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
                policies.push(policy);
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
    let search_started = Instant::now();
    let mut marks = old.marks.clone();
    // When most sources have a new goal side (a map mostly guessed wrong), the searches are a
    // construction from scratch: build it so (same edges, by the invariant above), in parallel.
    let (graph, edges_kept, edges_recomputed, pairs_searched) = if 2 * redo_out_ids.len() >= n {
        let graph = hop_graph::build_keeping_marks(&model, &policies, options, &mut marks, &|| {});
        let (found, searched) = (graph.edges().len(), graph.stats().searched);
        (graph, 0, found, searched)
    } else {
        let (graph, kept, found, searched) = splice(
            old,
            &model,
            &policies,
            &old_to_new,
            &redo_out,
            &redo_in,
            &changed,
            options,
            &mut marks,
        );
        (graph, kept, found, searched)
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
        marks,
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

/// The repaired graph when most sources keep their goal side: the old edges that stand (see the
/// module docs), and the searches of the other pairs, merged and indexed in one pass
/// ([`PreparesGraph::from_sorted_runs`]). Returns the graph, how many edges were kept, how many
/// found, and the pairs searched.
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
    marks: &mut MarkCache,
) -> (PreparesGraph, usize, usize, usize) {
    let n = policies.len();
    // Between a source with its old goal side and a target with its old domain side the edge
    // depends on the terrain only through the searched flights (`source_reads` and the target's
    // section, widened by the clearance scale): copied unless a change higher than the lower
    // section lies there.
    let reads: Vec<Option<Interval>> = policies.iter().map(source_reads).collect();
    // Each policy's section span and height, read per pair (a policy is large; these are not).
    let geometry: Vec<(Interval, Real)> = policies
        .iter()
        .map(|q| (q.section().span(), q.section().height))
        .collect();
    let touched = |i: usize, j: usize| {
        let (Some(r), Some(&(span_j, height_j))) = (reads[i], geometry.get(j)) else {
            return false;
        };
        let low = geometry[i].1.min(height_j);
        let span = r.hull(&span_j);
        let (lo, hi) = (span.lo - PAIR_MARGIN, span.hi + PAIR_MARGIN);
        changed
            .iter()
            .any(|(c, high)| *high > low && c.lo <= hi && c.hi >= lo)
    };
    // Which sources can have a touched pair at all. A pair's target has a domain box meeting the
    // source's goal box in `y` (an edge's witness lies in both; the searched targets are picked
    // so), so its section lies within `widest` of that goal box, `widest` the longest hull of a
    // domain box's `y` range and its section: no change near the hull of the source's reads and
    // that widened goal box, none touched.
    let widest = policies
        .iter()
        .filter_map(|q| Some(q.domain_box()?.y.hull(&q.section().span()).width()))
        .fold(0.0, Real::max);
    let lowest = policies
        .iter()
        .map(|q| q.section().height)
        .fold(Real::INFINITY, Real::min);
    let may_touch: Vec<bool> = policies
        .iter()
        .zip(&reads)
        .map(|(p, r)| {
            let (Some(r), Some(goal)) = (r, p.goal_box()) else {
                return false;
            };
            let lo = r.lo.min(goal.y.lo - widest) - PAIR_MARGIN;
            let hi = r.hi.max(goal.y.hi + widest) + PAIR_MARGIN;
            let low = p.section().height.min(lowest);
            changed
                .iter()
                .any(|(c, high)| *high > low && c.lo <= hi && c.hi >= lo)
        })
        .collect();
    let touched = |i: usize, j: usize| may_touch[i] && touched(i, j);
    // The old edges that stand, copied while the searches run.
    // Room for the searched edges too (merged into this allocation): a repair finds about as
    // many as it drops; beyond half the old count the merge grows it once.
    // Source by source (the old edges are sorted by source): a source searched again or gone
    // drops its whole run.
    let kept_edges = || -> Vec<Edge> {
        let old_edges = old.graph.edges();
        let mut kept = Vec::with_capacity(old_edges.len() + old_edges.len() / 2);
        let mut rest = old_edges;
        while let Some(first) = rest.first() {
            let (run, tail) = rest.split_at(rest.partition_point(|e| e.from == first.from));
            rest = tail;
            let from = old_to_new.get(first.from).copied().flatten();
            let Some(from) = from.filter(|&i| !redo_out[i]) else {
                continue;
            };
            kept.extend(run.iter().filter_map(|e| {
                let to = old_to_new.get(e.to).copied().flatten()?;
                (!redo_in[to] && !touched(from, to)).then_some(Edge { from, to, ..*e })
            }));
        }
        kept
    };
    // The pairs to search. From a policy with new regions: every target. From the others: every
    // target whose incoming edges are redone, in one search over the sources whose goal box can
    // meet such a target's domain box; a source with touched pairs besides searches those and
    // its redone targets on its own (once, so that its goal grid is made once).
    let all: Vec<usize> = (0..n).collect();
    let fresh: Vec<usize> = (0..n).filter(|&i| redo_out[i]).collect();
    let redo_targets: Vec<usize> = (0..n).filter(|&j| redo_in[j]).collect();
    let by_y = TargetsByY::new(policies, &all);
    let redo_by_y = TargetsByY::new(policies, &redo_targets);
    let pairs_of = |i: usize| -> Option<Pairs> {
        let goal = policies[i].goal_box()?;
        if redo_out[i] {
            return None;
        }
        if may_touch[i] && by_y.meeting(goal.y).any(|j| !redo_in[j] && touched(i, j)) {
            let targets = by_y
                .meeting(goal.y)
                .filter(|&j| redo_in[j] || touched(i, j))
                .collect();
            Some(Pairs::Alone(targets))
        } else {
            redo_by_y.meeting(goal.y).next().map(|_| Pairs::Into)
        }
    };
    #[cfg(feature = "parallel")]
    let pairs: Vec<Option<Pairs>> = {
        use rayon::prelude::*;
        (0..n).into_par_iter().map(pairs_of).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let pairs: Vec<Option<Pairs>> = (0..n).map(pairs_of).collect();
    let mut into: Vec<usize> = Vec::new();
    let mut alone: Vec<(usize, Vec<usize>)> = Vec::new();
    for (i, p) in pairs.into_iter().enumerate() {
        match p {
            Some(Pairs::Into) => into.push(i),
            Some(Pairs::Alone(targets)) => alone.push((i, targets)),
            None => {}
        }
    }
    let mut groups = vec![
        PairGroup {
            sources: &fresh,
            targets: &all,
        },
        PairGroup {
            sources: &into,
            targets: &redo_targets,
        },
    ];
    groups.extend(alone.iter().map(|(i, targets)| PairGroup {
        sources: std::slice::from_ref(i),
        targets,
    }));
    let search = || edges_between_groups(model, policies, &groups, options, marks);
    #[cfg(feature = "parallel")]
    let (kept, (fresh_edges, stats)) = rayon::join(kept_edges, search);
    #[cfg(not(feature = "parallel"))]
    let (kept, (fresh_edges, stats)) = (kept_edges(), search());
    let (edges_kept, found) = (kept.len(), fresh_edges.len());
    let graph_stats = GraphStats {
        pairs: n * n,
        ..GraphStats::default()
    };
    // The kept edges keep their order (new ids follow the sections, as the old ones did).
    let graph = PreparesGraph::from_sorted_runs(n, kept, fresh_edges, graph_stats);
    (graph, edges_kept, found, stats.searched)
}

/// The searches a source with its old goal side needs.
enum Pairs {
    /// Towards the targets whose incoming edges are redone (with the other such sources).
    Into,
    /// Towards these targets (touched pairs besides), on its own.
    Alone(Vec<usize>),
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn section(start: Real, end: Real, ground: Interval) -> Section {
        Section {
            index: 0,
            piece: 0,
            start,
            end,
            height: 0.0,
            ground,
        }
    }

    /// The landing term of `Policy::safety_depth` and of the search's bounds at touchdown `y`,
    /// capped as every depth caps it: `min(1/2, ..)`.
    fn landing(s: &Section, y: Real) -> [Real; 2] {
        let width = 4.0 * s.span().width();
        let g = s.ground;
        let divided = (y - g.lo).min(g.hi - y) / width;
        let multiplied = (y - g.lo).min(g.hi - y) * (1.0 / width);
        [divided.min(0.5), multiplied.min(0.5)]
    }

    /// The search's bound of the landing term over touchdowns in `[t0, t1]`: its tent at the
    /// point of the range nearest the ground's middle, capped (`Tent::best_over`, `depth_bound`).
    fn landing_over(s: &Section, t0: Real, t1: Real) -> Real {
        let g = s.ground;
        let scale = 1.0 / (4.0 * s.span().width());
        let (min, max) = (
            |a: Real, b: Real| if a < b { a } else { b },
            |a: Real, b: Real| {
                if a > b { a } else { b }
            },
        );
        let x = max(t0, min(g.mid(), t1));
        let tent = min(x - g.lo, g.hi - x) * scale;
        min(0.5, tent)
    }

    #[test]
    fn a_ground_change_said_not_to_matter_leaves_the_landing_term_unchanged() {
        // Ends on a 5 cm lattice, so that they fall exactly two sections' widths away as often
        // as not (the boundary case of the cap); every touchdown on the span, ends included.
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let lattice =
            |rng: &mut ChaCha8Rng, lo: i32, hi: i32| 0.05 * rng.random_range(lo..=hi) as Real;
        let (mut unchanged, mut changed) = (0, 0);
        for _ in 0..20_000 {
            let start = lattice(&mut rng, 10, 40);
            let end = start + lattice(&mut rng, 1, 6);
            let ground = |rng: &mut ChaCha8Rng| {
                Interval::new(start - lattice(rng, 0, 30), end + lattice(rng, 0, 30))
            };
            let old = section(start, end, ground(&mut rng));
            let mut new = section(start, end, ground(&mut rng));
            match rng.random_range(0..3) {
                0 => new.ground.hi = old.ground.hi,
                1 => new.ground.lo = old.ground.lo,
                _ => {}
            }
            if depth_may_change(&old, &new) {
                changed += 1;
                continue;
            }
            unchanged += 1;
            for _ in 0..20 {
                let (u, v) = (rng.random::<Real>(), rng.random::<Real>());
                let (t0, t1) = (
                    start + (end - start) * u.min(v),
                    start + (end - start) * u.max(v),
                );
                assert_eq!(
                    landing_over(&old, t0, t1).to_bits(),
                    landing_over(&new, t0, t1).to_bits(),
                    "[{t0}, {t1}]: old {old:?} new {new:?}"
                );
            }
            for k in 0..=200 {
                let y = if k == 200 {
                    end
                } else {
                    start + (end - start) * k as Real / 200.0
                };
                assert_eq!(
                    landing(&old, y).map(Real::to_bits),
                    landing(&new, y).map(Real::to_bits),
                    "y {y}: old {old:?} new {new:?}"
                );
            }
        }
        assert!(
            unchanged > 2_000 && changed > 2_000,
            "{unchanged} unchanged, {changed} changed"
        );
    }

    #[test]
    fn a_moved_ground_end_that_decides_somewhere_on_the_span_matters() {
        // Section [1.25, 1.5] (w = 0.25): its ground starting at 0 gives a capped term, starting
        // at 1.0 a term of 0.25 at the section's start; ending at 1.75 instead, the lower end
        // never decides and the move does not matter.
        let old = section(1.25, 1.5, Interval::new(0.0, 3.0));
        let new = section(1.25, 1.5, Interval::new(1.0, 3.0));
        assert!(depth_may_change(&old, &new));
        let old = section(1.5, 1.75, Interval::new(0.0, 1.75));
        let new = section(1.5, 1.75, Interval::new(1.0, 1.75));
        assert!(!depth_may_change(&old, &new));
    }
}
