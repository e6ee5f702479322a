//! Builds the prepares graph of the paper terrain once and prints the counts and the time
//! (a target for `valgrind --tool=callgrind`): `cargo run --release -p hop-graph --example
//! profile_graph [-- reference] [threads]`.

use std::time::Instant;

use hop_dynamics::Params;
use hop_graph::{GraphOptions, build, build_reference};
use hop_regions::{GenerationParams, Model, generate};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let reference = args.iter().any(|a| a == "reference");
    let threads = args
        .iter()
        .find_map(|a| a.parse::<usize>().ok())
        .unwrap_or(1);
    let model = Model::new(Params::default(), &hop_fixtures::paper_terrain());
    let policies = generate(&model, &GenerationParams::default())
        .expect("generation")
        .policies;
    let options = GraphOptions {
        threads: Some(threads),
        ..Default::default()
    };
    let t = Instant::now();
    let graph = if reference {
        build_reference(&model, &policies, &options, &|| {})
    } else {
        build(&model, &policies, &options, &|| {})
    };
    let elapsed = t.elapsed().as_secs_f64();
    // A checksum of every edge's bits: an optimisation that keeps it keeps the graph bit for bit.
    let checksum = graph.edges().iter().fold(0xcbf2_9ce4_8422_2325u64, |h, e| {
        [
            e.from as u64,
            e.to as u64,
            e.witness.y.to_bits(),
            e.witness.z.to_bits(),
            e.witness.yd.to_bits(),
            e.depth.to_bits(),
        ]
        .iter()
        .fold(h, |h, &x| (h ^ x).wrapping_mul(0x0100_0000_01b3))
    });
    println!(
        "{} policies, {} edges in {elapsed:.3} s (edge checksum {checksum:016x}): {:?}",
        policies.len(),
        graph.edges().len(),
        graph.stats()
    );
}
