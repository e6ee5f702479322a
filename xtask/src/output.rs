//! Writing the figures and traces of a run (drawing and serialising live in hop-report).

use std::path::Path;

use anyhow::Context;
use hop_pipeline::{Prepared, Runs};
use hop_report::{
    InstanceInfo, RunFigure, TraceInput, Trajectory, cross_sections_for_run, run_figure, trace_json,
};
use hop_sim::{Outcome, Run};

use crate::common::ensure_parent;

/// Writes `text` to `path`, creating its folder; says where it went.
pub fn write_file(path: &Path, text: &str, what: &str) -> anyhow::Result<()> {
    ensure_parent(path)?;
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))?;
    crate::say!("wrote {what}: {}", path.display());
    Ok(())
}

/// Where a run crashed, if it did.
pub fn crash_point(run: &Run) -> Option<hop_dynamics::Vector2> {
    match run.outcome {
        Outcome::Crashed { point, .. } => Some(point),
        _ => None,
    }
}

/// Writes the run's figure and, if asked, its trace.
pub fn write_run_outputs(
    p: &Prepared,
    runs: &Runs,
    figure: &Path,
    trace: Option<&Path>,
) -> anyhow::Result<()> {
    let s = &p.scenario;
    let policies = &p.generated.policies;
    let fig = RunFigure {
        title: format!("{}: {}", s.name, s.description),
        model: &p.model,
        actual: &s.actual,
        sensed: &s.sensed,
        leg_length: s.params.leg_length(),
        trajectories: vec![
            Trajectory {
                label: "ideal",
                path: &runs.ideal.path,
                crash: crash_point(&runs.ideal),
            },
            Trajectory {
                label: "open_loop",
                path: &runs.open_loop.path,
                crash: crash_point(&runs.open_loop),
            },
            Trajectory {
                label: "reactive",
                path: &runs.reactive.path,
                crash: crash_point(&runs.reactive),
            },
        ],
        cross_sections: cross_sections_for_run(&runs.reactive, policies),
        start: s.start,
        goal: s.goal,
    };
    write_file(figure, &run_figure(&fig)?, "figure")?;
    if let Some(trace) = trace {
        let instances: Vec<Option<InstanceInfo>> = p
            .plan
            .instances()
            .iter()
            .map(|i| {
                i.map(|i| InstanceInfo {
                    priority: i.priority,
                    goal: i.goal,
                    prepares: i.prepares,
                })
            })
            .collect();
        let input = TraceInput {
            scenario: &s.name,
            policies,
            instances: &instances,
            runs: &[
                ("ideal", &runs.ideal),
                ("reactive", &runs.reactive),
                ("open_loop", &runs.open_loop),
            ],
        };
        write_file(trace, &trace_json(&input), "trace")?;
    }
    Ok(())
}
