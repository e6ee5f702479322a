//! Writing the figures and traces of a run (drawing and serialising live in hop-report).

use std::path::Path;

use anyhow::Context;
use hop_pipeline::{Prepared, Runs};
use hop_report::{
    InstanceInfo, RunFigure, TraceInput, Trajectory, cross_sections_for_run, trace_json,
};
use hop_scenario::Scenario;
use hop_sim::Run;

use crate::common::{ensure_parent, xml_text};

/// Writes `text` to `path`, creating its folder; says where it went.
pub fn write_file(path: &Path, text: &str, what: &str) -> anyhow::Result<()> {
    ensure_parent(path)?;
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))?;
    crate::say!("wrote {what}: {}", path.display());
    Ok(())
}

/// Where a run of the scenario's plant crashed on the real terrain, if it did.
pub fn crash_point(run: &Run, s: &Scenario) -> Option<hop_dynamics::Vector2> {
    run.outcome.crash_contact(&s.plant, s.params.leg_length())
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
    let reactive_recoveries = hop_report::recovery_apexes(&runs.reactive);
    let mapping_recoveries = runs
        .mapping
        .as_ref()
        .map_or_else(Vec::new, |m| hop_report::recovery_apexes(&m.run));
    let fig = RunFigure {
        title: xml_text(&if s.description.trim().is_empty() {
            s.name.clone()
        } else {
            format!("{}: {}", s.name, s.description)
        }),
        model: &p.model,
        actual: &s.actual,
        sensed: &s.sensed,
        learned: runs.mapping.as_ref().map(|m| m.network.model.ground()),
        leg_length: s.params.leg_length(),
        trajectories: vec![
            Trajectory {
                label: "ideal",
                path: &runs.ideal.path,
                crash: crash_point(&runs.ideal, s),
                recoveries: &[],
            },
            Trajectory {
                label: "open_loop",
                path: &runs.open_loop.path,
                crash: crash_point(&runs.open_loop, s),
                recoveries: &[],
            },
            Trajectory {
                label: "reactive",
                path: &runs.reactive.path,
                crash: crash_point(&runs.reactive, s),
                recoveries: &reactive_recoveries,
            },
        ],
        cross_sections: cross_sections_for_run(&runs.reactive, policies),
        start: s.start,
        goal: s.goal,
    };
    let mut fig = fig;
    if let Some(m) = &runs.mapping {
        fig.trajectories.push(Trajectory {
            label: "mapping",
            path: &m.run.path,
            crash: crash_point(&m.run, s),
            recoveries: &mapping_recoveries,
        });
    }
    let legs = hop_report::slip_legs(&runs.reactive);
    write_file(
        figure,
        &hop_report::run_figure_with_legs(&fig, &legs)?,
        "figure",
    )?;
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
        let mut listed = vec![
            ("ideal", &runs.ideal),
            ("reactive", &runs.reactive),
            ("open_loop", &runs.open_loop),
        ];
        if let Some(m) = &runs.mapping {
            listed.push(("mapping", &m.run));
        }
        let input = TraceInput {
            scenario: &s.name,
            policies,
            instances: &instances,
            runs: &listed,
        };
        let mut json = trace_json(&input);
        if let Some(m) = &runs.mapping {
            json = with_mapping_log(&json, m).unwrap_or(json);
        }
        write_file(trace, &json, "trace")?;
    }
    Ok(())
}

/// Adds to the trace's `mapping` run, per apex, what the mapping executive did (docs/trace.md).
fn with_mapping_log(json: &str, m: &hop_pipeline::MappingRun) -> Option<String> {
    let mut value: serde_json::Value = serde_json::from_str(json).ok()?;
    let run = value
        .get_mut("runs")?
        .as_array_mut()?
        .iter_mut()
        .find(|r| r.get("controller").and_then(|c| c.as_str()) == Some("mapping"))?;
    let log: Vec<serde_json::Value> = m
        .log
        .iter()
        .map(|h| {
            let (policy, next) = m.names.get(h.hop).cloned().unwrap_or_default();
            serde_json::json!({
                "hop": h.hop,
                "map_changes": h.map_changes,
                "regenerated": h.repair.regenerated,
                "reground": h.repair.reground,
                "edges_recomputed": h.repair.edges_recomputed,
                "edges_kept": h.repair.edges_kept,
                "repair_s": h.repair.time.as_secs_f64(),
                "replan_s": h.plan_time.as_secs_f64(),
                "plan_failed": h.plan_failed,
                "unobserved": h.unobserved,
                "policy_name": policy,
                "hands_over_to": next,
            })
        })
        .collect();
    run.as_object_mut()?
        .insert("mapping".to_string(), serde_json::Value::Array(log));
    serde_json::to_string_pretty(&value).ok()
}
