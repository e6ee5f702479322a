//! `cargo xtask slip-deadbeat FILE`: how well the SLIP deadbeat reaches the ball's goal points.
//!
//! Samples goal points `G` from the feasible goal sets `G_f` and states `X` from the domains `D`
//! of the scenario's policies (a policy drawn uniformly among those with both non-empty, then
//! `X` and `G` uniformly by rejection), solves the SLIP deadbeat from `X` to `G` over the
//! policy's section height (started from the ball's control through the correspondences, within
//! the SLIP limits) and reports the fraction solved to the tolerance, the residual distribution,
//! the iterations and the time per solve. Twice: with the ball's policy limits `U` (the file's)
//! and with the SLIP-derived ones (`hop_pipeline::slip_generation`), which change `G_f`.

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
    /// Number of (state, goal) samples per setting.
    #[arg(long, default_value_t = 10_000)]
    samples: usize,
    /// Seed of the sampler (ChaCha8).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// A solve counts as solved when its residual is at most this (m, m, m/s).
    #[arg(long, default_value_t = 1e-6)]
    tolerance: f64,
    /// Write the residual distributions (SVG) here; default `out/<scenario>-deadbeat.svg`.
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
    pinned: usize,
}

fn measure(
    scenario: &hop_scenario::Scenario,
    slip: &hop_slip::SlipParams,
    generation: &GenerationParams,
    args: &Args,
) -> anyhow::Result<Measured> {
    let model = Model::new(scenario.params, &scenario.sensed);
    let generated = hop_regions::generate(&model, generation)?;
    let usable: Vec<_> = generated
        .policies
        .iter()
        .filter(|p| p.domain_box().is_some() && p.goal_box().is_some())
        .collect();
    if usable.is_empty() {
        return Ok(Measured {
            residuals: Vec::new(),
            iterations: Vec::new(),
            seconds: 0.0,
            skipped: args.samples,
            policies: 0,
            pinned: 0,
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
        pinned: 0,
    };
    let k = slip.limits.stiffness;
    for _ in 0..args.samples {
        let p = usable[rng.random_range(0..usable.len())];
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

/// Runs the measurement with both settings and prints the tables.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let scenario = load_scenario(&args.file)?;
    let Plant::Slip(slip) = scenario.plant else {
        bail!("{}: the plant is not a SLIP", args.file.display());
    };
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
    for (label, generation) in [("ball", &ball), ("slip-derived", &derived)] {
        let m = measure(&scenario, &slip, generation, args)?;
        all.push((label, m.residuals.clone()));
        let mut sorted = m.residuals.clone();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        let solved = sorted.iter().filter(|&&r| r <= args.tolerance).count();
        let frac = |c: usize| {
            if n > 0 {
                100.0 * c as f64 / n as f64
            } else {
                f64::NAN
            }
        };
        let it_avg = if n > 0 {
            m.iterations.iter().sum::<usize>() as f64 / n as f64
        } else {
            f64::NAN
        };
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
            if n > 0 {
                1e6 * m.seconds / n as f64
            } else {
                f64::NAN
            },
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
        "{}: SLIP deadbeat residuals, policy limits U of the ball and SLIP-derived",
        scenario.name
    );
    let path = args
        .figure
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/{}-deadbeat.svg", scenario.name)));
    crate::output::write_file(
        &path,
        &hop_report::residual_figure(&title, &series, args.tolerance)?,
        "figure",
    )?;
    Ok(())
}
