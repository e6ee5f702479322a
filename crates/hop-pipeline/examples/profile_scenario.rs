//! Loads a scenario and generates its policies once, printing the count, the time and a checksum
//! of the policies (a target for `valgrind --tool=callgrind`): `cargo run --release -p
//! hop-pipeline --example profile_scenario -- scenarios/long-1km.ron [graph] [threads]`; with
//! `graph`, also builds the prepares graph on `threads` threads (1) and prints its time and an
//! edge checksum.

use std::time::Instant;

use hop_regions::{Model, generate};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args
        .iter()
        .find(|a| a.ends_with(".ron"))
        .cloned()
        .unwrap_or("scenarios/fig9.ron".into());
    let threads = args
        .iter()
        .find_map(|a| a.parse::<usize>().ok())
        .unwrap_or(1);
    let text = std::fs::read_to_string(&path).expect("read the scenario");
    let scenario = hop_scenario::load(&path, &text).expect("a valid scenario");
    let model = Model::new(scenario.params, &scenario.sensed);
    let t = Instant::now();
    let policies = generate(&model, &scenario.generation)
        .expect("generation")
        .policies;
    let elapsed = t.elapsed().as_secs_f64();
    let checksum = hop_regions::policies_checksum(&policies);
    println!(
        "{path}: {} policies generated in {:.1} ms (policy checksum {checksum:016x})",
        policies.len(),
        elapsed * 1e3
    );
    if !args.iter().any(|a| a == "graph") {
        return;
    }
    let options = hop_graph::GraphOptions {
        threads: Some(threads),
        ..Default::default()
    };
    let t = Instant::now();
    let graph = hop_graph::build(&model, &policies, &options, &|| {});
    let elapsed = t.elapsed().as_secs_f64();
    // Every edge's bits: an optimisation that keeps the checksum keeps the graph bit for bit.
    let checksum = graph.checksum();
    println!(
        "{path}: {} edges in {elapsed:.3} s on {threads} threads (edge checksum {checksum:016x})",
        graph.edges().len()
    );
}
