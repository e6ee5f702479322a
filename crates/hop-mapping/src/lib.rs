//! Mapping while running: the planner's map is corrected from what the hopper senses (the ground
//! under the foot at each touchdown, a forward range scan at each apex), the policies and the
//! prepares graph are repaired where the change reaches, and the executive replans and continues
//! from the current apex.
//!
//! A layer above the executive: it uses regions, graph, planner and the executive's domain index,
//! and is a [`hop_sim::Controller`] that listens to [`hop_sim::Controller::observe`].
//!
//! A repair after a map change gives the graph a construction from scratch gives, edge for edge:
//! ```
//! use hop_dynamics::Params;
//! use hop_graph::GraphOptions;
//! use hop_mapping::{Network, repair};
//! use hop_regions::{GenerationParams, Model};
//! use hop_terrain::{PieceSpec, Terrain};
//! let (params, options) = (GenerationParams::default(), GraphOptions::default());
//! let flat = Terrain::new(&[PieceSpec::ground(0.0, 3.0, 0.0)]).unwrap();
//! let old = Network::build(Model::new(Params::default(), &flat), &params, &options).unwrap();
//! // The hopper found the last metre 0.1 m higher than the map said.
//! let found = Terrain::new(&[
//!     PieceSpec::ground(0.0, 2.0, 0.0),
//!     PieceSpec::ground(2.0, 3.0, 0.1),
//! ])
//! .unwrap();
//! let (repaired, stats) = repair(&old, &found, &params, &options).unwrap();
//! let rebuilt = Network::build(Model::new(Params::default(), &found), &params, &options).unwrap();
//! assert_eq!(repaired.graph.edges(), rebuilt.graph.edges());
//! assert!(stats.edges_kept > 0 && stats.regenerated < repaired.generated.policies.len());
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod executive;
mod map;
mod repair;

pub use executive::{HopLog, MappingExecutive, MappingSetup};
pub use map::{
    BOUNDARY_CREEP, Change, HEIGHT_ROUND_OFF, Map, MapOptions, differences, unknown_map,
};
pub use repair::{Network, RepairStats, reach, repair};

/// What can go wrong while mapping.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The map-update tolerance is not a finite number `>= 0`.
    #[error("map tolerance must be finite and >= 0, got {0}")]
    InvalidTolerance(hop_dynamics::Real),
    /// A map that is no valid terrain.
    #[error("map: {0}")]
    Terrain(#[from] hop_terrain::Error),
    /// Policy generation rejected the parameters.
    #[error("policy generation: {0}")]
    Regions(#[from] hop_regions::Error),
    /// The planner could not plan.
    #[error("planning: {0}")]
    Planner(#[from] hop_planner::Error),
}

/// The mapping crate's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
