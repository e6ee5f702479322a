//! Repair against rebuild on the map changes of a mapping scenario.
//!
//! ```text
//! cargo run --release -p hop-pipeline --example repair_bench -- scenarios/fig9-off-p30.ron [ROUNDS]
//! cargo run --release -p hop-pipeline --example repair_bench -- FILE --once repair|build|none [K]
//! ```
//! The first form records, during the mapping run, the network before every map change and the map
//! after it, then times `repair` and a construction from scratch on that map alternately, `ROUNDS`
//! times each (default 5), and prints the medians and their ratio per change. The second form does
//! one repair (or one rebuild, or nothing) of change `K` (default 0) after the run, for
//! instruction counts: `valgrind --tool=callgrind` of `repair` minus that of `none`.

use std::time::{Duration, Instant};

use hop_graph::GraphOptions;
use hop_mapping::{MappingExecutive, Network, repair};
use hop_sim::{Command, Controller, Observation};
use hop_terrain::Terrain;

struct Recording {
    executive: MappingExecutive,
    changes: Vec<(Network, Terrain)>,
}

impl Controller for Recording {
    fn decide(&mut self, measured: &hop_dynamics::Apex) -> Option<Command> {
        let before = self.executive.network().clone();
        let command = self.executive.decide(measured);
        if self
            .executive
            .log()
            .last()
            .is_some_and(|h| h.map_changes > 0)
        {
            self.changes
                .push((before, self.executive.map().terrain().clone()));
        }
        command
    }

    fn observe(&mut self, observation: &Observation) {
        self.executive.observe(observation);
    }
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let file = args
        .first()
        .expect("usage: repair_bench FILE [ROUNDS | --once WHAT [K]]");
    let text = std::fs::read_to_string(file).expect("read the scenario");
    let scenario = hop_scenario::load(file, &text).expect("a valid scenario");
    let options = GraphOptions::default();
    let p = hop_pipeline::prepare(scenario, &options, &|| {}).expect("prepare");
    let s = &p.scenario;
    let mut rec = Recording {
        executive: p.mapping_executive().expect("a mapping scenario"),
        changes: Vec::new(),
    };
    let run = p
        .world(&s.actual, &s.disturbances, &s.sensing.sensor)
        .run(s.start, &mut rec);
    let generation = &s.generation;
    if args.get(1).map(String::as_str) == Some("--once") {
        let what = args.get(2).map_or("none", String::as_str);
        let k: usize = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(0);
        let (old, map) = &rec.changes[k];
        match what {
            "repair" => {
                let (net, stats) = repair(old, map, generation, &options).expect("repair");
                println!("repair: {} edges, {stats:?}", net.graph.edges().len());
            }
            "build" => {
                let net = Network::build(
                    hop_regions::Model::new(*old.model.params(), map),
                    generation,
                    &options,
                )
                .expect("build");
                println!("build: {} edges", net.graph.edges().len());
            }
            _ => println!("none"),
        }
        return;
    }
    let rounds: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(5);
    println!(
        "{}: mapping {} after {} hops, {} map changes, {rounds} rounds",
        s.name,
        run.outcome.name(),
        run.hops(),
        rec.changes.len()
    );
    let (mut repairs, mut builds) = (Vec::new(), Vec::new());
    for (k, (old, map)) in rec.changes.iter().enumerate() {
        let (mut r, mut b) = (Vec::new(), Vec::new());
        let mut stats = None;
        for _ in 0..rounds {
            let t = Instant::now();
            let (net, st) = repair(old, map, generation, &options).expect("repair");
            r.push(t.elapsed());
            stats = Some(st);
            let t = Instant::now();
            let scratch = Network::build(
                hop_regions::Model::new(*old.model.params(), map),
                generation,
                &options,
            )
            .expect("build");
            b.push(t.elapsed());
            if scratch.graph.edges() != net.graph.edges() {
                let (a, b) = (net.graph.edges(), scratch.graph.edges());
                let extra: Vec<_> = a.iter().filter(|e| !b.contains(e)).collect();
                let missing: Vec<_> = b.iter().filter(|e| !a.contains(e)).collect();
                eprintln!(
                    "change {k}: repaired graph differs: {} edges not in the rebuild, {} missing",
                    extra.len(),
                    missing.len()
                );
                for e in extra.iter().take(5) {
                    eprintln!("  extra {e:?}");
                }
                for e in missing.iter().take(5) {
                    eprintln!("  missing {e:?}");
                }
                if let Some(e) = extra.first() {
                    for id in [e.from, e.to] {
                        let q = &net.generated.policies[id];
                        let o = old.generated.policies.iter().find(|o| {
                            o.section().start == q.section().start
                                && o.kind() == q.kind()
                                && o.level() == q.level()
                        });
                        eprintln!(
                            "new {} {:?} liftoff {:?}",
                            q.name(),
                            q.section(),
                            q.liftoff_range()
                        );
                        if let Some(o) = o {
                            eprintln!(
                                "old {} {:?} liftoff {:?} same {}",
                                o.name(),
                                o.section(),
                                o.liftoff_range(),
                                o.renumbered(id, *q.section()) == *q
                            );
                        }
                    }
                }
                std::process::exit(1);
            }
        }
        let (mr, mb) = (median(r), median(b));
        let st = stats.expect("rounds >= 1");
        println!(
            "change {k}: repair {:.1} ms (searches {:.1} ms), rebuild {:.1} ms, ratio {:.3}; regenerated {} (identical {}), reground {}, pairs searched {}, edges found {} kept {}",
            1e3 * mr.as_secs_f64(),
            1e3 * st.search_time.as_secs_f64(),
            1e3 * mb.as_secs_f64(),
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
    if !repairs.is_empty() {
        let max = *repairs.iter().max().expect("non-empty");
        let (mr, mb) = (median(repairs), median(builds));
        println!(
            "median repair {:.1} ms, max {:.1} ms, median rebuild {:.1} ms: median ratio {:.3}",
            1e3 * mr.as_secs_f64(),
            1e3 * max.as_secs_f64(),
            1e3 * mb.as_secs_f64(),
            mr.as_secs_f64() / mb.as_secs_f64()
        );
    }
}
