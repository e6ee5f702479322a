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
    /// The map and the section length would make too many policies.
    #[error(
        "the map would get about {estimate:.0} policies, more than the limit of {limit}: use longer sections"
    )]
    TooManyPolicies {
        /// Estimated number of policies.
        estimate: f64,
        /// The limit, [`crate::MAX_POLICIES`].
        limit: usize,
    },
}

/// The regions crate's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
