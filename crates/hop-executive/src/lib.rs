//! The runtime executive: at every measured apex, the prioritised inclusion test (the instance
//! with the lowest priority `P` whose domain holds the state), then the one-step deadbeat control
//! `u = F_a^{-1}(X_n, G_s)` to that instance's goal point.
//!
//! The instances are indexed by bins of the apex position `y`: each bin lists, in priority order,
//! the instances whose domain box meets it, so a decision tests only the instances near the state.
//!
//! The executive knows policies, the plan and the simulator's controller interface; it does not
//! plan and does not simulate.
//!
//! ```
//! use hop_dynamics::{Apex, Params};
//! use hop_executive::Executive;
//! use hop_graph::{GraphOptions, build};
//! use hop_planner::{PlannerOptions, plan};
//! use hop_regions::{GenerationParams, Model, generate};
//! use hop_sim::{Disturbances, Outcome, SimConfig, simulate};
//! use hop_terrain::{PieceSpec, Terrain};
//! let ground = Terrain::new(&[PieceSpec::ground(0.0, 2.0, 0.0)]).unwrap();
//! let model = Model::new(Params::default(), &ground);
//! let params = GenerationParams { section_length: 0.5, ..GenerationParams::default() };
//! let policies = generate(&model, &params).unwrap().policies;
//! let graph = build(&model, &policies, &GraphOptions::default(), &|| {});
//! let goal = Apex::new(1.5, 0.7, 0.0);
//! let plan = plan(&model, &policies, &graph, &goal, &PlannerOptions::default()).unwrap();
//! let mut executive = Executive::new(&model, &policies, &plan);
//! let config = SimConfig { goal, ..SimConfig::default() };
//! let start = Apex::new(0.3, 1.2, 0.0);
//! let run = simulate(model.params(), &ground, start, &mut executive, &Disturbances::default(), &config);
//! assert_eq!(run.outcome, Outcome::ReachedGoal);
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod executive;
mod slip;

pub use executive::{Decision, DomainIndex, Executive, OpenLoop, PlanView};
pub use slip::{HandOver, SlipGait, SlipOpenLoop, sensed_hop};
