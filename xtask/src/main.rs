//! `cargo xtask`: a thin shell over the library crates. One module per subcommand.
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use tracing_subscriber::EnvFilter;

mod bench;
mod bench_repair;
mod check;
mod common;
mod coverage;
mod output;
mod policies;
mod run;
mod slip_deadbeat;
mod study;
mod sweep;

/// Reactive footstep planning for a planar spring-mass hopper.
#[derive(Debug, Parser)]
#[command(name = "cargo xtask", version)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Debug, Subcommand)]
enum Cmd {
    /// Parse and validate scenario files; report every problem of every file.
    Check(check::Args),
    /// Generate the policies of a scenario, print a summary, write the table as JSON.
    Policies(policies::Args),
    /// Draw the coverage of domains and goal sets (the paper's Figs. 4-6).
    Coverage(coverage::Args),
    /// Plan a scenario, simulate the reactive and open-loop controllers, draw the figure.
    Run(run::Args),
    /// Run the reactive and open-loop controllers over many disturbance seeds.
    Study(study::Args),
    /// Success rates with 95 % intervals over a grid of disturbance values.
    Sweep(sweep::Args),
    /// Print the performance table (generate, graph, plan, decide) for 960 to 96,000 policies.
    Bench(bench::Args),
    /// Measure the SLIP deadbeat over sampled goal points (ball and SLIP-derived limits).
    SlipDeadbeat(slip_deadbeat::Args),
}

fn main() -> ExitCode {
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("warn"));
    // Colours only on a terminal: a log piped to a file stays plain text.
    let colour = std::io::IsTerminal::is_terminal(&std::io::stderr());
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(colour)
        .init();

    let cli = Cli::parse();
    let result = match cli.cmd {
        Cmd::Check(args) => check::run(&args),
        Cmd::Policies(args) => policies::run(&args),
        Cmd::Coverage(args) => coverage::run(&args),
        Cmd::Run(args) => run::run(&args),
        Cmd::Study(args) => study::run(&args),
        Cmd::Sweep(args) => sweep::run(&args),
        Cmd::Bench(args) => bench::run(&args),
        Cmd::SlipDeadbeat(args) => slip_deadbeat::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
