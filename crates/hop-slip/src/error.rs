//! The SLIP crate's error type.

use hop_dynamics::Real;

/// What is wrong with a set of SLIP parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A parameter is not finite or out of its range.
    #[error("SLIP parameter `{field}` {expected}, got {value}")]
    InvalidParameter {
        /// Field path inside the SLIP parameters (`stiffness`, `limits.stiffness`, ...).
        field: &'static str,
        /// What was expected.
        expected: &'static str,
        /// The offending value.
        value: Real,
    },
    /// A range is not finite and ordered, or does not hold what it must.
    #[error("SLIP range `{field}` = [{lo}, {hi}] {expected}")]
    InvalidRange {
        /// Field path.
        field: &'static str,
        /// What was expected.
        expected: &'static str,
        /// Lower bound.
        lo: Real,
        /// Upper bound.
        hi: Real,
    },
}

/// The SLIP crate's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
