//! Generates the policies of the paper terrain, builds their prepares graph once and prints the
//! counts and the times (a target for `valgrind --tool=callgrind`): `cargo run --release -p
//! hop-graph --example profile_graph [-- reference] [paper] [generate] [threads]`.
//!
//! - `paper`: the paper's envelope (apex heights `[0.2, 3]`, the four energy levels of
//!   `scenarios/long-100m.ron`, `GenerationParams::paper_envelope`): 960 policies; without it the default envelope, 1440.
//! - `generate`: only generate the policies (profile `hop_regions::generate`).
//! - `reference`: the exhaustive reference construction instead of the fast one.

use std::time::Instant;

use hop_dynamics::Params;
use hop_graph::{GraphOptions, build, build_reference};
use hop_regions::{GenerationParams, Model, generate};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let has = |name: &str| args.iter().any(|a| a == name);
    let threads = args
        .iter()
        .find_map(|a| a.parse::<usize>().ok())
        .unwrap_or(1);
    let model = Model::new(Params::default(), &hop_fixtures::paper_terrain());
    let params = if has("paper") {
        GenerationParams::paper_envelope()
    } else {
        GenerationParams::default()
    };
    let t = Instant::now();
    let policies = generate(&model, &params).expect("generation").policies;
    let generated = t.elapsed().as_secs_f64();
    let policy_checksum = hop_regions::policies_checksum(&policies);
    println!(
        "{} policies generated in {:.1} ms (policy checksum {policy_checksum:016x})",
        policies.len(),
        generated * 1e3
    );
    if has("generate") {
        return;
    }
    let options = GraphOptions {
        threads: Some(threads),
        ..Default::default()
    };
    let t = Instant::now();
    let graph = if has("reference") {
        build_reference(&model, &policies, &options, &|| {})
    } else {
        build(&model, &policies, &options, &|| {})
    };
    let elapsed = t.elapsed().as_secs_f64();
    // Every edge's bits: an optimisation that keeps the checksum keeps the graph bit for bit.
    let checksum = graph.checksum();
    println!(
        "{} policies, {} edges in {elapsed:.3} s (edge checksum {checksum:016x}): {:?}",
        policies.len(),
        graph.edges().len(),
        graph.stats()
    );
}
