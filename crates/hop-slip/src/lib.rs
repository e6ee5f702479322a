//! The Spring-Loaded Inverted Pendulum (SLIP) plant: a point mass `m` on a massless spring leg of
//! rest length `l0`, the model the planner's "controllable ball" stands in for.
//!
//! - [`params`]: stiffness, damping, control limits, the per-hop control `(phi, K_c, K_d)`;
//! - [`dopri`]: the Dormand-Prince 5(4) integrator and its event location;
//! - [`stance`]: the stance in polar coordinates around the fixed foot, an explicit mode machine
//!   (compression, decompression) with located events and named failures;
//! - [`map`]: the apex map over flat ground at a foothold height (closed-form flights);
//! - [`deadbeat`]: the SLIP deadbeat (Gauss-Newton on the integrated apex map, within the limits),
//!   the ball-to-SLIP correspondences it starts from and restarts over the limits;
//! - [`reach`]: the ball's equivalent of a SLIP hop and the policy limits derived from it.

//!
//! This crate knows no terrain: the stance takes a free-space guard, the map a ground height.
//!
//! One hop over flat ground, then the deadbeat back onto a goal apex that a SLIP can reach:
//! ```
//! use hop_dynamics::{Apex, Params};
//! use hop_slip::{DeadbeatOptions, SlipControl, SlipParams, hop, solve};
//! let (params, slip) = (Params::default(), SlipParams::default());
//! let apex = Apex::new(0.0, 0.8, 1.0); // y, z (m), forward speed (m/s); ground at 0
//! let neutral = slip.neutral();
//! let step = hop(&params, &slip, &apex, &neutral, 0.0, false).unwrap();
//! assert!(step.apex.y > apex.y && step.touchdown.foot.x > 0.0);
//! // A goal that another control in the limits reaches exactly.
//! let other = SlipControl::new(neutral.touchdown_angle + 0.02, 3500.0, 4500.0);
//! let goal = hop(&params, &slip, &apex, &other, 0.0, false).unwrap().apex;
//! let solution = solve(&params, &slip, &apex, &goal, 0.0, &neutral, &DeadbeatOptions::default());
//! assert!(solution.residual < 1e-6, "{solution:?}");
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod deadbeat;
pub mod dopri;
pub mod error;
pub mod map;
pub mod params;
pub mod reach;
pub mod stance;

pub use deadbeat::{
    DeadbeatOptions, DeadbeatSolution, from_ball, solve, solve_restarted, start_grid,
};
pub use error::{Error, Result};
pub use map::{Hop, HopFailure, SlipTouchdown, apex_map, hop};
pub use params::{DEFAULT_STIFFNESS, MAX_STIFFNESS_PER_KG, SlipControl, SlipLimits, SlipParams};
pub use reach::{
    DerivedLimits, JOINT_REACH_SCALES, JointReach, MIN_CHECKED_STEPS, ReachRow, StepEnvelope,
    derived_limits, joint_reach, joint_reach_unchecked, reach_row, reach_table,
};
pub use stance::{MAX_STANCE_STEPS, Polar, Stance, StanceFailure};
