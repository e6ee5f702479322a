//! `cargo xtask coverage FILE [--speed V] --out DIR`: the paper's Figs. 4-6 as SVG files.

use std::path::PathBuf;

use hop_regions::{Model, generate};

use crate::common::{load_scenario, output_stem};
use crate::output::write_file;

/// Arguments of `coverage`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (RON).
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Apex speed of the single cross section (Fig. 5), m/s.
    #[arg(long, default_value_t = 1.0)]
    speed: f64,
    /// Apex speeds of the small multiples (Figs. 4 and 6), m/s, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "-2,-1,0,1,2")]
    speeds: Vec<f64>,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out")]
    out: PathBuf,
}

/// Draws the union of domains and of goal sets, prints the covered areas.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let scenario = load_scenario(&args.file)?;
    let model = Model::new(scenario.params, &scenario.sensed);
    let generated = generate(&model, &scenario.generation)?;
    let mut speeds = vec![args.speed];
    // Fig. 5's speed comes first; Figs. 4 and 6 show every speed once.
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
