//! Parameter sweeps: success rates of the reactive and open-loop controllers over a grid of
//! disturbance values, many seeded trials per grid point, with 95 % Wilson intervals.
//!
//! Trial `t` of every grid point uses the disturbance seed `scenario seed + t` (common random
//! numbers across the grid). Its start apex is drawn (ChaCha8 from that seed, stream 1) uniformly
//! within `start_spread` of the scenario's start; with `disturbances.sensed_height_error > 0` it
//! gets its own sensed map ([`perturbed_sensed`], stream 2) and so its own policies, graph and
//! plan. Trials run in parallel (rayon) and their results are collected in trial order: a sweep
//! does not depend on the number of threads.

use hop_dynamics::{Apex, Real};
use hop_executive::{Executive, OpenLoop};
use hop_graph::GraphOptions;
use hop_scenario::{Scenario, magnitude};
use hop_sim::{CrashCause, Disturbances, Outcome, Run, simulate};
use hop_terrain::{PieceSpec, Surface, Terrain};
use rand::SeedableRng;
use rand::distr::uniform::SampleRange;
use rayon::prelude::*;

use crate::{Error, Prepared, Result, ideal_controls, prepare};

/// A disturbance a sweep can vary, named by its field path in the scenario schema.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Knob {
    /// `disturbances.wind.constant`, N.
    WindConstant,
    /// `disturbances.wind.gust_amplitude`, N.
    GustAmplitude,
    /// `disturbances.measurement_noise`: all three standard deviations (m, m, m/s) at once.
    Noise,
    /// `disturbances.measurement_noise.y`, m.
    NoiseY,
    /// `disturbances.measurement_noise.z`, m.
    NoiseZ,
    /// `disturbances.measurement_noise.yd`, m/s.
    NoiseYd,
    /// `disturbances.actuation_error.k` (relative).
    ActuationK,
    /// `disturbances.actuation_error.theta`, rad.
    ActuationTheta,
    /// `disturbances.actuation_error.dy`, m.
    ActuationDy,
    /// `disturbances.sensed_height_error`, m (a new sensed map per trial).
    SensedHeightError,
}

impl Knob {
    /// Every knob with its field path.
    pub const ALL: [(Knob, &'static str); 10] = [
        (Knob::WindConstant, "disturbances.wind.constant"),
        (Knob::GustAmplitude, "disturbances.wind.gust_amplitude"),
        (Knob::Noise, "disturbances.measurement_noise"),
        (Knob::NoiseY, "disturbances.measurement_noise.y"),
        (Knob::NoiseZ, "disturbances.measurement_noise.z"),
        (Knob::NoiseYd, "disturbances.measurement_noise.yd"),
        (Knob::ActuationK, "disturbances.actuation_error.k"),
        (Knob::ActuationTheta, "disturbances.actuation_error.theta"),
        (Knob::ActuationDy, "disturbances.actuation_error.dy"),
        (Knob::SensedHeightError, "disturbances.sensed_height_error"),
    ];

    /// The knob of a field path; the error lists the known paths.
    pub fn parse(path: &str) -> Result<Knob> {
        Knob::ALL
            .iter()
            .find(|(_, name)| *name == path.trim())
            .map(|(k, _)| *k)
            .ok_or_else(|| {
                let known: Vec<&str> = Knob::ALL.iter().map(|(_, n)| *n).collect();
                Error::Sweep(format!(
                    "unknown quantity `{path}`; known: {}",
                    known.join(", ")
                ))
            })
    }

    /// The field path.
    pub fn path(self) -> &'static str {
        Knob::ALL
            .iter()
            .find(|(k, _)| *k == self)
            .map_or("", |(_, n)| *n)
    }

    /// The unit of the quantity's values, as the schema gives it.
    pub fn unit(self) -> &'static str {
        match self {
            Knob::WindConstant | Knob::GustAmplitude => "N",
            Knob::Noise => "m, m, m/s",
            Knob::NoiseY | Knob::NoiseZ | Knob::ActuationDy | Knob::SensedHeightError => "m",
            Knob::NoiseYd => "m/s",
            Knob::ActuationK => "relative",
            Knob::ActuationTheta => "rad",
        }
    }

    /// Sets the quantity in `scenario` to `value`.
    pub fn apply(self, scenario: &mut Scenario, value: Real) {
        let d = &mut scenario.disturbances;
        match self {
            Knob::WindConstant => d.wind.constant = value,
            Knob::GustAmplitude => d.wind.gust_amplitude = value,
            Knob::Noise => {
                d.measurement.y = value;
                d.measurement.z = value;
                d.measurement.yd = value;
            }
            Knob::NoiseY => d.measurement.y = value,
            Knob::NoiseZ => d.measurement.z = value,
            Knob::NoiseYd => d.measurement.yd = value,
            Knob::ActuationK => d.actuation.k = value,
            Knob::ActuationTheta => d.actuation.theta = value,
            Knob::ActuationDy => d.actuation.dy = value,
            Knob::SensedHeightError => scenario.sensed_height_error = value,
        }
    }

    /// Why `value` is not allowed (finite; non-negative except the constant wind); `None` when it
    /// is.
    fn refuses(self, value: Real) -> Option<String> {
        if !value.is_finite() {
            Some(format!("{} must be finite, got {value}", self.path()))
        } else if self != Knob::WindConstant && value < 0.0 {
            Some(format!(
                "{} must be >= 0, got {}",
                self.path(),
                hop_scenario::sig(value)
            ))
        } else if !self.is_wind() && value > magnitude::ERROR {
            // The scenario's own bound (`hop_scenario::magnitude`); the wind's is per kg of
            // the hopper, checked by `sweep` with the scenario.
            Some(format!(
                "{} must be at most {} (as in a scenario), got {}",
                self.path(),
                hop_scenario::sig(magnitude::ERROR),
                hop_scenario::sig(value)
            ))
        } else {
            None
        }
    }

    /// A wind knob (bounded per kg of the hopper).
    fn is_wind(self) -> bool {
        matches!(self, Knob::WindConstant | Knob::GustAmplitude)
    }

    /// The scenario quantities the knob sets, one bit each (`Noise` sets three).
    fn sets(self) -> u16 {
        match self {
            Knob::WindConstant => 1,
            Knob::GustAmplitude => 1 << 1,
            Knob::Noise => (1 << 2) | (1 << 3) | (1 << 4),
            Knob::NoiseY => 1 << 2,
            Knob::NoiseZ => 1 << 3,
            Knob::NoiseYd => 1 << 4,
            Knob::ActuationK => 1 << 5,
            Knob::ActuationTheta => 1 << 6,
            Knob::ActuationDy => 1 << 7,
            Knob::SensedHeightError => 1 << 8,
        }
    }

    /// Whether the two knobs set a quantity in common (a knob overlaps itself;
    /// `disturbances.measurement_noise` overlaps each of its three components).
    pub fn overlaps(self, other: Knob) -> bool {
        self.sets() & other.sets() != 0
    }
}

/// One varied quantity and its values: `NAME=FROM:TO:STEPS`.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// The quantity.
    pub knob: Knob,
    /// Its values, `STEPS` evenly spaced from `FROM` to `TO` (both included).
    pub values: Vec<Real>,
}

/// The most grid values one `--vary` may ask for.
pub const MAX_STEPS: usize = 1000;

impl Vary {
    /// Parses `NAME=FROM:TO:STEPS` (STEPS >= 1; with 1 only `FROM`).
    pub fn parse(text: &str) -> Result<Vary> {
        let bad = |why: &str| Error::Sweep(format!("--vary `{text}`: {why}"));
        let (name, range) = text
            .split_once('=')
            .ok_or_else(|| bad("expected NAME=FROM:TO:STEPS"))?;
        let knob = Knob::parse(name)?;
        let parts: Vec<&str> = range.split(':').collect();
        let [from, to, steps] = parts[..] else {
            return Err(bad("expected FROM:TO:STEPS after `=`"));
        };
        let number = |s: &str| {
            s.trim()
                .parse::<Real>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(&format!("`{s}` is not a finite number")))
        };
        let (from, to) = (number(from)?, number(to)?);
        let steps: usize = steps
            .trim()
            .parse()
            .ok()
            .filter(|n| (1..=MAX_STEPS).contains(n))
            .ok_or_else(|| bad(&format!("STEPS must be an integer from 1 to {MAX_STEPS}")))?;
        let values: Vec<Real> = (0..steps)
            .map(|i| {
                if steps == 1 {
                    return from;
                }
                let t = i as Real / (steps - 1) as Real;
                let span = to - from;
                // Between FROM and TO, and finite when they are: TO - FROM overflows only when
                // they are far apart, then each end is weighted on its own. (The finite case in
                // the order of the earlier releases, so that their grids' values stay the same.)
                let v = if span.is_finite() {
                    from + span * i as Real / (steps - 1) as Real
                } else {
                    from * (1.0 - t) + to * t
                };
                // Rounded to 12 decimals so that 0:0.3:4 gives 0.1, not 0.09999999999999999
                // (not when the rounding itself would overflow: such a value has no decimals).
                let rounded = (v * 1e12).round() / 1e12;
                if rounded.is_finite() { rounded } else { v }
            })
            .collect();
        if let Some(why) = values.iter().find_map(|v| knob.refuses(*v)) {
            return Err(bad(&why));
        }
        Ok(Vary { knob, values })
    }
}

/// The most trials per grid point a sweep runs (`SweepOptions::trials`, `--trials`).
pub const MAX_TRIALS: u64 = 1_000_000;

/// The most grid points a sweep has (the product of the `--vary` steps).
pub const MAX_POINTS: u64 = 1_000_000;

/// Options of a sweep besides the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOptions {
    /// Trials per grid point.
    pub trials: u64,
    /// Half-widths `(y, z, yd)` of the box the start apex is drawn from, around the scenario's
    /// start (m, m, m/s); `None`: every trial starts at the scenario's start.
    pub start_spread: Option<[Real; 3]>,
    /// Options of every graph build.
    pub graph: GraphOptions,
}

impl Default for SweepOptions {
    fn default() -> Self {
        Self {
            trials: 100,
            start_spread: None,
            graph: GraphOptions::default(),
        }
    }
}

/// The failure kinds a sweep counts, in column order.
pub const FAILURE_KINDS: [&str; 11] = [
    "crashed_wall",
    "crashed_hole",
    "crashed_off_map",
    "crashed_stance_shift",
    "crashed_no_liftoff",
    "crashed_start_inside",
    "no_policy",
    "out_of_hops",
    "invalid",
    "no_plan",
    "crashed_slip_stance",
];

/// Index of `no_plan` in [`FAILURE_KINDS`]: the trial's own sensed map admits no plan to the goal.
const NO_PLAN: usize = 9;

/// The failure kind of an outcome (an index into [`FAILURE_KINDS`]); `None` for a success.
pub fn failure_kind(outcome: &Outcome) -> Option<usize> {
    Some(match outcome {
        Outcome::ReachedGoal => return None,
        Outcome::Crashed { cause, .. } => match cause {
            CrashCause::Wall { .. } => 0,
            CrashCause::Hole { .. } => 1,
            CrashCause::OffMap => 2,
            CrashCause::StanceShift => 3,
            CrashCause::NoLiftoff => 4,
            CrashCause::StartInside => 5,
            // A SLIP stance that failed (leg in the terrain, bottomed out, fell over, ...).
            CrashCause::LegInTerrain
            | CrashCause::LegBottomedOut
            | CrashCause::FellOver
            | CrashCause::StanceBlocked
            | CrashCause::NoCompression
            | CrashCause::StanceStalled => 10,
        },
        Outcome::NoPolicy => 6,
        Outcome::OutOfHops => 7,
        Outcome::Invalid(_) => 8,
    })
}

/// What a tally keeps of a run: its failure kind (`None`: success) and its hops.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Ended {
    kind: Option<usize>,
    hops: u64,
}

impl Ended {
    fn of(run: &Run) -> Self {
        Ended {
            kind: failure_kind(&run.outcome),
            hops: run.hops() as u64,
        }
    }
}

/// The outcomes of one controller over the trials of a grid point.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Tally {
    /// Trials run.
    pub trials: u64,
    /// Trials that reached the goal.
    pub successes: u64,
    /// Sum of the hops of the successful trials.
    pub success_hops: u64,
    /// Count of each failure kind, in [`FAILURE_KINDS`] order.
    pub failures: [u64; FAILURE_KINDS.len()],
}

impl Tally {
    fn add_no_plan(&mut self) {
        self.trials += 1;
        self.failures[NO_PLAN] += 1;
    }

    fn add(&mut self, run: Ended) {
        self.trials += 1;
        match run.kind {
            None => {
                self.successes += 1;
                self.success_hops += run.hops;
            }
            Some(k) => self.failures[k] += 1,
        }
    }

    /// Success rate `successes / trials` (0 without trials).
    pub fn rate(&self) -> Real {
        if self.trials == 0 {
            0.0
        } else {
            self.successes as Real / self.trials as Real
        }
    }

    /// The 95 % Wilson score interval of the success rate, `z = 1.96`:
    /// `(p + z²/2n ± z sqrt(p (1 - p) / n + z² / 4n²)) / (1 + z²/n)`; `(0, 1)` without trials.
    pub fn wilson(&self) -> (Real, Real) {
        wilson(self.successes, self.trials, 1.959_963_984_540_054)
    }

    /// Mean hops of the successful trials (`NaN` when none succeeded).
    pub fn mean_hops(&self) -> Real {
        if self.successes == 0 {
            Real::NAN
        } else {
            self.success_hops as Real / self.successes as Real
        }
    }
}

/// The Wilson score interval of `successes` of `n` at the normal quantile `z`.
pub fn wilson(successes: u64, n: u64, z: Real) -> (Real, Real) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let n = n as Real;
    let p = successes as Real / n;
    let z2 = z * z;
    let denominator = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denominator;
    let half = z / denominator * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// One grid point of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// The value of each varied quantity, in the order of the sweep's `varies`.
    pub values: Vec<Real>,
    /// The reactive controller.
    pub reactive: Tally,
    /// The open-loop replay of the ideal run.
    pub open_loop: Tally,
}

/// A finished sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Field paths of the varied quantities.
    pub names: Vec<String>,
    /// Trials per point.
    pub trials: u64,
    /// The grid points, the last quantity varying fastest.
    pub points: Vec<SweepPoint>,
}

/// The sensed terrain of `scenario` with every ground piece's height shifted by an amount drawn
/// uniformly in `[-e, e]`, `e = scenario.sensed_height_error` (ChaCha8 from `seed`, stream 2);
/// holes keep their floors. The sensed terrain itself when `e = 0`.
///
/// # Errors
///
/// [`Error::SensedMap`] naming `disturbances.sensed_height_error` when `e` is not finite and
/// `>= 0`, when `[-e, e]` is too wide to draw from (`2 e` overflows), or when a shifted map is not
/// a terrain (a height overflowed).
pub fn perturbed_sensed(scenario: &Scenario, seed: u64) -> Result<Terrain> {
    const FIELD: &str = "disturbances.sensed_height_error";
    let e = scenario.sensed_height_error;
    if e == 0.0 {
        return Ok(scenario.sensed.clone());
    }
    if !(e > 0.0 && e.is_finite()) {
        return Err(Error::sensed_map(FIELD, e, "must be finite and >= 0 (m)"));
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(2);
    let specs = scenario
        .sensed
        .pieces()
        .iter()
        .map(|p| {
            let height = match p.surface {
                // `random_range` without its unwrap: the same draw, an error instead of a panic.
                Surface::Ground => {
                    let shift = (-e..=e).sample_single(&mut rng).map_err(|err| {
                        Error::sensed_map(
                            FIELD,
                            e,
                            format!(
                                "cannot draw the height error in [-e, e]: its width 2 e is not finite ({err})"
                            ),
                        )
                    })?;
                    p.height + shift
                }
                Surface::Hole => p.height,
            };
            Ok(PieceSpec {
                start: p.start,
                end: p.end,
                height,
                surface: p.surface,
            })
        })
        .collect::<Result<Vec<PieceSpec>>>()?;
    Terrain::new(&specs).map_err(|err| {
        Error::sensed_map(
            FIELD,
            e,
            format!("the sensed map with this error (seed {seed}) is not a terrain: {err}"),
        )
    })
}

/// Why a start spread (the half-widths `(y, z, yd)` of [`SweepOptions::start_spread`]) cannot be
/// drawn from: a half-width not finite or negative, or a range `[-s, s]` whose width `2 s` is not
/// finite. `None` when it can.
fn spread_refused(spread: [Real; 3]) -> Option<String> {
    let shown = || {
        spread
            .iter()
            .map(|v| hop_scenario::sig(*v))
            .collect::<Vec<_>>()
            .join(",")
    };
    for (name, s) in ["Y", "Z", "YD"].into_iter().zip(spread) {
        if !(s.is_finite() && s >= 0.0) {
            return Some(format!(
                "--start-spread {}: {name} must be finite and >= 0, got {}",
                shown(),
                hop_scenario::sig(s)
            ));
        }
        if !(2.0 * s).is_finite() {
            return Some(format!(
                "--start-spread {}: the range of {name}, [-{s:e}, {s:e}], is not finite (its width overflows)",
                shown()
            ));
        }
    }
    None
}

/// The start apex of a trial: the scenario's start moved by a uniform draw within `spread`
/// (ChaCha8 from `seed`, stream 1).
///
/// # Errors
///
/// [`Error::Sweep`] naming `--start-spread` when a half-width is not finite, negative, or so
/// large that its range `[-s, s]` is not finite.
pub fn trial_start(start: Apex, spread: Option<[Real; 3]>, seed: u64) -> Result<Apex> {
    let Some(spread) = spread else {
        return Ok(start);
    };
    if let Some(why) = spread_refused(spread) {
        return Err(Error::Sweep(why));
    }
    let [sy, sz, syd] = spread;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1);
    let mut draw = |s: Real| {
        if s > 0.0 {
            // `random_range` without its unwrap: the same draw, an error instead of a panic.
            (-s..=s).sample_single(&mut rng).map_err(|e| {
                Error::Sweep(format!(
                    "--start-spread: cannot draw in [-{s:e}, {s:e}] ({e})"
                ))
            })
        } else {
            Ok(0.0)
        }
    };
    Ok(Apex::new(
        start.y + draw(sy)?,
        start.z + draw(sz)?,
        start.yd + draw(syd)?,
    ))
}

/// Checks a sweep's description before any work: trials from 1 to [`MAX_TRIALS`], a start
/// spread that can be drawn from, no quantity varied twice (nor `measurement_noise` with one of
/// its components), every grid value allowed and at most [`MAX_POINTS`] grid points. The errors
/// name the argument (`--trials`, `--start-spread`, `--vary`).
pub fn check_sweep(varies: &[Vary], options: &SweepOptions) -> Result<()> {
    if !(1..=MAX_TRIALS).contains(&options.trials) {
        return Err(Error::Sweep(format!(
            "--trials must be from 1 to {MAX_TRIALS}, got {}",
            options.trials
        )));
    }
    if let Some(why) = options.start_spread.and_then(spread_refused) {
        return Err(Error::Sweep(why));
    }
    for (i, v) in varies.iter().enumerate() {
        if let Some(earlier) = varies[..i].iter().find(|e| e.knob.overlaps(v.knob)) {
            let what = if earlier.knob == v.knob {
                format!("{} is varied twice", v.knob.path())
            } else {
                format!(
                    "{} and {} set the same quantity",
                    earlier.knob.path(),
                    v.knob.path()
                )
            };
            return Err(Error::Sweep(format!(
                "--vary: {what} (the later would override the earlier): vary each quantity once"
            )));
        }
        if v.values.is_empty() {
            return Err(Error::Sweep(format!("--vary {}: no values", v.knob.path())));
        }
        if let Some(why) = v.values.iter().find_map(|x| v.knob.refuses(*x)) {
            return Err(Error::Sweep(format!("--vary {}: {why}", v.knob.path())));
        }
    }
    let points = varies
        .iter()
        .try_fold(1_u64, |n, v| n.checked_mul(v.values.len() as u64))
        .filter(|n| *n <= MAX_POINTS);
    if points.is_none() {
        let steps: Vec<String> = varies.iter().map(|v| v.values.len().to_string()).collect();
        return Err(Error::Sweep(format!(
            "--vary: {} grid points are more than {MAX_POINTS}: use fewer steps",
            steps.join(" x ")
        )));
    }
    Ok(())
}

/// One trial's two runs from `start` under `disturbances`, over a prepared plan.
fn trial(prepared: &Prepared, start: Apex, disturbances: &Disturbances) -> (Run, Run) {
    let s = &prepared.scenario;
    let policies = &prepared.generated.policies;
    let mut executive = Executive::new(&prepared.model, policies, &prepared.plan);
    let reactive = simulate(
        &s.params,
        &s.actual,
        start,
        &mut executive,
        disturbances,
        &s.sim,
    );
    let mut open = OpenLoop::new(ideal_controls(&prepared.ideal_run()));
    let open_loop = simulate(&s.params, &s.actual, start, &mut open, disturbances, &s.sim);
    (reactive, open_loop)
}

/// Runs the sweep: for every grid point of `varies` (none: the scenario as it is), `trials`
/// trials of the reactive and open-loop controllers. `progress` is called once per trial.
pub fn sweep(
    scenario: &Scenario,
    varies: &[Vary],
    options: &SweepOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<Sweep> {
    check_sweep(varies, options)?;
    let wind_max = magnitude::WIND_PER_KG * scenario.params.mass();
    for v in varies.iter().filter(|v| v.knob.is_wind()) {
        if let Some(x) = v.values.iter().find(|x| x.abs() > wind_max) {
            return Err(Error::Sweep(format!(
                "--vary {}: must be at most {} N in magnitude (1000 N per kg of model.mass, as \
                 in a scenario), got {}",
                v.knob.path(),
                hop_scenario::sig(wind_max),
                hop_scenario::sig(*x)
            )));
        }
    }
    // The grid, the last quantity varying fastest.
    let mut grid: Vec<Vec<Real>> = vec![Vec::new()];
    for v in varies {
        grid = grid
            .into_iter()
            .flat_map(|prefix| {
                v.values.iter().map(move |&x| {
                    let mut p = prefix.clone();
                    p.push(x);
                    p
                })
            })
            .collect();
    }
    // Every grid point's disturbances pass the simulator's checks before any work (the rules
    // between fields, such as gusts needing a sinusoid, hold for the varied copies too): an
    // error names the point, not a column of `invalid` runs.
    let set = |s: &mut Scenario, values: &[Real]| {
        for (v, &x) in varies.iter().zip(values) {
            v.knob.apply(s, x);
        }
    };
    // One copy serves every point: each sets every varied quantity.
    let mut probe = scenario.clone();
    for values in &grid {
        set(&mut probe, values);
        if let Err(e) = probe.disturbances.validate() {
            let at: Vec<String> = varies
                .iter()
                .zip(values)
                .map(|(v, &x)| format!("{}={}", v.knob.path(), hop_scenario::sig(x)))
                .collect();
            return Err(Error::Sweep(format!(
                "--vary at {}: the disturbances are invalid: {e}",
                at.join(", ")
            )));
        }
    }
    let base_seed = scenario.disturbances.seed;
    let mut points = Vec::with_capacity(grid.len());
    for values in grid {
        let mut s = scenario.clone();
        set(&mut s, &values);
        let per_map = s.sensed_height_error > 0.0;
        // One plan for every trial unless each trial senses its own map.
        let shared = if per_map {
            None
        } else {
            Some(prepare(s.clone(), &options.graph, &|| {})?)
        };
        // Per trial only what the tallies keep (not the runs: a point may have a million trials).
        let runs: Vec<Result<Option<(Ended, Ended)>>> = (0..options.trials)
            .into_par_iter()
            .map(|t| {
                let seed = base_seed.wrapping_add(t);
                let disturbances = Disturbances {
                    seed,
                    ..s.disturbances.clone()
                };
                let out = (|| {
                    let start = trial_start(s.start, options.start_spread, seed)?;
                    match &shared {
                        Some(prepared) => Ok(Some(trial(prepared, start, &disturbances))),
                        None => {
                            let mut own = s.clone();
                            own.sensed = perturbed_sensed(&s, seed)?;
                            own.sensed_height_error = 0.0;
                            match prepare(own, &options.graph, &|| {}) {
                                Ok(prepared) => Ok(Some(trial(&prepared, start, &disturbances))),
                                // The goal is out of reach on this trial's map: a failure, not an
                                // error.
                                Err(Error::Planner(_)) => Ok(None),
                                Err(e) => Err(e),
                            }
                        }
                    }
                })();
                progress();
                out.map(|o| o.map(|(r, o)| (Ended::of(&r), Ended::of(&o))))
            })
            .collect();
        let mut point = SweepPoint {
            values,
            reactive: Tally::default(),
            open_loop: Tally::default(),
        };
        for r in runs {
            match r? {
                Some((reactive, open_loop)) => {
                    point.reactive.add(reactive);
                    point.open_loop.add(open_loop);
                }
                None => {
                    point.reactive.add_no_plan();
                    point.open_loop.add_no_plan();
                }
            }
        }
        points.push(point);
    }
    Ok(Sweep {
        names: varies.iter().map(|v| v.knob.path().to_string()).collect(),
        trials: options.trials,
        points,
    })
}

/// A grid value as the table, the CSV and the figure print it: the shortest text that reads
/// back as the value, in exponent form from `1e16` up (not 17 digits and more).
pub fn value_text(v: Real) -> String {
    if v.abs() >= 1e16 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

impl Sweep {
    /// The column names of [`Sweep::rows`] and the CSV.
    pub fn header(&self) -> Vec<String> {
        let mut h = self.names.clone();
        for c in [
            "controller",
            "trials",
            "successes",
            "success_rate",
            "wilson_lo",
            "wilson_hi",
            "mean_hops",
        ] {
            h.push(c.to_string());
        }
        h.extend(FAILURE_KINDS.iter().map(|k| k.to_string()));
        h
    }

    /// One row per grid point and controller (reactive first), as text cells.
    pub fn rows(&self) -> Vec<Vec<String>> {
        let mut rows = Vec::new();
        for p in &self.points {
            for (label, t) in [("reactive", &p.reactive), ("open_loop", &p.open_loop)] {
                let mut row: Vec<String> = p.values.iter().map(|v| value_text(*v)).collect();
                let (lo, hi) = t.wilson();
                let mean = t.mean_hops();
                row.push(label.to_string());
                row.push(t.trials.to_string());
                row.push(t.successes.to_string());
                row.push(format!("{:.4}", t.rate()));
                row.push(format!("{lo:.4}"));
                row.push(format!("{hi:.4}"));
                row.push(if mean.is_finite() {
                    format!("{mean:.2}")
                } else {
                    String::new()
                });
                row.extend(t.failures.iter().map(|n| n.to_string()));
                rows.push(row);
            }
        }
        rows
    }

    /// The results as a plain-text table (columns aligned).
    pub fn table(&self) -> String {
        let header = self.header();
        let rows = self.rows();
        let widths: Vec<usize> = (0..header.len())
            .map(|c| {
                rows.iter()
                    .map(|r| r[c].len())
                    .chain([header[c].len()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |cells: &[String]| {
            cells
                .iter()
                .zip(&widths)
                .map(|(c, w)| format!("{c:>w$}"))
                .collect::<Vec<_>>()
                .join("  ")
        };
        let mut out = line(&header);
        for r in &rows {
            out.push('\n');
            out += &line(r);
        }
        out.push('\n');
        out
    }

    /// The results as CSV (a header line, then [`Sweep::rows`]).
    pub fn csv(&self) -> Result<String> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let fail = |e: csv::Error| Error::Sweep(format!("csv: {e}"));
        w.write_record(self.header()).map_err(fail)?;
        for r in self.rows() {
            w.write_record(r).map_err(fail)?;
        }
        let bytes = w
            .into_inner()
            .map_err(|e| Error::Sweep(format!("csv: {e}")))?;
        String::from_utf8(bytes).map_err(|e| Error::Sweep(format!("csv: {e}")))
    }
}
