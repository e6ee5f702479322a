//! `cargo xtask bench [-- CRITERION ARGS]`: the criterion benchmarks of the workspace.

use std::process::Command;

use anyhow::bail;

/// Arguments of `bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Extra arguments passed to criterion (for example `--quick`, or a benchmark filter).
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    criterion: Vec<String>,
}

/// Runs `cargo bench` over the crates that have benchmarks.
pub fn run(args: &Args) -> anyhow::Result<()> {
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
    if !args.criterion.is_empty() {
        cmd.arg("--").args(&args.criterion);
    }
    let status = cmd.status()?;
    if !status.success() {
        bail!("cargo bench failed: {status}");
    }
    Ok(())
}
