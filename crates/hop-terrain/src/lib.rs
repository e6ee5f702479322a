//! Piecewise flat terrain: ground segments (footholds), holes (no foothold) and the vertical walls
//! between pieces of different height; the *virtual terrain* (every height raised by the leg rest
//! length `l0`) on which the controllable ball bounces; and exact free-space queries for the
//! ballistic arcs of the planner's model.
//!
//! Conventions (see `docs/method.md`):
//! - Pieces are contiguous and sorted; a gap between two given pieces is filled with a hole whose
//!   floor is [`HOLE_DEPTH`] below the lower neighbour. Beyond both ends of the map lies a hole of
//!   the same depth below the lowest piece.
//! - Free space is `z >= h(y)` where `h` is the virtual height, upper semicontinuous at walls (at a
//!   boundary it takes the higher neighbour): touching a surface is allowed, going below is not.
//! - The crate knows nothing of policies or controllers: it answers geometric questions only.
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod error;
mod generate;
mod terrain;

pub use error::{Error, Result};
pub use generate::{MAX_GENERATED_LENGTH, TerrainGenerator};
pub use terrain::{Contact, ContactKind, HOLE_DEPTH, Piece, PieceSpec, Surface, Terrain};
