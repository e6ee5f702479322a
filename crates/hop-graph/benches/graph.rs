//! The prepares graph of the e2e terrain's 960 policies and its parts: the whole construction on
//! one thread and on all, the per-policy goal grids (certified and exhaustive), the witness search
//! of the searched pairs of a few sources (fast and reference), the repair of one section's
//! edges (`edges_between`) and a repair's merge of the kept and the searched edges.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use hop_dynamics::Params;
use hop_graph::search::{GoalGrid, PairWork, SearchGrid, witness, witness_reference};
use hop_graph::{Edge, GraphOptions, GraphStats, PreparesGraph, build, edges_between};
use hop_regions::{GenerationParams, Model, Policy, generate};

fn world() -> (Model, Vec<Policy>) {
    let model = Model::new(Params::default(), &hop_fixtures::paper_terrain());
    let policies = generate(&model, &GenerationParams::default())
        .expect("generation")
        .policies;
    (model, policies)
}

fn graph_build(c: &mut Criterion) {
    let (model, policies) = world();
    let all = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut group = c.benchmark_group("graph_build_960");
    for (name, threads) in [("1_thread".to_string(), 1), (format!("{all}_threads"), all)] {
        let options = GraphOptions {
            threads: Some(threads),
            ..Default::default()
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                build(black_box(&model), &policies, &options, &|| {})
                    .edges()
                    .len()
            })
        });
    }
    group.finish();
}

fn goal_grids(c: &mut Criterion) {
    let (model, policies) = world();
    let n = SearchGrid::default().nodes;
    let mut group = c.benchmark_group("goal_grids_960");
    group.bench_function("certified", |b| {
        b.iter(|| {
            policies
                .iter()
                .filter_map(|p| GoalGrid::new(&model, p, n))
                .map(|g| g.feasible_count())
                .sum::<usize>()
        })
    });
    group.bench_function("exhaustive", |b| {
        b.iter(|| {
            policies
                .iter()
                .filter_map(|p| GoalGrid::exhaustive(&model, p, n))
                .map(|g| g.feasible_count())
                .sum::<usize>()
        })
    });
    group.finish();
}

fn witness_search(c: &mut Criterion) {
    let (model, policies) = world();
    let options = SearchGrid::default();
    // Every box-overlapping pair from every 40th policy.
    let pairs: Vec<(usize, usize)> = (0..policies.len())
        .step_by(40)
        .flat_map(|i| {
            let gb = policies[i].goal_box();
            policies
                .iter()
                .filter(move |p| {
                    matches!((gb, p.domain_box()), (Some(a), Some(b)) if a.intersect(&b).is_some())
                })
                .map(move |p| (i, p.id()))
        })
        .collect();
    let grids: Vec<Option<GoalGrid>> = policies
        .iter()
        .map(|p| GoalGrid::new(&model, p, options.nodes))
        .collect();
    let mut group = c.benchmark_group(format!("witness_{}_pairs", pairs.len()));
    group.bench_function("fast", |b| {
        b.iter(|| {
            let mut work = PairWork::default();
            pairs
                .iter()
                .filter(|&&(i, j)| {
                    grids[i].as_ref().is_some_and(|g| {
                        witness(&model, &policies[i], &policies[j], g, &options, &mut work)
                            .is_some()
                    })
                })
                .count()
        })
    });
    group.bench_function("reference", |b| {
        b.iter(|| {
            pairs
                .iter()
                .filter(|&&(i, j)| {
                    grids[i].as_ref().is_some_and(|g| {
                        witness_reference(&model, &policies[i], &policies[j], g, &options).is_some()
                    })
                })
                .count()
        })
    });
    group.finish();
}

fn repair(c: &mut Criterion) {
    let (model, policies) = world();
    // A map change on one section: its 24 policies' edges out and in.
    let section: Vec<usize> = (240..264).collect();
    let all: Vec<usize> = (0..policies.len()).collect();
    let options = GraphOptions {
        threads: Some(1),
        ..Default::default()
    };
    c.bench_function("repair_one_section_960", |b| {
        b.iter(|| {
            edges_between(&model, &policies, &section, &all, &options).len()
                + edges_between(&model, &policies, &all, &section, &options).len()
        })
    });
}

/// A repair's merge: the edges of every eighth source searched again, the others kept, merged
/// and indexed (`PreparesGraph::from_sorted_runs`).
fn merge(c: &mut Criterion) {
    let (model, policies) = world();
    let graph = build(&model, &policies, &GraphOptions::default(), &|| {});
    let (fresh, kept): (Vec<Edge>, Vec<Edge>) = graph.edges().iter().partition(|e| e.from % 8 == 0);
    c.bench_function(&format!("merge_{}_edges", graph.edges().len()), |b| {
        b.iter_batched(
            || {
                let mut first = Vec::with_capacity(kept.len() + kept.len() / 2);
                first.extend_from_slice(&kept);
                (first, fresh.clone())
            },
            |(first, second)| {
                PreparesGraph::from_sorted_runs(
                    policies.len(),
                    first,
                    second,
                    GraphStats::default(),
                )
                .edges()
                .len()
            },
            BatchSize::LargeInput,
        )
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(100))
        .measurement_time(Duration::from_secs(3));
    targets = graph_build, goal_grids, witness_search, repair, merge
}
criterion_main!(benches);
