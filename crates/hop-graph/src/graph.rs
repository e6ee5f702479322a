//! Construction and storage of the prepares graph.

use hop_dynamics::{Apex, Interval, Real};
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
    /// Indices into `edges` of the edges that end at each policy, policy by policy: those of
    /// policy `j` are `incoming[incoming_start[j]..incoming_start[j + 1]]`, in `edges` order.
    incoming: Vec<usize>,
    /// `policy_count + 1` offsets into `incoming`.
    incoming_start: Vec<usize>,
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
        let range = match (self.incoming_start.get(id), self.incoming_start.get(id + 1)) {
            (Some(&lo), Some(&hi)) => lo..hi,
            _ => 0..0,
        };
        self.incoming[range].iter().map(|&e| &self.edges[e])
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

    /// The graph of two edge lists, each sorted by `(from, to)`, with no pair in both (the kept
    /// and the searched edges of a repair): merged in place from the back into `first`'s
    /// allocation, the incoming-edge index filled in the same pass. The same graph as
    /// [`PreparesGraph::from_edges`] of their concatenation.
    pub fn from_sorted_runs(
        policy_count: usize,
        first: Vec<Edge>,
        second: Vec<Edge>,
        stats: GraphStats,
    ) -> Self {
        let graph = Self::merged_and_indexed(policy_count, first, second, stats);
        debug_assert!(
            graph
                .edges
                .windows(2)
                .all(|w| (w[0].from, w[0].to) < (w[1].from, w[1].to))
        );
        graph
    }

    /// [`PreparesGraph::from_sorted_runs`] without the check that no pair repeats (a counting
    /// sort of the edges by target, filled while the runs are merged).
    fn merged_and_indexed(
        policy_count: usize,
        mut first: Vec<Edge>,
        second: Vec<Edge>,
        stats: GraphStats,
    ) -> Self {
        let key = |e: &Edge| (e.from, e.to);
        debug_assert!(first.is_sorted_by_key(key) && second.is_sorted_by_key(key));
        let mut incoming_start = vec![0usize; policy_count + 1];
        for e in first.iter().chain(&second).filter(|e| e.to < policy_count) {
            incoming_start[e.to + 1] += 1;
        }
        for j in 1..incoming_start.len() {
            incoming_start[j] += incoming_start[j - 1];
        }
        // Filled from the back with falling slots: each target's list ends up rising.
        let mut next = incoming_start[1..].to_vec();
        let mut incoming = vec![0usize; incoming_start[policy_count]];
        let mut place = |slot: usize, e: &Edge| {
            if e.to < policy_count {
                next[e.to] -= 1;
                incoming[next[e.to]] = slot;
            }
        };
        let k = first.len();
        if let Some(&filler) = second.first() {
            first.resize(k + second.len(), filler);
        }
        // `first[..i]` and `second[..j]` are still to place, the slots above `i + j` are placed.
        let (mut i, mut j) = (k, second.len());
        while j > 0 {
            let slot = i + j - 1;
            if i > 0 && key(&first[i - 1]) > key(&second[j - 1]) {
                first[slot] = first[i - 1];
                i -= 1;
            } else {
                first[slot] = second[j - 1];
                j -= 1;
            }
            place(slot, &first[slot]);
        }
        // The rest of `first` is in place already.
        for slot in (0..i).rev() {
            place(slot, &first[slot]);
        }
        let stats = GraphStats {
            edges: first.len(),
            ..stats
        };
        Self {
            policy_count,
            edges: first,
            incoming,
            incoming_start,
            stats,
        }
    }

    /// Builds the graph from explicit edges (any order), for tests and tools.
    pub fn from_edges(policy_count: usize, mut edges: Vec<Edge>, stats: GraphStats) -> Self {
        if !edges.is_sorted_by_key(|e| (e.from, e.to)) {
            edges.sort_by_key(|e| (e.from, e.to));
        }
        Self::merged_and_indexed(policy_count, edges, Vec::new(), stats)
    }
}

/// Which construction: the fast branch and bound or the exhaustive reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Method {
    Fast,
    Reference,
}

/// Policies' domain boxes sorted by their lower `y` end, `(y_lo, y_hi, id)`, and the widest
/// box's extent in `y`: the boxes that can meet a range in `y` are found by two binary searches,
/// not by a scan of all of them (the graph's candidate targets of a source, a repair's).
#[derive(Debug, Clone)]
pub struct TargetsByY {
    boxes: Vec<(Real, Real, usize)>,
    max_width: Real,
}

impl TargetsByY {
    /// The domain boxes of the policies `ids` (those without a domain left out; an id out of
    /// range or repeated counts once at most).
    pub fn new(policies: &[Policy], ids: &[usize]) -> Self {
        let mut boxes: Vec<(Real, Real, usize)> = ids
            .iter()
            .filter_map(|&id| {
                let p = policies.get(id)?;
                p.domain_box().map(|b| (b.y.lo, b.y.hi, id))
            })
            .collect();
        boxes.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
        boxes.dedup_by_key(|t| t.2);
        let max_width = boxes
            .iter()
            .map(|&(lo, hi, _)| hi - lo)
            .fold(0.0, Real::max);
        Self { boxes, max_width }
    }

    /// Number of boxes.
    pub fn len(&self) -> usize {
        self.boxes.len()
    }

    /// Whether there is no box.
    pub fn is_empty(&self) -> bool {
        self.boxes.is_empty()
    }

    /// The ids whose domain box meets `y` in `y`, in the boxes' order.
    pub fn meeting(&self, y: Interval) -> impl Iterator<Item = usize> + '_ {
        self.near(y.lo, y.hi)
            .iter()
            .filter(move |&&(_, hi, _)| hi >= y.lo)
            .map(|&(_, _, id)| id)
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
    // Domain boxes sorted by their lower y end: only those near the goal box can overlap it.
    let near = by_y.near(goal_box.y.lo, goal_box.y.hi);
    // The searched targets' answers, with their domain box's lower y end (the order of `near`).
    let mut shared: Vec<(Real, DomainKey, Option<Witness>)> = Vec::with_capacity(near.len());
    let mut scratch = Scratch::default();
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
/// section, the speed range, the energy range and the minimum height (bits). Fields, not an
/// array: an array of the bits compared through a `memcmp` call, once per searched target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct DomainKey {
    section: usize,
    speed: (u64, u64),
    energy: (u64, u64),
    min_height: u64,
}

fn domain_key(p: &Policy) -> DomainKey {
    let (v, e) = (p.speed_in(), p.energy());
    DomainKey {
        section: p.section().index,
        speed: (v.lo.to_bits(), v.hi.to_bits()),
        energy: (e.lo.to_bits(), e.hi.to_bits()),
        min_height: p.min_height().to_bits(),
    }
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
    let mut cache = MarkCache::default();
    edges_over_groups(
        model,
        policies,
        &[PairGroup { sources, targets }],
        options,
        method,
        &mut cache,
        progress,
    )
}

/// Sources to search against targets: one group of [`crate::edges_between_groups`].
#[derive(Debug, Clone, Copy)]
pub struct PairGroup<'a> {
    /// Ids of the preparing policies.
    pub sources: &'a [usize],
    /// Ids of the policies they may prepare.
    pub targets: &'a [usize],
}

/// The certified velocity marks of goal grids ([`crate::search::GoalGrid`]), kept between
/// searches: an incremental repair certifies each kind and level once, not once per repair.
///
/// A policy's marks are a function of the model's parameters, the grid size and its kind and
/// level (its speed, energy and control ranges), not of the terrain, so the cache stays valid across map
/// changes; it empties itself when asked for another model's parameters. Any policy of a key
/// gives marks that hold every feasible node of the others' grids, so the edges never depend on
/// what the cache holds (only the work does).
#[derive(Debug, Clone, Default)]
pub struct MarkCache {
    params: Option<hop_dynamics::Params>,
    marks: HashMap<MarkKey, SharedMarks>,
}

impl MarkCache {
    /// Keys certified so far.
    pub fn len(&self) -> usize {
        self.marks.len()
    }

    /// Whether nothing is certified yet.
    pub fn is_empty(&self) -> bool {
        self.marks.is_empty()
    }
}

/// The edges of every group (each source of a group against that group's targets), in parallel
/// over all the sources of all groups, sorted by `(from, to)`, with the counts (`pairs` counts
/// `sources x targets` per group). The groups' pairs must be distinct. `cache` supplies and
/// receives the certified marks.
pub(crate) fn edges_over_groups(
    model: &Model,
    policies: &[Policy],
    groups: &[PairGroup<'_>],
    options: &GraphOptions,
    method: Method,
    cache: &mut MarkCache,
    progress: &(dyn Fn() + Sync),
) -> (Vec<Edge>, GraphStats) {
    if cache.params != Some(*model.params()) {
        cache.params = Some(*model.params());
        cache.marks.clear();
    }
    let mut stats = GraphStats::default();
    let mut by_ys = Vec::with_capacity(groups.len());
    let mut jobs: Vec<(usize, usize)> = Vec::new();
    for (g, group) in groups.iter().enumerate() {
        let by_y = TargetsByY::new(policies, group.targets);
        let mut sources: Vec<usize> = group
            .sources
            .iter()
            .copied()
            .filter(|&i| i < policies.len())
            .collect();
        sources.sort_unstable();
        sources.dedup();
        stats.pairs += sources.len() * by_y.len();
        jobs.extend(sources.into_iter().map(|i| (g, i)));
        by_ys.push(by_y);
    }
    let marks = &mut cache.marks;
    // One pool for both stages: the missing marks, then the sources.
    let results: Vec<(Vec<Edge>, GraphStats)> = run(options.threads, || {
        if method == Method::Fast {
            let sources: Vec<usize> = jobs.iter().map(|&(_, i)| i).collect();
            let missing = shared_marks(model, policies, &sources, options, marks);
            marks.extend(missing);
        }
        let marks = &*marks;
        let per_source = |&(g, i): &(usize, usize)| {
            let r = edges_from(
                model,
                policies,
                &by_ys[g],
                &policies[i],
                options,
                method,
                marks,
            );
            progress();
            r
        };
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            // One source per piece: the sources' costs differ by two orders of magnitude and
            // come in runs (a section's policies, a group's), and a piece rayon has started is
            // not split again, so longer pieces leave one thread waiting on another's run.
            jobs.par_iter().with_max_len(1).map(per_source).collect()
        }
        #[cfg(not(feature = "parallel"))]
        {
            jobs.iter().map(per_source).collect()
        }
    });
    // Each job's edges leave its source, sorted by target: in source order (the sort is
    // stable, so a source's jobs keep their group order), they are sorted unless a source is in
    // two groups.
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by_key(|&k| jobs[k].1);
    let mut results: Vec<Option<(Vec<Edge>, GraphStats)>> = results.into_iter().map(Some).collect();
    // Grown as the sources' lists are freed (reserving the total at once would hold every edge
    // twice at the peak).
    let mut edges = Vec::new();
    for k in order {
        if let Some((e, s)) = results[k].take() {
            stats = stats.add(&GraphStats { pairs: 0, ..s });
            edges.extend(e);
        }
    }
    if !edges.is_sorted_by_key(|e| (e.from, e.to)) {
        edges.sort_unstable_by_key(|e| (e.from, e.to));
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

/// [`build`], keeping the certified goal-grid marks in `cache` (those it lacks are certified
/// and added): a later [`crate::edges_between_groups`] over the same model parameters, as in an
/// incremental repair, then certifies nothing again. The same graph as [`build`].
pub fn build_keeping_marks(
    model: &Model,
    policies: &[Policy],
    options: &GraphOptions,
    cache: &mut MarkCache,
    progress: &(dyn Fn() + Sync),
) -> PreparesGraph {
    debug_assert!(policies.iter().enumerate().all(|(i, p)| p.id() == i));
    let all: Vec<usize> = (0..policies.len()).collect();
    let groups = [PairGroup {
        sources: &all,
        targets: &all,
    }];
    let (edges, mut stats) = edges_over_groups(
        model,
        policies,
        &groups,
        options,
        Method::Fast,
        cache,
        progress,
    );
    stats.pairs = policies.len() * policies.len();
    tracing::debug!(?stats, "prepares graph built");
    PreparesGraph::from_edges(policies.len(), edges, stats)
}

fn build_with(
    model: &Model,
    policies: &[Policy],
    options: &GraphOptions,
    method: Method,
    progress: &(dyn Fn() + Sync),
) -> PreparesGraph {
    if method == Method::Fast {
        return build_keeping_marks(
            model,
            policies,
            options,
            &mut MarkCache::default(),
            progress,
        );
    }
    debug_assert!(policies.iter().enumerate().all(|(i, p)| p.id() == i));
    let all: Vec<usize> = (0..policies.len()).collect();
    let (edges, mut stats) = edges_over(model, policies, &all, &all, options, method, progress);
    stats.pairs = policies.len() * policies.len();
    tracing::debug!(?stats, "prepares graph built");
    PreparesGraph::from_edges(policies.len(), edges, stats)
}

/// The certified velocity marks of the sources' grids that `known` lacks, once per [`MarkKey`]
/// (the same kind and level on every section): certified on the first source of each key (in
/// the order given), in parallel. Any policy of the key gives marks that hold every feasible
/// node of the others' grids, so the edges never depend on which one was certified.
fn shared_marks(
    model: &Model,
    policies: &[Policy],
    sources: &[usize],
    options: &GraphOptions,
    known: &HashMap<MarkKey, SharedMarks>,
) -> HashMap<MarkKey, SharedMarks> {
    let n = options.grid.nodes;
    let mut firsts: Vec<(MarkKey, usize)> = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for &i in sources {
        let key = mark_key(&policies[i], n);
        if policies[i].goal_box().is_some() && !known.contains_key(&key) && seen.insert(key) {
            firsts.push((key, i));
        }
    }
    let certify =
        |&(key, i): &(MarkKey, usize)| SharedMarks::of(model, &policies[i], n).map(|m| (key, m));
    // On the caller's pool (`edges_over_groups` runs this inside its `run`).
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
