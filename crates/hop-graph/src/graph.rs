//! Construction and storage of the prepares graph.

use hop_dynamics::{Apex, Real};
use hop_regions::{Model, Policy};
use petgraph::graph::DiGraph;

use crate::search::{GoalNodes, SearchGrid, witness};

/// An edge `from -> to`: `from` can prepare `to`, `G_f(from) ∩ D(to) ≠ ∅`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// The preparing policy's id.
    pub from: usize,
    /// The prepared policy's id.
    pub to: usize,
    /// A state in both `G_f(from)` and `D(to)`, the safest found (`hop_regions::handover_safety`).
    pub witness: Apex,
    /// How safely the witness hands over to `to` (`hop_regions::handover_safety`: landing depth
    /// and flight clearance), in `(0, 0.5]`.
    pub depth: Real,
    /// Flight height of the witness above `to`'s virtual surface, m (how long the next fall is).
    pub height: Real,
}

/// Options of the construction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GraphOptions {
    /// The witness search's grid.
    pub grid: SearchGrid,
    /// Worker threads (`None`: rayon's default; ignored without the `parallel` feature).
    pub threads: Option<usize>,
}

/// How much work the construction did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GraphStats {
    /// Ordered pairs of policies `n (n - 1)`, plus self pairs.
    pub pairs: usize,
    /// Pairs whose boxes overlap in `y` (within a flight's reach).
    pub in_reach: usize,
    /// Pairs whose boxes overlap in all of `(y, z, yd)`: searched exactly.
    pub searched: usize,
    /// Edges found.
    pub edges: usize,
}

/// The prepares graph over a policy table.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparesGraph {
    policy_count: usize,
    /// Edges sorted by `(from, to)`.
    edges: Vec<Edge>,
    /// For each policy, indices into `edges` of the edges that end at it.
    incoming: Vec<Vec<usize>>,
    stats: GraphStats,
}

impl PreparesGraph {
    /// Number of policies (nodes).
    #[inline]
    pub fn policy_count(&self) -> usize {
        self.policy_count
    }

    /// All edges, sorted by `(from, to)`.
    #[inline]
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// The edges `j -> id`: the policies that can prepare `id`.
    pub fn preparing(&self, id: usize) -> impl Iterator<Item = &Edge> + '_ {
        self.incoming
            .get(id)
            .into_iter()
            .flatten()
            .map(|&e| &self.edges[e])
    }

    /// Construction statistics.
    #[inline]
    pub fn stats(&self) -> GraphStats {
        self.stats
    }

    /// A petgraph view: node weights are policy ids, edge weights the edges.
    pub fn to_petgraph(&self) -> DiGraph<usize, Edge> {
        let mut g = DiGraph::with_capacity(self.policy_count, self.edges.len());
        let nodes: Vec<_> = (0..self.policy_count).map(|i| g.add_node(i)).collect();
        for e in &self.edges {
            g.add_edge(nodes[e.from], nodes[e.to], *e);
        }
        g
    }

    /// Builds the graph from explicit edges (any order), for tests and tools.
    pub fn from_edges(policy_count: usize, mut edges: Vec<Edge>, stats: GraphStats) -> Self {
        edges.sort_by_key(|e| (e.from, e.to));
        let mut incoming = vec![Vec::new(); policy_count];
        for (index, e) in edges.iter().enumerate() {
            if let Some(list) = incoming.get_mut(e.to) {
                list.push(index);
            }
        }
        let stats = GraphStats {
            edges: edges.len(),
            ..stats
        };
        Self {
            policy_count,
            edges,
            incoming,
            stats,
        }
    }
}

/// The edges leaving `from`, searched over the candidate targets, and the counts.
fn edges_from(
    model: &Model,
    policies: &[Policy],
    by_y: &[(Real, Real, usize)],
    from: &Policy,
    grid: &SearchGrid,
) -> (Vec<Edge>, usize, usize) {
    let Some(goal_box) = from.goal_box() else {
        return (Vec::new(), 0, 0);
    };
    let (mut in_reach, mut searched) = (0, 0);
    let mut out = Vec::new();
    let nodes = GoalNodes::new(model, from, grid.nodes);
    if nodes.is_empty() {
        return (out, 0, 0);
    }
    // Domain boxes sorted by their lower y end: those starting after the goal box's end are out.
    let end = by_y.partition_point(|&(lo, _, _)| lo <= goal_box.y.hi);
    for &(_, hi, to) in &by_y[..end] {
        if hi < goal_box.y.lo {
            continue;
        }
        in_reach += 1;
        let target = &policies[to];
        let Some(domain_box) = target.domain_box() else {
            continue;
        };
        if goal_box.intersect(&domain_box).is_none() {
            continue;
        }
        searched += 1;
        if let Some(w) = witness(model, from, target, &nodes, grid) {
            out.push(Edge {
                from: from.id(),
                to,
                witness: w.state,
                depth: w.depth,
                height: w.state.z - target.surface_height(),
            });
        }
    }
    (out, in_reach, searched)
}

/// Builds the prepares graph over `policies` (ids must equal their indices).
///
/// The result does not depend on the number of threads: each policy's edges are searched
/// deterministically and collected in id order. `progress` is called once per policy done.
pub fn build(
    model: &Model,
    policies: &[Policy],
    options: &GraphOptions,
    progress: &(dyn Fn() + Sync),
) -> PreparesGraph {
    debug_assert!(policies.iter().enumerate().all(|(i, p)| p.id() == i));
    let mut by_y: Vec<(Real, Real, usize)> = policies
        .iter()
        .filter_map(|p| p.domain_box().map(|b| (b.y.lo, b.y.hi, p.id())))
        .collect();
    by_y.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
    let grid = options.grid;
    let per_policy = |from: &Policy| {
        let r = edges_from(model, policies, &by_y, from, &grid);
        progress();
        r
    };
    let results: Vec<(Vec<Edge>, usize, usize)> = run(options.threads, || {
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            policies.par_iter().map(per_policy).collect()
        }
        #[cfg(not(feature = "parallel"))]
        {
            policies.iter().map(per_policy).collect()
        }
    });
    let mut stats = GraphStats {
        pairs: policies.len() * policies.len(),
        ..GraphStats::default()
    };
    let mut edges = Vec::new();
    for (e, in_reach, searched) in results {
        stats.in_reach += in_reach;
        stats.searched += searched;
        edges.extend(e);
    }
    tracing::debug!(?stats, edges = edges.len(), "prepares graph built");
    PreparesGraph::from_edges(policies.len(), edges, stats)
}

/// Runs `f` on a pool of `threads` workers (or rayon's global pool).
fn run<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> T {
    #[cfg(feature = "parallel")]
    if let Some(n) = threads {
        if let Ok(pool) = rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()
        {
            return pool.install(f);
        }
    }
    let _ = threads;
    f()
}
