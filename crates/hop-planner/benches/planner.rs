//! Planning on the e2e terrain's prepares graph: Dijkstra against the paper's FIFO version.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use hop_dynamics::{Apex, Params};
use hop_graph::{GraphOptions, build};
use hop_planner::{PlannerOptions, plan, plan_fifo};
use hop_regions::{GenerationParams, Model, generate};

fn planning(c: &mut Criterion) {
    let model = Model::new(Params::default(), &hop_fixtures::paper_terrain());
    let policies = generate(&model, &GenerationParams::default())
        .expect("generation")
        .policies;
    let graph = build(&model, &policies, &GraphOptions::default(), &|| {});
    let goal = Apex::new(10.6, 0.7, 0.0);
    let options = PlannerOptions::default();
    let mut group = c.benchmark_group("plan_960");
    group.bench_function("dijkstra", |b| {
        b.iter(|| {
            plan(&model, &policies, &graph, black_box(&goal), &options)
                .expect("plan")
                .len()
        })
    });
    group.bench_function("fifo", |b| {
        b.iter(|| {
            plan_fifo(&model, &policies, &graph, black_box(&goal), &options)
                .expect("plan")
                .len()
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
    targets = planning
}
criterion_main!(benches);
