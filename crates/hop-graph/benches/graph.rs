//! Building the prepares graph of the e2e terrain's 960 policies, on one thread and on all.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use hop_dynamics::Params;
use hop_graph::{GraphOptions, build};
use hop_regions::{GenerationParams, Model, generate};

fn graph_build(c: &mut Criterion) {
    let model = Model::new(Params::default(), &hop_fixtures::paper_terrain());
    let policies = generate(&model, &GenerationParams::default())
        .expect("generation")
        .policies;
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

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(100))
        .measurement_time(Duration::from_secs(5));
    targets = graph_build
}
criterion_main!(benches);
