use hop_graph::GraphOptions;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let scenario = hop_scenario::load(&path, &text).unwrap();
    let mut p = hop_pipeline::prepare(scenario, &GraphOptions::default(), &|| {}).unwrap();
    let runs = p.simulate();
    for a in &runs.reactive.apexes {
        println!(
            "{:?} cmd {:?} td {:?}",
            a.state,
            a.command.map(|c| (
                c.policy.map(|i| p.generated.policies[i].name().to_string()),
                c.control
            )),
            a.touchdown
        );
    }
    let x = runs.reactive.apexes.last().unwrap().measured;
    let g = 9.81;
    for q in &p.generated.policies {
        let h = x.z - q.surface_height();
        if h > 0.0 {
            let ytd = x.y + x.yd * (2.0 * h / g).sqrt();
            if q.section().span().contains(ytd) && q.speed_in().contains(x.yd) {
                println!(
                    "lands on {} H={:.3} energy {:?} in D: {}",
                    q.name(),
                    h + x.yd * x.yd / (2.0 * g),
                    q.energy(),
                    q.domain_contains(&p.model, &x)
                );
            }
        }
    }
}
