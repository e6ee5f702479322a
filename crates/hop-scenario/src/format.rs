//! Writing numbers back in messages.

use hop_dynamics::Real;

/// `x` rounded to `decimals` places (when that is exact enough to matter), written like RON.
pub(crate) fn rounded(x: Real, decimals: i32) -> String {
    if !x.is_finite() || x.abs() >= 1e6 {
        return format!("{x:?}");
    }
    let scale = 10f64.powi(decimals);
    // `+ 0.0` turns `-0.0` into `0.0`.
    let r = (x * scale).round() / scale + 0.0;
    format!("{r:?}")
}

/// A number in a message: rounding noise removed (9 decimals).
pub(crate) fn num(x: Real) -> String {
    rounded(x, 9)
}

/// A range `(lo, hi)` in a message.
pub(crate) fn range((lo, hi): (Real, Real)) -> String {
    format!("({}, {})", num(lo), num(hi))
}
