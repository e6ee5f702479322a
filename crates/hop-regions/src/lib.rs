//! Per-foothold control policies: generation from a terrain map, exact domain `D` and feasible
//! goal `G_f` inclusion tests, bounding boxes and uniform samplers.
//!
//! The crate knows the hopper's model (`hop-dynamics`) and the map (`hop-terrain`), nothing of
//! graphs, planners or simulators.
//!
//! ```
//! use hop_dynamics::{Apex, Params};
//! use hop_regions::{GenerationParams, GlobalDomain, Model, generate};
//! use hop_terrain::{PieceSpec, Terrain};
//! let ground = Terrain::new(&[PieceSpec::ground(0.0, 2.0, 0.0)]).unwrap();
//! let model = Model::new(Params::default(), &ground);
//! let generated = generate(&model, &GenerationParams::default()).unwrap();
//! // 8 sections of 0.25 m, six kinds, six energy levels.
//! assert_eq!(generated.policies.len(), 8 * 6 * 6);
//! let all = GlobalDomain::all(&generated.policies);
//! assert!(all.contains(&model, &generated.policies, &Apex::new(1.0, 1.2, 0.5)));
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod aabb;
mod clearance;
mod coverage;
mod error;
mod generate;
mod params;
mod policy;
mod touchdown_set;

pub use aabb::Aabb;
pub use clearance::{CLEARANCE_SCALE, arc_clearance, handover_safety, handover_safety_at_least};
pub use coverage::{CoverageGrid, GlobalDomain, SpeedCoverage, safe_landing_coverage};
pub use error::{Error, Result};
pub use generate::{Generated, MAX_POLICIES, Skipped, generate, policies_checksum, sections};
pub use params::{GenerationParams, Kind, ShiftSign};
pub use policy::{
    BOUND_SLACK, CORNER_MARGIN, DescentChecks, EDGE_MARGIN, Envelope, Model, Policy, PolicySpec,
    Section, model_step,
};
pub use touchdown_set::TouchdownSet;
