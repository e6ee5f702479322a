//! Terrains and shared fixtures of the graph tests.

use std::sync::OnceLock;

use hop_dynamics::Params;
use hop_graph::{GraphOptions, PreparesGraph, build};
use hop_regions::{GenerationParams, Model, Policy, generate};
use hop_terrain::{PieceSpec, Surface, Terrain};

pub fn ground(start: f64, end: f64, height: f64) -> PieceSpec {
    PieceSpec {
        start,
        end,
        height,
        surface: Surface::Ground,
    }
}

pub fn hole(start: f64, end: f64, floor: f64) -> PieceSpec {
    PieceSpec {
        start,
        end,
        height: floor,
        surface: Surface::Hole,
    }
}

/// The terrain of the end-to-end example (`hop-executive/examples/e2e.rs`): 40 sections, 960
/// policies, two gaps.
pub fn e2e_terrain() -> Terrain {
    let g = ground;
    Terrain::new(&[
        g(0.0, 1.75, 0.0),
        g(1.75, 2.5, 0.25),
        g(3.0, 4.5, 0.1),
        g(4.5, 5.0, -0.2),
        g(5.0, 5.75, 0.45),
        g(5.75, 6.5, 0.2),
        g(7.0, 8.5, 0.0),
        g(8.5, 9.0, 0.6),
        g(9.5, 11.5, 0.0),
    ])
    .unwrap()
}

/// A small terrain: a step up, a hole, flat ground (10 sections, 240 policies).
pub fn small_terrain() -> Terrain {
    Terrain::new(&[
        ground(0.0, 1.0, 0.0),
        ground(1.0, 1.5, 0.3),
        hole(1.5, 2.0, -1.0),
        ground(2.0, 3.0, 0.0),
    ])
    .unwrap()
}

/// A terrain, its model, its policies and the graph built over them with `threads`.
pub struct World {
    pub model: Model,
    pub policies: Vec<Policy>,
    pub graph: PreparesGraph,
}

impl World {
    pub fn new(terrain: &Terrain, threads: Option<usize>) -> Self {
        let model = Model::new(Params::default(), terrain);
        let policies = generate(&model, &GenerationParams::default())
            .unwrap()
            .policies;
        let graph = build(
            &model,
            &policies,
            &GraphOptions {
                threads,
                ..Default::default()
            },
            &|| {},
        );
        Self {
            model,
            policies,
            graph,
        }
    }
}

/// The e2e world built on four threads, shared by the tests.
pub fn e2e() -> &'static World {
    static WORLD: OnceLock<World> = OnceLock::new();
    WORLD.get_or_init(|| World::new(&e2e_terrain(), Some(4)))
}

/// The small world built on four threads, shared by the tests.
pub fn small() -> &'static World {
    static WORLD: OnceLock<World> = OnceLock::new();
    WORLD.get_or_init(|| World::new(&small_terrain(), Some(4)))
}
