//! The fast construction against the exhaustive reference, and `edges_between`.

use hop_graph::search::{DEPTH_TOLERANCE, GoalGrid};
use hop_graph::{
    Edge, GraphOptions, MarkCache, PairGroup, build, build_keeping_marks, build_reference,
    edges_between, edges_between_groups, reference_edges_between,
};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::*;

/// Compares fast edges with the reference's over the same pairs: the same pairs, and each fast
/// witness at least as deep as the reference's deepest node up to the search's tolerance
/// `DEPTH_TOLERANCE` (the
/// reference runs without refinement; both are exact: the fast witnesses are checked in
/// `every_edge_holds_an_exact_witness`, the reference's here).
fn compare(name: &str, w: &World, fast: &[Edge], reference: &[Edge]) {
    let pairs = |e: &[Edge]| e.iter().map(|e| (e.from, e.to)).collect::<Vec<_>>();
    let (f, r) = (pairs(fast), pairs(reference));
    let missed: Vec<_> = r.iter().filter(|p| f.binary_search(p).is_err()).collect();
    let extra: Vec<_> = f.iter().filter(|p| r.binary_search(p).is_err()).collect();
    assert!(
        missed.is_empty() && extra.is_empty(),
        "{name}: {} reference edges missed ({:?}...), {} edges not in the reference ({:?}...)",
        missed.len(),
        missed.iter().take(5).collect::<Vec<_>>(),
        extra.len(),
        extra.iter().take(5).collect::<Vec<_>>()
    );
    let mut worst: f64 = 0.0;
    let mut identical = 0;
    for (a, b) in fast.iter().zip(reference) {
        let (from, to) = (&w.policies[b.from], &w.policies[b.to]);
        assert!(
            from.goal_contains(&w.model, &b.witness) && to.domain_contains(&w.model, &b.witness),
            "{name}: reference witness not exact"
        );
        worst = worst.max(b.depth - a.depth);
        identical += usize::from(a == b);
    }
    println!(
        "{name}: {} edges equal to the reference's; {identical} identical witnesses; the reference's \
         deepest node is at most {worst:.2e} deeper than the fast witness",
        fast.len()
    );
    assert!(
        worst <= DEPTH_TOLERANCE + 1e-12,
        "{name}: a reference node is {worst} deeper than the fast witness"
    );
}

#[test]
fn the_fast_graph_equals_the_reference_on_the_small_terrain() {
    let w = small();
    let options = reference_options();
    let reference = build_reference(&w.model, &w.policies, &options, &|| {});
    compare("small", w, w.graph.edges(), reference.edges());
    println!(
        "fast {:?}\nreference {:?}",
        w.graph.stats(),
        reference.stats()
    );
}

/// The reference's options: the default grid, no refinement (its best node, which the fast
/// witness must match before its own refinement), four threads.
fn reference_options() -> GraphOptions {
    let mut options = GraphOptions {
        threads: Some(4),
        ..Default::default()
    };
    options.grid.refine = 0;
    options
}

/// The reference is slow: it is run from a random tenth of the sources to every target.
fn compare_from_some_sources(name: &str, w: &World, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let sources: Vec<usize> = (0..w.policies.len())
        .filter(|_| rng.random_bool(0.1))
        .collect();
    let all: Vec<usize> = (0..w.policies.len()).collect();
    let options = reference_options();
    let reference = reference_edges_between(&w.model, &w.policies, &sources, &all, &options);
    let fast: Vec<Edge> = w
        .graph
        .edges()
        .iter()
        .filter(|e| sources.binary_search(&e.from).is_ok())
        .copied()
        .collect();
    assert!(reference.len() > 500, "{name}: too few edges to compare");
    compare(name, w, &fast, &reference);
}

#[test]
fn the_fast_graph_equals_the_reference_on_the_paper_terrain() {
    compare_from_some_sources("e2e", e2e(), 1);
}

#[test]
fn the_fast_graph_equals_the_reference_on_a_generated_terrain() {
    compare_from_some_sources("random", random(), 2);
}

#[test]
fn certified_velocity_marks_hold_every_feasible_node() {
    for (name, w) in [("small", small()), ("e2e", e2e()), ("random", random())] {
        let (mut feasible, mut marked) = (0, 0);
        for p in &w.policies {
            for n in [7, 64] {
                let fast = GoalGrid::new(&w.model, p, n);
                let exhaustive = GoalGrid::exhaustive(&w.model, p, n);
                let (Some(fast), Some(exhaustive)) = (fast, exhaustive) else {
                    assert!(p.goal_box().is_none(), "{name}: {} has a box", p.name());
                    continue;
                };
                for a in 0..n {
                    for c in 0..n {
                        assert!(
                            fast.is_marked(a, c) || !exhaustive.is_marked(a, c),
                            "{name}: {} node ({a}, {c}) of {n} is feasible but not marked",
                            p.name()
                        );
                    }
                }
                feasible += exhaustive.feasible_count();
                marked += fast.feasible_count();
            }
        }
        println!("{name}: {feasible} feasible nodes, {marked} marked");
        assert!(feasible > 0, "{name}: no feasible node at all");
        // The certification is worth its name: few infeasible nodes stay marked.
        assert!(
            marked * 10 <= feasible * 13,
            "{name}: {marked} marked, {feasible} feasible"
        );
    }
}

#[test]
fn edges_between_all_policies_is_the_graph() {
    for (name, w) in [("small", small()), ("random", random())] {
        let all: Vec<usize> = (0..w.policies.len()).collect();
        let options = GraphOptions {
            threads: Some(2),
            ..Default::default()
        };
        let edges = edges_between(&w.model, &w.policies, &all, &all, &options);
        assert_eq!(edges.as_slice(), w.graph.edges(), "{name}");
    }
}

#[test]
fn edges_between_subsets_are_the_subsets_of_the_graph() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for (name, w) in [("small", small()), ("random", random())] {
        let n = w.policies.len();
        for round in 0..6 {
            let mut ids: Vec<usize> = (0..n).collect();
            ids.shuffle(&mut rng);
            let sources: Vec<usize> = ids[..rng.random_range(1..n / 3)].to_vec();
            ids.shuffle(&mut rng);
            let targets: Vec<usize> = ids[..rng.random_range(1..n / 2)].to_vec();
            let options = GraphOptions {
                threads: Some(1 + round % 2),
                ..Default::default()
            };
            let edges = edges_between(&w.model, &w.policies, &sources, &targets, &options);
            let expected: Vec<Edge> = w
                .graph
                .edges()
                .iter()
                .filter(|e| sources.contains(&e.from) && targets.contains(&e.to))
                .copied()
                .collect();
            assert_eq!(edges, expected, "{name}: round {round}");
        }
    }
}

#[test]
fn grouped_searches_with_a_mark_cache_are_the_subsets_of_the_graph() {
    // Disjoint groups of pairs in one search, with a cache empty, filled by a build, or filled
    // by an earlier grouped search: each group's edges are the graph's between its policies.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for (name, w) in [("small", small()), ("random", random())] {
        let n = w.policies.len();
        let options = GraphOptions::default();
        let mut warm = MarkCache::default();
        let graph = build_keeping_marks(&w.model, &w.policies, &options, &mut warm, &|| {});
        assert_eq!(
            graph.edges(),
            w.graph.edges(),
            "{name}: build_keeping_marks"
        );
        assert!(!warm.is_empty(), "{name}: the build certified marks");
        let mut reused = MarkCache::default();
        for round in 0..4 {
            let mut ids: Vec<usize> = (0..n).collect();
            ids.shuffle(&mut rng);
            let cut = rng.random_range(1..n / 2);
            let (first, second) = ids.split_at(cut);
            let (first, second) = (first.to_vec(), second[..second.len().min(n / 4)].to_vec());
            let targets_a: Vec<usize> = (0..n).collect();
            let mut targets_b = ids.clone();
            targets_b.truncate(rng.random_range(1..n));
            let groups = [
                PairGroup {
                    sources: &first,
                    targets: &targets_a,
                },
                PairGroup {
                    sources: &second,
                    targets: &targets_b,
                },
            ];
            let expected: Vec<Edge> = w
                .graph
                .edges()
                .iter()
                .filter(|e| {
                    (first.contains(&e.from) && targets_a.contains(&e.to))
                        || (second.contains(&e.from) && targets_b.contains(&e.to))
                })
                .copied()
                .collect();
            for (label, cache) in [
                ("empty", &mut MarkCache::default()),
                ("from the build", &mut warm.clone()),
                ("reused", &mut reused),
            ] {
                let (edges, stats) =
                    edges_between_groups(&w.model, &w.policies, &groups, &options, cache);
                assert_eq!(edges, expected, "{name}: round {round}, cache {label}");
                assert_eq!(stats.edges, edges.len(), "{name}: round {round}, {label}");
            }
        }
    }
}

#[test]
fn a_graph_over_a_subset_of_policies_keeps_their_edges() {
    // An edge depends only on its two policies: the graph of the policies of the first half of
    // the map (re-numbered) holds exactly the edges of the whole graph between them.
    let w = small();
    let half = w.policies.len() / 2;
    let sub = &w.policies[..half];
    let graph = build(&w.model, sub, &GraphOptions::default(), &|| {});
    let expected: Vec<Edge> = w
        .graph
        .edges()
        .iter()
        .filter(|e| e.from < half && e.to < half)
        .copied()
        .collect();
    assert_eq!(graph.edges(), expected.as_slice());
}

/// The velocity margin that certifies the marks: `>= 0` exactly where the velocity test holds,
/// and 1-Lipschitz in the liftoff velocity (on pairs of points sampled in the goal boxes).
#[test]
fn the_velocity_margin_has_the_sign_of_the_test_and_is_1_lipschitz() {
    use hop_dynamics::Vector2;
    let w = e2e();
    let g = w.model.gravity();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let (mut inside, mut outside, mut worst) = (0, 0, 0.0f64);
    for p in w.policies.iter().step_by(7) {
        let Some(b) = p.goal_box() else { continue };
        let velocity = |yd: f64, z: f64| {
            Vector2::new(yd, (2.0 * g * (z - p.surface_height())).max(0.0).sqrt())
        };
        for _ in 0..200 {
            let (yd, z) = (b.yd.lerp(rng.random()), b.z.lerp(rng.random()));
            let v = velocity(yd, z);
            let m = p.goal_velocity_margin(v).unwrap();
            let feasible = p.goal_velocity_contains(&w.model, yd, z);
            if b.yd.contains(yd) && z > p.surface_height() {
                assert_eq!(
                    m >= 0.0,
                    feasible,
                    "{}: margin {m} at ({yd}, {z})",
                    p.name()
                );
            }
            if feasible {
                inside += 1
            } else {
                outside += 1
            }
            let u = velocity(b.yd.lerp(rng.random()), b.z.lerp(rng.random()));
            let other = p.goal_velocity_margin(u).unwrap();
            let ratio = (m - other).abs() / (v - u).length().max(1e-12);
            worst = worst.max(ratio);
        }
    }
    println!("{inside} feasible and {outside} infeasible samples; largest slope {worst:.4}");
    assert!(inside > 100 && outside > 100);
    assert!(
        worst <= 1.0 + 1e-9,
        "the margin is not 1-Lipschitz: slope {worst}"
    );
}

#[test]
fn the_checksum_tells_graphs_apart_by_one_bit() {
    let w = small();
    let edges = w.graph.edges().to_vec();
    let same =
        hop_graph::PreparesGraph::from_edges(w.policies.len(), edges.clone(), w.graph.stats());
    assert_eq!(same.checksum(), w.graph.checksum());
    // One ulp of one witness, the depth of another, or a dropped edge changes it.
    let mut nudged = edges.clone();
    nudged[edges.len() / 2].witness.yd =
        f64::from_bits(nudged[edges.len() / 2].witness.yd.to_bits() + 1);
    let mut deeper = edges.clone();
    deeper[0].depth = f64::from_bits(deeper[0].depth.to_bits() + 1);
    let dropped = edges[1..].to_vec();
    for (what, changed) in [("witness", nudged), ("depth", deeper), ("dropped", dropped)] {
        let g = hop_graph::PreparesGraph::from_edges(w.policies.len(), changed, w.graph.stats());
        assert_ne!(g.checksum(), w.graph.checksum(), "{what}");
    }
    // Policies: the same generation gives the same checksum, one policy fewer another.
    let checksum = hop_regions::policies_checksum(&w.policies);
    assert_eq!(
        checksum,
        hop_regions::policies_checksum(&w.policies.clone())
    );
    assert_ne!(checksum, hop_regions::policies_checksum(&w.policies[1..]));
}
