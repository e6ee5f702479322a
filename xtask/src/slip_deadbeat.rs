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
//! printed per band; last with one generation per kind, energy level and band whose `U` is a
//! box of ball controls checked inside the SLIP's joint reach
//! (`hop_pipeline::slip_reach_generations`, its policies built as they are drawn; with
//! `--reach-scale S` the boxes unchecked at a fixed scale).
//! `--restarts` solves every miss again from a grid of starts over the SLIP limits;
//! `--scan N` measures, for N pairs, the length of the domain's slice (at the state's height
//! and speed) from which the SLIP reaches the goal.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::bail;
use hop_dynamics::Apex;
use hop_regions::{GenerationParams, Kind, Model, Policy};
use hop_report::SliceReach;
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
    /// Rejection tries for a state in `D` and for a goal in `G_f` (each drawn uniformly in its
    /// box) before a sample is skipped (1 to 1,000,000).
    #[arg(long, default_value_t = 500)]
    tries: usize,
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
    /// The joint-reach setting's boxes at this fixed scale of the SLIP hops' 10-90 % spread,
    /// not checked (`hop_slip::joint_reach_unchecked`): what the check buys (finite, > 0, at
    /// most 100; above 1 wider, clipped to the ball's limits). Default: checked.
    #[arg(long, value_name = "SCALE")]
    reach_scale: Option<f64>,
    /// When the solve from the correspondences misses the tolerance, restart it from a grid of
    /// 13 touchdown angles x 5 x 5 stiffness pairs over the SLIP limits and keep the best
    /// (`hop_slip::solve_restarted`): whether a miss is the local solver's or the plant's.
    #[arg(long)]
    restarts: bool,
    /// Print the limits and the solved fraction of every banded and joint-reach generation
    /// (over a hundred lines each on the defaults), not only per kind.
    #[arg(long)]
    per_generation: bool,
    /// Also, for this many (state, goal) pairs of the ball's and the banded limits, scan the
    /// state's `y` across the domain's slice at its height and speed and solve the SLIP
    /// deadbeat from every point: the length of `y` from which the SLIP reaches the goal,
    /// against the slice's (0: no scan; at most 10,000).
    #[arg(long, default_value_t = 0)]
    scan: usize,
    /// Write `--scan`'s figure (SVG) here; default `out/<stem>-scan.svg`.
    #[arg(long, value_name = "OUT.svg")]
    scan_figure: Option<PathBuf>,
    /// Write the residual distributions (SVG) here; default `out/<stem>-deadbeat.svg` (the FILE's
    /// stem, as `run` names its figure).
    #[arg(long, value_name = "OUT.svg")]
    figure: Option<PathBuf>,
}

/// The tolerance of the joint-reach check (`hop_slip::joint_reach`): below the measurement's
/// default `1e-6`, so that a box passing it is not passed at the margin.
const REACH_TOLERANCE: f64 = 1e-8;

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
    /// Per kind, in `Kind::ALL` order: solves, solved.
    by_kind: [(usize, usize); 6],
    /// Solves that missed from the correspondences and were solved after restarts.
    rescued: usize,
}

/// The restart grid of `--restarts`: touchdown angles, stiffnesses per spring.
const RESTART_GRID: (usize, usize) = (13, 5);

/// Where a setting's samples come from: a policy drawn uniformly among those with non-empty
/// `D` and `G_f`, with the index of its generation.
trait PolicySource {
    /// Policies generated (or, when built on demand, candidates).
    fn generated(&self) -> usize;
    /// Policies with non-empty `D` and `G_f` (estimated when built on demand).
    fn usable(&self) -> usize;
    /// One draw; `None` when there is nothing to draw.
    fn draw(&mut self, model: &Model, rng: &mut ChaCha8Rng) -> Option<(usize, Policy)>;
}

/// Every policy of every generation, generated up front.
struct Generated {
    usable: Vec<(usize, Policy)>,
    generated: usize,
}

impl Generated {
    /// The policies of `generations` whose kind belongs to it (`bool`: the stopping kinds too).
    fn new(model: &Model, generations: &[(GenerationParams, bool)]) -> anyhow::Result<Self> {
        let mut usable = Vec::new();
        let mut generated = 0;
        for (i, (g, stops)) in generations.iter().enumerate() {
            let policies = hop_regions::generate(model, g)?.policies;
            for p in policies
                .into_iter()
                .filter(|p| *stops || !p.kind().is_stop())
            {
                generated += 1;
                if p.domain_box().is_some() && p.goal_box().is_some() {
                    usable.push((i, p));
                }
            }
        }
        Ok(Self { usable, generated })
    }
}

impl PolicySource for Generated {
    fn generated(&self) -> usize {
        self.generated
    }
    fn usable(&self) -> usize {
        self.usable.len()
    }
    fn draw(&mut self, _: &Model, rng: &mut ChaCha8Rng) -> Option<(usize, Policy)> {
        if self.usable.is_empty() {
            return None;
        }
        Some(self.usable[rng.random_range(0..self.usable.len())].clone())
    }
}

/// The policies of one kind per generation (`hop_pipeline::slip_reach_generations`), built
/// when drawn: a section drawn uniformly over all generations' sections, its policy built, and
/// drawn again while its `D` or `G_f` is empty (rejection keeps the draw uniform over the
/// usable policies).
struct OnDemand<'a> {
    generations: &'a [hop_pipeline::ReachGeneration],
    sections: Vec<(usize, hop_regions::Section)>,
    built: usize,
    accepted: usize,
}

impl<'a> OnDemand<'a> {
    fn new(model: &Model, generations: &'a [hop_pipeline::ReachGeneration]) -> Self {
        let sections = generations
            .iter()
            .enumerate()
            .filter(|(_, r)| r.reach.is_some())
            .flat_map(|(i, r)| {
                hop_regions::sections(model, &r.generation)
                    .0
                    .into_iter()
                    .map(move |s| (i, s))
            })
            .collect();
        Self {
            generations,
            sections,
            built: 0,
            accepted: 0,
        }
    }
}

/// Draws of [`OnDemand`] before it gives up (every policy's `D` or `G_f` empty).
const MAX_DRAWS: usize = 100_000;

impl PolicySource for OnDemand<'_> {
    fn generated(&self) -> usize {
        self.sections.len()
    }
    fn usable(&self) -> usize {
        if self.built == 0 {
            return 0;
        }
        (self.sections.len() as f64 * self.accepted as f64 / self.built as f64).round() as usize
    }
    fn draw(&mut self, model: &Model, rng: &mut ChaCha8Rng) -> Option<(usize, Policy)> {
        if self.sections.is_empty() {
            return None;
        }
        for _ in 0..MAX_DRAWS {
            let (i, section) = self.sections[rng.random_range(0..self.sections.len())];
            let r = &self.generations[i];
            let g = &r.generation;
            let p = g.policy(model, g.envelope(), 0, section, r.kind, 0);
            self.built += 1;
            if p.domain_box().is_some() && p.goal_box().is_some() {
                self.accepted += 1;
                return Some((i, p));
            }
        }
        None
    }
}

/// One (state, goal) pair: a policy drawn from `source` (with its generation's index), then a
/// state of its `D` and a goal of its `G_f`, each by rejection in `tries`; `None` (a skipped
/// sample) when any of the three fails.
fn draw_pair(
    source: &mut dyn PolicySource,
    model: &Model,
    rng: &mut ChaCha8Rng,
    tries: usize,
) -> Option<(usize, Policy, Apex, Apex)> {
    let (from, p) = source.draw(model, rng)?;
    let (Some(x), Some(goal)) = (
        p.sample_domain(model, rng, tries),
        p.sample_goal(model, rng, tries),
    ) else {
        tracing::debug!(policy = p.name(), tries, "no sample in D or G_f");
        return None;
    };
    Some((from, p, x, goal))
}

fn measure(
    scenario: &hop_scenario::Scenario,
    model: &Model,
    slip: &hop_slip::SlipParams,
    generations: usize,
    source: &mut dyn PolicySource,
    args: &Args,
) -> anyhow::Result<Measured> {
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let params = scenario.params;
    let options = hop_slip::DeadbeatOptions::default();
    let mut m = Measured {
        residuals: Vec::with_capacity(args.samples),
        iterations: Vec::with_capacity(args.samples),
        seconds: 0.0,
        skipped: 0,
        policies: 0,
        generated: 0,
        pinned: 0,
        by_generation: vec![(0, 0); generations],
        by_kind: [(0, 0); 6],
        rescued: 0,
    };
    let k = slip.limits.stiffness;
    let restarts = if args.restarts {
        hop_slip::start_grid(slip, RESTART_GRID.0, RESTART_GRID.1)
    } else {
        Vec::new()
    };
    for _ in 0..args.samples {
        let Some((from, p, x, goal)) = draw_pair(source, model, &mut rng, args.tries) else {
            m.skipped += 1;
            continue;
        };
        let Some(ball) = p.control(model, &x, &goal) else {
            m.skipped += 1;
            continue;
        };
        let ground = p.section().height;
        let t = Instant::now();
        let start = hop_slip::from_ball(&params, slip, &x, &ball);
        let first = hop_slip::solve(&params, slip, &x, &goal, ground, &start, &options);
        let sol = if !restarts.is_empty() && first.residual > args.tolerance {
            let again =
                hop_slip::solve_restarted(&params, slip, &x, &goal, ground, &restarts, &options);
            m.rescued += usize::from(again.residual <= args.tolerance);
            first.or_better(again)
        } else {
            first
        };
        m.seconds += t.elapsed().as_secs_f64();
        let u = sol.control;
        if [u.compression, u.decompression]
            .iter()
            .any(|&v| v <= k.lo * (1.0 + 1e-9) || v >= k.hi * (1.0 - 1e-9))
        {
            m.pinned += 1;
        }
        m.residuals.push(sol.residual);
        let kind = Kind::ALL.iter().position(|&k| k == p.kind()).unwrap_or(0);
        m.by_generation[from].0 += 1;
        m.by_kind[kind].0 += 1;
        if sol.residual <= args.tolerance {
            m.by_generation[from].1 += 1;
            m.by_kind[kind].1 += 1;
        }
        m.iterations.push(sol.iterations);
    }
    m.policies = source.usable();
    m.generated = source.generated();
    Ok(m)
}

/// Points of `--scan`'s `y` scan across a domain box.
const SCAN_POINTS: usize = 401;

/// The most `--tries` per rejection sample.
pub const MAX_TRIES: usize = 1_000_000;

/// The most `--scan` pairs.
pub const MAX_SCAN: usize = 10_000;

/// `--scan`: for `pairs` (state, goal) pairs drawn as [`measure`] draws them, the domain's
/// slice `{y : (y, z, yd) in D}` at the state's height and speed, scanned at [`SCAN_POINTS`]
/// over the domain box, and the SLIP deadbeat to the goal from every point of it. By the
/// translation bound (`docs/slip.md`) the reached length is at most the stance-travel width
/// `W`, however long the slice.
fn scan(
    scenario: &hop_scenario::Scenario,
    model: &Model,
    slip: &hop_slip::SlipParams,
    source: &mut dyn PolicySource,
    pairs: usize,
    args: &Args,
) -> Vec<SliceReach> {
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let params = scenario.params;
    let options = hop_slip::DeadbeatOptions::default();
    let mut out = Vec::with_capacity(pairs);
    for _ in 0..pairs {
        let Some((_, p, x, goal)) = draw_pair(source, model, &mut rng, args.tries) else {
            continue;
        };
        let Some(b) = p.domain_box() else {
            continue;
        };
        let ground = p.section().height;
        let step = b.y.width() / (SCAN_POINTS - 1) as f64;
        let (mut inside, mut reached) = (0, 0);
        for i in 0..SCAN_POINTS {
            let from = Apex::new(b.y.lo + step * i as f64, x.z, x.yd);
            if !p.domain_contains(model, &from) {
                continue;
            }
            inside += 1;
            let Some(ball) = p.control(model, &from, &goal) else {
                continue;
            };
            let start = hop_slip::from_ball(&params, slip, &from, &ball);
            let sol = hop_slip::solve(&params, slip, &from, &goal, ground, &start, &options);
            reached += usize::from(sol.residual <= args.tolerance);
        }
        out.push(SliceReach {
            speed: x.yd.abs(),
            slice: inside as f64 * step,
            reached: reached as f64 * step,
        });
    }
    out
}

/// Prints `--scan`'s result: per band of the state's speed, the pairs, the median slice and
/// the median and largest reached length, and the pairs reached from at least 95 % of their
/// slice.
fn print_scan(label: &str, scanned: &[SliceReach]) {
    crate::say!(
        "{label}: scan of {} (state, goal) pairs: y reached by the SLIP against the domain's slice at the state's height and speed",
        scanned.len()
    );
    // Bands of 0.5 m/s up to the fastest state, the last one closed.
    let fastest = scanned
        .iter()
        .map(|s| s.speed)
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let bands = ((fastest / 0.5).ceil() as usize).max(1);
    for j in 0..bands {
        let (lo, hi) = (0.5 * j as f64, 0.5 * (j + 1) as f64);
        let last = j + 1 == bands;
        let band: Vec<&SliceReach> = scanned
            .iter()
            .filter(|s| s.speed >= lo && (s.speed < hi || (last && s.speed <= hi)))
            .collect();
        if band.is_empty() {
            continue;
        }
        let sorted = |f: fn(&SliceReach) -> f64| {
            let mut v: Vec<f64> = band.iter().map(|s| f(s)).collect();
            v.sort_by(f64::total_cmp);
            v
        };
        let slice = sorted(|s| s.slice);
        let reached = sorted(|s| s.reached);
        // As the figure's legend counts them.
        let full = band
            .iter()
            .filter(|s| s.percent().is_some_and(|p| p >= 95.0))
            .count();
        let some = band.iter().filter(|s| s.reached > 0.0).count();
        crate::say!(
            "  speed [{lo:.1}, {hi:.1}] m/s: {} pairs, {some} reached from some y; slice p50 {:.3} m, reached p50 {:.3} m, max {:.3} m; reached from >= 95 % of the slice: {full}",
            band.len(),
            quantile(&slice, 0.5),
            quantile(&reached, 0.5),
            reached.last().copied().unwrap_or(f64::NAN),
        );
    }
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// The most `--samples` per setting (each keeps its residual for the figure).
pub const MAX_SAMPLES: usize = 1_000_000;

/// Every flag in its range, before any work: `--samples` from 1 to [`MAX_SAMPLES`], `--tries`
/// from 1 to [`MAX_TRIES`], `--bands` from 1 to `hop_pipeline::MAX_BANDS`, `--tolerance` finite
/// and > 0, `--shrink` finite in `(0, 1]`, `--reach-scale` finite in `(0, 100]`, `--scan` at
/// most [`MAX_SCAN`], `--min-section` finite and > 0 (and, once the scenario is read, at most
/// its section length: [`check_min_section`]).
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
    if let Some(scale) = args.reach_scale
        && !(scale.is_finite() && scale > 0.0 && scale <= 100.0)
    {
        bail!(
            "--reach-scale must be finite, > 0 and <= 100, got {}",
            hop_scenario::sig(scale)
        );
    }
    if !(1..=MAX_TRIES).contains(&args.tries) {
        bail!("--tries must be from 1 to {MAX_TRIES}, got {}", args.tries);
    }
    if args.scan > MAX_SCAN {
        bail!("--scan must be at most {MAX_SCAN}, got {}", args.scan);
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
    let mut all = Vec::new();
    let mut scans: Vec<(&str, Vec<SliceReach>)> = Vec::new();
    let banded = hop_pipeline::slip_banded_generations(
        &scenario.params,
        &slip,
        &ball,
        args.bands,
        args.min_section,
    )?;
    for b in banded.iter().filter(|_| args.per_generation) {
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
    let reach = hop_pipeline::slip_reach_generations(
        &scenario.params,
        &slip,
        &ball,
        args.bands,
        args.min_section,
        match args.reach_scale {
            Some(scale) => hop_pipeline::ReachBox::Unchecked { scale },
            None => hop_pipeline::ReachBox::Checked {
                tolerance: REACH_TOLERANCE,
            },
        },
    )?;
    for r in reach.iter().filter(|_| args.per_generation) {
        let g = &r.generation;
        match &r.reach {
            Some(j) => crate::say!(
                "reach: {} {}: k [{:.3}, {:.3}], theta [{:.3}, {:.3}], shift [{:.4}, {:.4}], scale {}, {} steps checked, sections {:.4} m",
                band(g),
                r.kind.name(),
                j.bounds.k.lo,
                j.bounds.k.hi,
                j.bounds.theta.lo,
                j.bounds.theta.hi,
                j.bounds.dy.lo,
                j.bounds.dy.hi,
                j.scale,
                j.checked,
                g.section_length
            ),
            None => crate::say!("reach: {} {}: no box passed", band(g), r.kind.name()),
        }
    }
    let boxes: Vec<String> = Kind::ALL
        .iter()
        .map(|&k| {
            let of_kind = reach.iter().filter(|r| r.kind == k);
            let with_box = of_kind.clone().filter(|r| r.reach.is_some()).count();
            format!("{} {with_box} of {}", k.name(), of_kind.count())
        })
        .collect();
    let how = match args.reach_scale {
        Some(scale) => format!(
            "a box (not checked: --reach-scale {})",
            hop_scenario::sig(scale)
        ),
        None => "a box passed".to_string(),
    };
    crate::say!(
        "banded: {} generations; reach: {how} for {} of {} generations ({}){}",
        banded.len(),
        reach.iter().filter(|r| r.reach.is_some()).count(),
        reach.len(),
        boxes.join(", "),
        if args.per_generation {
            ""
        } else {
            "; --per-generation prints each"
        }
    );
    let names = |generations: &[(GenerationParams, bool)]| -> Vec<String> {
        generations.iter().map(|(g, _)| band(g)).collect()
    };
    let model = Model::new(scenario.params, &scenario.sensed);
    let single = |g: &GenerationParams| vec![(g.clone(), true)];
    let mut settings: Vec<(&str, Vec<String>, Box<dyn PolicySource>)> = vec![
        (
            "ball",
            Vec::new(),
            Box::new(Generated::new(&model, &single(&ball))?),
        ),
        (
            "slip-derived",
            Vec::new(),
            Box::new(Generated::new(&model, &single(&derived))?),
        ),
        (
            "slip-banded",
            names(&banded),
            Box::new(Generated::new(&model, &banded)?),
        ),
        (
            "slip-reach",
            reach
                .iter()
                .map(|r| format!("{} {}", band(&r.generation), r.kind.name()))
                .collect(),
            Box::new(OnDemand::new(&model, &reach)),
        ),
    ];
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
    for (label, names, source) in &mut settings {
        let label = *label;
        let m = measure(
            &scenario,
            &model,
            &slip,
            names.len().max(1),
            source.as_mut(),
            args,
        )?;
        crate::say!(
            "{label}: {} policies generated, {} with non-empty D and G_f",
            m.generated,
            m.policies
        );
        if args.per_generation && names.len() > 1 {
            for (name, (n, ok)) in names.iter().zip(&m.by_generation) {
                if *n == 0 {
                    crate::say!("  {name}: no solves");
                } else {
                    crate::say!(
                        "  {name}: {ok} of {n} solved ({:.1}%)",
                        100.0 * *ok as f64 / *n as f64
                    );
                }
            }
        }
        let per_kind: Vec<String> = Kind::ALL
            .iter()
            .zip(&m.by_kind)
            .map(|(k, (n, ok))| format!("{} {ok} of {n}", k.name()))
            .collect();
        crate::say!("{label}: solved per kind: {}", per_kind.join(", "));
        if args.restarts {
            crate::say!(
                "{label}: {} solves missed from the correspondences and solved after restarts",
                m.rescued
            );
        }
        if args.scan > 0 && matches!(label, "ball" | "slip-banded") {
            let scanned = scan(&scenario, &model, &slip, source.as_mut(), args.scan, args);
            print_scan(label, &scanned);
            scans.push((label, scanned));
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
    if !scans.is_empty() {
        let series: Vec<(&str, &[SliceReach])> =
            scans.iter().map(|(l, v)| (*l, v.as_slice())).collect();
        let title = format!(
            "{}: from how much of the domain's slice (same height and speed) the SLIP reaches a goal",
            scenario.name
        );
        let path = args
            .scan_figure
            .clone()
            .unwrap_or_else(|| crate::common::default_output(&args.file, "-scan.svg"));
        crate::output::write_file(
            &path,
            &hop_report::scan_figure(&title, &series, 95.0)?,
            "figure",
        )?;
    }
    let series: Vec<(&str, &[f64])> = all.iter().map(|(l, v)| (*l, v.as_slice())).collect();
    let title = format!(
        "{}: SLIP deadbeat residuals, policy limits U of the ball, SLIP-derived, SLIP per band, SLIP joint reach",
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
                "--restarts",
                "--per-generation",
                "--scan",
                "10000",
                "--reach-scale",
                "100",
                "--tries",
                "1000000",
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
                &["--tries", "0"],
                "--tries must be from 1 to 1000000, got 0",
            ),
            (
                &["--scan", "10001"],
                "--scan must be at most 10000, got 10001",
            ),
            (
                &["--reach-scale", "0"],
                "--reach-scale must be finite, > 0 and <= 100, got 0.0",
            ),
            (
                &["--reach-scale", "NaN"],
                "--reach-scale must be finite, > 0 and <= 100, got NaN",
            ),
            (
                &["--reach-scale", "101"],
                "--reach-scale must be finite, > 0 and <= 100",
            ),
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
