//! `cargo xtask study FILE [--seeds N] [--new-terrain]`: Monte Carlo over disturbance seeds
//! (and, with `--new-terrain`, over terrains).

use std::path::PathBuf;

use anyhow::Context;

use hop_graph::GraphOptions;
use hop_pipeline::prepare;
use hop_sim::Outcome;

use hop_report::{RunFigure, Trajectory, run_figure};

use crate::common::{default_output, load_scenario, policy_estimate, progress_bar, xml_text};
use crate::output::{crash_point, write_file};

/// Arguments of `study`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (RON); its disturbances are used with every seed.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Number of seeds (at least 1; the last, first + N - 1, at most 2^64 - 1).
    #[arg(long, default_value_t = 40)]
    seeds: u64,
    /// First seed.
    #[arg(long, default_value_t = 1)]
    first_seed: u64,
    /// Write a figure of the first 20 seeds' trajectories here; default
    /// `out/<FILE's stem>-study.svg` (not with `--new-terrain`: each seed has its own terrain).
    #[arg(long, value_name = "OUT.svg")]
    figure: Option<PathBuf>,
    /// A new terrain per seed: the file's `terrain_generator` with its seed set to the study's
    /// (mapping studies; the sensed map follows the file's rules, e.g. `unknown_beyond`).
    #[arg(long)]
    new_terrain: bool,
}

/// Plans once, then runs the reactive and open-loop controllers for every seed.
pub fn run(args: &Args) -> anyhow::Result<()> {
    check_seeds(args.first_seed, args.seeds)?;
    let scenario = load_scenario(&args.file)?;
    check_study_steps(&scenario, args.seeds)?;
    // A new map per seed (and, with --new-terrain, a new terrain) needs a plan per seed.
    let per_seed_map =
        scenario.sensed_error > 0.0 || scenario.controller == hop_scenario::ControllerKind::Mapping;
    if per_seed_map {
        return map_study(args, scenario);
    }
    if args.new_terrain {
        anyhow::bail!(
            "{}: --new-terrain is for mapping studies (controller: Mapping or sensed_error)",
            args.file.display()
        );
    }
    let bar = progress_bar(policy_estimate(&scenario), "prepares graph");
    let prepared = prepare(scenario, &GraphOptions::default(), &|| bar.inc(1));
    bar.finish_and_clear();
    let prepared = prepared.with_context(|| format!("scenario {}", args.file.display()))?;
    let runs = prepared.study(args.first_seed, args.seeds)?;
    crate::say!(
        "scenario {}: {} seeds from {}",
        prepared.scenario.name,
        runs.len(),
        args.first_seed
    );
    crate::say!(
        "{:<10} {:>12} {:>8} {:>10} {:>11}",
        "controller",
        "reached_goal",
        "crashed",
        "no_policy",
        "out_of_hops"
    );
    let reactive: Vec<&Outcome> = runs.iter().map(|r| &r.reactive.outcome).collect();
    let open_loop: Vec<&Outcome> = runs.iter().map(|r| &r.open_loop.outcome).collect();
    for (label, outcomes) in [("reactive", &reactive), ("open_loop", &open_loop)] {
        let count = |name: &str| outcomes.iter().filter(|o| o.name() == name).count();
        crate::say!(
            "{label:<10} {:>12} {:>8} {:>10} {:>11}",
            count("reached_goal"),
            count("crashed"),
            count("no_policy"),
            count("out_of_hops")
        );
    }
    for r in runs.iter().filter(|r| !r.reactive.outcome.is_success()) {
        crate::say!("  seed {}: reactive {}", r.seed, r.reactive.outcome);
    }
    slip_summary(&prepared.generated.policies, &runs);
    let s = &prepared.scenario;
    let shown = &runs[..runs.len().min(20)];
    let recoveries: Vec<_> = shown
        .iter()
        .map(|r| hop_report::recovery_apexes(&r.reactive))
        .collect();
    let mut trajectories = Vec::new();
    for r in shown {
        trajectories.push(Trajectory {
            label: "open_loop",
            path: &r.open_loop.path,
            crash: crash_point(&r.open_loop, &prepared.scenario),
            recoveries: &[],
        });
    }
    for (r, recoveries) in shown.iter().zip(&recoveries) {
        trajectories.push(Trajectory {
            label: "reactive",
            path: &r.reactive.path,
            crash: crash_point(&r.reactive, &prepared.scenario),
            recoveries,
        });
    }
    let title = format!(
        "{}: {} seeds, reactive (blue) and open loop (red)",
        s.name,
        shown.len()
    );
    write_study_figure(args, &prepared.model, s, &s.sensed, &title, trajectories)
}

/// Writes a study's figure (to `--figure`, else `out/<FILE's stem>-study.svg`): the runs over the
/// scenario's actual terrain, with `sensed` dashed where it differs, no cross sections.
fn write_study_figure(
    args: &Args,
    model: &hop_regions::Model,
    s: &hop_scenario::Scenario,
    sensed: &hop_terrain::Terrain,
    title: &str,
    trajectories: Vec<Trajectory<'_>>,
) -> anyhow::Result<()> {
    let figure = RunFigure {
        title: xml_text(title),
        model,
        actual: &s.actual,
        sensed,
        learned: None,
        leg_length: s.params.leg_length(),
        trajectories,
        cross_sections: Vec::new(),
        start: s.start,
        goal: s.goal,
    };
    let path = args
        .figure
        .clone()
        .unwrap_or_else(|| default_output(&args.file, "-study.svg"));
    write_file(&path, &run_figure(&figure)?, "figure")?;
    Ok(())
}

/// `--seeds` and `--first-seed`: at least one seed, and every seed `first_seed ..= first_seed +
/// seeds - 1` a `u64` (a study must run the seeds its header says).
fn check_seeds(first_seed: u64, seeds: u64) -> anyhow::Result<()> {
    if seeds == 0 {
        anyhow::bail!("--seeds must be at least 1, got 0");
    }
    if first_seed.checked_add(seeds - 1).is_none() {
        anyhow::bail!(
            "--first-seed {first_seed} with --seeds {seeds}: the last seed, {first_seed} + {seeds} - 1, is past the largest seed {} (from this first seed, --seeds {} at most)",
            u64::MAX,
            u64::MAX - first_seed + 1
        );
    }
    Ok(())
}

/// A study runs the reactive and open-loop controllers once per seed: its steps (estimated as
/// validation does, 2 runs per seed) must stay within the scenario's `limits.simulation_steps`.
fn check_study_steps(s: &hop_scenario::Scenario, seeds: u64) -> anyhow::Result<()> {
    let per_seed = 2.0 * s.sim.max_hops as f64 * s.work.steps_per_flight;
    let steps = per_seed * seeds as f64;
    let limit = s.limits.simulation_steps;
    if !(steps <= limit as f64) {
        anyhow::bail!(
            "{seeds} seeds of up to {} integration steps each make about {} steps, more than limits.simulation_steps = {limit}: use fewer seeds, or raise limits.simulation_steps in the scenario knowingly",
            hop_scenario::sig(per_seed),
            hop_scenario::sig(steps)
        );
    }
    Ok(())
}

/// For a SLIP plant: over every reactive hop of the study, the deadbeat residual, the miss of the
/// goal point, and where the foot landed against the chosen policy's section.
fn slip_summary(policies: &[hop_regions::Policy], runs: &[hop_pipeline::StudyRun]) {
    // Per run, its hop rows (once: the recovery count below reads them too).
    let per_run: Vec<_> = runs
        .iter()
        .map(|r| {
            (
                hop_report::slip_hop_rows(&r.reactive, policies),
                &r.reactive,
            )
        })
        .collect();
    let rows: Vec<_> = per_run.iter().flat_map(|(rows, _)| rows).collect();
    if rows.is_empty() {
        return;
    }
    let quantiles = |mut v: Vec<f64>| -> String {
        if v.is_empty() {
            return "-".to_string();
        }
        v.sort_by(f64::total_cmp);
        let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
        format!("p50 {:.3}, p90 {:.3}, max {:.3}", q(0.5), q(0.9), q(1.0))
    };
    let landed: Vec<_> = rows.iter().filter_map(|r| r.outside_section).collect();
    let outside = landed.iter().filter(|&&d| d > 0.0).count();
    let ahead: Vec<f64> = rows.iter().filter_map(|r| r.foot_ahead).collect();
    crate::say!(
        "SLIP reactive hops: {}; deadbeat residual {}; miss of G_s {}",
        rows.len(),
        quantiles(rows.iter().filter_map(|r| r.residual).collect()),
        quantiles(rows.iter().filter_map(|r| r.miss).collect()),
    );
    crate::say!(
        "  foot outside the policy's section on {} of {} touchdowns (by {}); foot ahead of the body {}",
        outside,
        landed.len(),
        quantiles(landed.iter().copied().filter(|&d| d > 0.0).collect()),
        quantiles(ahead.iter().map(|a| a.abs()).collect()),
    );
    let recovering: Vec<_> = per_run
        .iter()
        .map(|(rows, run)| (rows.iter().filter(|h| h.recovery).count(), run))
        .filter(|(n, _)| *n > 0)
        .collect();
    crate::say!(
        "  recovery hops: {} in {} runs, of which {} reached the goal",
        recovering.iter().map(|(n, _)| n).sum::<usize>(),
        recovering.len(),
        recovering
            .iter()
            .filter(|(_, run)| run.outcome == Outcome::ReachedGoal)
            .count(),
    );
}

/// One run drawn in a mapping study's figure: its label, the body's path, where it crashed and
/// the apexes of its recovery hops.
struct Drawn {
    label: &'static str,
    path: Vec<hop_dynamics::Vector2>,
    crash: Option<hop_dynamics::Vector2>,
    recoveries: Vec<hop_dynamics::Vector2>,
}

/// A new sensed map per seed (when the scenario has `sensed_error`), prepared from scratch, then
/// the reactive, mapping and open-loop runs with that seed's disturbances.
fn map_study(args: &Args, scenario: hop_scenario::Scenario) -> anyhow::Result<()> {
    if let (true, Some(figure)) = (args.new_terrain, &args.figure) {
        crate::say!(
            "note: with --new-terrain a study draws no figure (each seed has its own terrain): {} not written",
            figure.display()
        );
    }
    // With --new-terrain: the file's definition, to be validated with each seed's generator.
    let name = args.file.display().to_string();
    let def = if args.new_terrain {
        let text =
            std::fs::read_to_string(&args.file).with_context(|| format!("cannot read {name}"))?;
        let def = hop_scenario::parse(&name, &text)?;
        if def.terrain_generator.is_none() {
            anyhow::bail!("{name}: --new-terrain needs a terrain_generator in the file");
        }
        Some(def)
    } else {
        None
    };
    let bar = indicatif::ProgressBar::new(args.seeds);
    let mut outcomes: Vec<[String; 3]> = Vec::new();
    let mut failed = Vec::new();
    // The figure's runs (the first 20 seeds; one terrain only).
    let mut drawn: Vec<Drawn> = Vec::new();
    // The first seed's model and scenario, for the figure.
    let mut first: Option<(hop_regions::Model, hop_scenario::Scenario)> = None;
    for seed in hop_pipeline::study_seeds(args.first_seed, args.seeds)? {
        // This seed's scenario (its own terrain with --new-terrain), prepared.
        let prepared = (|| -> anyhow::Result<hop_pipeline::Prepared> {
            let scenario = match &def {
                Some(def) => {
                    let mut def = def.clone();
                    if let Some(g) = def.terrain_generator.as_mut() {
                        g.seed = seed;
                    }
                    hop_scenario::Scenario::from_def(&name, &def)
                        .context("the terrain of this seed")?
                }
                None => scenario.clone(),
            };
            Ok(hop_pipeline::prepare_seeded(
                scenario,
                seed,
                &GraphOptions::default(),
                &|| {},
            )?)
        })();
        let prepared = match prepared {
            Ok(p) => p,
            // A map that cannot be drawn: the study would not be the one its header describes.
            Err(e)
                if matches!(
                    e.downcast_ref::<hop_pipeline::Error>(),
                    Some(hop_pipeline::Error::SensedMap { .. })
                ) =>
            {
                bar.finish_and_clear();
                return Err(e.context(args.file.display().to_string()));
            }
            Err(e) => {
                crate::say!("seed {seed}: {e:#}");
                outcomes.push(std::array::from_fn(|_| "no_plan".to_string()));
                failed.push(seed);
                bar.inc(1);
                continue;
            }
        };
        let disturbances = hop_sim::Disturbances {
            seed,
            ..prepared.scenario.disturbances.clone()
        };
        let runs = prepared.simulate_with(&disturbances);
        let mapping = runs
            .mapping
            .as_ref()
            .map_or("none".to_string(), |m| m.run.outcome.name().to_string());
        if runs
            .mapping
            .as_ref()
            .is_some_and(|m| !m.run.outcome.is_success())
        {
            failed.push(seed);
        }
        outcomes.push([
            runs.reactive.outcome.name().to_string(),
            mapping,
            runs.open_loop.outcome.name().to_string(),
        ]);
        if def.is_none() && outcomes.len() <= 20 {
            let s = &prepared.scenario;
            if first.is_none() {
                first = Some((prepared.model.clone(), s.clone()));
            }
            for (label, run) in [("open_loop", &runs.open_loop), ("reactive", &runs.reactive)]
                .into_iter()
                .chain(runs.mapping.as_ref().map(|m| ("mapping", &m.run)))
            {
                drawn.push(Drawn {
                    label,
                    path: run.path.clone(),
                    crash: crash_point(run, s),
                    recoveries: hop_report::recovery_apexes(run),
                });
            }
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let what = if def.is_some() {
        "a new terrain per seed (terrain_generator.seed = seed)".to_string()
    } else if scenario.sensed_error > 0.0 {
        format!(
            "a new sensed map per seed (height error sd {} m)",
            hop_scenario::sig(scenario.sensed_error)
        )
    } else {
        "the file's sensed map, new disturbance draws per seed".to_string()
    };
    crate::say!(
        "scenario {}: {} seeds from {}, {what}",
        scenario.name,
        outcomes.len(),
        args.first_seed,
    );
    crate::say!(
        "{:<10} {:>12} {:>8} {:>10} {:>11} {:>8}",
        "controller",
        "reached_goal",
        "crashed",
        "no_policy",
        "out_of_hops",
        "no_plan"
    );
    for (column, label) in ["reactive", "mapping", "open_loop"].iter().enumerate() {
        let count = |name: &str| outcomes.iter().filter(|o| o[column] == name).count();
        crate::say!(
            "{label:<10} {:>12} {:>8} {:>10} {:>11} {:>8}",
            count("reached_goal"),
            count("crashed"),
            count("no_policy"),
            count("out_of_hops"),
            count("no_plan")
        );
    }
    if !failed.is_empty() {
        crate::say!("mapping failed on seeds {failed:?}");
    }
    if let Some((model, s)) = &first {
        // The runs in order: open loop under reactive under mapping.
        drawn.sort_by_key(|d| match d.label {
            "open_loop" => 0,
            "reactive" => 1,
            _ => 2,
        });
        let maps = if scenario.sensed_error > 0.0 {
            ", a new sensed map each"
        } else {
            ""
        };
        let title = format!(
            "{}: {} seeds{maps}: open loop (red), reactive (blue), mapping (pink)",
            s.name,
            outcomes.len().min(20)
        );
        let trajectories = drawn
            .iter()
            .map(|d| Trajectory {
                label: d.label,
                path: &d.path,
                crash: d.crash,
                recoveries: &d.recoveries,
            })
            .collect();
        // With a sensed-map error every seed has its own map: none is drawn; otherwise the
        // file's sensed map (the mapping executive's prior), dashed where it differs.
        let sensed = if scenario.sensed_error > 0.0 {
            &s.actual
        } else {
            &s.sensed
        };
        write_study_figure(args, model, s, sensed, &title, trajectories)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_study_runs_at_least_one_seed() {
        let e = format!("{:#}", check_seeds(1, 0).unwrap_err());
        assert!(e.contains("--seeds must be at least 1"), "{e}");
        assert!(check_seeds(1, 1).is_ok());
    }

    #[test]
    fn every_seed_of_a_study_is_a_u64() {
        for (first, seeds) in [(u64::MAX, 3), (u64::MAX - 1, 3), (u64::MAX, 2)] {
            let e = format!("{:#}", check_seeds(first, seeds).unwrap_err());
            assert!(
                e.contains(&format!("--first-seed {first} with --seeds {seeds}")),
                "{e}"
            );
        }
        assert!(check_seeds(u64::MAX, 1).is_ok());
        assert!(check_seeds(u64::MAX - 2, 3).is_ok());
        assert!(check_seeds(0, u64::MAX).is_ok());
    }
}
