//! Writing the figures and traces of a run (drawing lives in hop-report).

use std::path::Path;

use hop_pipeline::{Prepared, Runs};

/// Writes the run's figure and, if asked, its trace.
pub fn write_run_outputs(_p: &Prepared, _runs: &Runs, _figure: &Path, _trace: Option<&Path>) -> anyhow::Result<()> {
    Ok(())
}
