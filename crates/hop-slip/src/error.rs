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
    /// The nominal stiffness lies outside the stiffness limits.
    #[error(
        "SLIP parameter `stiffness` must lie within `limits.stiffness` = [{lo}, {hi}] N/m, got {value}"
    )]
    StiffnessOutsideLimits {
        /// The nominal stiffness, N/m.
        value: Real,
        /// Lower limit, N/m.
        lo: Real,
        /// Upper limit, N/m.
        hi: Real,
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

impl Error {
    /// The field path inside the SLIP parameters the error names (`stiffness`, `limits.stiffness`,
    /// ...).
    pub fn field(&self) -> &'static str {
        match self {
            Error::InvalidParameter { field, .. } | Error::InvalidRange { field, .. } => field,
            Error::StiffnessOutsideLimits { .. } => "stiffness",
        }
    }
}

/// The SLIP crate's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
