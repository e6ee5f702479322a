//! `cargo xtask policies FILE [--json OUT]`: generate the policies and print a summary.

use std::path::PathBuf;

use hop_regions::{Model, generate};

use crate::common::load_scenario;
use crate::output::write_file;

/// Arguments of `policies`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (RON).
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Write the policy table (JSON) here.
    #[arg(long, value_name = "OUT.json")]
    json: Option<PathBuf>,
}

/// Generates the policies over the sensed terrain, prints the summary, writes the table.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let scenario = load_scenario(&args.file)?;
    let model = Model::new(scenario.params, &scenario.sensed);
    let generated = generate(&model, &scenario.generation)?;
    crate::say_raw!("{}", hop_report::policy_summary(&generated));
    if let Some(path) = &args.json {
        let table = serde_json::to_string_pretty(&hop_report::policy_table(&generated.policies))?;
        write_file(path, &table, "policy table")?;
    }
    Ok(())
}
