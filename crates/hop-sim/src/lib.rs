//! Apex-to-apex simulator of the simplified hopper on the *actual* terrain.
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

mod config;

pub use config::{ActuationError, Disturbances, MeasurementNoise, SimConfig, Tolerance, Wind};
