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

mod sweep;

use std::time::{Duration, Instant};

use hop_dynamics::Control;
use hop_executive::{Decision, Executive, OpenLoop};
pub use hop_graph::GraphOptions;
use hop_graph::PreparesGraph;
use hop_planner::Plan;
use hop_regions::{Generated, Model};
use hop_scenario::Scenario;
use hop_sim::{Disturbances, Run, simulate};
pub use sweep::{
    FAILURE_KINDS, Knob, MAX_STEPS, Sweep, SweepOptions, SweepPoint, Tally, Vary, failure_kind,
    perturbed_sensed, sweep, trial_start, wilson,
};

/// What can stop a scenario from running.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// Policy generation rejected the parameters.
    #[error("policy generation: {0}")]
    Regions(#[from] hop_regions::Error),
    /// The planner could not plan (for example a goal in no feasible goal set).
    #[error("planning: {0}")]
    Planner(#[from] hop_planner::Error),
    /// A sweep's description is meaningless (the message names the argument).
    #[error("sweep: {0}")]
    Sweep(String),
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
}

/// Generates the policies, builds the graph and plans. `progress` is called once per policy
/// during the graph construction. With `disturbances.sensed_height_error > 0` the planner's map
/// is first [`perturbed_sensed`] with the scenario's seed.
pub fn prepare(
    mut scenario: Scenario,
    graph_options: &GraphOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<Prepared> {
    if scenario.sensed_height_error > 0.0 {
        scenario.sensed = perturbed_sensed(&scenario, scenario.disturbances.seed);
        scenario.sensed_height_error = 0.0;
    }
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
        Runs {
            ideal,
            reactive,
            reactive_decisions: executive.decisions().to_vec(),
            open_loop,
        }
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
