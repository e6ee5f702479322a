//! The runtime executive: at every measured apex, the prioritised inclusion test (the instance
//! with the lowest priority `P` whose domain holds the state), then the one-step deadbeat control
//! `u = F_a^{-1}(X_n, G_s)` to that instance's goal point.
//!
//! The instances are indexed by bins of the apex position `y`: each bin lists, in priority order,
//! the instances whose domain box meets it, so a decision tests only the instances near the state.
//!
//! The executive knows policies, the plan and the simulator's controller interface; it does not
//! plan and does not simulate.
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod executive;
mod slip;

pub use executive::{Decision, DomainIndex, Executive, OpenLoop};
pub use slip::{HandOver, SlipGait, SlipOpenLoop};
