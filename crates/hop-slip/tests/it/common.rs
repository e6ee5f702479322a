//! Shared set-up: the default hopper and SLIP, a free-space guard for flat ground.

use hop_dynamics::{Params, Real, Vector2};
use hop_slip::SlipParams;

pub fn params() -> Params {
    Params::default()
}

pub fn slip() -> SlipParams {
    SlipParams::default()
}

pub fn free(_: Vector2, _: Vector2) -> bool {
    true
}

/// Touchdown velocity after falling from `height` above the touchdown height at speed `yd`.
pub fn velocity(yd: Real, height: Real) -> Vector2 {
    Vector2::new(yd, -(2.0 * 9.81 * height).sqrt())
}
