//! `cargo xtask slip-deadbeat FILE`: how well the SLIP deadbeat reaches the ball's goal points.
//!
//! Samples goal points `G` from the feasible goal sets `G_f` and states `X` from the domains `D`
//! of the scenario's policies (a policy drawn uniformly among those with both non-empty, then
//! `X` and `G` uniformly by rejection), solves the SLIP deadbeat from `X` to `G` over the
//! policy's section height (started from the ball's control through the correspondences, within
//! the SLIP limits) and reports the fraction solved to the tolerance, the residual distribution,
//! the iterations and the time per solve. Twice: with the ball's policy limits `U` (the file's)
//! and with the SLIP-derived ones (`hop_pipeline::slip_generation`), which change `G_f`; then
//! with limits derived per energy level and forward-speed band on sections as short as the
//! band's stance-shift range (`hop_pipeline::slip_banded_generations`), the solved fraction
//! printed per band.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::bail;
use hop_regions::{GenerationParams, Model};
use hop_sim::Plant;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::load_scenario;

/// Arguments of `slip-deadbeat`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (RON) with a SLIP plant.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Number of (state, goal) samples per setting (1 to 1,000,000).
    #[arg(long, default_value_t = 10_000)]
    samples: usize,
    /// Seed of the sampler (ChaCha8).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// A solve counts as solved when its residual is at most this (m, m, m/s; finite, > 0).
    #[arg(long, default_value_t = 1e-6)]
    tolerance: f64,
    /// Forward-speed bands of the banded SLIP limits (per energy level and band; 1 to 100).
    #[arg(long, default_value_t = 5)]
    bands: usize,
    /// Shrinks the banded limits' `k` (in log scale, towards 1) and `theta` (towards 0) to this
    /// fraction of their derived width: the derived ranges are per control, and their box is
    /// not inside the SLIP's joint reach (`1`: as derived; in `(0, 1]`).
    #[arg(long, default_value_t = 1.0)]
    shrink: f64,
    /// Shortest section of the banded SLIP limits, m (finite, > 0, at most the scenario's
    /// section length).
    #[arg(long, default_value_t = 0.01)]
    min_section: f64,
    /// Write the residual distributions (SVG) here; default `out/<stem>-deadbeat.svg` (the FILE's
    /// stem, as `run` names its figure).
    #[arg(long, value_name = "OUT.svg")]
    figure: Option<PathBuf>,
}

/// The measurements of one setting.
struct Measured {
    residuals: Vec<f64>,
    iterations: Vec<usize>,
    seconds: f64,
    skipped: usize,
    policies: usize,
    generated: usize,
    pinned: usize,
    /// Per generation: solves, solved.
    by_generation: Vec<(usize, usize)>,
}

fn measure(
    scenario: &hop_scenario::Scenario,
    slip: &hop_slip::SlipParams,
    generations: &[(GenerationParams, bool)],
    args: &Args,
) -> anyhow::Result<Measured> {
    let model = Model::new(scenario.params, &scenario.sensed);
    let generated = generations
        .iter()
        .map(|(g, stops)| Ok((hop_regions::generate(&model, g)?, *stops)))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let usable: Vec<_> = generated
        .iter()
        .enumerate()
        .flat_map(|(i, (generated, stops))| {
            generated
                .policies
                .iter()
                .filter(move |p| *stops || !p.kind().is_stop())
                .map(move |p| (i, p))
        })
        .filter(|(_, p)| p.domain_box().is_some() && p.goal_box().is_some())
        .collect();
    let total: usize = generated
        .iter()
        .map(|(generated, stops)| {
            generated
                .policies
                .iter()
                .filter(|p| *stops || !p.kind().is_stop())
                .count()
        })
        .sum();
    if usable.is_empty() {
        return Ok(Measured {
            residuals: Vec::new(),
            iterations: Vec::new(),
            seconds: 0.0,
            skipped: args.samples,
            policies: 0,
            generated: total,
            pinned: 0,
            by_generation: Vec::new(),
        });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let params = scenario.params;
    let options = hop_slip::DeadbeatOptions::default();
    let mut m = Measured {
        residuals: Vec::with_capacity(args.samples),
        iterations: Vec::with_capacity(args.samples),
        seconds: 0.0,
        skipped: 0,
        policies: usable.len(),
        generated: total,
        pinned: 0,
        by_generation: vec![(0, 0); generations.len()],
    };
    let k = slip.limits.stiffness;
    for _ in 0..args.samples {
        let (from, p) = usable[rng.random_range(0..usable.len())];
        let (Some(x), Some(goal)) = (
            p.sample_domain(&model, &mut rng, 500),
            p.sample_goal(&model, &mut rng, 500),
        ) else {
            tracing::debug!(policy = p.name(), "no sample in D or G_f after 500 tries");
            m.skipped += 1;
            continue;
        };
        let Some(ball) = p.control(&model, &x, &goal) else {
            m.skipped += 1;
            continue;
        };
        let ground = p.section().height;
        let t = Instant::now();
        let start = hop_slip::from_ball(&params, slip, &x, &ball);
        let sol = hop_slip::solve(&params, slip, &x, &goal, ground, &start, &options);
        m.seconds += t.elapsed().as_secs_f64();
        let u = sol.control;
        if [u.compression, u.decompression]
            .iter()
            .any(|&v| v <= k.lo * (1.0 + 1e-9) || v >= k.hi * (1.0 - 1e-9))
        {
            m.pinned += 1;
        }
        m.residuals.push(sol.residual);
        m.by_generation[from].0 += 1;
        if sol.residual <= args.tolerance {
            m.by_generation[from].1 += 1;
        }
        m.iterations.push(sol.iterations);
    }
    Ok(m)
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// The most `--samples` per setting (each keeps its residual for the figure).
pub const MAX_SAMPLES: usize = 1_000_000;

/// Every flag in its range, before any work: `--samples` from 1 to [`MAX_SAMPLES`], `--bands`
/// from 1 to `hop_pipeline::MAX_BANDS`, `--tolerance` finite and > 0, `--shrink` finite in
/// `(0, 1]`, `--min-section` finite and > 0 (and, once the scenario is read, at most its section
/// length: [`check_min_section`]).
fn check_args(args: &Args) -> anyhow::Result<()> {
    if !(1..=MAX_SAMPLES).contains(&args.samples) {
        bail!(
            "--samples must be from 1 to {MAX_SAMPLES}, got {}",
            args.samples
        );
    }
    let max_bands = hop_pipeline::MAX_BANDS;
    if !(1..=max_bands).contains(&args.bands) {
        bail!("--bands must be from 1 to {max_bands}, got {}", args.bands);
    }
    if !(args.tolerance.is_finite() && args.tolerance > 0.0) {
        bail!(
            "--tolerance must be finite and > 0, got {}",
            hop_scenario::sig(args.tolerance)
        );
    }
    if !(args.shrink.is_finite() && args.shrink > 0.0 && args.shrink <= 1.0) {
        bail!(
            "--shrink must be finite, > 0 and <= 1, got {}",
            hop_scenario::sig(args.shrink)
        );
    }
    if !(args.min_section.is_finite() && args.min_section > 0.0) {
        bail!(
            "--min-section must be finite and > 0 (m), got {}",
            hop_scenario::sig(args.min_section)
        );
    }
    Ok(())
}

/// `--min-section` is at most the scenario's section length (the banded sections are between
/// the two).
fn check_min_section(min_section: f64, section_length: f64) -> anyhow::Result<()> {
    if !(min_section <= section_length) {
        bail!(
            "--min-section {} is longer than the scenario's policies.section_length {} m",
            hop_scenario::sig(min_section),
            hop_scenario::sig(section_length)
        );
    }
    Ok(())
}

/// Runs the measurement with both settings and prints the tables.
pub fn run(args: &Args) -> anyhow::Result<()> {
    check_args(args)?;
    let scenario = load_scenario(&args.file)?;
    let Plant::Slip(slip) = scenario.plant else {
        bail!("{}: the plant is not a SLIP", args.file.display());
    };
    check_min_section(args.min_section, scenario.generation.section_length)?;
    let ball = scenario.generation.clone();
    let (derived, limits) = hop_pipeline::slip_generation(&scenario.params, &slip, &ball);
    crate::say!(
        "scenario {}: {} samples per setting, seed {}, solved = residual <= {:e}",
        scenario.name,
        args.samples,
        args.seed,
        args.tolerance
    );
    crate::say!(
        "SLIP-derived limits: k [{:.3}, {:.3}], theta [{:.3}, {:.3}], exit shift [{:.3}, {:.3}] (policies use [{:.3}, {:.3}]), stop shift [{:.3}, {:.3}] (policies use [{:.3}, {:.3}])",
        limits.k.lo,
        limits.k.hi,
        limits.theta.lo,
        limits.theta.hi,
        limits.exit_shift.lo,
        limits.exit_shift.hi,
        derived.exit_shift.lo,
        derived.exit_shift.hi,
        limits.stop_shift.lo,
        limits.stop_shift.hi,
        derived.stop_shift.lo,
        derived.stop_shift.hi,
    );
    crate::say!(
        "{:<13} {:>8} {:>7} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>6} {:>6} {:>7} {:>9}",
        "limits U",
        "policies",
        "solves",
        "solved",
        "res p50",
        "res p90",
        "res p99",
        "res max",
        "pinned K",
        "it avg",
        "it max",
        "skipped",
        "us/solve"
    );
    let mut all = Vec::new();
    let banded = hop_pipeline::slip_banded_generations(
        &scenario.params,
        &slip,
        &ball,
        args.bands,
        args.min_section,
    )?;
    for b in &banded {
        let g = &b.generation;
        crate::say!(
            "banded: {}: k [{:.3}, {:.3}], theta [{:.3}, {:.3}], exit shift [{:.4}, {:.4}], stop shift [{:.4}, {:.4}], sections {:.4} m",
            band(g),
            g.k.lo,
            g.k.hi,
            g.theta.lo,
            g.theta.hi,
            g.exit_shift.lo,
            g.exit_shift.hi,
            g.stop_shift.lo,
            g.stop_shift.hi,
            g.section_length
        );
    }
    // In (0, 1] (check_args).
    let f = args.shrink;
    let banded: Vec<(GenerationParams, bool)> = banded
        .into_iter()
        .map(|b| {
            let mut g = b.generation;
            g.k = hop_dynamics::Interval::new((g.k.lo.ln() * f).exp(), (g.k.hi.ln() * f).exp());
            g.theta = hop_dynamics::Interval::new(g.theta.lo * f, g.theta.hi * f);
            (g, b.stops)
        })
        .collect();
    let settings: [(&str, Vec<(GenerationParams, bool)>); 3] = [
        ("ball", vec![(ball.clone(), true)]),
        ("slip-derived", vec![(derived.clone(), true)]),
        ("slip-banded", banded),
    ];
    for (label, generations) in &settings {
        let label = *label;
        let m = measure(&scenario, &slip, generations, args)?;
        crate::say!(
            "{label}: {} policies generated, {} with non-empty D and G_f",
            m.generated,
            m.policies
        );
        if generations.len() > 1 {
            for ((g, _), (n, ok)) in generations.iter().zip(&m.by_generation) {
                if *n == 0 {
                    crate::say!("  {}: no solves", band(g));
                } else {
                    crate::say!(
                        "  {}: {ok} of {n} solved ({:.1}%)",
                        band(g),
                        100.0 * *ok as f64 / *n as f64
                    );
                }
            }
        }
        all.push((label, m.residuals.clone()));
        let mut sorted = m.residuals.clone();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        if n == 0 {
            // No percentages of nothing: say why instead.
            crate::say!(
                "{label:<13} {:>8} {:>7}  no solves: all {} samples skipped (no policy with non-empty D and G_f, or no state and goal sampled in one)",
                m.policies,
                n,
                m.skipped
            );
            continue;
        }
        let solved = sorted.iter().filter(|&&r| r <= args.tolerance).count();
        let frac = |c: usize| 100.0 * c as f64 / n as f64;
        let it_avg = m.iterations.iter().sum::<usize>() as f64 / n as f64;
        crate::say!(
            "{label:<13} {:>8} {:>7} {:>7.1}% {:>9.1e} {:>9.1e} {:>9.1e} {:>9.1e} {:>8.1}% {:>6.1} {:>6} {:>7} {:>9.0}",
            m.policies,
            n,
            frac(solved),
            quantile(&sorted, 0.5),
            quantile(&sorted, 0.9),
            quantile(&sorted, 0.99),
            sorted.last().copied().unwrap_or(f64::NAN),
            frac(m.pinned),
            it_avg,
            m.iterations.iter().max().copied().unwrap_or(0),
            m.skipped,
            1e6 * m.seconds / n as f64,
        );
        let bins = [1e-9, 1e-6, 1e-3, 1e-2, 0.05, 0.1, 0.2, f64::INFINITY];
        let mut line = format!("{:<13} residual histogram:", "");
        let mut lo = 0.0;
        for hi in bins {
            let c = sorted
                .iter()
                .filter(|&&r| r > lo && r <= hi || (lo == 0.0 && r == 0.0 && hi == bins[0]))
                .count();
            line.push_str(&format!(" ({lo:.0e},{hi:.0e}] {:.1}%", frac(c)));
            lo = hi;
        }
        crate::say!("{line}");
    }
    let series: Vec<(&str, &[f64])> = all.iter().map(|(l, v)| (*l, v.as_slice())).collect();
    let title = format!(
        "{}: SLIP deadbeat residuals, policy limits U of the ball, SLIP-derived, SLIP per band",
        scenario.name
    );
    let path = args
        .figure
        .clone()
        .unwrap_or_else(|| crate::common::default_output(&args.file, "-deadbeat.svg"));
    crate::output::write_file(
        &path,
        &hop_report::residual_figure(&title, &series, args.tolerance)?,
        "figure",
    )?;
    Ok(())
}

/// The energy level and forward-speed band of a banded generation, as printed.
fn band(g: &GenerationParams) -> String {
    format!(
        "energy [{:.2}, {:.2}] speed [{:.2}, {:.2}]",
        g.energy_levels[0].lo, g.energy_levels[0].hi, g.forward_speed.lo, g.forward_speed.hi
    )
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

    /// The error of `slip-deadbeat FILE ARGS...`'s flag checks (no file is read).
    fn checked(args: &[&str]) -> anyhow::Result<()> {
        let cli = Cli::try_parse_from(["slip-deadbeat", "none.ron"].iter().chain(args))
            .unwrap_or_else(|e| panic!("{e}"));
        check_args(&cli.args)
    }

    fn refused(args: &[&str]) -> String {
        match checked(args) {
            Ok(()) => panic!("{args:?} accepted"),
            Err(e) => format!("{e:#}"),
        }
    }

    #[test]
    fn the_defaults_are_accepted() {
        assert!(checked(&[]).is_ok());
        assert!(
            checked(&[
                "--samples",
                "1",
                "--bands",
                "100",
                "--shrink",
                "1",
                "--tolerance",
                "1e-300",
                "--min-section",
                "1e-9",
            ])
            .is_ok()
        );
    }

    #[test]
    fn every_flag_out_of_range_is_refused_by_name() {
        for (args, expected) in [
            (
                &["--samples", "0"][..],
                "--samples must be from 1 to 1000000, got 0",
            ),
            (
                &["--samples", "18446744073709551615"],
                "--samples must be from 1 to 1000000, got 18446744073709551615",
            ),
            (&["--bands", "0"], "--bands must be from 1 to 100, got 0"),
            (
                &["--bands", "100000000"],
                "--bands must be from 1 to 100, got 100000000",
            ),
            (
                &["--tolerance", "NaN"],
                "--tolerance must be finite and > 0, got NaN",
            ),
            (&["--tolerance", "0"], "--tolerance must be finite and > 0"),
            (
                &["--tolerance", "inf"],
                "--tolerance must be finite and > 0",
            ),
            (
                &["--shrink", "0"],
                "--shrink must be finite, > 0 and <= 1, got 0.0",
            ),
            (
                &["--shrink", "NaN"],
                "--shrink must be finite, > 0 and <= 1, got NaN",
            ),
            (
                &["--shrink", "1.5"],
                "--shrink must be finite, > 0 and <= 1",
            ),
            (
                &["--min-section", "NaN"],
                "--min-section must be finite and > 0 (m), got NaN",
            ),
            (
                &["--min-section", "0"],
                "--min-section must be finite and > 0",
            ),
            (
                &["--min-section", "inf"],
                "--min-section must be finite and > 0",
            ),
        ] {
            let e = refused(args);
            assert!(e.contains(expected), "{args:?}: {e}");
        }
    }

    #[test]
    fn min_section_is_at_most_the_section_length() {
        assert!(check_min_section(0.25, 0.25).is_ok());
        let e = format!("{:#}", check_min_section(0.5, 0.25).unwrap_err());
        assert!(
            e.contains(
                "--min-section 0.5 is longer than the scenario's policies.section_length 0.25 m"
            ),
            "{e}"
        );
    }
}
