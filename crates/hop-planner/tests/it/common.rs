//! The e2e world shared by the planner tests.

use std::sync::OnceLock;

use hop_dynamics::{Apex, Params};
use hop_graph::{GraphOptions, PreparesGraph, build};
use hop_regions::{GenerationParams, Kind, Model, Policy, generate};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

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
        let model = Model::new(Params::default(), &hop_fixtures::paper_terrain());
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
