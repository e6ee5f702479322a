//! Edges between chosen policies, for incremental repair of the graph (a map change touches some
//! policies: their edges are searched again and spliced into the graph).

use hop_regions::{Model, Policy};

use crate::graph::{
    Edge, GraphOptions, GraphStats, MarkCache, Method, PairGroup, edges_over, edges_over_groups,
};

/// The edges `i -> j` of the prepares graph for every `i` in `sources` and `j` in `targets`
/// (ids into `policies`): exactly the edges `build` finds between them, sorted by `(from, to)`.
///
/// An edge and its witness depend only on `(model, from policy, to policy, options)`, never on
/// the other policies, so a graph repaired with this function equals one built from scratch.
/// Ids out of range are ignored; repeated ids count once.
pub fn edges_between(
    model: &Model,
    policies: &[Policy],
    sources: &[usize],
    targets: &[usize],
    options: &GraphOptions,
) -> Vec<Edge> {
    edges_between_with_stats(model, policies, sources, targets, options).0
}

/// [`edges_between`] with the counts of the work done (`pairs` counts `sources x targets`).
pub fn edges_between_with_stats(
    model: &Model,
    policies: &[Policy],
    sources: &[usize],
    targets: &[usize],
    options: &GraphOptions,
) -> (Vec<Edge>, GraphStats) {
    edges_over(
        model,
        policies,
        sources,
        targets,
        options,
        Method::Fast,
        &|| {},
    )
}

/// The same edges by the exhaustive reference search (see `build_reference`).
pub fn reference_edges_between(
    model: &Model,
    policies: &[Policy],
    sources: &[usize],
    targets: &[usize],
    options: &GraphOptions,
) -> Vec<Edge> {
    edges_over(
        model,
        policies,
        sources,
        targets,
        options,
        Method::Reference,
        &|| {},
    )
    .0
}

/// The edges of several groups of pairs in one parallel search (each source of a group against
/// that group's targets), sorted by `(from, to)`, with the counts: [`edges_between`] of every
/// group, merged. The groups' pairs must be distinct. `cache` keeps the certified goal-grid
/// marks between calls (a repair after each map change certifies each kind and level once);
/// the edges do not depend on what it holds.
pub fn edges_between_groups(
    model: &Model,
    policies: &[Policy],
    groups: &[PairGroup<'_>],
    options: &GraphOptions,
    cache: &mut MarkCache,
) -> (Vec<Edge>, GraphStats) {
    edges_over_groups(
        model,
        policies,
        groups,
        options,
        Method::Fast,
        cache,
        &|| {},
    )
}
