//! The order-based policy priority planner of the paper's Table I.
//!
//! Given a goal apex `X_g`, the goal policies (`X_g ∈ G_f`) are instantiated with goal `X_g` and
//! priority `0`; then, backchaining over the prepares graph, every policy `j` that can prepare an
//! instantiated `i` gets the goal point of the edge `j -> i` (the point of `G_f(j) ∩ D(i)` found
//! deepest in `D(i)`) and the priority `P(j) = P(i) + C(j, i)` when that lowers it. Priorities start
//! at infinity (the paper's line 14 reads `P(Phi_j)` before it is set).
//!
//! The cost of a step is `C = step_cost + safety_weight (1 - 2 depth)`, where `depth` in `(0, 0.5]`
//! is how deep the goal point lies inside the next domain: every hop costs, and shallow hand-overs
//! cost more. All costs are positive, so [`plan`] is Dijkstra's algorithm; [`plan_fifo`] is the
//! paper's FIFO version and gives the same priorities.
//!
//! The planner knows policies, their regions and the graph; nothing of simulation or runtime.
//!
//! ```
//! use hop_dynamics::{Apex, Params};
//! use hop_graph::{GraphOptions, build};
//! use hop_planner::{PlannerOptions, plan};
//! use hop_regions::{GenerationParams, Model, generate};
//! use hop_terrain::{PieceSpec, Terrain};
//! let ground = Terrain::new(&[PieceSpec::ground(0.0, 2.0, 0.0)]).unwrap();
//! let model = Model::new(Params::default(), &ground);
//! let params = GenerationParams { section_length: 0.5, ..GenerationParams::default() };
//! let policies = generate(&model, &params).unwrap().policies;
//! let graph = build(&model, &policies, &GraphOptions::default(), &|| {});
//! let goal = Apex::new(1.5, 0.7, 0.0);
//! let plan = plan(&model, &policies, &graph, &goal, &PlannerOptions::default()).unwrap();
//! assert!(plan.in_global_domain(&model, &policies, &Apex::new(0.3, 1.2, 0.0)));
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod plan;

pub use plan::{Error, Instance, Plan, PlannerOptions, Result, plan, plan_fifo};
