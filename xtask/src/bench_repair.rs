//! `cargo xtask bench --repair`: the incremental repair against a construction from scratch on
//! the map changes of mapping scenarios (by default the eight fig9 variants with a wrong first
//! metre), each with the file's policy envelope and with the paper's (960 policies on fig9), and
//! the median against the target of the mapping issue (under 20 ms on fig9).

use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::Context;
use hop_pipeline::{Prepared, median, time_repair};

use crate::bench::{ratio, use_paper_envelope};
use crate::common::{load_scenario, seconds};

/// The mapping issue's target for the median repair on the fig9 terrain.
pub const REPAIR_TARGET: Duration = Duration::from_millis(20);

/// The fig9 variants of the mapping issue: the sensed ground off over the first metre.
const FIG9_OFFSETS: [&str; 8] = ["m40", "m30", "m20", "m10", "p10", "p20", "p30", "p40"];

/// One scenario with one envelope.
struct Row {
    name: String,
    envelope: &'static str,
    policies: usize,
    run: String,
    /// Per map change: median repair, median rebuild.
    changes: Vec<(Duration, Duration)>,
    /// Every round's repaired graph equals the rebuild.
    equal: bool,
}

/// Measures `files` (default: the fig9 variants) with both envelopes, `rounds` rounds per change.
pub fn run(files: &[PathBuf], rounds: usize) -> anyhow::Result<()> {
    let files: Vec<PathBuf> = if files.is_empty() {
        FIG9_OFFSETS
            .iter()
            .map(|x| PathBuf::from(format!("scenarios/fig9-off-{x}.ron")))
            .collect()
    } else {
        files.to_vec()
    };
    let mut rows = Vec::new();
    for paper in [false, true] {
        for file in &files {
            let row = measure(file, paper, rounds)
                .with_context(|| format!("scenario {}", file.display()))?;
            eprintln!("{} ({} envelope): done", row.name, row.envelope);
            rows.push(row);
        }
    }
    print(&rows, rounds);
    Ok(())
}

fn measure(file: &Path, paper: bool, rounds: usize) -> anyhow::Result<Row> {
    let mut scenario = load_scenario(file)?;
    if paper {
        use_paper_envelope(&mut scenario);
    }
    let prepared = Prepared::new(scenario)?;
    let (run, changes) = prepared
        .map_changes()
        .context("the scenario's map options are invalid")?;
    let mut row = Row {
        name: prepared.scenario.name.clone(),
        envelope: if paper { "paper" } else { "file" },
        policies: prepared.generated.policies.len(),
        run: format!("{} in {} hops", run.outcome.name(), run.hops()),
        changes: Vec::new(),
        equal: true,
    };
    for change in &changes {
        let timing = time_repair(&prepared, change, rounds)?;
        row.equal &= timing.equal;
        row.changes
            .push((timing.repair_median(), timing.rebuild_median()));
    }
    Ok(row)
}

fn print(rows: &[Row], rounds: usize) {
    crate::say!(
        "repair against rebuild, median of {rounds} alternating rounds per map change (ms), {} threads",
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    crate::say!();
    crate::say!(
        "| scenario | envelope | policies | mapping run | changes | repair median | repair max | rebuild median | repair / rebuild | equal to rebuild |"
    );
    crate::say!("|---|---|---:|---|---:|---:|---:|---:|---:|---|");
    for r in rows {
        let repairs: Vec<Duration> = r.changes.iter().map(|c| c.0).collect();
        let rebuilds: Vec<Duration> = r.changes.iter().map(|c| c.1).collect();
        let (repair, rebuild) = (median(&repairs), median(&rebuilds));
        let max = repairs.iter().max().copied().unwrap_or_default();
        crate::say!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {:.3} | {} |",
            r.name,
            r.envelope,
            r.policies,
            r.run,
            r.changes.len(),
            seconds(repair),
            seconds(max),
            seconds(rebuild),
            ratio(repair, rebuild),
            if r.equal { "yes" } else { "NO" }
        );
    }
    crate::say!();
    for envelope in ["file", "paper"] {
        let repairs: Vec<Duration> = rows
            .iter()
            .filter(|r| r.envelope == envelope)
            .flat_map(|r| r.changes.iter().map(|c| c.0))
            .collect();
        if repairs.is_empty() {
            continue;
        }
        let m = median(&repairs);
        crate::say!(
            "{envelope} envelope: median repair over {} map changes {} (target under {}: {})",
            repairs.len(),
            seconds(m),
            seconds(REPAIR_TARGET),
            if m < REPAIR_TARGET { "met" } else { "not met" }
        );
    }
}
