//! Edges between chosen policies, for incremental repair of the graph (a map change touches some
//! policies: their edges are searched again and spliced into the graph).

use hop_regions::{Model, Policy};

use crate::graph::{Edge, GraphOptions, GraphStats, Method, edges_over};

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
