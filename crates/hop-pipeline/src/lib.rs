//! Runs a scenario end to end, the way `cargo xtask run` does, as library calls:
//! generate the policies over the sensed terrain, build the prepares graph, plan for the goal,
//! then simulate on the actual terrain under the scenario's disturbances
//! - the **ideal** run: the reactive controller on the planner's own model (sensed terrain, no
//!   disturbance), whose applied controls make the open-loop plan;
//! - the **reactive** run: the executive, deciding at every measured apex;
//! - the **open-loop** run: the ideal run's controls replayed whatever the state.
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

use std::time::{Duration, Instant};

use hop_dynamics::Control;
use hop_executive::{Decision, Executive, OpenLoop};
use hop_graph::{GraphOptions, PreparesGraph};
use hop_mapping::{HopLog, MapOptions, MappingExecutive, MappingSetup, Network};
use hop_planner::Plan;
use hop_regions::{Generated, Model};
use hop_scenario::ControllerKind;
use hop_scenario::Scenario;
use hop_sim::{Disturbances, Run, simulate, simulate_sensing};
use hop_terrain::{PieceSpec, Surface, Terrain};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// What can stop a scenario from running.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// Policy generation rejected the parameters.
    #[error("policy generation: {0}")]
    Regions(#[from] hop_regions::Error),
    /// The planner could not plan (for example a goal in no feasible goal set).
    #[error("planning: {0}")]
    Planner(#[from] hop_planner::Error),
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
    /// The scenario.
    pub scenario: Scenario,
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
    /// The policies and graph at the end of the run (over the final map).
    pub network: Network,
}

/// Generates the policies, builds the graph and plans. `progress` is called once per policy
/// during the graph construction.
pub fn prepare(
    scenario: Scenario,
    graph_options: &GraphOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<Prepared> {
    let mut timings = Timings::default();
    let model = Model::new(scenario.params, &scenario.sensed);
    let t = Instant::now();
    let generated = hop_regions::generate(&model, &scenario.generation)?;
    timings.generate = t.elapsed();
    tracing::info!(policies = generated.policies.len(), "policies generated");
    let t = Instant::now();
    let graph = hop_graph::build(&model, &generated.policies, graph_options, progress);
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
        model,
        generated,
        graph,
        plan,
        timings,
        graph_options: *graph_options,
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
    scenario.sensed = sensed_with_error(&scenario, seed);
    prepare(scenario, graph_options, progress)
}

/// The sensed terrain with a random error `N(0, sensed_error^2)` added to every ground piece's
/// height but the goal's (the goal apex is given in absolute height: a map that moves the goal's
/// ground would make the goal itself unreachable), drawn from `seed` (ChaCha8, its own stream);
/// the sensed terrain itself when `sensed_error` is 0.
pub fn sensed_with_error(scenario: &Scenario, seed: u64) -> Terrain {
    let sd = scenario.sensed_error;
    let Ok(normal) = Normal::new(0.0, sd) else {
        return scenario.sensed.clone();
    };
    if !(sd > 0.0) {
        return scenario.sensed.clone();
    }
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
    Terrain::new(&pieces).unwrap_or_else(|_| scenario.sensed.clone())
}

impl Prepared {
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
        let mut executive = Executive::new(&self.model, &self.generated.policies, &self.plan);
        let reactive = simulate(
            &s.params,
            &s.actual,
            s.start,
            &mut executive,
            disturbances,
            &s.sim,
        );
        let mut open = OpenLoop::new(ideal_controls(&ideal));
        let open_loop = simulate(
            &s.params,
            &s.actual,
            s.start,
            &mut open,
            disturbances,
            &s.sim,
        );
        let mapping = (s.controller == ControllerKind::Mapping)
            .then(|| self.mapping_run(disturbances))
            .flatten();
        Runs {
            ideal,
            reactive,
            reactive_decisions: executive.decisions().to_vec(),
            open_loop,
            mapping,
        }
    }

    /// The mapping executive on the actual terrain, sensing as the scenario says; `None` when its
    /// map options are invalid (validation rules them out).
    pub fn mapping_run(&self, disturbances: &Disturbances) -> Option<MappingRun> {
        let s = &self.scenario;
        let network = Network {
            model: self.model.clone(),
            generated: self.generated.clone(),
            graph: self.graph.clone(),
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
        };
        let mut executive = MappingExecutive::new(network, self.plan.clone(), setup).ok()?;
        let run = simulate_sensing(
            &s.params,
            &s.actual,
            s.start,
            &mut executive,
            disturbances,
            &s.sim,
            &s.sensing.sensor,
        );
        Some(MappingRun {
            run,
            log: executive.log().to_vec(),
            decisions: executive.decisions().to_vec(),
            names: executive.names().to_vec(),
            network: executive.network().clone(),
        })
    }

    /// The reactive controller on the planner's own world: sensed terrain, no disturbance.
    pub fn ideal_run(&self) -> Run {
        let s = &self.scenario;
        let mut executive = Executive::new(&self.model, &self.generated.policies, &self.plan);
        simulate(
            &s.params,
            &s.sensed,
            s.start,
            &mut executive,
            &Disturbances::default(),
            &s.sim,
        )
    }

    /// A Monte Carlo study: the reactive and open-loop runs under the scenario's disturbances with
    /// the seeds `first_seed .. first_seed + count`, each run independent of the others.
    pub fn study(&self, first_seed: u64, count: u64) -> Vec<StudyRun> {
        let s = &self.scenario;
        let controls = ideal_controls(&self.ideal_run());
        (first_seed..first_seed.saturating_add(count))
            .map(|seed| {
                let disturbances = Disturbances {
                    seed,
                    ..s.disturbances.clone()
                };
                let mut executive =
                    Executive::new(&self.model, &self.generated.policies, &self.plan);
                let reactive = simulate(
                    &s.params,
                    &s.actual,
                    s.start,
                    &mut executive,
                    &disturbances,
                    &s.sim,
                );
                let mut open = OpenLoop::new(controls.clone());
                let open_loop = simulate(
                    &s.params,
                    &s.actual,
                    s.start,
                    &mut open,
                    &disturbances,
                    &s.sim,
                );
                StudyRun {
                    seed,
                    reactive,
                    open_loop,
                }
            })
            .collect()
    }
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
