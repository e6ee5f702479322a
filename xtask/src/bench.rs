//! `cargo xtask bench`: the performance table of the pipeline (docs/performance.md) for fig9 with
//! the paper's envelope (960 policies, the case) and with the default one (1,440), and the
//! 9,264- and 92,544-policy long terrains; `cargo xtask bench --criterion [ARGS]` runs the
//! criterion benchmarks of the workspace instead, `cargo xtask bench --repair [FILE...]` times the
//! incremental repair of mapping scenarios ([`crate::bench_repair`]).

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use hop_executive::Executive;
use hop_graph::{GraphOptions, GraphStats, PreparesGraph, build, build_reference};
use hop_regions::{Model, generate};
use hop_sim::simulate;

use crate::common::{load_scenario, seconds};

/// Arguments of `bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenarios of the table (default: fig9 with the paper's envelope, fig9, long-100m and
    /// long-1km).
    #[arg(value_name = "FILE")]
    files: Vec<PathBuf>,
    /// Generate every scenario's policies with the paper's envelope
    /// (`GenerationParams::paper_envelope`: 960 policies on fig9) instead of its own.
    #[arg(long)]
    paper_envelope: bool,
    /// Skip the naive (exhaustive reference) construction of the first scenario.
    #[arg(long)]
    no_naive: bool,
    /// Time the incremental repair against a rebuild on the map changes of mapping scenarios
    /// instead (default: the eight fig9 variants), with the file's and the paper's envelope.
    #[arg(long)]
    repair: bool,
    /// Rounds per map change of `--repair` (repair and rebuild alternately).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..=1000))]
    rounds: u64,
    /// Run the criterion benchmarks instead, with these extra arguments (e.g. `--quick`).
    #[arg(long, num_args = 0.., allow_hyphen_values = true, value_name = "ARGS")]
    criterion: Option<Vec<String>>,
}

/// One column of the table.
struct Column {
    name: String,
    policies: usize,
    generate: Duration,
    graph_one: Duration,
    graph_all: Duration,
    plan: Duration,
    decision: Duration,
    stats: GraphStats,
    peak_bytes: Option<u64>,
    naive: Option<(Duration, bool)>,
    run: String,
}

/// Prints the table, or runs criterion.
pub fn run(args: &Args) -> anyhow::Result<()> {
    if let Some(extra) = &args.criterion {
        return criterion(extra);
    }
    if args.repair {
        return crate::bench_repair::run(&args.files, args.rounds as usize);
    }
    // (file, with the paper's envelope)
    let files: Vec<(PathBuf, bool)> = if args.files.is_empty() {
        [
            ("fig9", true),
            ("fig9", false),
            ("long-100m", false),
            ("long-1km", false),
        ]
        .iter()
        .map(|&(n, paper)| (PathBuf::from(format!("scenarios/{n}.ron")), paper))
        .collect()
    } else {
        args.files
            .iter()
            .map(|f| (f.clone(), args.paper_envelope))
            .collect()
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut columns = Vec::new();
    for (index, (file, paper)) in files.iter().enumerate() {
        let naive = index == 0 && !args.no_naive;
        let column = measure(file, *paper, threads, naive)
            .with_context(|| format!("scenario {}", file.display()))?;
        eprintln!("{}: done", column.name);
        columns.push(column);
    }
    print_table(&columns, threads);
    Ok(())
}

/// Peak resident memory of this process since the last reset, bytes (Linux only).
fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Resets the peak resident memory to the current one (Linux only; ignored elsewhere).
fn reset_peak_memory() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

fn measure(
    file: &std::path::Path,
    paper_envelope: bool,
    threads: usize,
    naive: bool,
) -> anyhow::Result<Column> {
    let mut scenario = load_scenario(file)?;
    if paper_envelope {
        use_paper_envelope(&mut scenario);
        scenario.name = format!("{}-paper", scenario.name);
    }
    reset_peak_memory();
    let model = Model::new(scenario.params, &scenario.sensed);
    let t = Instant::now();
    let generated = generate(&model, &scenario.generation)?;
    let generate_time = t.elapsed();
    let policies = &generated.policies;
    let options = |n: usize| GraphOptions {
        threads: Some(n),
        ..GraphOptions::default()
    };
    let t = Instant::now();
    let graph_one = build(&model, policies, &options(1), &|| {});
    let one = t.elapsed();
    drop(graph_one);
    let t = Instant::now();
    let graph = build(&model, policies, &options(threads), &|| {});
    let all = t.elapsed();
    let peak_bytes = peak_memory();
    let naive = if naive {
        let t = Instant::now();
        let reference = build_reference(&model, policies, &options(threads), &|| {});
        Some((t.elapsed(), same_pairs(&graph, &reference)))
    } else {
        None
    };
    let t = Instant::now();
    let plan = hop_planner::plan(&model, policies, &graph, &scenario.goal, &scenario.planner)?;
    let plan_time = t.elapsed();
    // The executive's decisions along the ideal run, timed over many repetitions.
    let mut executive = Executive::new(&model, policies, &plan);
    let run = simulate(
        &scenario.params,
        &scenario.sensed,
        scenario.start,
        &mut executive,
        &hop_sim::Disturbances::default(),
        &scenario.sim,
    );
    let states: Vec<_> = run.apexes.iter().map(|r| r.measured).collect();
    let executive = Executive::new(&model, policies, &plan);
    let repeats = (200_000 / states.len().max(1)).max(1);
    let t = Instant::now();
    let mut found = 0usize;
    for _ in 0..repeats {
        for x in &states {
            found += usize::from(std::hint::black_box(executive.decide_at(x)).is_some());
        }
    }
    let decision = t.elapsed() / (repeats * states.len().max(1)) as u32;
    std::hint::black_box(found);
    Ok(Column {
        name: scenario.name.clone(),
        policies: policies.len(),
        generate: generate_time,
        graph_one: one,
        graph_all: all,
        plan: plan_time,
        decision,
        stats: graph.stats(),
        peak_bytes,
        naive,
        run: format!("{} in {} hops", run.outcome.name(), run.hops()),
    })
}

fn same_pairs(a: &PreparesGraph, b: &PreparesGraph) -> bool {
    a.edges().len() == b.edges().len()
        && a.edges()
            .iter()
            .zip(b.edges())
            .all(|(x, y)| (x.from, x.to) == (y.from, y.to))
}

fn print_table(columns: &[Column], threads: usize) {
    let row = |label: &str, cells: Vec<String>| {
        let mut line = format!("| {label:<44} |");
        for c in cells {
            line.push_str(&format!(" {c:>14} |"));
        }
        crate::say!("{line}");
    };
    row("scenario", columns.iter().map(|c| c.name.clone()).collect());
    let mut rule = format!("|{}|", "-".repeat(46));
    for _ in columns {
        rule.push_str(&format!("{}:|", "-".repeat(15)));
    }
    crate::say!("{rule}");
    let count = |n: usize| group_digits(n as u64);
    let each = |f: &dyn Fn(&Column) -> String| columns.iter().map(f).collect::<Vec<_>>();
    row("policies", each(&|c| count(c.policies)));
    row("generate policies", each(&|c| seconds(c.generate)));
    row("graph, 1 thread", each(&|c| seconds(c.graph_one)));
    row(
        &format!("graph, {threads} threads"),
        each(&|c| seconds(c.graph_all)),
    );
    row(
        "speed-up of the threads",
        each(&|c| format!("{:.2}", ratio(c.graph_one, c.graph_all))),
    );
    row("plan", each(&|c| seconds(c.plan)));
    row(
        "generate + graph + plan",
        each(&|c| seconds(c.generate + c.graph_all + c.plan)),
    );
    row(
        "one executive decision",
        each(&|c| format!("{} ns", c.decision.as_nanos())),
    );
    row("ideal run", each(&|c| c.run.clone()));
    row("edges", each(&|c| count(c.stats.edges)));
    row("pairs", each(&|c| count(c.stats.pairs)));
    row(
        "rejected: out of a flight's reach (y boxes)",
        each(&|c| count(c.stats.pairs - c.stats.in_reach)),
    );
    row(
        "rejected: boxes in (z, yd)",
        each(&|c| count(c.stats.in_reach - c.stats.searched)),
    );
    row(
        "rejected: closed-form bounds, no node tried",
        each(&|c| count(c.stats.rejected_closed_form)),
    );
    row(
        "rejected: branch and bound, no node tried",
        each(&|c| count(c.stats.rejected_search)),
    );
    row(
        "answered by an identical domain (ff=fb, bb=bf)",
        each(&|c| count(c.stats.shared_domain)),
    );
    row("pairs tested exactly", each(&|c| count(c.stats.tested)));
    row(
        "points scored exactly",
        each(&|c| count(c.stats.exact_tests)),
    );
    row(
        "rectangles bounded in closed form",
        each(&|c| count(c.stats.bounded)),
    );
    row(
        "peak memory",
        each(&|c| {
            c.peak_bytes
                .map_or("n/a".into(), |b| format!("{:.0} MiB", b as f64 / 1048576.0))
        }),
    );
    let Some(first) = columns.first() else {
        return;
    };
    if let Some((naive, same)) = first.naive {
        crate::say!();
        crate::say!(
            "naive all-pairs at {} policies (every node of every pair tried exactly, {threads} threads): {}, {:.1} times the fast graph's {}; same edges: {}",
            count(first.policies),
            seconds(naive),
            ratio(naive, first.graph_all),
            seconds(first.graph_all),
            if same { "yes" } else { "NO" }
        );
    }
    if columns.len() >= 2 {
        crate::say!();
        for pair in columns.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            crate::say!(
                "{} -> {}: {:.1} times the policies, {:.1} times the graph time ({threads} threads), {:.1} on 1 thread",
                a.name,
                b.name,
                b.policies as f64 / a.policies.max(1) as f64,
                ratio(b.graph_all, a.graph_all),
                ratio(b.graph_one, a.graph_one)
            );
        }
    }
}

/// Generates `scenario`'s policies with the paper's envelope (`GenerationParams::paper_envelope`:
/// its apex heights and energy levels), the rest of its generation parameters kept.
pub(crate) fn use_paper_envelope(scenario: &mut hop_scenario::Scenario) {
    let paper = hop_regions::GenerationParams::paper_envelope();
    scenario.generation.apex_height = paper.apex_height;
    scenario.generation.energy_levels = paper.energy_levels;
}

/// `a / b` (a `b` of zero counts as a picosecond).
pub(crate) fn ratio(a: Duration, b: Duration) -> f64 {
    a.as_secs_f64() / b.as_secs_f64().max(1e-12)
}

/// `96000` -> `96,000`.
fn group_digits(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, ch) in s.chars().enumerate() {
        if i > 0 && (s.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(ch);
    }
    out
}

/// Runs `cargo bench` over the crates that have benchmarks.
fn criterion(extra: &[String]) -> anyhow::Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let mut cmd = Command::new(cargo);
    cmd.args([
        "bench",
        "-p",
        "hop-regions",
        "-p",
        "hop-graph",
        "-p",
        "hop-planner",
        "-p",
        "hop-executive",
        "-p",
        "hop-slip",
    ]);
    if !extra.is_empty() {
        cmd.arg("--").args(extra);
    }
    let status = cmd.status()?;
    if !status.success() {
        bail!("cargo bench failed: {status}");
    }
    Ok(())
}
