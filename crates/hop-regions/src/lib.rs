//! Per-foothold control policies: generation from a terrain map, exact domain `D` and feasible
//! goal `G_f` inclusion tests, bounding boxes and uniform samplers.
//!
//! The crate knows the hopper's model (`hop-dynamics`) and the map (`hop-terrain`), nothing of
//! graphs, planners or simulators.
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
pub use clearance::{CLEARANCE_SCALE, arc_clearance, handover_safety};
pub use coverage::{CoverageGrid, GlobalDomain, SpeedCoverage, safe_landing_coverage};
pub use error::{Error, Result};
pub use generate::{Generated, Skipped, generate, sections};
pub use params::{GenerationParams, Kind, ShiftSign};
pub use policy::{BOUND_SLACK, Envelope, Model, Policy, PolicySpec, Section, model_step};
pub use touchdown_set::TouchdownSet;
