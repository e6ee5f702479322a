//! `cargo xtask sweep FILE --vary NAME=FROM:TO:STEPS [--vary ...] --trials N [--out DIR]`:
//! success rates with 95 % Wilson intervals over a grid of disturbances (hop_pipeline::sweep).

use std::path::PathBuf;

use anyhow::Context;

use hop_pipeline::{GraphOptions, SweepOptions, Vary, check_sweep, sweep, value_text};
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
    /// `disturbances.wind.constant=0:0.3:7`; several give a grid (the first is the figure's x;
    /// each quantity once, at most 1,000,000 grid points).
    #[arg(long, value_name = "NAME=FROM:TO:STEPS")]
    vary: Vec<String>,
    /// Trials per grid point (disturbance seeds `seed .. seed + N`; 1 to 1,000,000).
    #[arg(long, default_value_t = 100)]
    trials: u64,
    /// Draw each trial's start apex uniformly within `Y,Z,YD` (m, m, m/s) of the scenario's start,
    /// e.g. `0.1,0.1,0.1` (finite, >= 0, and `2 x` each finite).
    #[arg(long, value_name = "Y,Z,YD", value_delimiter = ',')]
    start_spread: Option<Vec<f64>>,
    /// Output folder of `<stem>-sweep.csv` and `<stem>-sweep.svg` (`<stem>`: the FILE's name
    /// without extension, other characters than letters, digits, `-`, `_`, `.` made `_`).
    #[arg(long, value_name = "DIR", default_value = "out")]
    out: PathBuf,
}

/// The grid and the options of the arguments, checked before any work
/// (`hop_pipeline::check_sweep`: `--trials` from 1 to `MAX_TRIALS`, a `--start-spread` whose
/// ranges are finite, no quantity varied twice, at most `MAX_POINTS` grid points).
fn setup(args: &Args) -> anyhow::Result<(Vec<Vary>, SweepOptions)> {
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
    check_sweep(&varies, &options)?;
    Ok((varies, options))
}

/// Runs the sweep, prints the table, writes the CSV and the figure.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let (varies, options) = setup(args)?;
    let scenario = load_scenario(&args.file)?;
    // At most MAX_POINTS x MAX_TRIALS (checked): no overflow.
    let points: u64 = varies.iter().map(|v| v.values.len() as u64).product();
    let bar = progress_bar(points * args.trials, "trials");
    let result = sweep(&scenario, &varies, &options, &|| bar.inc(1));
    bar.finish_and_clear();
    let result = result.with_context(|| format!("scenario {}", args.file.display()))?;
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
    // The files are named after the FILE's stem, never the scenario's `name` (which may hold
    // `/` or `..`); the name stays in the title.
    let stem = crate::common::output_stem(&args.file);
    let name = &scenario.name;
    write_file(
        &args.out.join(format!("{stem}-sweep.csv")),
        &result.csv()?,
        "table",
    )?;
    // The figure: x the first varied quantity, a curve per controller and value of the others.
    let x_label = varies.first().map_or_else(
        || "grid point".to_string(),
        |v| format!("{} ({})", v.knob.path(), v.knob.unit()),
    );
    let mut series: Vec<SweepSeries> = Vec::new();
    for (i, p) in result.points.iter().enumerate() {
        let x = p.values.first().copied().unwrap_or(i as f64);
        let rest: Vec<String> = result
            .names
            .iter()
            .zip(&p.values)
            .skip(1)
            .map(|(n, v)| format!("{} {}", n.rsplit('.').next().unwrap_or(n), value_text(*v)))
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
        &args.out.join(format!("{stem}-sweep.svg")),
        &sweep_figure(&figure)?,
        "figure",
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        args: Args,
    }

    /// The error of `sweep FILE ARGS...`'s argument checks (no file is read).
    fn refused(args: &[&str]) -> String {
        let cli = Cli::try_parse_from(["sweep", "none.ron"].iter().chain(args))
            .unwrap_or_else(|e| panic!("{e}"));
        match setup(&cli.args) {
            Ok(_) => panic!("{args:?} accepted"),
            Err(e) => format!("{e:#}"),
        }
    }

    fn accepted(args: &[&str]) -> (Vec<Vary>, SweepOptions) {
        let cli = Cli::try_parse_from(["sweep", "none.ron"].iter().chain(args))
            .unwrap_or_else(|e| panic!("{e}"));
        setup(&cli.args).unwrap_or_else(|e| panic!("{args:?}: {e:#}"))
    }

    #[test]
    fn a_start_spread_whose_range_is_not_finite_is_refused() {
        let e = refused(&["--trials", "2", "--start-spread", "1e308,0,0"]);
        assert!(
            e.contains("--start-spread") && e.contains("not finite"),
            "{e}"
        );
        for bad in ["NaN,0,0", "0,inf,0", "0,0,-1"] {
            let e = refused(&["--start-spread", bad]);
            assert!(
                e.contains("--start-spread") && e.contains("finite and >= 0"),
                "{e}"
            );
        }
        let e = refused(&["--start-spread", "0.1,0.1"]);
        assert!(e.contains("three numbers"), "{e}");
        let (_, options) = accepted(&["--start-spread", "8e307,0.1,0"]);
        assert_eq!(options.start_spread, Some([8e307, 0.1, 0.0]));
    }

    #[test]
    fn trials_are_capped() {
        let e = refused(&[
            "--trials",
            "18446744073709551615",
            "--vary",
            "disturbances.wind.constant=0:1:2",
        ]);
        assert!(
            e.contains("--trials must be from 1 to 1000000, got 18446744073709551615"),
            "{e}"
        );
        let e = refused(&["--trials", "0"]);
        assert!(e.contains("--trials must be from 1"), "{e}");
        assert_eq!(accepted(&["--trials", "1000000"]).1.trials, 1_000_000);
    }

    #[test]
    fn a_quantity_varied_twice_is_refused() {
        let e = refused(&[
            "--vary",
            "disturbances.wind.constant=0:1:2",
            "--vary",
            "disturbances.wind.constant=0:2:3",
        ]);
        assert!(
            e.contains("--vary: disturbances.wind.constant is varied twice"),
            "{e}"
        );
        let e = refused(&[
            "--vary",
            "disturbances.measurement_noise=0:0.1:2",
            "--vary",
            "disturbances.measurement_noise.z=0:0.1:2",
        ]);
        assert!(
            e.contains(
                "disturbances.measurement_noise and disturbances.measurement_noise.z set the same quantity"
            ),
            "{e}"
        );
        let (varies, _) = accepted(&[
            "--vary",
            "disturbances.measurement_noise.y=0:0.1:2",
            "--vary",
            "disturbances.measurement_noise.z=0:0.1:2",
        ]);
        assert_eq!(varies.len(), 2);
    }

    #[test]
    fn too_many_grid_points_are_refused() {
        let e = refused(&[
            "--vary",
            "disturbances.wind.constant=0:1:1000",
            "--vary",
            "disturbances.wind.gust_amplitude=0:1:1000",
            "--vary",
            "disturbances.actuation_error.k=0:1:2",
        ]);
        assert!(e.contains("1000 x 1000 x 2 grid points"), "{e}");
    }

    #[test]
    fn huge_vary_values_are_what_was_asked_and_negative_ones_named() {
        // 0:1e308:2 is 0 and 1e308 (the rounding to 12 decimals used to make it inf).
        let (varies, _) = accepted(&["--vary", "disturbances.wind.constant=0:1e308:2"]);
        assert_eq!(varies[0].values, vec![0.0, 1e308]);
        // TO - FROM overflows: still the values between them.
        let (varies, _) = accepted(&["--vary", "disturbances.wind.constant=-1e308:1e308:3"]);
        assert_eq!(varies[0].values, vec![-1e308, 0.0, 1e308]);
        let e = refused(&["--vary", "disturbances.wind.constant=0:inf:2"]);
        assert!(e.contains("`inf` is not a finite number"), "{e}");
        let e = refused(&["--vary", "disturbances.wind.gust_amplitude=-1:1:3"]);
        assert!(
            e.contains("disturbances.wind.gust_amplitude must be >= 0, got -1.0"),
            "{e}"
        );
    }
}
