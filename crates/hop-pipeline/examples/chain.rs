use hop_graph::GraphOptions;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let scenario = hop_scenario::load(&path, &text).unwrap();
    let p = hop_pipeline::prepare(scenario, &GraphOptions::default(), &|| {}).unwrap();
    let ps = &p.generated.policies;
    let start = p.scenario.start;
    // all policies containing start, sorted by priority
    let mut c: Vec<_> = ps
        .iter()
        .filter(|q| q.domain_contains(&p.model, &start))
        .filter_map(|q| p.plan.instance(q.id()).map(|i| (i.priority, q.id())))
        .collect();
    c.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (pr, id) in c.iter().take(8) {
        println!("start in {} P={pr:.3}", ps[*id].name());
    }
    let mut id = c[0].1;
    loop {
        let i = p.plan.instance(id).unwrap();
        let e = p
            .graph
            .edges()
            .iter()
            .find(|e| e.from == id && Some(e.to) == i.prepares);
        println!(
            "{:12} P={:.3} goal=({:.3},{:.3},{:.3}) depth={:?} h={:?} out-edges={}",
            ps[id].name(),
            i.priority,
            i.goal.y,
            i.goal.z,
            i.goal.yd,
            e.map(|e| e.depth),
            e.map(|e| e.height),
            p.graph.edges().iter().filter(|e| e.from == id).count()
        );
        match i.prepares {
            Some(n) => id = n,
            None => break,
        }
    }
}
