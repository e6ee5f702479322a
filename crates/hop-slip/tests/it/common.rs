//! Shared set-up: the default hopper and SLIP, a free-space guard for flat ground, a root finder.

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

/// A root of `f` by the secant method from `a` and `b` (at most 50 steps, stopping once
/// `|f| < 1e-14`): the last iterate.
pub fn secant(mut f: impl FnMut(Real) -> Real, a: Real, b: Real) -> Real {
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (f(a), f(b));
    for _ in 0..50 {
        if fb.abs() < 1e-14 {
            break;
        }
        let c = b - fb * (b - a) / (fb - fa);
        (a, fa) = (b, fb);
        b = c;
        fb = f(b);
    }
    b
}
