//! `cargo xtask study FILE [--seeds N]`: Monte Carlo over disturbance seeds.

use std::path::PathBuf;

use hop_graph::GraphOptions;
use hop_pipeline::prepare;
use hop_sim::Outcome;

use crate::common::{load_scenario, progress_bar};

/// Arguments of `study`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (RON); its disturbances are used with every seed.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Number of seeds.
    #[arg(long, default_value_t = 40)]
    seeds: u64,
    /// First seed.
    #[arg(long, default_value_t = 1)]
    first_seed: u64,
}

/// Plans once, then runs the reactive and open-loop controllers for every seed.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let scenario = load_scenario(&args.file)?;
    let bar = progress_bar(0, "prepares graph");
    let prepared = prepare(scenario, &GraphOptions::default(), &|| bar.inc(1))?;
    bar.finish_and_clear();
    let runs = prepared.study(args.first_seed, args.seeds);
    println!(
        "scenario {}: {} seeds from {}",
        prepared.scenario.name,
        runs.len(),
        args.first_seed
    );
    println!(
        "{:<10} {:>12} {:>8} {:>10} {:>11}",
        "controller", "reached_goal", "crashed", "no_policy", "out_of_hops"
    );
    let reactive: Vec<&Outcome> = runs.iter().map(|r| &r.reactive.outcome).collect();
    let open_loop: Vec<&Outcome> = runs.iter().map(|r| &r.open_loop.outcome).collect();
    for (label, outcomes) in [("reactive", &reactive), ("open_loop", &open_loop)] {
        let count = |name: &str| outcomes.iter().filter(|o| o.name() == name).count();
        println!(
            "{label:<10} {:>12} {:>8} {:>10} {:>11}",
            count("reached_goal"),
            count("crashed"),
            count("no_policy"),
            count("out_of_hops")
        );
    }
    for r in runs.iter().filter(|r| !r.reactive.outcome.is_success()) {
        println!("  seed {}: reactive {}", r.seed, r.reactive.outcome);
    }
    Ok(())
}
