//! Checks of the SLIP dynamics that can fail: energy, mirror symmetry, a fixed point of the apex
//! map, events on their guards, the stiff-leg limit against the ball, the deadbeat and the
//! parameter validation.

mod common;
mod deadbeat;
mod map;
mod params;
mod reach;
mod stance;
