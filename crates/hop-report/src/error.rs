//! The report crate's error type.

/// What can go wrong when drawing a figure.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The figure's input is unusable (e.g. no speeds, a non-finite speed or leg length).
    #[error("invalid figure input: {0}")]
    InvalidInput(String),
    /// The embedded font could not be registered with plotters.
    #[error("cannot register the embedded font: {0}")]
    Font(String),
    /// plotters failed to draw.
    #[error("drawing failed: {0}")]
    Draw(String),
}

/// The report crate's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// Wraps any plotters drawing error.
    pub(crate) fn draw(e: impl std::fmt::Display) -> Self {
        Error::Draw(e.to_string())
    }
}
