//! `cargo xtask run FILE`: plan a scenario and simulate the reactive and open-loop controllers.

use std::path::PathBuf;

use anyhow::Context;
use hop_graph::GraphOptions;
use hop_pipeline::{Prepared, Runs, prepare, selected_names};
use hop_sim::{Outcome, Run};

use crate::common::{
    capped_threads, default_output, load_scenario, policy_estimate, progress_bar, seconds,
};

/// Arguments of `run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (RON).
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Write the trace (JSON, see docs/trace.md) here.
    #[arg(long, value_name = "OUT.json")]
    trace: Option<PathBuf>,
    /// Write the figure (SVG) here; default `out/<FILE's stem>.svg`.
    #[arg(long, value_name = "OUT.svg")]
    figure: Option<PathBuf>,
    /// Worker threads of the graph construction (default: all cores; at most 4 per core, 256).
    #[arg(long)]
    threads: Option<usize>,
}

/// Loads, plans, simulates, prints the table, writes the figure and the trace.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let scenario = load_scenario(&args.file)?;
    let bar = progress_bar(policy_estimate(&scenario), "prepares graph");
    let options = GraphOptions {
        threads: capped_threads(args.threads),
        ..GraphOptions::default()
    };
    let mut prepared = prepare(scenario, &options, &|| bar.inc(1))
        .with_context(|| format!("scenario {}", args.file.display()))?;
    bar.finish_and_clear();
    let runs = prepared.simulate();
    print_report(&prepared, &runs);
    let figure = args
        .figure
        .clone()
        .unwrap_or_else(|| default_output(&args.file, ".svg"));
    crate::output::write_run_outputs(&prepared, &runs, &figure, args.trace.as_deref())?;
    Ok(())
}

fn print_report(p: &Prepared, runs: &Runs) {
    let s = &p.scenario;
    let stats = p.graph.stats();
    crate::say!(
        "scenario {}: {} policies on {} sections, {} prepares edges ({} pairs searched), {} instances planned",
        s.name,
        p.generated.policies.len(),
        p.generated.sections.len(),
        p.graph.edges().len(),
        stats.searched,
        p.plan.len()
    );
    let t = &p.timings;
    crate::say!(
        "time: generate {}, graph {}, plan {}, simulate {}",
        seconds(t.generate),
        seconds(t.graph),
        seconds(t.plan),
        seconds(t.simulate)
    );
    crate::say!();
    crate::say!(
        "{:<10} {:<13} {:>4} {:>8} {:>7} {:>9}  detail",
        "controller",
        "outcome",
        "hops",
        "end y",
        "end z",
        "to goal"
    );
    for (label, run) in [
        ("ideal", &runs.ideal),
        ("reactive", &runs.reactive),
        ("open_loop", &runs.open_loop),
    ] {
        let (y, z) = end_point(run);
        let goal = s.goal;
        let distance = ((y - goal.y).powi(2) + (z - goal.z).powi(2)).sqrt();
        let detail = match &run.outcome {
            Outcome::Crashed { .. } | Outcome::Invalid(_) => run.outcome.to_string(),
            _ => String::new(),
        };
        let line = format!(
            "{label:<10} {:<13} {:>4} {y:>8.3} {z:>7.3} {distance:>9.3}  {detail}",
            run.outcome.name(),
            run.hops()
        );
        crate::say!("{}", line.trim_end());
    }
    crate::say!();
    crate::say!(
        "reactive policy sequence: {}",
        selected_names(&p.generated, &runs.reactive).join(" ")
    );
    for (label, run) in [("reactive", &runs.reactive), ("open_loop", &runs.open_loop)] {
        let table = hop_report::slip_hop_table(run, &p.generated.policies);
        if !table.is_empty() {
            crate::say!();
            crate::say!(
                "SLIP hops of the {label} run (miss: |apex - G_s|; resid: deadbeat on flat ground; outside: foot beyond the section):"
            );
            crate::say!("{}", table.trim_end());
        }
    }
}

/// Where a run ended: the crash point, or the last apex.
pub fn end_point(run: &Run) -> (f64, f64) {
    match &run.outcome {
        Outcome::Crashed { point, .. } => (point.x, point.y),
        _ => run
            .final_apex()
            .map_or((f64::NAN, f64::NAN), |a| (a.state.y, a.state.z)),
    }
}
