use hop_graph::GraphOptions;
use hop_planner::PlannerOptions;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let scenario = hop_scenario::load(&path, &text).unwrap();
    let mut p = hop_pipeline::prepare(scenario, &GraphOptions::default(), &|| {}).unwrap();
    for (sw, hw) in [
        (0.5, 0.0),
        (4.0, 0.0),
        (8.0, 0.0),
        (8.0, 0.5),
        (16.0, 0.0),
        (16.0, 1.0),
        (32.0, 0.0),
    ] {
        let o = PlannerOptions {
            step_cost: 1.0,
            safety_weight: sw,
            height_weight: hw,
        };
        p.plan = hop_planner::plan(
            &p.model,
            &p.generated.policies,
            &p.graph,
            &p.scenario.goal,
            &o,
        )
        .unwrap();
        let runs = p.study(1, 40);
        let ok = runs
            .iter()
            .filter(|r| r.reactive.outcome.is_success())
            .count();
        let hops: usize = runs.iter().map(|r| r.reactive.hops()).sum();
        let ideal = p.ideal_run();
        let fails: Vec<String> = runs
            .iter()
            .filter(|r| !r.reactive.outcome.is_success())
            .take(3)
            .map(|r| {
                format!(
                    "{}@{:.2},{:.2},{:.2}",
                    r.reactive.outcome.name(),
                    r.reactive.final_apex().unwrap().measured.y,
                    r.reactive.final_apex().unwrap().measured.z,
                    r.reactive.final_apex().unwrap().measured.yd
                )
            })
            .collect();
        println!(
            "sw {sw} hw {hw}: reactive {ok}/40, ideal hops {}, mean hops {:.1}; {:?}",
            ideal.hops(),
            hops as f64 / 40.0,
            fails
        );
    }
}
