//! The terrain crate's error type.

use hop_dynamics::Real;

/// What is wrong with a list of terrain pieces.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// No piece was given.
    #[error("terrain has no pieces")]
    Empty,
    /// No ground piece was given (the hopper would have nowhere to land).
    #[error("terrain has no ground piece (only holes)")]
    NoGround,
    /// A coordinate is NaN or infinite.
    #[error("piece {index}: `{field}` must be finite, got {value}")]
    NonFinite {
        /// Index of the piece in the given list.
        index: usize,
        /// `start`, `end` or `height`.
        field: &'static str,
        /// The offending value.
        value: Real,
    },
    /// A piece has `end <= start`.
    #[error("piece {index}: length must be positive, got start {start} and end {end}")]
    NonPositiveLength {
        /// Index of the piece in the given list.
        index: usize,
        /// Its start.
        start: Real,
        /// Its end.
        end: Real,
    },
    /// A piece starts before the previous one starts.
    #[error(
        "piece {index}: pieces must be sorted by start, but start {start} comes after {previous_start}"
    )]
    Unsorted {
        /// Index of the piece in the given list.
        index: usize,
        /// Its start.
        start: Real,
        /// The previous piece's start.
        previous_start: Real,
    },
    /// A piece starts before the previous one ends.
    #[error(
        "piece {index}: overlaps the previous piece (starts at {start}, previous ends at {previous_end})"
    )]
    Overlap {
        /// Index of the piece in the given list.
        index: usize,
        /// Its start.
        start: Real,
        /// The previous piece's end.
        previous_end: Real,
    },
}

/// The terrain crate's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
