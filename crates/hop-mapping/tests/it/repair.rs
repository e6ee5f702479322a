//! The repaired network equals the network built from scratch on the new map: same sections, same
//! policies, same edges with the same witnesses, over a chain of map changes.

use hop_dynamics::{Interval, Params};
use hop_graph::{Edge, GraphOptions, edges_between};
use hop_mapping::{Map, MapOptions, Network, RepairStats, repair};
use hop_regions::{GenerationParams, Model};
use hop_sim::Observation;
use hop_terrain::{PieceSpec, Terrain};

fn bits(e: &Edge) -> (usize, usize, [u64; 3], u64, u64) {
    let w = e.witness;
    (
        e.from,
        e.to,
        [w.y.to_bits(), w.z.to_bits(), w.yd.to_bits()],
        e.depth.to_bits(),
        e.height.to_bits(),
    )
}

fn assert_same(name: &str, repaired: &Network, scratch: &Network) {
    assert_eq!(
        repaired.generated.sections, scratch.generated.sections,
        "{name}: sections"
    );
    assert_eq!(
        repaired.generated.skipped, scratch.generated.skipped,
        "{name}"
    );
    let (a, b) = (&repaired.generated.policies, &scratch.generated.policies);
    assert_eq!(a.len(), b.len(), "{name}: policy count");
    for (p, q) in a.iter().zip(b) {
        assert_eq!(p, q, "{name}: policy {}", q.name());
    }
    let (a, b) = (repaired.graph.edges(), scratch.graph.edges());
    // On a mismatch, name the first differing edges (the repaired one beside the scratch one).
    if a.len() != b.len() || a.iter().zip(b).any(|(e, f)| bits(e) != bits(f)) {
        let names = |e: &Edge| {
            format!(
                "{} -> {}",
                scratch.generated.policies[e.from].name(),
                scratch.generated.policies[e.to].name()
            )
        };
        for e in b
            .iter()
            .filter(|e| !a.iter().any(|f| bits(f) == bits(e)))
            .take(8)
        {
            let old = a.iter().find(|f| f.from == e.from && f.to == e.to);
            println!("missing {} {e:?}\n   repaired has {old:?}", names(e));
        }
        for e in a
            .iter()
            .filter(|e| !b.iter().any(|f| bits(f) == bits(e)))
            .take(8)
        {
            println!("extra {} {e:?}", names(e));
        }
    }
    let missing = b
        .iter()
        .filter(|e| !a.iter().any(|f| bits(f) == bits(e)))
        .count();
    assert_eq!(
        a.len(),
        b.len(),
        "{name}: edge counts ({missing} of scratch's missing)"
    );
    for (e, f) in a.iter().zip(b) {
        assert_eq!(bits(e), bits(f), "{name}: edge");
    }
}

fn seen(start: f64, end: f64, height: f64) -> Observation {
    Observation::Scan {
        span: Interval::new(start, end),
        pieces: vec![PieceSpec::ground(start, end, height)],
    }
}

/// A 5 m terrain: flat, a step up, a hole, flat (18 sections, 432 policies).
fn small() -> Terrain {
    Terrain::new(&[
        PieceSpec::ground(0.0, 1.0, 0.0),
        PieceSpec::ground(1.0, 1.5, 0.3),
        PieceSpec::hole(1.5, 2.0, -1.0),
        PieceSpec::ground(2.0, 5.0, 0.0),
    ])
    .unwrap()
}

#[test]
fn edges_between_finds_exactly_the_edges_of_build() {
    let model = Model::new(Params::default(), &small());
    let options = GraphOptions::default();
    let net = Network::build(model, &GenerationParams::default(), &options).unwrap();
    let n = net.generated.policies.len();
    let sources: Vec<usize> = (0..n).filter(|i| i % 7 == 3).collect();
    let targets: Vec<usize> = (0..n).filter(|i| i % 3 != 1).collect();
    let found = edges_between(
        &net.model,
        &net.generated.policies,
        &sources,
        &targets,
        &options,
    );
    let expected: Vec<_> = net
        .graph
        .edges()
        .iter()
        .filter(|e| sources.contains(&e.from) && targets.contains(&e.to))
        .map(bits)
        .collect();
    assert!(!expected.is_empty());
    assert_eq!(found.iter().map(bits).collect::<Vec<_>>(), expected);
}

#[test]
fn the_repaired_graph_equals_the_graph_built_from_scratch() {
    let params = GenerationParams::default();
    let options = GraphOptions::default();
    let prior = small();
    let mut net = Network::build(Model::new(Params::default(), &prior), &params, &options).unwrap();
    let mut map = Map::new(&prior, MapOptions::default()).unwrap();
    let footprint = |y: f64| Interval::new(y - 0.125, y + 0.125);
    let changes: Vec<(&str, Observation)> = vec![
        (
            "dip felt at a touchdown",
            Observation::Touchdown {
                y: 0.375,
                height: -0.2,
            },
        ),
        ("a bump on the flat", seen(3.0, 3.25, 0.3)),
        (
            "a hole seen in the flat",
            Observation::Scan {
                span: Interval::new(4.2, 4.6),
                pieces: vec![
                    PieceSpec::ground(4.2, 4.5, 0.0),
                    PieceSpec::hole(4.5, 4.6, -1.0),
                ],
            },
        ),
        ("the hole after the step partly filled", seen(1.5, 1.8, 0.3)),
        ("the start raised", seen(0.0, 0.6, 0.3)),
    ];
    for (name, o) in &changes {
        let changed = map.observe(o, footprint);
        assert!(!changed.is_empty(), "{name}: the map did not change");
        let (repaired, stats) = repaired_as_rebuilt(name, &net, &map);
        assert!(stats.kept > 0, "{name}: nothing kept");
        net = repaired;
    }
}

/// Repairs `net` for `map`, checks the result against a construction from scratch and returns it.
fn repaired_as_rebuilt(name: &str, net: &Network, map: &Map) -> (Network, RepairStats) {
    let params = GenerationParams::default();
    let options = GraphOptions::default();
    let (repaired, stats) = repair(net, map.terrain(), &params, &options).unwrap();
    let scratch = Network::build(
        Model::new(Params::default(), map.terrain()),
        &params,
        &options,
    )
    .unwrap();
    println!(
        "{name}: {} regenerated, {} reground, {} kept; {} edges searched again, {} kept; {:?}",
        stats.regenerated,
        stats.reground,
        stats.kept,
        stats.edges_recomputed,
        stats.edges_kept,
        stats.time
    );
    assert_same(name, &repaired, &scratch);
    (repaired, stats)
}

/// `truth` seen over `span`: its pieces clipped to the span.
fn scan_of(truth: &Terrain, span: Interval) -> Observation {
    let pieces = truth
        .pieces()
        .iter()
        .filter(|p| p.end > span.lo && p.start < span.hi)
        .map(|&p| PieceSpec {
            start: p.start.max(span.lo),
            end: p.end.min(span.hi),
            ..p.into()
        })
        .collect();
    Observation::Scan { span, pieces }
}

#[test]
fn mapping_an_unknown_terrain_on_the_lattice_keeps_the_policies_beyond_the_scans() {
    // Nothing known but flat ground; scans of 1.3 m (ending between section ends) reveal the
    // small terrain from the start on. On the prior's lattice, the guessed ground beyond each
    // scan keeps its sections and policies; merged (`Map::new`), it is cut anew every time.
    let params = GenerationParams::default();
    let options = GraphOptions::default();
    let prior = Terrain::new(&[PieceSpec::ground(0.0, 5.0, 0.0)]).unwrap();
    let truth = small();
    let build =
        |t: &Terrain| Network::build(Model::new(Params::default(), t), &params, &options).unwrap();
    let first = build(&prior);
    let n = first.generated.policies.len();
    let options_map = MapOptions {
        tolerance: 0.05,
        min_piece: params.section_length,
    };
    let mut totals = Vec::new();
    for mut map in [
        Map::on_lattice(&prior, &first.generated.sections, options_map).unwrap(),
        Map::new(&prior, options_map).unwrap(),
    ] {
        let mut net = first.clone();
        let mut regenerated = Vec::new();
        for origin in [0.2, 0.65, 1.1, 1.55, 2.0] {
            let span = Interval::new(origin, origin + 1.3);
            if map
                .observe(&scan_of(&truth, span), |y| Interval::new(y, y))
                .is_empty()
            {
                continue;
            }
            let (repaired, stats) = repaired_as_rebuilt(&format!("scan from {origin}"), &net, &map);
            regenerated.push(stats.regenerated);
            net = repaired;
        }
        assert!(regenerated.len() >= 3, "{regenerated:?}");
        totals.push(regenerated);
    }
    let (lattice, merged) = (&totals[0], &totals[1]);
    println!("of {n} policies regenerated: on the lattice {lattice:?}, merged {merged:?}");
    // The first scan shows the step and the hole: much changes either way. Then only the
    // lattice keeps what lies beyond the scan.
    assert_eq!(lattice[0], merged[0]);
    assert!(
        lattice[1..].iter().all(|&r| 5 * r < n) && merged[1..].iter().all(|&r| 2 * r > n),
        "after the first scan: {lattice:?} on the lattice, {merged:?} merged, of {n}"
    );
    assert!(lattice.iter().sum::<usize>() * 2 < merged.iter().sum::<usize>());
}

#[test]
fn an_unchanged_map_keeps_everything() {
    let params = GenerationParams::default();
    let options = GraphOptions::default();
    let t = Terrain::new(&[
        PieceSpec::ground(0.0, 1.0, 0.0),
        PieceSpec::hole(1.0, 1.5, -1.0),
        PieceSpec::ground(1.5, 3.0, 0.0),
    ])
    .unwrap();
    let net = Network::build(Model::new(Params::default(), &t), &params, &options).unwrap();
    let (same, stats) = repair(&net, &t, &params, &options).unwrap();
    assert_eq!(stats.regenerated + stats.reground, 0);
    assert_eq!(stats.edges_recomputed, 0);
    assert_same("unchanged", &same, &net);
}
