//! Integration tests of the prepares graph: determinism over threads, exact witnesses, sound
//! pruning, and the views (`preparing`, petgraph).

mod common;
mod reference;

use common::*;
use hop_dynamics::Apex;
use hop_graph::{Edge, GraphStats, PreparesGraph};
use hop_regions::{Aabb, Model};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The edge as bits: equal iff identical.
fn bits(e: &Edge) -> (usize, usize, [u64; 3], u64, u64) {
    let w = e.witness;
    (
        e.from,
        e.to,
        [w.y.to_bits(), w.z.to_bits(), w.yd.to_bits()],
        e.depth.to_bits(),
        e.height.to_bits(),
    )
}

#[test]
fn the_graph_does_not_depend_on_the_thread_count() {
    for (name, terrain, shared) in [
        ("small", small_terrain(), small()),
        ("e2e", hop_fixtures::paper_terrain(), e2e()),
    ] {
        let single = World::new(&terrain, Some(1));
        let (a, b) = (single.graph.edges(), shared.graph.edges());
        assert_eq!(a.len(), b.len(), "{name}: edge counts on 1 and 4 threads");
        for (x, y) in a.iter().zip(b) {
            assert_eq!(bits(x), bits(y), "{name}: edges differ");
        }
        assert_eq!(
            single.graph.stats(),
            shared.graph.stats(),
            "{name}: stats differ"
        );
        assert_eq!(single.graph, shared.graph, "{name}");
        println!(
            "{name}: {} policies, {:?}",
            single.policies.len(),
            single.graph.stats()
        );
    }
}

#[test]
fn every_edge_holds_an_exact_witness() {
    for (name, w) in [("small", small()), ("e2e", e2e())] {
        let edges = w.graph.edges();
        assert!(!edges.is_empty(), "{name}: no edges");
        for pair in edges.windows(2) {
            assert!(
                (pair[0].from, pair[0].to) < (pair[1].from, pair[1].to),
                "{name}: not sorted or duplicated"
            );
        }
        for e in edges {
            let (from, to) = (&w.policies[e.from], &w.policies[e.to]);
            let x = e.witness;
            assert!(
                from.goal_contains(&w.model, &x),
                "{name}: witness {x:?} not in G_f({})",
                from.name()
            );
            assert!(
                to.domain_contains(&w.model, &x),
                "{name}: witness {x:?} not in D({})",
                to.name()
            );
            assert!(
                e.depth > 0.0 && e.depth <= 0.5,
                "{name}: depth {} of {} -> {} at {x:?}",
                e.depth,
                from.name(),
                to.name()
            );
            assert_eq!(
                e.depth.to_bits(),
                hop_regions::handover_safety(&w.model, from, to, &x).to_bits(),
                "{name}: depth is not the hand-over safety"
            );
            assert!(e.depth <= to.safety_depth(&w.model, &x));
            assert!(
                e.depth <= to.domain_depth(&w.model, &x),
                "{name}: safety depth beyond the domain depth"
            );
            assert_eq!(
                e.height,
                x.z - to.surface_height(),
                "{name}: flight height of the witness"
            );
            let (gb, db) = (from.goal_box().unwrap(), to.domain_box().unwrap());
            assert!(
                gb.contains(&x) && db.contains(&x),
                "{name}: witness outside the boxes"
            );
            assert!(gb.intersect(&db).is_some());
        }
    }
}

#[test]
fn stats_are_consistent() {
    for (name, w) in [("small", small()), ("e2e", e2e())] {
        let s = w.graph.stats();
        let n = w.policies.len();
        assert_eq!(w.graph.policy_count(), n);
        assert_eq!(s.pairs, n * n, "{name}");
        assert_eq!(s.edges, w.graph.edges().len(), "{name}");
        assert!(
            s.edges <= s.searched && s.searched <= s.in_reach && s.in_reach <= s.pairs,
            "{name}: {s:?}"
        );
    }
}

/// `lo - f w, hi + f w` on every axis.
fn grown(b: &Aabb, f: f64) -> Aabb {
    let g = |i: hop_dynamics::Interval| {
        let w = i.width().max(0.05);
        hop_dynamics::Interval::new(i.lo - f * w, i.hi + f * w)
    };
    Aabb {
        y: g(b.y),
        z: g(b.z),
        yd: g(b.yd),
    }
}

/// A box around the whole map: every apex a policy can use.
fn map_box(model: &Model) -> Aabb {
    let (lo, hi) = model.surface().extent();
    let (z_lo, z_hi) = model.surface().height_range();
    Aabb {
        y: hop_dynamics::Interval::new(lo - 2.0, hi + 2.0),
        z: hop_dynamics::Interval::new(z_lo, z_hi + 4.0),
        yd: hop_dynamics::Interval::new(-3.0, 3.0),
    }
}

fn uniform(b: &Aabb, rng: &mut ChaCha8Rng) -> Apex {
    b.at([rng.random(), rng.random(), rng.random()])
}

/// A set's name, its box and its exact membership test.
type Set<'a> = (&'static str, Option<Aabb>, &'a dyn Fn(&Apex) -> bool);

/// The boxes the pruning uses hold their sets: members of `G_f` (`D`) found by uniform sampling
/// around the goal (domain) box, independently of it, all lie inside it. Policies without a box
/// have no member anywhere on the map.
fn check_boxes(name: &str, w: &World, samples: usize, rng: &mut ChaCha8Rng) -> (usize, usize) {
    let whole = map_box(&w.model);
    let (mut goals, mut states) = (0, 0);
    for p in &w.policies {
        let sets: [Set<'_>; 2] = [
            ("G_f", p.goal_box(), &|x| p.goal_contains(&w.model, x)),
            ("D", p.domain_box(), &|x| p.domain_contains(&w.model, x)),
        ];
        for (set, b, member) in sets {
            let around = b.map_or(whole, |b| grown(&b, 0.5));
            for _ in 0..samples {
                let x = uniform(&around, rng);
                if member(&x) {
                    assert!(
                        b.is_some_and(|b| b.contains(&x)),
                        "{name}: {x:?} in {set}({}) but outside its box {b:?}",
                        p.name()
                    );
                    if set == "D" { states += 1 } else { goals += 1 }
                }
            }
        }
    }
    (goals, states)
}

#[test]
fn pruning_by_boxes_loses_no_pair() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for (name, w, samples) in [("small", small(), 4000), ("e2e", e2e(), 1000)] {
        let (goals, states) = check_boxes(name, w, samples, &mut rng);
        println!("{name}: {goals} goals and {states} states sampled around the boxes, all inside");
        assert!(
            goals > w.policies.len() && states > 10 * w.policies.len(),
            "{name}: too few members hit"
        );
    }
    // Pairs the boxes reject have no common point: sampled goals of i never fall in D(j).
    let w = small();
    let goals: Vec<Vec<Apex>> = w
        .policies
        .iter()
        .map(|p| {
            (0..100)
                .filter_map(|_| p.sample_goal(&w.model, &mut rng, 20_000))
                .collect()
        })
        .collect();
    let has_edge = |i: usize, j: usize| {
        w.graph
            .edges()
            .binary_search_by_key(&(i, j), |e| (e.from, e.to))
            .is_ok()
    };
    let (mut rejected, mut meeting, mut missed) = (0, 0, 0);
    for (i, from) in w.policies.iter().enumerate() {
        for (j, to) in w.policies.iter().enumerate() {
            let boxes_meet = match (from.goal_box(), to.domain_box()) {
                (Some(a), Some(b)) => a.intersect(&b).is_some(),
                _ => false,
            };
            let meets = goals[i].iter().any(|x| to.domain_contains(&w.model, x));
            if !boxes_meet {
                rejected += 1;
                assert!(
                    !meets,
                    "{} -> {}: rejected by the boxes, yet a goal of G_f lies in D",
                    from.name(),
                    to.name()
                );
            }
            if meets {
                meeting += 1;
                missed += usize::from(!has_edge(i, j));
            }
        }
    }
    println!(
        "small: {rejected} pairs rejected by the boxes; {meeting} pairs with a sampled common point, \
         {missed} of them without an edge (missed by the witness search)"
    );
    assert!(
        meeting > 1000,
        "too few intersecting pairs found: {meeting}"
    );
    // The search may miss intersections that hold no grid node, or where the centred candidate
    // of every node is blocked by the terrain, but not many (6 of 6,979 when written).
    assert!(
        missed * 500 <= meeting,
        "the witness search misses {missed} of {meeting} intersecting pairs"
    );
}

#[test]
fn preparing_lists_exactly_the_incoming_edges() {
    for (name, w) in [("small", small()), ("e2e", e2e())] {
        let mut seen = 0;
        for j in 0..w.policies.len() {
            let listed: Vec<_> = w.graph.preparing(j).map(bits).collect();
            let expected: Vec<_> = w
                .graph
                .edges()
                .iter()
                .filter(|e| e.to == j)
                .map(bits)
                .collect();
            assert_eq!(listed, expected, "{name}: preparing({j})");
            seen += listed.len();
        }
        assert_eq!(seen, w.graph.edges().len());
        assert_eq!(
            w.graph.preparing(w.policies.len()).count(),
            0,
            "{name}: out-of-range id"
        );
    }
}

#[test]
fn petgraph_view_matches() {
    for (name, w) in [("small", small()), ("e2e", e2e())] {
        let g = w.graph.to_petgraph();
        assert_eq!(g.node_count(), w.graph.policy_count(), "{name}");
        assert_eq!(g.edge_count(), w.graph.edges().len(), "{name}");
        for n in g.node_indices() {
            assert_eq!(g[n], n.index());
        }
        let mut from_view: Vec<_> = g
            .edge_indices()
            .map(|e| {
                let (a, b) = g.edge_endpoints(e).unwrap();
                let weight = g[e];
                assert_eq!((g[a], g[b]), (weight.from, weight.to), "{name}: endpoints");
                bits(&weight)
            })
            .collect();
        from_view.sort();
        let mut edges: Vec<_> = w.graph.edges().iter().map(bits).collect();
        edges.sort();
        assert_eq!(from_view, edges, "{name}");
    }
}

#[test]
fn from_edges_sorts_and_indexes() {
    let w = small();
    let mut edges = w.graph.edges().to_vec();
    edges.reverse();
    let stats = GraphStats {
        edges: 0,
        ..w.graph.stats()
    };
    let rebuilt = PreparesGraph::from_edges(w.policies.len(), edges, stats);
    assert_eq!(rebuilt, w.graph);
}

#[test]
fn two_sorted_runs_make_the_graph_of_their_union() {
    let w = small();
    let stats = GraphStats {
        edges: 0,
        ..w.graph.stats()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    for share in [0.0, 0.01, 0.3, 0.7, 1.0] {
        // Split the graph's edges at random into two sorted runs.
        let (mut first, mut second) = (Vec::new(), Vec::new());
        for e in w.graph.edges() {
            if rng.random::<f64>() < share {
                first.push(*e);
            } else {
                second.push(*e);
            }
        }
        let merged = PreparesGraph::from_sorted_runs(w.policies.len(), first, second, stats);
        assert_eq!(merged, w.graph, "share {share}");
        assert_index_is_the_edges_by_target(&merged, &format!("share {share}"));
    }
    // A repair's runs: every edge of some sources searched again, the rest kept (the two halves
    // of the merge split at a source, so whole runs of one source in either list matter).
    for every in [1, 2, 3, 7, 50] {
        let (second, first): (Vec<Edge>, Vec<Edge>) =
            w.graph.edges().iter().partition(|e| e.from % every == 0);
        let merged = PreparesGraph::from_sorted_runs(w.policies.len(), first, second, stats);
        assert_eq!(merged.edges(), w.graph.edges(), "every {every}");
        assert_index_is_the_edges_by_target(&merged, &format!("every {every}"));
    }
}

/// `preparing(j)` lists the edges into `j` in edge order (checked against a filter of the edges,
/// not against another index).
fn assert_index_is_the_edges_by_target(graph: &PreparesGraph, what: &str) {
    for j in 0..graph.policy_count() {
        let filtered = graph.edges().iter().filter(|e| e.to == j).map(bits);
        assert!(
            graph.preparing(j).map(bits).eq(filtered),
            "{what}: into {j}"
        );
    }
}

/// The fast search splits the goal test into its velocity part (remembered per node) and the
/// rest: `goal_contains == goal_velocity_contains && goal_position_contains` at states sampled
/// around every goal box, members and non-members both found.
#[test]
fn the_goal_test_splits_into_velocity_and_position_parts() {
    let w = e2e();
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let (mut inside, mut outside) = (0, 0);
    for p in &w.policies {
        let Some(b) = p.goal_box() else { continue };
        let around = grown(&b, 0.2);
        for _ in 0..50 {
            let x = uniform(&around, &mut rng);
            let whole = p.goal_contains(&w.model, &x);
            let parts = p.goal_velocity_contains(&w.model, x.yd, x.z)
                && p.goal_position_contains(&w.model, &x);
            assert_eq!(whole, parts, "policy {} at {x:?}", p.id());
            if whole {
                inside += 1;
            } else {
                outside += 1;
            }
        }
    }
    assert!(
        inside > 100 && outside > 100,
        "{inside} members, {outside} non-members"
    );
}
