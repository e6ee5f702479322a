//! The regions crate's error type.

/// What can go wrong when generating policies.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A generation parameter is meaningless.
    #[error("policy parameter `{field}` is invalid: {value}")]
    InvalidParameter {
        /// The parameter's name.
        field: &'static str,
        /// The offending value, formatted.
        value: String,
    },
}

/// The regions crate's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
