//! Scenario files: the RON schema (see `docs/scenarios.md`), parsing with exact error positions,
//! and validation into the library types ("serde at the scenario edge": no other crate of the
//! workspace knows serde).
//!
//! The crate does no I/O: callers read the file and pass its name and text to [`load`].
//!
//! ```
//! let text = r#"Scenario(
//!     name: "flat",
//!     model: (mass: 1.0, gravity: 9.81, leg_length: 0.4),
//!     terrain: [Ground(start: 0.0, end: 4.0, height: 0.0)],
//!     start: (y: 0.2, z: 1.2, yd: 0.0),
//!     goal: (y: 3.5, z: 0.7, yd: 0.0),
//! )"#;
//! let scenario = hop_scenario::load("flat.ron", text).unwrap();
//! assert_eq!(scenario.params.leg_length(), 0.4);
//! assert_eq!(scenario.sim.max_hops, 60);
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod error;
mod format;
mod locate;
mod rules;
mod scenario;
pub mod schema;
mod slip_limits;
mod validate;

pub use error::{Problem, Result, ScenarioError};
pub use format::{SIGNIFICANT_DIGITS, sig};
pub use rules::{Limits, THETA_SLACK, WorkEstimate};
pub use scenario::{ControllerKind, Scenario, SensingConfig, expand_generator, load, parse};
pub use schema::LimitsDef;
pub use slip_limits::slip_generation;
pub use validate::{MAX_GAIN, MAX_HOPS, magnitude};
