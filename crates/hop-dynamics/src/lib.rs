//! The simplified planar spring-mass hopper of Arslan, Saranli and Morgul (Section III): a
//! "controllable ball" that flies ballistically and bounces off a *virtual surface* (the terrain
//! raised by the leg rest length `l0`) with a controlled, instantaneous stance map.
//!
//! Everything here is closed form and allocation free. The crate knows nothing of terrain shapes,
//! policies or graphs: a touchdown surface is just a height `z_v`.
//!
//! Frames and conventions: `y` is horizontal (east positive), `z` is vertical (up positive,
//! absolute, metres). An apex state is `X = (y, z, yd)` with zero vertical speed. Velocities are
//! `(vy, vz)`; at touchdown `vz < 0`.
//!
//! ```
//! use hop_dynamics::{Apex, Params, deadbeat, return_map};
//! let params = Params::default();
//! // From an apex 0.8 m above a virtual surface at 0.4 m, to the next apex 0.5 m forward.
//! let (now, goal) = (Apex::new(0.0, 1.2, 0.5), Apex::new(0.5, 1.1, 0.5));
//! let u = deadbeat(&params, &now, &goal, 0.4).unwrap();
//! let next = return_map(&params, &now, &u, 0.4).unwrap();
//! assert!(next.max_abs_diff(&goal) < 1e-9);
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod control;
pub mod error;
pub mod flight;
pub mod map;
pub mod math;
pub mod params;
pub mod stance;
pub mod state;

pub use control::{Control, ControlBounds, Interval};
pub use error::{Error, Result};
pub use flight::{Liftoff, Touchdown};
pub use map::{deadbeat, return_map};
pub use math::{Real, Vector2, Vector3};
pub use params::Params;
pub use state::Apex;
