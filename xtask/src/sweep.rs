//! `cargo xtask sweep FILE --vary NAME=FROM:TO:STEPS [--vary ...] --trials N [--out DIR]`:
//! success rates with 95 % Wilson intervals over a grid of disturbances (hop_pipeline::sweep).

use std::path::PathBuf;

use hop_pipeline::{GraphOptions, SweepOptions, Vary, sweep};
use hop_report::{SweepFigure, SweepSeries, sweep_figure};

use crate::common::{load_scenario, progress_bar};
use crate::output::write_file;

/// Arguments of `sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (RON); the varied quantities override its disturbances.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// A varied quantity as its schema field path and its values, e.g.
    /// `disturbances.wind.constant=0:0.3:7`; several give a grid (the first is the figure's x).
    #[arg(long, value_name = "NAME=FROM:TO:STEPS")]
    vary: Vec<String>,
    /// Trials per grid point (disturbance seeds `seed .. seed + N`).
    #[arg(long, default_value_t = 100)]
    trials: u64,
    /// Draw each trial's start apex uniformly within `Y,Z,YD` (m, m, m/s) of the scenario's start,
    /// e.g. `0.1,0.1,0.1`.
    #[arg(long, value_name = "Y,Z,YD", value_delimiter = ',')]
    start_spread: Option<Vec<f64>>,
    /// Output folder of `<scenario>-sweep.csv` and `<scenario>-sweep.svg`.
    #[arg(long, value_name = "DIR", default_value = "out")]
    out: PathBuf,
}

/// Runs the sweep, prints the table, writes the CSV and the figure.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let scenario = load_scenario(&args.file)?;
    let varies = args
        .vary
        .iter()
        .map(|v| Vary::parse(v))
        .collect::<Result<Vec<_>, _>>()?;
    let start_spread = match args.start_spread.as_deref() {
        None => None,
        Some(&[y, z, yd]) => Some([y, z, yd]),
        Some(other) => anyhow::bail!(
            "--start-spread takes three numbers Y,Z,YD, got {} ({other:?})",
            other.len()
        ),
    };
    let options = SweepOptions {
        trials: args.trials,
        start_spread,
        graph: GraphOptions::default(),
    };
    let points: u64 = varies.iter().map(|v| v.values.len() as u64).product();
    let bar = progress_bar(points * args.trials, "trials");
    let result = sweep(&scenario, &varies, &options, &|| bar.inc(1))?;
    bar.finish_and_clear();
    crate::say!(
        "scenario {}: {} grid points x {} trials{}",
        scenario.name,
        result.points.len(),
        result.trials,
        options
            .start_spread
            .map(|s| format!(", start drawn within {s:?} of the scenario's start"))
            .unwrap_or_default()
    );
    crate::say_raw!("{}", result.table());
    let name = &scenario.name;
    write_file(
        &args.out.join(format!("{name}-sweep.csv")),
        &result.csv()?,
        "table",
    )?;
    // The figure: x the first varied quantity, a curve per controller and value of the others.
    let x_label = result
        .names
        .first()
        .cloned()
        .unwrap_or_else(|| "grid point".to_string());
    let mut series: Vec<SweepSeries> = Vec::new();
    for (i, p) in result.points.iter().enumerate() {
        let x = p.values.first().copied().unwrap_or(i as f64);
        let rest: Vec<String> = result
            .names
            .iter()
            .zip(&p.values)
            .skip(1)
            .map(|(n, v)| format!("{} {v}", n.rsplit('.').next().unwrap_or(n)))
            .collect();
        for (controller, t) in [("reactive", &p.reactive), ("open_loop", &p.open_loop)] {
            let label = if rest.is_empty() {
                controller.to_string()
            } else {
                format!("{controller}, {}", rest.join(", "))
            };
            let (lo, hi) = t.wilson();
            let point = (x, t.rate(), lo, hi);
            match series.iter_mut().find(|s| s.label == label) {
                Some(s) => s.points.push(point),
                None => series.push(SweepSeries {
                    label,
                    controller: controller.to_string(),
                    points: vec![point],
                }),
            }
        }
    }
    let figure = SweepFigure {
        title: format!("{name}: success over {} trials per point", result.trials),
        x_label,
        series,
    };
    write_file(
        &args.out.join(format!("{name}-sweep.svg")),
        &sweep_figure(&figure)?,
        "figure",
    )?;
    Ok(())
}
