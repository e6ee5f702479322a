//! Repair against rebuild on the map changes of a mapping scenario.
//!
//! ```text
//! cargo run --release -p hop-pipeline --example repair_bench -- scenarios/fig9-off-p30.ron [ROUNDS]
//! cargo run --release -p hop-pipeline --example repair_bench -- FILE --once repair|build|none [K]
//! ```
//! The first form records, during the mapping run, the network before every map change and the map
//! after it, then times `repair` and a construction from scratch on that map alternately, `ROUNDS`
//! times each (default 5), and prints the medians and their ratio per change
//! ([`hop_pipeline::time_repair`]; `cargo xtask bench --repair` tabulates the same over several
//! files and both envelopes). The second form does one repair (or one rebuild, or nothing) of
//! change `K` (default 0) after the run, for instruction counts: `valgrind --tool=callgrind` of
//! `repair` minus that of `none`.

use std::time::Duration;

use hop_mapping::{Network, repair};
use hop_pipeline::{Prepared, median, time_repair};

fn ms(d: Duration) -> f64 {
    1e3 * d.as_secs_f64()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let file = args
        .first()
        .expect("usage: repair_bench FILE [ROUNDS | --once WHAT [K]]");
    let text = std::fs::read_to_string(file).expect("read the scenario");
    let scenario = hop_scenario::load(file, &text).expect("a valid scenario");
    let p = Prepared::new(scenario).expect("prepare");
    let (run, changes) = p.map_changes().expect("a mapping scenario");
    let generation = &p.scenario.generation;
    if args.get(1).map(String::as_str) == Some("--once") {
        let what = args.get(2).map_or("none", String::as_str);
        let k: usize = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(0);
        let change = &changes[k];
        match what {
            "repair" => {
                let (net, stats) =
                    repair(&change.before, &change.map, generation, &p.graph_options)
                        .expect("repair");
                println!("repair: {} edges, {stats:?}", net.graph.edges().len());
            }
            "build" => {
                let model = hop_regions::Model::new(*change.before.model.params(), &change.map);
                let net = Network::build(model, generation, &p.graph_options).expect("build");
                println!("build: {} edges", net.graph.edges().len());
            }
            _ => println!("none"),
        }
        return;
    }
    let rounds: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(5);
    println!(
        "{}: mapping {} after {} hops, {} map changes, {rounds} rounds",
        p.scenario.name,
        run.outcome.name(),
        run.hops(),
        changes.len()
    );
    let (mut repairs, mut builds) = (Vec::new(), Vec::new());
    for (k, change) in changes.iter().enumerate() {
        let timing = time_repair(&p, change, rounds).expect("repair and rebuild");
        if !timing.equal {
            eprintln!("change {k}: the repaired graph differs from the rebuild");
            std::process::exit(1);
        }
        let (mr, mb) = (timing.repair_median(), timing.rebuild_median());
        let st = timing.stats;
        println!(
            "change {k}: repair {:.1} ms (searches {:.1} ms), rebuild {:.1} ms, ratio {:.3}; regenerated {} (identical {}), reground {}, pairs searched {}, edges found {} kept {}",
            ms(mr),
            ms(st.search_time),
            ms(mb),
            mr.as_secs_f64() / mb.as_secs_f64(),
            st.regenerated,
            st.identical,
            st.reground,
            st.pairs_searched,
            st.edges_recomputed,
            st.edges_kept
        );
        repairs.push(mr);
        builds.push(mb);
    }
    if let Some(&max) = repairs.iter().max() {
        let (mr, mb) = (median(&repairs), median(&builds));
        println!(
            "median repair {:.1} ms, max {:.1} ms, median rebuild {:.1} ms: median ratio {:.3}",
            ms(mr),
            ms(max),
            ms(mb),
            mr.as_secs_f64() / mb.as_secs_f64()
        );
    }
}
