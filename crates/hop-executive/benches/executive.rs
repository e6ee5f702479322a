//! One executive decision (`decide_at`: prioritised inclusion test and deadbeat control) at the
//! apexes of the ideal e2e run and at a state no domain holds.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use hop_dynamics::{Apex, Params};
use hop_executive::Executive;
use hop_graph::{GraphOptions, build};
use hop_planner::{PlannerOptions, plan};
use hop_regions::{GenerationParams, Model, generate};
use hop_sim::{Disturbances, SimConfig, simulate};

fn decisions(c: &mut Criterion) {
    let terrain = hop_fixtures::paper_terrain();
    let params = Params::default();
    let model = Model::new(params, &terrain);
    let policies = generate(&model, &GenerationParams::default())
        .expect("generation")
        .policies;
    let graph = build(&model, &policies, &GraphOptions::default(), &|| {});
    let goal = Apex::new(10.6, 0.7, 0.0);
    let plan = plan(&model, &policies, &graph, &goal, &PlannerOptions::default()).expect("plan");
    // The apexes of the ideal run from the paper's start.
    let mut exec = Executive::new(&model, &policies, &plan);
    let config = SimConfig {
        goal,
        max_hops: 60,
        ..Default::default()
    };
    let run = simulate(
        &params,
        &terrain,
        Apex::new(0.2, 1.2, 0.0),
        &mut exec,
        &Disturbances::default(),
        &config,
    );
    let apexes: Vec<Apex> = run
        .apexes
        .iter()
        .filter(|r| r.command.is_some())
        .map(|r| r.state)
        .collect();
    assert!(
        !apexes.is_empty(),
        "the ideal run made no decision: {}",
        run.outcome
    );
    let exec = Executive::new(&model, &policies, &plan);
    let mut group = c.benchmark_group("decide_at");
    group.bench_function("start_apex", |b| {
        b.iter(|| exec.decide_at(black_box(&apexes[0])))
    });
    let mid = apexes[apexes.len() / 2];
    group.bench_function("mid_run_apex", |b| {
        b.iter(|| exec.decide_at(black_box(&mid)))
    });
    let nowhere = Apex::new(4.0, 3.9, -2.9);
    assert!(exec.decide_at(&nowhere).is_none());
    group.bench_function("no_domain", |b| {
        b.iter(|| exec.decide_at(black_box(&nowhere)))
    });
    group.throughput(Throughput::Elements(apexes.len() as u64));
    group.bench_function("every_run_apex", |b| {
        b.iter(|| {
            apexes
                .iter()
                .filter_map(|x| exec.decide_at(black_box(x)))
                .count()
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = decisions
}
criterion_main!(benches);
