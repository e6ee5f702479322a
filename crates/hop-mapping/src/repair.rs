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
//! Every other policy is kept (renumbered into the new table). An edge depends only on the model,
//! its two policies and the options, and reads the terrain only in its policies' reach, so only
//! the edges leaving or entering a regenerated policy are searched again; the edges entering a
//! policy whose flat ground changed (and nothing else) are searched again too, since the witness's
//! safety depth reads the flat ground. The result equals a construction from scratch on the new
//! map, edge for edge (tested).

use std::collections::HashMap;
use std::time::{Duration, Instant};

use hop_dynamics::{Interval, Real};
use hop_graph::{Edge, GraphOptions, GraphStats, PreparesGraph, edges_between};
use hop_regions::{Generated, GenerationParams, Kind, Model, Policy, Section, sections};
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
    /// Policies kept whose flat ground changed (their incoming edges are searched again).
    pub reground: usize,
    /// Policies kept as they were.
    pub kept: usize,
    /// Edges found by the searches of the repair (leaving or entering a regenerated policy).
    pub edges_recomputed: usize,
    /// Edges copied from the old graph.
    pub edges_kept: usize,
    /// Wall-clock time of the repair.
    pub time: Duration,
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
                    policies.push(params.policy(&model, envelope, new_id, *section, kind, level));
                }
            }
        }
    }
    let n = policies.len();
    let mut redo_in = vec![false; n];
    let mut redo_out = vec![false; n];
    for &i in &regenerated {
        redo_in[i] = true;
        redo_out[i] = true;
    }
    for &i in &reground {
        redo_in[i] = true;
    }
    let mut edges: Vec<Edge> = Vec::with_capacity(old.graph.edges().len());
    for e in old.graph.edges() {
        if let (Some(Some(from)), Some(Some(to))) = (old_to_new.get(e.from), old_to_new.get(e.to)) {
            if !redo_out[*from] && !redo_in[*to] {
                edges.push(Edge {
                    from: *from,
                    to: *to,
                    ..*e
                });
            }
        }
    }
    let edges_kept = edges.len();
    let all: Vec<usize> = (0..n).collect();
    let others: Vec<usize> = (0..n).filter(|&i| !redo_out[i]).collect();
    let targets: Vec<usize> = (0..n).filter(|&i| redo_in[i]).collect();
    let mut fresh = edges_between(&model, &policies, &regenerated, &all, options);
    fresh.extend(edges_between(&model, &policies, &others, &targets, options));
    let edges_recomputed = fresh.len();
    edges.extend(fresh);
    let stats = GraphStats {
        pairs: n * n,
        ..GraphStats::default()
    };
    let graph = PreparesGraph::from_edges(n, edges, stats);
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
        reground: reground.len(),
        kept: n - regenerated.len() - reground.len(),
        edges_recomputed,
        edges_kept,
        time: started.elapsed(),
    };
    Ok((repaired, stats))
}
