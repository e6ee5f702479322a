//! The e2e world and its plan, shared by the executive tests.

use std::sync::OnceLock;

use hop_dynamics::{Apex, Params};
use hop_graph::{GraphOptions, build};
use hop_planner::{Plan, PlannerOptions, plan};
use hop_regions::{GenerationParams, Model, Policy, generate};
use hop_terrain::{PieceSpec, Surface, Terrain};

fn ground(start: f64, end: f64, height: f64) -> PieceSpec {
    PieceSpec {
        start,
        end,
        height,
        surface: Surface::Ground,
    }
}

/// The terrain of the end-to-end example (`hop-executive/examples/e2e.rs`): 960 policies.
pub fn e2e_terrain() -> Terrain {
    let g = ground;
    Terrain::new(&[
        g(0.0, 1.75, 0.0),
        g(1.75, 2.5, 0.25),
        g(3.0, 4.5, 0.1),
        g(4.5, 5.0, -0.2),
        g(5.0, 5.75, 0.45),
        g(5.75, 6.5, 0.2),
        g(7.0, 8.5, 0.0),
        g(8.5, 9.0, 0.6),
        g(9.5, 11.5, 0.0),
    ])
    .unwrap()
}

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
        let terrain = e2e_terrain();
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
