//! The prepares-graph edges between two subsets of the policies (for an incremental repair).
//!
//! PROVISIONAL: the same pair tests as [`crate::build`] (reach of the goal box in `y`, the three
//! box overlaps, then [`crate::search::witness`]), restricted to the given sources and targets. An
//! edge depends only on the model, its two policies and the options, so the edges found here are
//! exactly those `build` finds between the two sets.

use hop_regions::{Model, Policy};

use crate::search::{GoalNodes, witness};
use crate::{Edge, GraphOptions};

/// The edges `i -> j` of the prepares graph for every `i` in `sources` and `j` in `targets`
/// (ids into `policies`): exactly the edges `build` finds between them, sorted by `(from, to)`.
pub fn edges_between(
    model: &Model,
    policies: &[Policy],
    sources: &[usize],
    targets: &[usize],
    options: &GraphOptions,
) -> Vec<Edge> {
    let mut targets: Vec<usize> = targets
        .iter()
        .copied()
        .filter(|&j| j < policies.len())
        .collect();
    targets.sort_unstable();
    targets.dedup();
    let mut sources: Vec<usize> = sources
        .iter()
        .copied()
        .filter(|&i| i < policies.len())
        .collect();
    sources.sort_unstable();
    sources.dedup();
    let grid = options.grid;
    let from_one = |&i: &usize| -> Vec<Edge> {
        let from = &policies[i];
        let Some(goal_box) = from.goal_box() else {
            return Vec::new();
        };
        // The targets within reach and box overlap; the goal nodes only when there is one.
        let candidates: Vec<usize> = targets
            .iter()
            .copied()
            .filter(|&to| {
                policies[to].domain_box().is_some_and(|domain_box| {
                    domain_box.y.lo <= goal_box.y.hi
                        && domain_box.y.hi >= goal_box.y.lo
                        && goal_box.intersect(&domain_box).is_some()
                })
            })
            .collect();
        if candidates.is_empty() {
            return Vec::new();
        }
        let nodes = GoalNodes::new(model, from, grid.nodes);
        if nodes.is_empty() {
            return Vec::new();
        }
        let mut out = Vec::new();
        for to in candidates {
            let target = &policies[to];
            if let Some(w) = witness(model, from, target, &nodes, &grid) {
                out.push(Edge {
                    from: i,
                    to,
                    witness: w.state,
                    depth: w.depth,
                    height: w.state.z - target.surface_height(),
                });
            }
        }
        out
    };
    #[cfg(feature = "parallel")]
    let per_source: Vec<Vec<Edge>> = {
        use rayon::prelude::*;
        let work = || sources.par_iter().map(from_one).collect();
        match options.threads.and_then(|n| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n.max(1))
                .build()
                .ok()
        }) {
            Some(pool) => pool.install(work),
            None => work(),
        }
    };
    #[cfg(not(feature = "parallel"))]
    let per_source: Vec<Vec<Edge>> = sources.iter().map(from_one).collect();
    // Sources are sorted and each source's targets are sorted: the concatenation is sorted.
    per_source.into_iter().flatten().collect()
}
