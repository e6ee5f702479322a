//! The *can prepare* graph (the paper's Definition 1): an edge `i -> j` when the feasible goal set
//! of policy `i` meets the domain of policy `j`, `G_f(i) ∩ D(j) ≠ ∅`.
//!
//! Built once per terrain and reusable for any goal. Pairs are pruned by the reach of a flight
//! (the goal box of `i`, which bounds where the apex after `i` can be, must overlap the domain box
//! of `j`, which bounds the apexes from which `j`'s section can be reached), then by the boxes in
//! `z` and `yd`; the remaining pairs are searched for a witness (see [`search`]). Every edge holds a
//! witness that passes both exact membership tests: the point of the intersection found deepest
//! inside `D(j)`, which the planner uses as the goal point of `i` (the "maximally safe" choice).
//!
//! The crate knows policies and their regions; it knows nothing of goals, priorities or runs.
//!
//! ```
//! use hop_dynamics::Params;
//! use hop_graph::{GraphOptions, build};
//! use hop_regions::{GenerationParams, Model, generate};
//! use hop_terrain::{PieceSpec, Terrain};
//! let ground = Terrain::new(&[PieceSpec::ground(0.0, 2.0, 0.0)]).unwrap();
//! let model = Model::new(Params::default(), &ground);
//! let params = GenerationParams { section_length: 0.5, ..GenerationParams::default() };
//! let policies = generate(&model, &params).unwrap().policies;
//! let graph = build(&model, &policies, &GraphOptions::default(), &|| {});
//! assert!(!graph.edges().is_empty());
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod graph;
pub mod search;

pub use graph::{Edge, GraphOptions, GraphStats, PreparesGraph, build};
