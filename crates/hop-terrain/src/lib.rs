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
//!
//! ```
//! use hop_terrain::{ContactKind, PieceSpec, Terrain};
//! let ground = Terrain::new(&[
//!     PieceSpec::ground(0.0, 1.0, 0.0),
//!     PieceSpec::hole(1.0, 1.5, -1.0),
//!     PieceSpec::ground(1.5, 3.0, 0.2),
//! ])
//! .unwrap();
//! // Falling from (0.2, 1.0) at 1 m/s east lands on the first piece.
//! let contact = ground.first_contact(0.2, 1.0, 1.0, 9.81);
//! assert_eq!(contact.kind, ContactKind::Ground(0));
//! assert!(!ground.is_free(1.6, 0.1));
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod error;
mod generate;
mod terrain;

pub use error::{Error, Result};
pub use generate::{MAX_GENERATED_LENGTH, MAX_GENERATED_SECTIONS, TerrainGenerator};
pub use terrain::{Contact, ContactKind, HOLE_DEPTH, Piece, PieceSpec, Surface, Terrain, Window};
