//! Writing numbers back in messages: a few significant digits, never hundreds.

use hop_dynamics::Real;

/// Significant digits of a number in a message.
pub const SIGNIFICANT_DIGITS: usize = 6;

/// `x` rounded to `decimals` places (when that is exact enough to matter), written like RON.
/// Numbers too large or too small for fixed decimals fall back to [`sig`].
pub(crate) fn rounded(x: Real, decimals: i32) -> String {
    if !x.is_finite() || x.abs() >= 1e6 || (x != 0.0 && x.abs() < 10f64.powi(-decimals)) {
        return sig(x);
    }
    let scale = 10f64.powi(decimals);
    // `+ 0.0` turns `-0.0` into `0.0`.
    let r = (x * scale).round() / scale + 0.0;
    format!("{r:?}")
}

/// `x` with at most `digits` significant digits, in the shortest form that reads back as that
/// rounded value: `0.1 + 0.2` -> `0.3`, `-5e-324` -> `-5e-324`, `u64::MAX as f64` ->
/// `1.84467e19`, `1.5707963267949` -> `1.5708`.
pub fn sig_digits(x: Real, digits: usize) -> String {
    if !x.is_finite() {
        return format!("{x:?}");
    }
    let digits = digits.max(1);
    // Rounding in decimal, through the exponent form, then the shortest round trip.
    let text = format!("{:.*e}", digits - 1, x);
    let r: Real = text.parse::<Real>().unwrap_or(x) + 0.0;
    if r != 0.0 && !(1e-5..1e9).contains(&r.abs()) {
        format!("{r:e}")
    } else {
        format!("{r:?}")
    }
}

/// A number in a message: [`SIGNIFICANT_DIGITS`] significant digits.
pub fn sig(x: Real) -> String {
    sig_digits(x, SIGNIFICANT_DIGITS)
}

/// A number in a message: rounding noise removed ([`SIGNIFICANT_DIGITS`] significant digits).
pub(crate) fn num(x: Real) -> String {
    sig(x)
}

/// A range `(lo, hi)` in a message.
pub(crate) fn range((lo, hi): (Real, Real)) -> String {
    format!("({}, {})", num(lo), num(hi))
}

/// A count that may be astronomically large (an estimate in floating point): an integer up to a
/// billion, else [`sig`] (`1.84467e19`).
pub fn count(x: Real) -> String {
    if x.is_finite() && x.abs() < 1e9 {
        format!("{}", x.round() as i64)
    } else {
        sig(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // pi/2 written to 13 decimals, as people write it, is the point of one case.
    #[allow(clippy::approx_constant)]
    #[test]
    fn few_digits() {
        assert_eq!(sig(-5e-324), "-5e-324");
        assert_eq!(sig(18446744073709551615u64 as f64), "1.84467e19");
        assert_eq!(sig(0.1 + 0.2), "0.3");
        assert_eq!(sig(1.5707963267949), "1.5708");
        assert_eq!(sig(-0.0), "0.0");
        assert_eq!(sig(11.5), "11.5");
        assert_eq!(sig(f64::NAN), "NaN");
        assert_eq!(rounded(-5e-324, 3), "-5e-324");
        assert_eq!(count(18446744073709551615u64 as f64), "1.84467e19");
        assert_eq!(count(960.0), "960");
        assert_eq!(sig(66360200000.0), "6.63602e10");
        assert_eq!(sig(1e-7), "1e-7");
    }
}
