use hop_graph::GraphOptions;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let scenario = hop_scenario::load(&path, &text).unwrap();
    let p = hop_pipeline::prepare(scenario, &GraphOptions::default(), &|| {}).unwrap();
    let ps = &p.generated.policies;
    let mut out = vec![0; ps.len()];
    for e in p.graph.edges() {
        out[e.from] += 1;
    }
    let mut none_goal = vec![];
    let mut no_out = vec![];
    let mut no_inst = vec![];
    for q in ps {
        let gnodes = hop_graph::search::GoalNodes::new(&p.model, q, 24);
        if gnodes.is_empty() {
            none_goal.push(q.name().to_string());
        } else if out[q.id()] == 0 {
            no_out.push(q.name().to_string());
        } else if p.plan.instance(q.id()).is_none() {
            no_inst.push(q.name().to_string());
        }
    }
    println!(
        "empty goal velocity grid ({}): {:?}",
        none_goal.len(),
        none_goal
    );
    println!(
        "goal nodes but no out edge ({}): {:?}",
        no_out.len(),
        no_out
    );
    println!(
        "out edges but no instance ({}): {:?}",
        no_inst.len(),
        no_inst
    );
}
