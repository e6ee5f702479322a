//! The *can prepare* graph (the paper's Definition 1): an edge `i -> j` when the feasible goal set
//! of policy `i` meets the domain of policy `j`, `G_f(i) ∩ D(j) ≠ ∅`.
//!
//! Built once per terrain and reusable for any goal. Pairs are pruned by the reach of a flight
//! (the goal box of `i`, which bounds where the apex after `i` can be, must overlap the domain box
//! of `j`, which bounds the apexes from which `j`'s section can be reached), then by the boxes in
//! `z` and `yd`; the remaining pairs are searched for a witness (see [`search`]): closed-form
//! bounds reject most of them before any point is tried, and a branch and bound over `i`'s grid of
//! `(yd*, z*)` nodes finds exactly the pairs that the exhaustive reference ([`build_reference`])
//! finds. Every edge holds a witness that passes both exact membership tests: a point of the
//! intersection as deep inside `D(j)` as the reference's deepest node (up to
//! `search::DEPTH_TOLERANCE`), which the planner uses as the goal point of `i` (the "maximally
//! safe" choice).
//!
//! An edge depends only on the model, its two policies and the options, never on the other
//! policies or the thread count: [`edges_between`] searches the edges between chosen policies (an
//! incremental repair after a map change) and gives exactly what [`build`] gives.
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
mod subset;

pub use graph::{
    Edge, GraphOptions, GraphStats, MarkCache, PairGroup, PreparesGraph, TargetsByY, build,
    build_keeping_marks, build_reference,
};
pub use subset::{
    edges_between, edges_between_groups, edges_between_with_stats, reference_edges_between,
};
