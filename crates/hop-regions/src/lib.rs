//! Per-foothold control policies: generation from a terrain map, exact domain `D` and feasible
//! goal `G_f` inclusion tests, bounding boxes and uniform samplers.
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

mod params;

pub use params::{GenerationParams, Kind};
