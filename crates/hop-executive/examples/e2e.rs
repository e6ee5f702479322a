use hop_dynamics::{Apex, Params};
use hop_executive::Executive;
use hop_graph::*;
use hop_planner::*;
use hop_regions::*;
use hop_sim::*;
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
    let actual9 = Terrain::new(&[
        g(0.0, 1.0, 0.2),
        g(1.0, 1.75, 0.0),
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
    let params = Params::default();
    let model = Model::new(params, &terrain);
    let generated = generate(&model, &GenerationParams::default()).unwrap();
    let t = Instant::now();
    let graph = build(
        &model,
        &generated.policies,
        &GraphOptions::default(),
        &|| {},
    );
    println!("graph {:?} {:?}", t.elapsed(), graph.stats());
    let goal = Apex::new(10.6, 0.7, 0.0);
    let t = Instant::now();
    let plan = plan(
        &model,
        &generated.policies,
        &graph,
        &goal,
        &PlannerOptions::default(),
    )
    .unwrap();
    println!("plan {:?}: {} instances", t.elapsed(), plan.len());
    let start = Apex::new(0.2, 1.2, 0.0);
    let config = SimConfig {
        goal,
        max_hops: 60,
        ..Default::default()
    };
    for (name, actual, wind) in [
        ("fig7", &terrain, 0.0),
        ("fig8", &terrain, 0.05),
        ("fig9", &actual9, 0.0),
    ] {
        let mut ideal_exec = Executive::new(&model, &generated.policies, &plan);
        let ideal = simulate(
            &params,
            &terrain,
            start,
            &mut ideal_exec,
            &Disturbances::default(),
            &config,
        );
        let dist = Disturbances {
            wind: Wind {
                constant: wind,
                ..Default::default()
            },
            ..Default::default()
        };
        let mut exec = Executive::new(&model, &generated.policies, &plan);
        let run = simulate(&params, actual, start, &mut exec, &dist, &config);
        let controls: Vec<_> = ideal.apexes.iter().filter_map(|a| a.applied).collect();
        let mut replay = ReplayController::new(controls);
        let open = simulate(&params, actual, start, &mut replay, &dist, &config);
        let names: Vec<_> = run
            .apexes
            .iter()
            .filter_map(|a| a.command.and_then(|c| c.policy))
            .map(|i| generated.policies[i].name().to_string())
            .collect();
        println!(
            "{name}: ideal {} ({} hops) reactive {} ({} hops) open {} ({} hops, end {:?})",
            ideal.outcome,
            ideal.apexes.len(),
            run.outcome,
            run.apexes.len(),
            open.outcome,
            open.apexes.len(),
            open.apexes.last().map(|a| a.state)
        );
        println!("   {}", names.join(" "));
    }
}
