//! Per-foothold control policies: generation from a terrain map, exact domain `D` and feasible
//! goal `G_f` inclusion tests, bounding boxes and uniform samplers.
//!
//! The crate knows the hopper's model (`hop-dynamics`) and the map (`hop-terrain`), nothing of
//! graphs, planners or simulators.
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

mod aabb;
mod error;
mod generate;
mod params;
mod policy;
mod touchdown_set;

pub use aabb::Aabb;
pub use error::{Error, Result};
pub use generate::{generate, sections, Generated, Skipped};
pub use params::{GenerationParams, Kind};
pub use policy::{model_step, Model, Policy, PolicySpec, Section};
pub use touchdown_set::TouchdownSet;
