//! Terrains and shared fixtures of the graph tests.

use std::sync::OnceLock;

use hop_dynamics::Params;
use hop_fixtures::ground;
use hop_fixtures::hole;
use hop_graph::{GraphOptions, PreparesGraph, build};
use hop_regions::{GenerationParams, Model, Policy, generate};
use hop_terrain::Terrain;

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
    WORLD.get_or_init(|| World::new(&hop_fixtures::paper_terrain(), Some(4)))
}

/// The small world built on four threads, shared by the tests.
pub fn small() -> &'static World {
    static WORLD: OnceLock<World> = OnceLock::new();
    WORLD.get_or_init(|| World::new(&small_terrain(), Some(4)))
}

/// A randomly generated terrain (seeded): 12 m of steps, holes and walls.
pub fn random_terrain(seed: u64) -> Terrain {
    let generator = hop_terrain::TerrainGenerator {
        seed,
        length: 12.0,
        section: 0.25,
        steps: 0.25,
        holes: 0.2,
        walls: 0.15,
    };
    Terrain::new(&generator.pieces(0.0).unwrap()).unwrap()
}

/// The generated world built on four threads, shared by the tests.
pub fn random() -> &'static World {
    static WORLD: OnceLock<World> = OnceLock::new();
    WORLD.get_or_init(|| World::new(&random_terrain(11), Some(4)))
}
