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
    /// Number of (state, goal) samples per setting.
    #[arg(long, default_value_t = 10_000)]
    samples: usize,
    /// Seed of the sampler (ChaCha8).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// A solve counts as solved when its residual is at most this (m, m, m/s).
    #[arg(long, default_value_t = 1e-6)]
    tolerance: f64,
    /// Forward-speed bands of the banded SLIP limits (per energy level and band).
    #[arg(long, default_value_t = 5)]
    bands: usize,
    /// Shrinks the banded limits' `k` (in log scale, towards 1) and `theta` (towards 0) to this
    /// fraction of their derived width: the derived ranges are per control, and their box is
    /// not inside the SLIP's joint reach (`1`: as derived).
    #[arg(long, default_value_t = 1.0)]
    shrink: f64,
    /// Shortest section of the banded SLIP limits, m.
    #[arg(long, default_value_t = 0.01)]
    min_section: f64,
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
    let banded = hop_pipeline::slip_banded_generations(
        &scenario.params,
        &slip,
        &ball,
        args.bands,
        args.min_section,
    );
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
    let f = args.shrink.clamp(0.0, 1.0);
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
                crate::say!(
                    "  {}: {ok} of {n} solved ({:.1}%)",
                    band(g),
                    100.0 * *ok as f64 / (*n).max(1) as f64
                );
            }
        }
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
        "{}: SLIP deadbeat residuals, policy limits U of the ball, SLIP-derived, SLIP per band",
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

/// The energy level and forward-speed band of a banded generation, as printed.
fn band(g: &GenerationParams) -> String {
    format!(
        "energy [{:.2}, {:.2}] speed [{:.2}, {:.2}]",
        g.energy_levels[0].lo, g.energy_levels[0].hi, g.forward_speed.lo, g.forward_speed.hi
    )
}
