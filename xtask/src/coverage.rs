//! `cargo xtask coverage FILE [--speed V] --out DIR`: the paper's Figs. 4-6 as SVG files.

use std::path::PathBuf;

use hop_graph::GraphOptions;
use hop_regions::{CoverageGrid, GlobalDomain, Model, generate, safe_landing_coverage};

use crate::common::{load_scenario, output_stem, policy_estimate, progress_bar};
use crate::output::write_file;

/// Arguments of `coverage`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (RON).
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Apex speed of the single cross section (Fig. 5), m/s (finite).
    #[arg(long, default_value_t = 1.0)]
    speed: f64,
    /// Apex speeds of the small multiples (Figs. 4 and 6), m/s, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "-2,-1,0,1,2")]
    speeds: Vec<f64>,
    /// Instead of the figures, report the fraction of a fine grid of safely landing states (apex
    /// 0.05 to 3.5 m above the surface landed on) held by all domains and by the global domain.
    #[arg(long)]
    report: bool,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out")]
    out: PathBuf,
}

/// `--speed` and `--speeds`: finite speeds (their number is `hop_report::coverage_figures`'s
/// to check).
fn check_speeds(speed: f64, speeds: &[f64]) -> anyhow::Result<()> {
    if !speed.is_finite() {
        anyhow::bail!(
            "--speed must be a finite apex speed (m/s), got {}",
            hop_scenario::sig(speed)
        );
    }
    if let Some(s) = speeds.iter().find(|s| !s.is_finite()) {
        anyhow::bail!(
            "--speeds must be finite apex speeds (m/s), got {}",
            hop_scenario::sig(*s)
        );
    }
    Ok(())
}

/// Draws the union of domains and of goal sets, prints the covered areas.
pub fn run(args: &Args) -> anyhow::Result<()> {
    if !args.report {
        check_speeds(args.speed, &args.speeds)?;
    }
    let scenario = load_scenario(&args.file)?;
    if args.report {
        return report(scenario);
    }
    let model = Model::new(scenario.params, &scenario.sensed);
    let generated = generate(&model, &scenario.generation)?;
    let mut speeds = vec![args.speed];
    // Fig. 5 is drawn at the first speed; Figs. 4 and 6 show every speed once, increasing.
    speeds.extend(args.speeds.iter().copied().filter(|v| *v != args.speed));
    let coverage =
        hop_report::coverage_figures(&model, &generated.policies, &scenario.actual, &speeds)?;
    let name = output_stem(&args.file);
    crate::say!(
        "{:>10} {:>16} {:>22}",
        "speed m/s",
        "domains area m2",
        "goals in domains m2"
    );
    for slice in &coverage.slices {
        crate::say!(
            "{:>10.2} {:>16.3} {:>22.3}",
            slice.speed,
            slice.domain_area,
            slice.goal_area
        );
    }
    write_file(
        &args.out.join(format!("{name}-fig5-domain-slice.svg")),
        &coverage.domain_slice,
        "Fig. 5",
    )?;
    write_file(
        &args.out.join(format!("{name}-fig4-domains.svg")),
        &coverage.domains,
        "Fig. 4",
    )?;
    write_file(
        &args.out.join(format!("{name}-fig6-goals.svg")),
        &coverage.goals,
        "Fig. 6",
    )?;
    Ok(())
}

/// `--report`: prepares the scenario, then counts the safely landing grid states per speed.
fn report(scenario: hop_scenario::Scenario) -> anyhow::Result<()> {
    let bar = progress_bar(policy_estimate(&scenario), "prepares graph");
    let prepared = hop_pipeline::prepare(scenario, &GraphOptions::default(), &|| bar.inc(1))?;
    bar.finish_and_clear();
    let policies = &prepared.generated.policies;
    let grid = CoverageGrid::default();
    let all = safe_landing_coverage(
        &prepared.model,
        policies,
        &GlobalDomain::all(policies),
        &grid,
    );
    let global = safe_landing_coverage(
        &prepared.model,
        policies,
        &prepared.plan.global_domain(policies),
        &grid,
    );
    crate::say!(
        "scenario {}: safely landing apex states, apex {}..{} m above the surface landed on \
         (grid {} m x {} m), {} policies, {} instances",
        prepared.scenario.name,
        grid.height.lo,
        grid.height.hi,
        grid.touchdown_step,
        grid.height_step,
        policies.len(),
        prepared.plan.len()
    );
    crate::say!(
        "{:>10} {:>10} {:>14} {:>16}",
        "speed m/s",
        "safe",
        "all domains %",
        "global domain %"
    );
    let (mut safe, mut in_all, mut in_global) = (0, 0, 0);
    for (a, g) in all.iter().zip(&global) {
        crate::say!(
            "{:>10.2} {:>10} {:>14.2} {:>16.2}",
            a.speed,
            a.safe,
            100.0 * a.fraction(),
            100.0 * g.fraction()
        );
        safe += a.safe;
        in_all += a.covered;
        in_global += g.covered;
    }
    let pct = |n: usize| 100.0 * n as f64 / safe.max(1) as f64;
    crate::say!(
        "{:>10} {:>10} {:>14.2} {:>16.2}",
        "all",
        safe,
        pct(in_all),
        pct(in_global)
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_that_are_not_finite_are_refused_by_flag() {
        let e = format!("{:#}", check_speeds(f64::NAN, &[1.0]).unwrap_err());
        assert!(e.contains("--speed must be a finite apex speed"), "{e}");
        assert!(e.contains("got NaN"), "{e}");
        let e = format!(
            "{:#}",
            check_speeds(1.0, &[0.0, f64::INFINITY]).unwrap_err()
        );
        assert!(e.contains("--speeds must be finite apex speeds"), "{e}");
        assert!(check_speeds(1.0, &[-2.0, -1.0, 0.0, 1.0, 2.0]).is_ok());
    }
}
