//! The dynamics crate's error type.

use crate::Real;

/// What can go wrong when building model objects from numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A model parameter is not finite or not positive.
    #[error("model parameter `{field}` must be a finite positive number, got {value}")]
    InvalidParameter {
        /// The parameter's name.
        field: &'static str,
        /// The offending value.
        value: Real,
    },
    /// An interval has a non-finite bound or `lo > hi`.
    #[error("interval `{field}` must have finite bounds with lo <= hi, got [{lo}, {hi}]")]
    InvalidInterval {
        /// The interval's name.
        field: &'static str,
        /// Lower bound.
        lo: Real,
        /// Upper bound.
        hi: Real,
    },
}

/// The dynamics crate's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
