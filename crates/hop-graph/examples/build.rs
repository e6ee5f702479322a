use hop_dynamics::Params;
use hop_graph::*;
use hop_regions::*;
use hop_terrain::{PieceSpec, Surface, Terrain};
use std::time::Instant;

fn main() {
    let g = |s, e, h| PieceSpec {
        start: s,
        end: e,
        height: h,
        surface: Surface::Ground,
    };
    let terrain = Terrain::new(&[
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
    .unwrap();
    let model = Model::new(Params::default(), &terrain);
    let generated = generate(&model, &GenerationParams::default()).unwrap();
    println!("{} policies", generated.policies.len());
    for (c, f) in [(16, 8), (24, 12), (24, 16)] {
        let t = Instant::now();
        let o = GraphOptions {
            grid: search::SearchGrid {
                nodes: c,
                refine: 5,
                pair: f,
            },
            threads: None,
        };
        let graph = build(&model, &generated.policies, &o, &|| {});
        println!("coarse {c} fine {f}: {:?} {:?}", t.elapsed(), graph.stats());
    }
    let t = Instant::now();
    let graph = build(
        &model,
        &generated.policies,
        &GraphOptions::default(),
        &|| {},
    );
    println!("built in {:?}: {:?}", t.elapsed(), graph.stats());
    let exact = generated
        .policies
        .iter()
        .filter(|p| p.goal_is_exact())
        .count();
    println!("exact goal sets: {exact}");
    let mut outdeg = vec![0; generated.policies.len()];
    for e in graph.edges() {
        outdeg[e.from] += 1;
    }
    let zero = outdeg.iter().filter(|&&d| d == 0).count();
    println!(
        "policies with no out-edges: {zero}; mean depth {}",
        graph.edges().iter().map(|e| e.depth).sum::<f64>() / graph.edges().len() as f64
    );
}
