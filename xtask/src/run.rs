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
    let mut rows = vec![
        ("ideal", &runs.ideal),
        ("reactive", &runs.reactive),
        ("open_loop", &runs.open_loop),
    ];
    if let Some(m) = &runs.mapping {
        rows.push(("mapping", &m.run));
    }
    for (label, run) in rows {
        let (y, z) = end_point(run);
        let goal = s.goal;
        let distance = ((y - goal.y).powi(2) + (z - goal.z).powi(2)).sqrt();
        let detail = match &run.outcome {
            Outcome::Crashed { .. } | Outcome::Invalid(_) => run.outcome.to_string(),
            Outcome::NoPolicy if run.hops() == 0 => {
                "no policy's domain holds the start apex".to_string()
            }
            Outcome::NoPolicy => "no policy's domain holds the measured apex".to_string(),
            // The baseline replays the ideal run's controls: with none, it only hops in place.
            Outcome::OutOfHops if label == "open_loop" && runs.ideal.hops() == 0 => {
                "nothing to replay (the ideal run made no hop): hopped in place".to_string()
            }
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
    let sequence = selected_names(&p.generated, &runs.reactive);
    crate::say!(
        "reactive policy sequence: {}",
        if sequence.is_empty() {
            "(none)".to_string()
        } else {
            sequence.join(" ")
        }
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
    if let Some(m) = &runs.mapping {
        // Its policy ids change at every repair: the names and sections are the executive's
        // own record.
        let rows = hop_report::slip_hop_rows_by(&m.run, |apex, _| {
            let name = m.names.get(apex)?.0.clone()?;
            Some((name, m.sections.get(apex).copied().flatten()?))
        });
        if !rows.is_empty() {
            crate::say!();
            crate::say!(
                "SLIP hops of the mapping run (miss: |apex - G_s|; resid: deadbeat on the map; outside: foot beyond the section):"
            );
            crate::say!("{}", hop_report::slip_hop_table_of(&rows).trim_end());
        }
        print_mapping(p, m);
    }
}

/// The mapping executive's work per map change, and a full rebuild on the final map to compare.
fn print_mapping(p: &Prepared, m: &hop_pipeline::MappingRun) {
    crate::say!();
    crate::say!(
        "{:>4} {:>7} {:>8} {:>12} {:>9} {:>7} {:>9} {:>8}  policy -> hands over to",
        "hop",
        "apex y",
        "changes",
        "regenerated",
        "reground",
        "edges",
        "repair",
        "replan"
    );
    let mut repairs: Vec<f64> = Vec::new();
    for (h, apex) in m.log.iter().zip(&m.run.apexes) {
        let (policy, next) = m.names.get(h.hop).cloned().unwrap_or_default();
        let changed = h.map_changes > 0;
        let dash = |v: String| if changed { v } else { "-".to_string() };
        crate::say!(
            "{:>4} {:>7.3} {:>8} {:>12} {:>9} {:>7} {:>9} {:>8}  {} -> {}{}{}",
            h.hop,
            apex.state.y,
            h.map_changes,
            dash(h.repair.regenerated.to_string()),
            dash(h.repair.reground.to_string()),
            dash(h.repair.edges_recomputed.to_string()),
            dash(seconds(h.repair.time)),
            dash(seconds(h.plan_time)),
            policy.as_deref().unwrap_or("none"),
            next.as_deref().unwrap_or("goal"),
            if h.plan_failed { "  (plan failed)" } else { "" },
            if h.unobserved {
                "  (over unobserved terrain)"
            } else {
                ""
            }
        );
        if changed {
            repairs.push(h.repair.time.as_secs_f64());
        }
    }
    let final_model = m.network.model.clone();
    let t = std::time::Instant::now();
    let scratch =
        hop_mapping::Network::build(final_model, &p.scenario.generation, &p.graph_options);
    let full = t.elapsed();
    repairs.sort_by(f64::total_cmp);
    let same = scratch
        .as_ref()
        .is_ok_and(|s| s.graph.edges() == m.network.graph.edges());
    if let (Some(max), false) = (repairs.last(), repairs.is_empty()) {
        let median = repairs[repairs.len() / 2];
        crate::say!(
            "map changes: {}; repair median {:.1} ms, max {:.1} ms; full rebuild on the final map {:.1} ms (median repair / rebuild = {:.3}); repaired graph equals the rebuild: {same}",
            repairs.len(),
            1e3 * median,
            1e3 * max,
            1e3 * full.as_secs_f64(),
            median / full.as_secs_f64()
        );
    } else {
        crate::say!("map changes: none");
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
