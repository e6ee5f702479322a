//! Runs a scenario end to end, the way `cargo xtask run` does, as library calls:
//! generate the policies over the sensed terrain, build the prepares graph, plan for the goal,
//! then simulate on the actual terrain under the scenario's disturbances
//! - the **ideal** run: the reactive controller on the planner's own model (sensed terrain, no
//!   disturbance), whose applied controls make the open-loop plan;
//! - the **reactive** run: the executive, deciding at every measured apex;
//! - the **open-loop** run: the ideal run's controls replayed whatever the state.
//!
//! ```
//! let text = r#"Scenario(
//!     name: "flat",
//!     model: (mass: 1.0, gravity: 9.81, leg_length: 0.4),
//!     terrain: [Ground(start: 0.0, end: 2.0, height: 0.0)],
//!     policies: (section_length: 0.5),
//!     start: (y: 0.3, z: 1.2, yd: 0.0),
//!     goal: (y: 1.5, z: 0.7, yd: 0.0),
//! )"#;
//! let scenario = hop_scenario::load("flat.ron", text).unwrap();
//! let mut prepared = hop_pipeline::Prepared::new(scenario).unwrap();
//! assert!(prepared.in_global_domain(&prepared.scenario.start));
//! let runs = prepared.simulate();
//! assert!(runs.reactive.outcome.is_success());
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod repair_timing;
mod slip_reach;
mod sweep;

use std::time::{Duration, Instant};

use hop_dynamics::Control;
use hop_dynamics::Interval;
use hop_dynamics::Real;
use hop_executive::{Decision, Executive, OpenLoop, SlipGait, SlipOpenLoop};
pub use hop_graph::GraphOptions;
use hop_graph::PreparesGraph;
use hop_mapping::{HopLog, MapOptions, MappingExecutive, MappingSetup, Network};
use hop_planner::Plan;
use hop_regions::{Generated, GenerationParams, Model};
use hop_scenario::ControllerKind;
use hop_scenario::Scenario;
pub use hop_scenario::slip_generation;
use hop_sim::{Disturbances, Plant, Run, Sensing, World};
use hop_slip::DerivedLimits;
use hop_slip::SlipControl;
use hop_slip::SlipParams;
use hop_terrain::{PieceSpec, Surface, Terrain};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
pub use repair_timing::{MapChange, RepairTiming, median, time_repair};
pub use slip_reach::{ReachBox, ReachGeneration, slip_reach_generations};
pub use sweep::{
    FAILURE_KINDS, Knob, MAX_POINTS, MAX_STEPS, MAX_TRIALS, Sweep, SweepOptions, SweepPoint, Tally,
    Vary, check_sweep, failure_kind, perturbed_sensed, sweep, trial_start, value_text, wilson,
};

/// What can stop a scenario from running. Each variant prints its cause once, in its own
/// message, and has no separate `source` (so that `{:#}` chains do not print it twice).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// Policy generation rejected the parameters.
    #[error("policy generation: {0}")]
    Regions(hop_regions::Error),
    /// The planner could not plan (for example a goal in no feasible goal set).
    #[error("planning: {0}")]
    Planner(hop_planner::Error),
    /// A repair of the policies and the graph after a map change failed.
    #[error("repair: {0}")]
    Mapping(hop_mapping::Error),
    /// A sweep's description is meaningless (the message names the argument).
    #[error("sweep: {0}")]
    Sweep(String),
    /// A study's seeds are meaningless (the message names the argument).
    #[error("study: {0}")]
    Study(String),
    /// The banded SLIP limits' arguments are out of range (the message names the argument).
    #[error("banded SLIP limits: {0}")]
    Banded(String),
    /// A sensed map with a random height error could not be made: the error cannot be drawn, or
    /// the perturbed map is not a terrain. `field` is the scenario field of the error
    /// (`sensed_error`, `disturbances.sensed_height_error`), `value` its value as printed.
    #[error("{field} = {value}: {reason}")]
    SensedMap {
        /// The scenario field of the height error.
        field: &'static str,
        /// Its value, as printed.
        value: String,
        /// What went wrong.
        reason: String,
    },
}

impl Error {
    /// A [`Error::SensedMap`] of the height error `field` with value `value`.
    fn sensed_map(field: &'static str, value: Real, reason: impl Into<String>) -> Self {
        Error::SensedMap {
            field,
            value: hop_scenario::sig(value),
            reason: reason.into(),
        }
    }
}

impl From<hop_regions::Error> for Error {
    fn from(e: hop_regions::Error) -> Self {
        Error::Regions(e)
    }
}

impl From<hop_planner::Error> for Error {
    fn from(e: hop_planner::Error) -> Self {
        Error::Planner(e)
    }
}

/// The pipeline's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Wall-clock time of each stage.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Timings {
    /// Policy generation.
    pub generate: Duration,
    /// Prepares-graph construction.
    pub graph: Duration,
    /// Planning.
    pub plan: Duration,
    /// The three simulations.
    pub simulate: Duration,
}

/// The offline part: policies, graph and plan for a scenario.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The scenario (for a SLIP with derived limits, its generation parameters carry them).
    pub scenario: Scenario,
    /// The policy limits derived from the SLIP, when they replaced the ball's.
    pub slip_limits: Option<DerivedLimits>,
    /// The planner's model (sensed terrain).
    pub model: Model,
    /// The policies.
    pub generated: Generated,
    /// The prepares graph.
    pub graph: PreparesGraph,
    /// The plan for the scenario's goal.
    pub plan: Plan,
    /// Time of each stage so far.
    pub timings: Timings,
    /// The graph options it was built with (the mapping executive repairs with the same).
    pub graph_options: GraphOptions,
    /// The graph search's certified goal-grid marks (the mapping executive's repairs reuse them).
    pub marks: hop_graph::MarkCache,
}

/// The three simulated runs.
#[derive(Debug, Clone)]
pub struct Runs {
    /// Reactive controller on the planner's model, no disturbance.
    pub ideal: Run,
    /// Reactive controller on the actual terrain under the disturbances.
    pub reactive: Run,
    /// The executive's decision at every apex of the reactive run.
    pub reactive_decisions: Vec<Option<Decision>>,
    /// The ideal run's controls replayed on the actual terrain under the disturbances.
    pub open_loop: Run,
    /// The mapping executive's run (when the scenario's controller is `Mapping`).
    pub mapping: Option<MappingRun>,
}

/// A run of the mapping executive and what it did at every apex.
#[derive(Debug, Clone)]
pub struct MappingRun {
    /// The run.
    pub run: Run,
    /// Per apex: map changes, repair, replanning.
    pub log: Vec<HopLog>,
    /// The executive's decision at every apex.
    pub decisions: Vec<Option<Decision>>,
    /// Per apex: the selected policy's name and the name of the policy it hands over to.
    pub names: Vec<(Option<String>, Option<String>)>,
    /// Per apex: the span of the selected policy's section.
    pub sections: Vec<Option<Interval>>,
    /// The policies and graph at the end of the run (over the final map).
    pub network: Network,
}

/// How many standard deviations of the actuation error a SLIP hand-over must survive
/// (`SlipGait::with_actuation_band`; measurements in `docs/slip.md`, "Actuation band").
pub const ACTUATION_BAND_SIGMAS: Real = 2.0;

/// Generates the policies, builds the graph and plans. `progress` is called once per policy
/// during the graph construction. With `disturbances.sensed_height_error > 0` the planner's map
/// is first [`perturbed_sensed`] with the scenario's seed.
pub fn prepare(
    mut scenario: Scenario,
    graph_options: &GraphOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<Prepared> {
    if scenario.sensed_height_error != 0.0 {
        scenario.sensed = perturbed_sensed(&scenario, scenario.disturbances.seed)?;
        scenario.sensed_height_error = 0.0;
    }
    // The file's `sensed_error` draws its map from the disturbance seed (`cargo xtask study`
    // draws one per seed through `prepare_seeded`); `run` used to plan on the exact map.
    if scenario.sensed_error != 0.0 {
        scenario.sensed = sensed_with_error(&scenario, scenario.disturbances.seed)?;
        scenario.sensed_error = 0.0;
    }
    let mut timings = Timings::default();
    let slip_limits = match scenario.plant {
        Plant::Slip(slip) if scenario.slip_policy_limits => {
            let (generation, limits) =
                slip_generation(&scenario.params, &slip, &scenario.generation);
            scenario.generation = generation;
            Some(limits)
        }
        _ => None,
    };
    let model = Model::new(scenario.params, &scenario.sensed);
    let t = Instant::now();
    let generated = hop_regions::generate(&model, &scenario.generation)?;
    timings.generate = t.elapsed();
    tracing::info!(policies = generated.policies.len(), "policies generated");
    let t = Instant::now();
    let mut marks = hop_graph::MarkCache::default();
    let graph = hop_graph::build_keeping_marks(
        &model,
        &generated.policies,
        graph_options,
        &mut marks,
        progress,
    );
    timings.graph = t.elapsed();
    tracing::info!(edges = graph.edges().len(), "prepares graph built");
    let t = Instant::now();
    let plan = hop_planner::plan(
        &model,
        &generated.policies,
        &graph,
        &scenario.goal,
        &scenario.planner,
    )?;
    timings.plan = t.elapsed();
    tracing::info!(instances = plan.len(), "planned");
    Ok(Prepared {
        scenario,
        slip_limits,
        model,
        generated,
        graph,
        plan,
        timings,
        graph_options: *graph_options,
        marks,
    })
}

/// [`prepare`] over the sensed terrain with the scenario's random height error drawn from
/// `seed` (see [`sensed_with_error`]).
pub fn prepare_seeded(
    mut scenario: Scenario,
    seed: u64,
    graph_options: &GraphOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<Prepared> {
    scenario.sensed = sensed_with_error(&scenario, seed)?;
    scenario.sensed_error = 0.0;
    prepare(scenario, graph_options, progress)
}

/// The sensed terrain with a random error `N(0, sensed_error^2)` added to every ground piece's
/// height but the goal's (the goal apex is given in absolute height: a map that moves the goal's
/// ground would make the goal itself unreachable), drawn from `seed` (ChaCha8, its own stream);
/// the sensed terrain itself when `sensed_error` is 0.
///
/// # Errors
///
/// [`Error::SensedMap`] naming `sensed_error` when it is not a finite standard deviation `>= 0`,
/// or when the perturbed map is not a terrain (a height overflowed): the study would otherwise
/// not run on the map its header describes.
pub fn sensed_with_error(scenario: &Scenario, seed: u64) -> Result<Terrain> {
    const FIELD: &str = "sensed_error";
    let sd = scenario.sensed_error;
    if sd == 0.0 {
        return Ok(scenario.sensed.clone());
    }
    if !(sd > 0.0 && sd.is_finite()) {
        return Err(Error::sensed_map(
            FIELD,
            sd,
            "must be a finite standard deviation >= 0",
        ));
    }
    let normal = Normal::new(0.0, sd).map_err(|e| Error::sensed_map(FIELD, sd, e.to_string()))?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(11);
    let goal_piece = scenario.sensed.piece_index_at(scenario.goal.y);
    let pieces: Vec<PieceSpec> = scenario
        .sensed
        .pieces()
        .iter()
        .enumerate()
        .map(|(index, p)| PieceSpec {
            start: p.start,
            end: p.end,
            height: match p.surface {
                Surface::Ground if Some(index) != goal_piece => p.height + normal.sample(&mut rng),
                _ => p.height,
            },
            surface: p.surface,
        })
        .collect();
    Terrain::new(&pieces).map_err(|e| {
        Error::sensed_map(
            FIELD,
            sd,
            format!("the sensed map with this error (seed {seed}) is not a terrain: {e}"),
        )
    })
}

impl Prepared {
    /// [`prepare`] with the default graph options and no progress callback.
    pub fn new(scenario: Scenario) -> Result<Prepared> {
        prepare(scenario, &GraphOptions::default(), &|| {})
    }

    /// `x` lies in the global domain: the union of the domains of the plan's instances (exact).
    pub fn in_global_domain(&self, x: &hop_dynamics::Apex) -> bool {
        self.plan
            .in_global_domain(&self.model, &self.generated.policies, x)
    }

    /// Simulates the ideal, reactive and open-loop runs under the scenario's disturbances.
    pub fn simulate(&mut self) -> Runs {
        let t = Instant::now();
        let runs = self.simulate_with(&self.scenario.disturbances);
        self.timings.simulate = t.elapsed();
        runs
    }

    /// Simulates the ideal, reactive and open-loop runs under the given disturbances.
    pub fn simulate_with(&self, disturbances: &Disturbances) -> Runs {
        let s = &self.scenario;
        let ideal = self.ideal_run();
        let (reactive, reactive_decisions) = self.reactive_run(&s.actual, disturbances);
        let open_loop = self.open_loop_run(&OpenPlan::of(&ideal), disturbances);
        let mapping = (s.controller == ControllerKind::Mapping)
            .then(|| self.mapping_run(disturbances))
            .flatten();
        Runs {
            ideal,
            reactive,
            reactive_decisions,
            open_loop,
            mapping,
        }
    }

    /// The mapping executive deployed over this preparation (the prior map, its network and
    /// plan), set up as the scenario says; `None` when its map options are invalid (validation
    /// rules them out).
    pub fn mapping_executive(&self) -> Option<MappingExecutive> {
        let s = &self.scenario;
        let network = Network {
            model: self.model.clone(),
            generated: self.generated.clone(),
            graph: self.graph.clone(),
            marks: self.marks.clone(),
        };
        let setup = MappingSetup {
            generation: s.generation.clone(),
            graph: self.graph_options,
            planner: s.planner,
            goal: s.goal,
            map: MapOptions {
                tolerance: s.sensing.tolerance,
                min_piece: s.generation.section_length,
            },
            observed_handover: s.sensing.sensor.horizon.is_some(),
            observed_only: s.sensing.unknown_beyond,
        };
        MappingExecutive::new(network, self.plan.clone(), setup).ok()
    }

    /// The SLIP gait around `inner` as the scenario sets it up: recovery hops as the plant says,
    /// and a hand-over must hold with the touchdown angle and the stiffnesses off by
    /// [`ACTUATION_BAND_SIGMAS`] standard deviations of the scenario's actuation error (`theta`,
    /// `k`) either way: the actuator's precision, none without actuation error.
    fn gait<C>(&self, inner: C, slip: SlipParams) -> SlipGait<C> {
        let s = &self.scenario;
        let error = s.disturbances.actuation;
        SlipGait::new(inner, s.params, slip)
            .with_recovery(s.slip_recovery)
            .with_actuation_band(
                ACTUATION_BAND_SIGMAS * error.theta,
                ACTUATION_BAND_SIGMAS * error.k,
            )
    }

    /// The scenario's hopper and plant on `ground` under `disturbances`, sensing `sensing`.
    pub fn world<'a>(
        &'a self,
        ground: &'a Terrain,
        disturbances: &'a Disturbances,
        sensing: &'a Sensing,
    ) -> World<'a> {
        let s = &self.scenario;
        World {
            params: &s.params,
            plant: &s.plant,
            ground,
            disturbances,
            config: &s.sim,
            sensing,
        }
    }

    /// The mapping executive on the actual terrain, sensing as the scenario says; `None` when its
    /// map options are invalid (validation rules them out).
    pub fn mapping_run(&self, disturbances: &Disturbances) -> Option<MappingRun> {
        let s = &self.scenario;
        let executive = self.mapping_executive()?;
        let world = self.world(&s.actual, disturbances, &s.sensing.sensor);
        // For a SLIP the gait controller realises the executive's goal points, judging hops
        // over the executive's current map (`HandOver::gait_terrain`).
        let (run, executive) = match s.plant {
            Plant::Ball => {
                let mut executive = executive;
                (world.run(s.start, &mut executive), executive)
            }
            Plant::Slip(slip) => {
                let mut gait = self.gait(executive, slip);
                (world.run(s.start, &mut gait), gait.into_inner())
            }
        };
        Some(MappingRun {
            run,
            log: executive.log().to_vec(),
            decisions: executive.decisions().to_vec(),
            names: executive.names().to_vec(),
            sections: executive.sections().to_vec(),
            network: executive.network().clone(),
        })
    }

    /// The reactive controller on the planner's own world: sensed terrain, no disturbance.
    pub fn ideal_run(&self) -> Run {
        self.reactive_run(&self.scenario.sensed, &Disturbances::default())
            .0
    }

    /// The executive (for a SLIP plant wrapped in the SLIP gait controller) on `terrain`.
    fn reactive_run(
        &self,
        terrain: &Terrain,
        disturbances: &Disturbances,
    ) -> (Run, Vec<Option<Decision>>) {
        let s = &self.scenario;
        let executive = Executive::new(&self.model, &self.generated.policies, &self.plan);
        let world = self.world(terrain, disturbances, &Sensing::NOTHING);
        match s.plant {
            Plant::Ball => {
                let mut executive = executive;
                let run = world.run(s.start, &mut executive);
                (run, executive.decisions().to_vec())
            }
            Plant::Slip(slip) => {
                let mut gait = self.gait(executive, slip).with_terrain(s.sensed.clone());
                let run = world.run(s.start, &mut gait);
                (run, gait.inner().decisions().to_vec())
            }
        }
    }

    /// The open-loop replay of `plan` on the actual terrain.
    fn open_loop_run(&self, plan: &OpenPlan, disturbances: &Disturbances) -> Run {
        let s = &self.scenario;
        let world = self.world(&s.actual, disturbances, &Sensing::NOTHING);
        match (&s.plant, plan) {
            (Plant::Slip(slip), OpenPlan::Slip(controls)) => {
                world.run(s.start, &mut SlipOpenLoop::new(controls.clone(), slip))
            }
            (Plant::Slip(slip), OpenPlan::Ball(_)) => {
                world.run(s.start, &mut SlipOpenLoop::new(Vec::new(), slip))
            }
            (Plant::Ball, OpenPlan::Ball(controls)) => {
                world.run(s.start, &mut OpenLoop::new(controls.clone()))
            }
            (Plant::Ball, OpenPlan::Slip(_)) => world.run(s.start, &mut OpenLoop::new(Vec::new())),
        }
    }

    /// A Monte Carlo study: the reactive and open-loop runs under the scenario's disturbances with
    /// the seeds `first_seed .. first_seed + count`, each run independent of the others.
    ///
    /// # Errors
    ///
    /// [`Error::Study`] when the last seed, `first_seed + count - 1`, is past `u64::MAX` (the
    /// study would otherwise run fewer seeds than asked).
    pub fn study(&self, first_seed: u64, count: u64) -> Result<Vec<StudyRun>> {
        let seeds = study_seeds(first_seed, count)?;
        let s = &self.scenario;
        let plan = OpenPlan::of(&self.ideal_run());
        Ok(seeds
            .map(|seed| {
                let disturbances = Disturbances {
                    seed,
                    ..s.disturbances.clone()
                };
                let reactive = self.reactive_run(&s.actual, &disturbances).0;
                let open_loop = self.open_loop_run(&plan, &disturbances);
                StudyRun {
                    seed,
                    reactive,
                    open_loop,
                }
            })
            .collect())
    }
}

/// The seeds of a study of `count` seeds from `first_seed`, every one of them: an error naming
/// both when the last, `first_seed + count - 1`, is past `u64::MAX`. Empty when `count` is 0.
pub fn study_seeds(first_seed: u64, count: u64) -> Result<std::ops::RangeInclusive<u64>> {
    if count == 0 {
        // Empty: its start is past its end.
        return Ok(std::ops::RangeInclusive::new(1, 0));
    }
    let last = first_seed.checked_add(count - 1).ok_or_else(|| {
        Error::Study(format!(
            "{count} seeds from first seed {first_seed} go past the largest seed {} \
             (the last would be {first_seed} + {count} - 1)",
            u64::MAX
        ))
    })?;
    Ok(first_seed..=last)
}

/// The open-loop plan: the controls the ideal run applied, in order.
#[derive(Debug, Clone, PartialEq)]
pub enum OpenPlan {
    /// Ball controls `(k, theta, dy)`.
    Ball(Vec<Control>),
    /// SLIP controls `(phi, K_c, K_d)`.
    Slip(Vec<SlipControl>),
}

impl OpenPlan {
    /// The plan of the ideal run (SLIP controls when its hops were SLIP hops).
    pub fn of(ideal: &Run) -> Self {
        if ideal.apexes.iter().any(|a| a.slip.is_some()) {
            OpenPlan::Slip(
                ideal
                    .apexes
                    .iter()
                    .filter_map(|a| a.slip.as_ref().map(|r| r.control))
                    .collect(),
            )
        } else {
            OpenPlan::Ball(ideal_controls(ideal))
        }
    }
}

/// The most forward-speed bands [`slip_banded_generations`] takes (each band costs a reach table
/// per energy level).
pub const MAX_BANDS: usize = 100;

/// One generation of [`slip_banded_generations`]: the policies of one energy level and one
/// forward-speed band, with limits `U` derived from the SLIP hops of that band only.
#[derive(Debug, Clone)]
pub struct BandedGeneration {
    /// What to generate (one energy level, the band's forward speeds, its own `U` and sections).
    pub generation: GenerationParams,
    /// The SLIP's limits over the band's states (not widened).
    pub limits: DerivedLimits,
    /// Whether the stopping kinds of this generation belong to the band (only the slowest band:
    /// stopping kinds take speeds up to `stop_speed` whatever `forward_speed` is).
    pub stops: bool,
}

/// Policies whose limits `U` lie inside what the SLIP realises over their own domain: per energy
/// level of `g` and per forward-speed band (`bands` equal bands over `[0, forward_speed.hi]`,
/// the first at least `stop_speed` wide), a reach table over the band's states (five speeds of
/// the band times four energies of the level) and the derived limits of those states only, the
/// stance shifts **not** widened. The section length is half the derived forward-shift band (a
/// goal of `G_f` must be reached from every touchdown of a section), at most `g`'s and at least
/// `min_section`. For measuring the deadbeat (`xtask slip-deadbeat`); too many policies for
/// the prepares graph.
///
/// # Errors
///
/// [`Error::Banded`] naming the argument when `bands` is not in `1..=`[`MAX_BANDS`], or
/// `min_section` is not finite and positive, or longer than `g.section_length`.
pub fn slip_banded_generations(
    params: &hop_dynamics::Params,
    slip: &hop_slip::SlipParams,
    g: &GenerationParams,
    bands: usize,
    min_section: f64,
) -> Result<Vec<BandedGeneration>> {
    check_bands(g, bands, min_section)?;
    let top = g.forward_speed.hi.max(g.stop_speed);
    let first = (top / bands as f64).max(g.stop_speed).min(top);
    let edges: Vec<f64> = std::iter::once(0.0)
        .chain((0..bands).map(|i| first + (top - first) * i as f64 / (bands - 1).max(1) as f64))
        .collect();
    let g_acc = params.gravity();
    let mut out = Vec::new();
    for level in &g.energy_levels {
        for (j, w) in edges.windows(2).enumerate() {
            let band = Interval::new(w[0], w[1]);
            let rows_at = |speeds: &[f64]| -> Vec<hop_slip::ReachRow> {
                let mut rows = Vec::new();
                for &v in speeds {
                    for e in 0..4 {
                        let energy = level.lerp(e as f64 / 3.0);
                        let h = energy - v * v / (2.0 * g_acc);
                        if h >= g.apex_height.lo && h <= g.apex_height.hi {
                            rows.push(hop_slip::reach_row(params, slip, h, v));
                        }
                    }
                }
                rows
            };
            let speeds: Vec<f64> = (0..5).map(|i| band.lerp(i as f64 / 4.0)).collect();
            let moving = rows_at(&speeds);
            if moving.is_empty() {
                continue;
            }
            let slow = if j == 0 {
                rows_at(&[0.0, 0.5 * g.stop_speed, g.stop_speed])
            } else {
                Vec::new()
            };
            let limits =
                hop_slip::derived_limits(&moving, &slow, g.k, g.theta, g.exit_shift, g.stop_shift);
            let width = (limits.exit_shift.hi - limits.exit_shift.lo).min(if j == 0 {
                limits.stop_shift.hi - limits.stop_shift.lo
            } else {
                f64::INFINITY
            });
            let section_length = (0.5 * width).clamp(min_section, g.section_length);
            out.push(BandedGeneration {
                generation: GenerationParams {
                    section_length,
                    forward_speed: band,
                    energy_levels: vec![*level],
                    k: limits.k,
                    theta: limits.theta,
                    exit_shift: limits.exit_shift,
                    stop_shift: limits.stop_shift,
                    ..g.clone()
                },
                limits,
                stops: j == 0,
            });
        }
    }
    Ok(out)
}

/// `bands` in `1..=`[`MAX_BANDS`] and `min_section` finite, positive and at most
/// `g.section_length` (the banded generations' arguments).
fn check_bands(g: &GenerationParams, bands: usize, min_section: f64) -> Result<()> {
    if !(1..=MAX_BANDS).contains(&bands) {
        return Err(Error::Banded(format!(
            "bands = {bands}: must be from 1 to {MAX_BANDS}"
        )));
    }
    if !(min_section.is_finite() && min_section > 0.0) {
        return Err(Error::Banded(format!(
            "min_section = {}: must be finite and > 0 (m)",
            hop_scenario::sig(min_section)
        )));
    }
    // Also false for a NaN section length: `clamp` below needs `min_section <= section_length`.
    if !(min_section <= g.section_length) {
        return Err(Error::Banded(format!(
            "min_section = {}: longer than the section length {} m (policies.section_length)",
            hop_scenario::sig(min_section),
            hop_scenario::sig(g.section_length)
        )));
    }
    Ok(())
}

/// One seed of a study.
#[derive(Debug, Clone)]
pub struct StudyRun {
    /// The disturbance seed.
    pub seed: u64,
    /// The reactive run.
    pub reactive: Run,
    /// The open-loop run.
    pub open_loop: Run,
}

/// The controls the ideal run applied, in order: the open-loop plan.
fn ideal_controls(ideal: &Run) -> Vec<Control> {
    ideal.apexes.iter().filter_map(|a| a.applied).collect()
}

/// The names of the policies selected along a run, in order.
pub fn selected_names(generated: &Generated, run: &Run) -> Vec<String> {
    run.apexes
        .iter()
        .filter_map(|a| a.command.and_then(|c| c.policy))
        .filter_map(|id| generated.policies.get(id).map(|p| p.name().to_string()))
        .collect()
}
