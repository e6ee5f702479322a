//! The e2e world shared by the planner tests.

use std::sync::OnceLock;

use hop_dynamics::{Apex, Params};
use hop_graph::{GraphOptions, PreparesGraph, build};
use hop_regions::{GenerationParams, Kind, Model, Policy, generate};
use hop_terrain::{PieceSpec, Surface, Terrain};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn ground(start: f64, end: f64, height: f64) -> PieceSpec {
    PieceSpec {
        start,
        end,
        height,
        surface: Surface::Ground,
    }
}

/// The terrain of the end-to-end example (`hop-executive/examples/e2e.rs`): 960 policies.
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

/// The paper's goal on that terrain.
pub const PAPER_GOAL: Apex = Apex::new(10.6, 0.7, 0.0);

pub struct World {
    pub model: Model,
    pub policies: Vec<Policy>,
    pub graph: PreparesGraph,
}

pub fn e2e() -> &'static World {
    static WORLD: OnceLock<World> = OnceLock::new();
    WORLD.get_or_init(|| {
        let model = Model::new(Params::default(), &e2e_terrain());
        let policies = generate(&model, &GenerationParams::default())
            .unwrap()
            .policies;
        let graph = build(&model, &policies, &GraphOptions::default(), &|| {});
        World {
            model,
            policies,
            graph,
        }
    })
}

/// The paper's goal and `extra` goals drawn from the feasible goal sets of random stop policies.
pub fn goals(w: &World, extra: usize, seed: u64) -> Vec<Apex> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let stops: Vec<&Policy> = w.policies.iter().filter(|p| p.kind().is_stop()).collect();
    assert!(
        stops
            .iter()
            .all(|p| matches!(p.kind(), Kind::Fs | Kind::Bs))
    );
    let mut out = vec![PAPER_GOAL];
    while out.len() < 1 + extra {
        let p = stops[rng.random_range(0..stops.len())];
        if let Some(g) = p.sample_goal(&w.model, &mut rng, 20_000) {
            out.push(g);
        }
    }
    out
}
