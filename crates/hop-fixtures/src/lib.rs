//! Fixtures for tests and benchmarks: the rough terrain of `scenarios/fig7.ron` (40 sections of
//! 0.25 m, 960 policies) with the paper's start and goal, and piece constructors.
//!
//! Only dev-dependencies use this crate; a test that `scenarios/fig7.ron` holds the same terrain
//! lives in `hop-pipeline`.
//!
//! ```
//! let terrain = hop_fixtures::paper_terrain();
//! assert_eq!(terrain.pieces().len(), 12);
//! assert_eq!(terrain.extent(), (0.0, 11.5));
//! ```

use hop_dynamics::Apex;
use hop_terrain::{PieceSpec, Terrain};

/// A ground piece `[start, end]` at `height`.
pub fn ground(start: f64, end: f64, height: f64) -> PieceSpec {
    PieceSpec::ground(start, end, height)
}

/// A hole `[start, end]` with its floor at `floor`.
pub fn hole(start: f64, end: f64, floor: f64) -> PieceSpec {
    PieceSpec::hole(start, end, floor)
}

/// The pieces of the paper-like terrain (`scenarios/fig7.ron`): 11.5 m, three holes, two walls.
pub fn paper_pieces() -> Vec<PieceSpec> {
    vec![
        ground(0.0, 1.75, 0.0),
        ground(1.75, 2.5, 0.25),
        hole(2.5, 3.0, -1.0),
        ground(3.0, 4.5, 0.1),
        ground(4.5, 5.0, -0.2),
        ground(5.0, 5.75, 0.45),
        ground(5.75, 6.5, 0.2),
        hole(6.5, 7.0, -1.0),
        ground(7.0, 8.5, 0.0),
        ground(8.5, 9.0, 0.6),
        hole(9.0, 9.5, -1.0),
        ground(9.5, 11.5, 0.0),
    ]
}

/// The paper-like terrain (`scenarios/fig7.ron`).
pub fn paper_terrain() -> Terrain {
    match Terrain::new(&paper_pieces()) {
        Ok(t) => t,
        Err(e) => unreachable!("the fixture terrain is valid: {e}"),
    }
}

/// The paper's start apex, `(0.2, 1.2, 0)`.
pub const PAPER_START: Apex = Apex::new(0.2, 1.2, 0.0);

/// The paper's goal apex, `(10.6, 0.7, 0)`.
pub const PAPER_GOAL: Apex = Apex::new(10.6, 0.7, 0.0);
