//! The e2e world and its plan, shared by the executive tests.

use std::sync::OnceLock;

use hop_dynamics::{Apex, Params};
use hop_graph::{GraphOptions, build};
use hop_planner::{Plan, PlannerOptions, plan};
use hop_regions::{GenerationParams, Model, Policy, generate};
use hop_terrain::Terrain;

/// The paper's goal on that terrain.
pub const PAPER_GOAL: Apex = Apex::new(10.6, 0.7, 0.0);

/// The paper's start on that terrain.
pub const PAPER_START: Apex = Apex::new(0.2, 1.2, 0.0);

pub struct World {
    pub terrain: Terrain,
    pub model: Model,
    pub policies: Vec<Policy>,
    /// The plan for [`PAPER_GOAL`] with the default options.
    pub plan: Plan,
}

pub fn e2e() -> &'static World {
    static WORLD: OnceLock<World> = OnceLock::new();
    WORLD.get_or_init(|| {
        let terrain = hop_fixtures::paper_terrain();
        let model = Model::new(Params::default(), &terrain);
        let policies = generate(&model, &GenerationParams::default())
            .unwrap()
            .policies;
        let graph = build(&model, &policies, &GraphOptions::default(), &|| {});
        let plan = plan(
            &model,
            &policies,
            &graph,
            &PAPER_GOAL,
            &PlannerOptions::default(),
        )
        .unwrap();
        World {
            terrain,
            model,
            policies,
            plan,
        }
    })
}
