//! `cargo xtask check FILE...`: load every scenario file, print `ok` or its errors.

use std::path::PathBuf;

use anyhow::bail;

/// Arguments of `check`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario files (RON) to check.
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
}

/// Checks every file (an unreadable or invalid one does not stop the others); fails when any did.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let mut failed = 0usize;
    for path in &args.files {
        let name = path.display().to_string();
        tracing::debug!(file = %name, "checking");
        let text = match std::fs::read_to_string(path) {
            Ok(text) => text,
            Err(e) => {
                crate::say!("{name}: cannot read: {e}");
                failed += 1;
                continue;
            }
        };
        match hop_scenario::load(&name, &text) {
            Ok(scenario) => {
                crate::say!("ok  {name}  ({})", scenario.summary());
                for n in &scenario.notes {
                    match n.location {
                        Some((line, column)) => {
                            crate::say!("    note: {name}:{line}:{column}: {n}")
                        }
                        None => crate::say!("    note: {name}: {n}"),
                    }
                }
            }
            Err(e) => {
                crate::say!("{e}");
                failed += 1;
            }
        }
    }
    if failed > 0 {
        bail!("{failed} of {} scenario files failed", args.files.len());
    }
    Ok(())
}
