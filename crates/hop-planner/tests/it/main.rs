//! Integration tests of the priority planner: Dijkstra against the paper's FIFO version and an
//! independent shortest-path computation, the invariants of every instance, and the errors.

mod common;

use common::*;
use hop_dynamics::{Apex, Real};
use hop_graph::{Edge, GraphStats, PreparesGraph};
use hop_planner::{Error, Plan, PlannerOptions, plan, plan_fifo};
use petgraph::algo::dijkstra;
use petgraph::graph::DiGraph;
use petgraph::visit::{EdgeRef, Reversed};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const TOL: Real = 1e-12;

/// The edge `from -> to` of the graph.
fn edge(graph: &PreparesGraph, from: usize, to: usize) -> Option<&Edge> {
    let edges = graph.edges();
    edges
        .binary_search_by_key(&(from, to), |e| (e.from, e.to))
        .ok()
        .map(|i| &edges[i])
}

/// Shortest costs to the goal policies by petgraph's Dijkstra over the reversed graph, from a
/// virtual source joined to every goal policy at cost 0.
fn reference_priorities(
    graph: &PreparesGraph,
    goal_policies: &[usize],
    options: &PlannerOptions,
) -> Vec<Option<Real>> {
    let view = graph.to_petgraph();
    let mut g: DiGraph<usize, Real> = view.map(|_, &id| id, |_, e| options.cost(e));
    let source = g.add_node(usize::MAX);
    for &id in goal_policies {
        // Reversed below: goal -> source becomes source -> goal.
        g.add_edge(petgraph::graph::NodeIndex::new(id), source, 0.0);
    }
    let scores = dijkstra(Reversed(&g), source, None, |e| *e.weight());
    (0..graph.policy_count())
        .map(|id| scores.get(&petgraph::graph::NodeIndex::new(id)).copied())
        .collect()
}

/// Every invariant of a plan over `graph` for `goal`.
fn check_plan(
    w: &World,
    graph: &PreparesGraph,
    goal: &Apex,
    options: &PlannerOptions,
    plan: &Plan,
    exact_witnesses: bool,
) {
    assert_eq!(plan.goal(), *goal);
    let goal_policies: Vec<usize> = w
        .policies
        .iter()
        .filter(|p| p.goal_contains(&w.model, goal))
        .map(|p| p.id())
        .collect();
    assert!(!goal_policies.is_empty());
    // The order: every instance once, by priority then id.
    let instantiated: Vec<usize> = (0..w.policies.len())
        .filter(|&i| plan.instance(i).is_some())
        .collect();
    let mut ordered = plan.order().to_vec();
    assert_eq!(ordered.len(), plan.len());
    for pair in ordered.windows(2) {
        let (a, b) = (
            plan.instance(pair[0]).unwrap(),
            plan.instance(pair[1]).unwrap(),
        );
        assert!(
            (a.priority, a.policy) < (b.priority, b.policy),
            "order not by priority then id"
        );
    }
    ordered.sort_unstable();
    assert_eq!(ordered, instantiated);
    for &id in &instantiated {
        let inst = plan.instance(id).unwrap();
        let p = &w.policies[id];
        assert_eq!(inst.policy, id);
        assert!(inst.priority.is_finite());
        if goal_policies.contains(&id) {
            assert_eq!(
                inst.priority,
                0.0,
                "{}: goal policy with priority {}",
                p.name(),
                inst.priority
            );
            assert_eq!(inst.goal, *goal);
            assert_eq!(inst.prepares, None);
            continue;
        }
        assert!(
            inst.priority > 0.0,
            "{}: priority {} off the goal",
            p.name(),
            inst.priority
        );
        let next = inst
            .prepares
            .unwrap_or_else(|| panic!("{}: no prepared policy", p.name()));
        let prepared = plan
            .instance(next)
            .unwrap_or_else(|| panic!("{} prepares an uninstantiated policy", p.name()));
        let e = edge(graph, id, next)
            .unwrap_or_else(|| panic!("{} -> {}: no such edge", p.name(), next));
        assert_eq!(
            inst.goal,
            e.witness,
            "{}: goal point is not the edge's witness",
            p.name()
        );
        if exact_witnesses {
            assert!(
                p.goal_contains(&w.model, &inst.goal),
                "{}: goal point outside its own G_f",
                p.name()
            );
            let q = &w.policies[next];
            assert!(
                q.domain_contains(&w.model, &inst.goal),
                "{}: goal point outside D({})",
                p.name(),
                q.name()
            );
        }
        let expected = prepared.priority + options.cost(e);
        assert!(
            (inst.priority - expected).abs() <= TOL,
            "{}: P = {} but P(next) + C = {expected}",
            p.name(),
            inst.priority
        );
        assert!(inst.priority > prepared.priority);
    }
    // Optimality (Bellman): no edge into an instance offers a cheaper priority, and every policy
    // that can prepare an instance is instantiated.
    for e in graph.edges() {
        if let Some(to) = plan.instance(e.to) {
            let from = plan
                .instance(e.from)
                .unwrap_or_else(|| panic!("{} -> {}: preparer left out", e.from, e.to));
            assert!(
                from.priority <= to.priority + options.cost(e) + TOL,
                "edge {} -> {} would lower P",
                e.from,
                e.to
            );
        }
    }
    // Against the independent shortest paths.
    let reference = reference_priorities(graph, &goal_policies, options);
    for (id, r) in reference.iter().enumerate() {
        let got = plan.instance(id).map(|i| i.priority);
        match (got, r) {
            (None, None) => {}
            (Some(a), Some(b)) => assert!(
                (a - b).abs() <= TOL,
                "policy {id}: priority {a} vs petgraph {b}"
            ),
            _ => panic!("policy {id}: planner {got:?} vs petgraph {r:?}"),
        }
    }
}

/// Dijkstra and FIFO: same instances, same priorities.
fn check_same(a: &Plan, b: &Plan) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.instances().iter().zip(b.instances()) {
        match (x, y) {
            (None, None) => {}
            (Some(x), Some(y)) => {
                assert!(
                    (x.priority - y.priority).abs() <= TOL,
                    "policy {}: {} vs {}",
                    x.policy,
                    x.priority,
                    y.priority
                )
            }
            _ => panic!("instantiated by one planner only: {x:?} {y:?}"),
        }
    }
}

#[test]
fn dijkstra_and_fifo_agree_with_the_shortest_paths() {
    let w = e2e();
    let options = PlannerOptions::default();
    let mut sizes = Vec::new();
    for goal in goals(w, 5, 21) {
        let a = plan(&w.model, &w.policies, &w.graph, &goal, &options).unwrap();
        let b = plan_fifo(&w.model, &w.policies, &w.graph, &goal, &options).unwrap();
        check_plan(w, &w.graph, &goal, &options, &a, true);
        check_plan(w, &w.graph, &goal, &options, &b, true);
        check_same(&a, &b);
        sizes.push(a.len());
    }
    println!(
        "instances per goal: {sizes:?} of {} policies",
        w.policies.len()
    );
    assert!(
        sizes[0] > w.policies.len() / 2,
        "the paper's goal reaches few policies: {}",
        sizes[0]
    );
}

#[test]
fn other_weights_give_the_same_agreement() {
    let w = e2e();
    let goal = PAPER_GOAL;
    for options in [
        PlannerOptions {
            step_cost: 1.0,
            safety_weight: 0.0,
            height_weight: 0.0,
        },
        PlannerOptions {
            step_cost: 0.3,
            safety_weight: 2.0,
            height_weight: 5.0,
        },
    ] {
        let a = plan(&w.model, &w.policies, &w.graph, &goal, &options).unwrap();
        let b = plan_fifo(&w.model, &w.policies, &w.graph, &goal, &options).unwrap();
        check_plan(w, &w.graph, &goal, &options, &a, true);
        check_same(&a, &b);
    }
}

#[test]
fn random_graphs_agree_with_the_shortest_paths() {
    // Synthetic graphs over the e2e policies with random costs: many ties broken and re-pushes in
    // the FIFO version. Witnesses are arbitrary here (the planner does not test them).
    let w = e2e();
    let n = w.policies.len();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut sizes = Vec::new();
    for _ in 0..20 {
        let count = rng.random_range(1_000..30_000);
        let mut seen = std::collections::HashSet::new();
        let edges: Vec<Edge> = (0..count)
            .filter_map(|_| {
                let (from, to) = (rng.random_range(0..n), rng.random_range(0..n));
                seen.insert((from, to)).then(|| Edge {
                    from,
                    to,
                    witness: Apex::new(rng.random(), rng.random(), rng.random()),
                    depth: if rng.random_bool(0.2) {
                        0.5
                    } else {
                        rng.random_range(0.0..0.5)
                    },
                    height: rng.random_range(0.0..3.0),
                })
            })
            .collect();
        let graph = PreparesGraph::from_edges(n, edges, GraphStats::default());
        let options = PlannerOptions {
            step_cost: rng.random_range(0.1..2.0),
            safety_weight: rng.random_range(0.0..20.0),
            height_weight: rng.random_range(0.0..2.0),
        };
        let a = plan(&w.model, &w.policies, &graph, &PAPER_GOAL, &options).unwrap();
        let b = plan_fifo(&w.model, &w.policies, &graph, &PAPER_GOAL, &options).unwrap();
        check_plan(w, &graph, &PAPER_GOAL, &options, &a, false);
        check_plan(w, &graph, &PAPER_GOAL, &options, &b, false);
        check_same(&a, &b);
        sizes.push(a.len());
    }
    println!("random graphs: instances {sizes:?}");
    assert!(
        sizes.iter().filter(|&&s| s > n / 2).count() >= 10,
        "too few random graphs reach far"
    );
}

#[test]
fn infeasible_goals_are_rejected() {
    let w = e2e();
    let options = PlannerOptions::default();
    let candidates = [
        ("underground", Apex::new(10.6, -0.5, 0.0)),
        ("below the virtual surface", Apex::new(10.6, 0.3, 0.0)),
        ("off the map", Apex::new(20.0, 1.0, 0.0)),
        ("far too high", Apex::new(10.6, 20.0, 0.0)),
        ("far too fast", Apex::new(10.6, 1.0, 6.0)),
        (
            "deep in the hole of the second gap",
            Apex::new(9.25, 0.45, 0.0),
        ),
        ("not a number", Apex::new(f64::NAN, 1.0, 0.0)),
    ];
    for (what, goal) in candidates {
        // Independent: no policy's exact test holds the goal.
        assert!(
            w.policies.iter().all(|p| !p.goal_contains(&w.model, &goal)),
            "{what}: {goal:?} is feasible"
        );
        for planner in [plan, plan_fifo] {
            match planner(&w.model, &w.policies, &w.graph, &goal, &options) {
                Err(Error::GoalNotFeasible { goal: g }) => {
                    assert_eq!(g.to_vec3().is_nan(), goal.to_vec3().is_nan())
                }
                other => panic!("{what}: {other:?}"),
            }
        }
    }
}

#[test]
fn invalid_options_and_graphs_are_rejected() {
    let w = e2e();
    let d = PlannerOptions::default();
    let bad = [
        (
            "step_cost",
            PlannerOptions {
                step_cost: 0.0,
                ..d
            },
        ),
        (
            "step_cost",
            PlannerOptions {
                step_cost: -1.0,
                ..d
            },
        ),
        (
            "step_cost",
            PlannerOptions {
                step_cost: f64::NAN,
                ..d
            },
        ),
        (
            "step_cost",
            PlannerOptions {
                step_cost: f64::INFINITY,
                ..d
            },
        ),
        (
            "safety_weight",
            PlannerOptions {
                safety_weight: -0.1,
                ..d
            },
        ),
        (
            "safety_weight",
            PlannerOptions {
                safety_weight: f64::NAN,
                ..d
            },
        ),
        (
            "safety_weight",
            PlannerOptions {
                safety_weight: f64::INFINITY,
                ..d
            },
        ),
        (
            "height_weight",
            PlannerOptions {
                height_weight: -1.0,
                ..d
            },
        ),
        (
            "height_weight",
            PlannerOptions {
                height_weight: f64::NAN,
                ..d
            },
        ),
    ];
    for (field, options) in bad {
        for planner in [plan, plan_fifo] {
            match planner(&w.model, &w.policies, &w.graph, &PAPER_GOAL, &options) {
                Err(e @ Error::InvalidOption { field: f, .. }) => {
                    assert_eq!(f, field);
                    assert!(e.to_string().contains(field), "{e}");
                }
                other => panic!("{field}: {other:?}"),
            }
        }
    }
    // Zero weights are allowed.
    let free = PlannerOptions {
        safety_weight: 0.0,
        height_weight: 0.0,
        ..d
    };
    assert!(plan(&w.model, &w.policies, &w.graph, &PAPER_GOAL, &free).is_ok());
    // A graph over another table.
    let fewer = &w.policies[..w.policies.len() - 1];
    for planner in [plan, plan_fifo] {
        let e = planner(&w.model, fewer, &w.graph, &PAPER_GOAL, &d).unwrap_err();
        assert_eq!(
            e,
            Error::GraphMismatch {
                graph: w.policies.len(),
                policies: w.policies.len() - 1
            }
        );
    }
}
