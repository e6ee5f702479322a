//! Construction and storage of the prepares graph.

use hop_dynamics::{Apex, Real};
use hop_regions::{Model, Policy};
use petgraph::graph::DiGraph;

use std::collections::HashMap;

use crate::search::{
    GoalGrid, MarkKey, PairWork, Scratch, SearchGrid, SharedMarks, Witness, mark_key,
    witness_reference, witness_with,
};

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

/// How much work the construction did, stage by stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GraphStats {
    /// Ordered pairs of policies `n (n - 1)`, plus self pairs.
    pub pairs: usize,
    /// Pairs whose boxes overlap in `y` (within a flight's reach).
    pub in_reach: usize,
    /// Pairs whose boxes overlap in all of `(y, z, yd)`: handed to the witness search.
    pub searched: usize,
    /// Searched pairs rejected by the closed-form bounds over all their nodes (speed, height,
    /// energy, travel band, velocity-feasible nodes, depth), before any point was tried.
    pub rejected_closed_form: usize,
    /// Searched pairs that the branch and bound proved empty without trying a point exactly.
    pub rejected_search: usize,
    /// Pairs with at least one point scored exactly (`try_node`).
    pub tested: usize,
    /// Searched pairs whose target has the domain of an earlier target of the same source (the
    /// kinds `ff` and `fb`, `bb` and `bf` differ only in their goal sets): the answer is shared.
    pub shared_domain: usize,
    /// Points scored exactly, over all pairs.
    pub exact_tests: usize,
    /// Rectangles of nodes (and refinement points) bounded in closed form, over all pairs.
    pub bounded: usize,
    /// Edges found.
    pub edges: usize,
}

impl GraphStats {
    /// The sum of two counts (of disjoint sets of pairs).
    pub fn add(&self, other: &GraphStats) -> GraphStats {
        GraphStats {
            pairs: self.pairs + other.pairs,
            in_reach: self.in_reach + other.in_reach,
            searched: self.searched + other.searched,
            rejected_closed_form: self.rejected_closed_form + other.rejected_closed_form,
            rejected_search: self.rejected_search + other.rejected_search,
            tested: self.tested + other.tested,
            shared_domain: self.shared_domain + other.shared_domain,
            exact_tests: self.exact_tests + other.exact_tests,
            bounded: self.bounded + other.bounded,
            edges: self.edges + other.edges,
        }
    }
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

    /// A checksum of every edge's ends and the bits of its witness and depth
    /// ([`hop_dynamics::math::bits_checksum`], in `(from, to)` order): equal for two graphs that
    /// agree bit for bit (an optimisation that keeps it keeps the graph).
    pub fn checksum(&self) -> u64 {
        hop_dynamics::math::bits_checksum(self.edges.iter().flat_map(|e| {
            [
                e.from as u64,
                e.to as u64,
                e.witness.y.to_bits(),
                e.witness.z.to_bits(),
                e.witness.yd.to_bits(),
                e.depth.to_bits(),
            ]
        }))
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

/// Which construction: the fast branch and bound or the exhaustive reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Method {
    Fast,
    Reference,
}

/// The domain boxes of targets sorted by their lower `y` end, `(y_lo, y_hi, id)`, and the widest
/// box's extent in `y` (so that a source finds the boxes that can overlap its goal box by two
/// binary searches, not by a scan of all targets).
pub(crate) struct TargetsByY {
    boxes: Vec<(Real, Real, usize)>,
    max_width: Real,
}

impl TargetsByY {
    pub(crate) fn len(&self) -> usize {
        self.boxes.len()
    }

    /// The boxes whose `y` range can meet `[lo, hi]`: every box starting in
    /// `[lo - max_width, hi]` (a box starting earlier ends before `lo`).
    fn near(&self, lo: Real, hi: Real) -> &[(Real, Real, usize)] {
        let start = self
            .boxes
            .partition_point(|&(b, _, _)| b < lo - self.max_width);
        let end = self.boxes.partition_point(|&(b, _, _)| b <= hi);
        &self.boxes[start..end.max(start)]
    }
}

/// The domain boxes of `targets`, sorted by their lower `y` end.
pub(crate) fn targets_by_y(policies: &[Policy], targets: &[usize]) -> TargetsByY {
    let mut by_y: Vec<(Real, Real, usize)> = targets
        .iter()
        .filter_map(|&id| {
            let p = policies.get(id)?;
            p.domain_box().map(|b| (b.y.lo, b.y.hi, id))
        })
        .collect();
    by_y.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
    by_y.dedup_by_key(|t| t.2);
    let max_width = by_y.iter().map(|&(lo, hi, _)| hi - lo).fold(0.0, Real::max);
    TargetsByY {
        boxes: by_y,
        max_width,
    }
}

/// The edges leaving `from` towards the candidate targets `by_y`, sorted by target, and the counts.
pub(crate) fn edges_from(
    model: &Model,
    policies: &[Policy],
    by_y: &TargetsByY,
    from: &Policy,
    options: &GraphOptions,
    method: Method,
    marks: &HashMap<MarkKey, SharedMarks>,
) -> (Vec<Edge>, GraphStats) {
    let mut stats = GraphStats::default();
    let mut out = Vec::new();
    let Some(goal_box) = from.goal_box() else {
        return (out, stats);
    };
    let n = options.grid.nodes;
    let grid = match method {
        Method::Fast => match marks.get(&mark_key(from, n)) {
            Some(shared) => GoalGrid::with_shared(model, from, n, shared),
            None => GoalGrid::new(model, from, n),
        },
        Method::Reference => GoalGrid::exhaustive(model, from, n),
    };
    let Some(grid) = grid else {
        return (out, stats);
    };
    // The searched targets' answers, with their domain box's lower y end (the order of `near`).
    let mut shared: Vec<(Real, DomainKey, Option<Witness>)> = Vec::new();
    let mut scratch = Scratch::default();
    // Domain boxes sorted by their lower y end: only those near the goal box can overlap it.
    let near = by_y.near(goal_box.y.lo, goal_box.y.hi);
    for &(lo, hi, to) in near {
        if hi < goal_box.y.lo {
            continue;
        }
        stats.in_reach += 1;
        let target = &policies[to];
        let Some(domain_box) = target.domain_box() else {
            continue;
        };
        if goal_box.intersect(&domain_box).is_none() {
            continue;
        }
        stats.searched += 1;
        let found = match method {
            Method::Fast => {
                // Kinds that differ only in their goal sets (ff and fb, bb and bf) share the
                // domain: the search towards the second gives what it gave towards the first.
                // The same domain has the same box: only the latest answers, those of boxes
                // starting at the same `y` (contiguous in `near`), can be its.
                let key = domain_key(target);
                let earlier = shared
                    .iter()
                    .rev()
                    .take_while(|(l, _, _)| *l == lo)
                    .find(|(_, k, _)| *k == key);
                if let Some((_, _, w)) = earlier {
                    stats.shared_domain += 1;
                    if let Some(w) = *w {
                        out.push(edge(from, to, target, w));
                    }
                    continue;
                }
                let mut work = PairWork::default();
                let w = witness_with(
                    model,
                    from,
                    target,
                    &grid,
                    &options.grid,
                    &mut work,
                    &mut scratch,
                );
                stats.exact_tests += work.exact_tests;
                stats.bounded += work.bounded;
                if work.rejected_closed_form {
                    stats.rejected_closed_form += 1;
                } else if work.exact_tests == 0 {
                    stats.rejected_search += 1;
                } else {
                    stats.tested += 1;
                }
                shared.push((lo, key, w));
                w
            }
            Method::Reference => {
                stats.tested += 1;
                witness_reference(model, from, target, &grid, &options.grid)
            }
        };
        if let Some(w) = found {
            out.push(edge(from, to, target, w));
        }
    }
    out.sort_by_key(|e| e.to);
    stats.edges = out.len();
    (out, stats)
}

/// The edge `from -> to` with witness `w`.
fn edge(from: &Policy, to: usize, target: &Policy, w: Witness) -> Edge {
    Edge {
        from: from.id(),
        to,
        witness: w.state,
        depth: w.depth,
        height: w.state.z - target.surface_height(),
    }
}

/// What a policy's domain, its safety depth and its part of the witness search depend on: the
/// section, the speed range, the energy range and the minimum height (bits).
type DomainKey = (usize, [u64; 5]);

fn domain_key(p: &Policy) -> DomainKey {
    let (v, e) = (p.speed_in(), p.energy());
    (
        p.section().index,
        [
            v.lo.to_bits(),
            v.hi.to_bits(),
            e.lo.to_bits(),
            e.hi.to_bits(),
            p.min_height().to_bits(),
        ],
    )
}

/// The edges from every policy of `sources` to those of `targets`, in parallel over the sources,
/// sorted by `(from, to)` (sources in id order, each source's edges by target), with the counts;
/// `progress` is called once per source done.
pub(crate) fn edges_over(
    model: &Model,
    policies: &[Policy],
    sources: &[usize],
    targets: &[usize],
    options: &GraphOptions,
    method: Method,
    progress: &(dyn Fn() + Sync),
) -> (Vec<Edge>, GraphStats) {
    let by_y = targets_by_y(policies, targets);
    let mut sources: Vec<usize> = sources
        .iter()
        .copied()
        .filter(|&i| i < policies.len())
        .collect();
    sources.sort_unstable();
    sources.dedup();
    // One pool for both stages: the shared marks, then the sources.
    let results: Vec<(Vec<Edge>, GraphStats)> = run(options.threads, || {
        let marks = match method {
            Method::Fast => shared_marks(model, policies, &sources, options),
            Method::Reference => HashMap::new(),
        };
        let per_source = |&i: &usize| {
            let r = edges_from(
                model,
                policies,
                &by_y,
                &policies[i],
                options,
                method,
                &marks,
            );
            progress();
            r
        };
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            sources.par_iter().map(per_source).collect()
        }
        #[cfg(not(feature = "parallel"))]
        {
            sources.iter().map(per_source).collect()
        }
    });
    let mut stats = GraphStats {
        pairs: sources.len() * by_y.len(),
        ..GraphStats::default()
    };
    let mut edges = Vec::new();
    for (e, s) in results {
        stats = stats.add(&s);
        edges.extend(e);
    }
    debug_assert!(
        edges
            .windows(2)
            .all(|w| (w[0].from, w[0].to) < (w[1].from, w[1].to))
    );
    (edges, stats)
}

/// Builds the prepares graph over `policies` (ids must equal their indices).
///
/// The result does not depend on the number of threads: each policy's edges are searched
/// deterministically and collected in id order; an edge depends only on the model, its two
/// policies and the options. `progress` is called once per policy done.
pub fn build(
    model: &Model,
    policies: &[Policy],
    options: &GraphOptions,
    progress: &(dyn Fn() + Sync),
) -> PreparesGraph {
    build_with(model, policies, options, Method::Fast, progress)
}

/// The same graph by the exhaustive reference search (every node of the grid scored exactly):
/// equal to [`build`] edge for edge, many times slower. For tests and benchmarks.
pub fn build_reference(
    model: &Model,
    policies: &[Policy],
    options: &GraphOptions,
    progress: &(dyn Fn() + Sync),
) -> PreparesGraph {
    build_with(model, policies, options, Method::Reference, progress)
}

fn build_with(
    model: &Model,
    policies: &[Policy],
    options: &GraphOptions,
    method: Method,
    progress: &(dyn Fn() + Sync),
) -> PreparesGraph {
    debug_assert!(policies.iter().enumerate().all(|(i, p)| p.id() == i));
    let all: Vec<usize> = (0..policies.len()).collect();
    let (edges, mut stats) = edges_over(model, policies, &all, &all, options, method, progress);
    stats.pairs = policies.len() * policies.len();
    tracing::debug!(?stats, "prepares graph built");
    PreparesGraph::from_edges(policies.len(), edges, stats)
}

/// The certified velocity marks of the sources' grids, once per [`MarkKey`] (the same kind and
/// level on every section): certified on the first source of each key (in id order), in parallel.
/// Any policy of the key gives marks that hold every feasible node of the others' grids, so the
/// edges never depend on which one was certified.
fn shared_marks(
    model: &Model,
    policies: &[Policy],
    sources: &[usize],
    options: &GraphOptions,
) -> HashMap<MarkKey, SharedMarks> {
    let n = options.grid.nodes;
    let mut firsts: Vec<(MarkKey, usize)> = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for &i in sources {
        let key = mark_key(&policies[i], n);
        if policies[i].goal_box().is_some() && seen.insert(key) {
            firsts.push((key, i));
        }
    }
    let certify =
        |&(key, i): &(MarkKey, usize)| SharedMarks::of(model, &policies[i], n).map(|m| (key, m));
    // On the caller's pool (`edges_over` runs this inside its `run`).
    #[cfg(feature = "parallel")]
    let certified: Vec<Option<(MarkKey, SharedMarks)>> = {
        use rayon::prelude::*;
        firsts.par_iter().map(certify).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let certified: Vec<Option<(MarkKey, SharedMarks)>> = firsts.iter().map(certify).collect();
    certified.into_iter().flatten().collect()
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
