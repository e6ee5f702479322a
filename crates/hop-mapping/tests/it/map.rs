//! The map update: changes only beyond the tolerance, snapping and merging, differences.

use hop_dynamics::Interval;
use hop_mapping::{Map, MapOptions, differences};
use hop_sim::Observation;
use hop_terrain::{PieceSpec, Surface, Terrain};

fn flat() -> Terrain {
    Terrain::new(&[
        PieceSpec::ground(0.0, 2.0, 0.0),
        PieceSpec::hole(2.0, 2.5, -1.0),
        PieceSpec::ground(2.5, 4.0, 0.0),
    ])
    .unwrap()
}

fn scan(pieces: Vec<PieceSpec>) -> Observation {
    let span = Interval::new(pieces[0].start, pieces[pieces.len() - 1].end);
    Observation::Scan { span, pieces }
}

#[test]
fn heights_within_tolerance_change_nothing() {
    let mut map = Map::new(
        &flat(),
        MapOptions {
            tolerance: 0.05,
            min_piece: 0.0,
        },
    )
    .unwrap();
    let before = map.clone();
    let changes = map.observe(
        &scan(vec![
            PieceSpec::ground(0.5, 2.0, 0.04),
            PieceSpec::hole(2.0, 2.5, -0.3),
            PieceSpec::ground(2.5, 3.0, -0.049),
        ]),
        |y| Interval::new(y, y),
    );
    assert!(changes.is_empty());
    assert_eq!(map.pieces(), before.pieces());
    assert_eq!(map.terrain(), before.terrain());
}

#[test]
fn a_touchdown_rewrites_its_footprint_and_a_scan_its_stretch() {
    let mut map = Map::new(&flat(), MapOptions::default()).unwrap();
    let changes = map.observe(
        &Observation::Touchdown {
            y: 0.3,
            height: -0.2,
        },
        |y| Interval::new(y - 0.05, y + 0.2),
    );
    assert_eq!(changes.len(), 1);
    assert_eq!(changes[0].span, Interval::new(0.25, 0.5));
    let p = map.pieces();
    assert_eq!(p[0], PieceSpec::ground(0.0, 0.25, 0.0));
    assert_eq!(p[1], PieceSpec::ground(0.25, 0.5, -0.2));
    assert_eq!(p[2], PieceSpec::ground(0.5, 2.0, 0.0));
    // A wall and a filled hole seen ahead; a noisy reading next to a known height snaps to it.
    let changes = map.observe(
        &scan(vec![
            PieceSpec::ground(1.0, 1.5, 0.61),
            PieceSpec::ground(1.5, 2.2, 0.01),
            PieceSpec::hole(2.2, 2.5, -1.0),
        ]),
        |y| Interval::new(y, y),
    );
    assert_eq!(changes.len(), 2, "{changes:?}");
    let p = map.pieces();
    assert_eq!(p[3], PieceSpec::ground(1.0, 1.5, 0.61));
    assert_eq!(p[4], PieceSpec::ground(1.5, 2.2, 0.0));
    assert_eq!(p[5].surface, Surface::Hole);
    assert_eq!((p[5].start, p[5].end), (2.2, 2.5));
    let d = differences(&flat(), map.terrain());
    let spans: Vec<_> = d.iter().map(|(s, _)| (s.lo, s.hi)).collect();
    assert_eq!(spans, vec![(0.25, 0.5), (1.0, 1.5), (2.0, 2.2)]);
    assert_eq!(d[1].1, 0.61);
}

#[test]
fn a_bad_tolerance_is_an_error() {
    assert!(
        Map::new(
            &flat(),
            MapOptions {
                tolerance: -1.0,
                ..MapOptions::default()
            }
        )
        .is_err()
    );
    assert!(
        Map::new(
            &flat(),
            MapOptions {
                tolerance: f64::NAN,
                ..MapOptions::default()
            }
        )
        .is_err()
    );
}

#[test]
fn a_short_rest_joins_the_correction_and_what_was_seen_is_remembered() {
    let options = MapOptions {
        tolerance: 0.05,
        min_piece: 0.25,
    };
    let mut map = Map::new(&flat(), options).unwrap();
    // Seen from y = 0.2: the 0.2 m left of the piece joins the correction; 0.3 m on the right
    // (more than min_piece) stays.
    let changes = map.observe(&scan(vec![PieceSpec::ground(0.2, 1.7, 0.3)]), |y| {
        Interval::new(y, y)
    });
    assert_eq!(changes.len(), 1);
    assert_eq!(changes[0].span, Interval::new(0.0, 1.7));
    assert_eq!(map.pieces()[0], PieceSpec::ground(0.0, 1.7, 0.3));
    assert_eq!(map.pieces()[1], PieceSpec::ground(1.7, 2.0, 0.0));
    assert!(map.is_seen(Interval::new(0.5, 1.0)));
    assert!(!map.is_seen(Interval::new(1.5, 1.8)));
    map.observe(&scan(vec![PieceSpec::ground(1.6, 2.0, 0.0)]), |y| {
        Interval::new(y, y)
    });
    assert!(map.is_seen(Interval::new(1.5, 1.8)));
    assert!(!map.is_seen(Interval::new(0.0, 0.3)));
}

/// The fig7-like terrain of the lattice tests: flat, a step, a hole, flat (3 m).
fn stepped() -> Terrain {
    Terrain::new(&[
        PieceSpec::ground(0.0, 1.0, 0.0),
        PieceSpec::ground(1.0, 1.75, 0.25),
        PieceSpec::hole(1.75, 2.0, -1.0),
        PieceSpec::ground(2.0, 3.0, 0.0),
    ])
    .unwrap()
}

/// The foothold sections of `t` (the cells of the lattice).
fn sections(t: &Terrain) -> Vec<hop_regions::Section> {
    let model = hop_regions::Model::new(hop_dynamics::Params::default(), t);
    hop_regions::sections(&model, &hop_regions::GenerationParams::default()).0
}

#[test]
fn on_the_lattice_the_prior_is_cut_into_cells_with_the_same_sections_and_heights() {
    let prior = stepped();
    let map = Map::on_lattice(&prior, &sections(&prior), MapOptions::default()).unwrap();
    // 4 + 3 cells of ground, the hole, 4 cells.
    assert_eq!(map.pieces().len(), 12);
    for y in [0.0, 0.1, 0.25, 0.99, 1.0, 1.6, 1.75, 1.9, 2.0, 2.5, 3.0] {
        assert_eq!(map.terrain().height_at(y), prior.height_at(y), "y = {y}");
    }
    let (a, b) = (sections(&prior), sections(map.terrain()));
    let geometry = |s: &hop_regions::Section| {
        (
            s.start.to_bits(),
            s.end.to_bits(),
            s.height.to_bits(),
            s.ground,
        )
    };
    assert_eq!(
        a.iter().map(geometry).collect::<Vec<_>>(),
        b.iter().map(geometry).collect::<Vec<_>>()
    );
}

#[test]
fn a_correction_cuts_only_the_cells_it_meets_and_unchanged_cells_stay_apart() {
    let prior = unknown_flat();
    // As the mapping executive sets it: a rest shorter than a section joins a neighbour.
    let options = MapOptions {
        tolerance: 1e-6,
        min_piece: 0.25,
    };
    let mut map = Map::on_lattice(&prior, &sections(&prior), options).unwrap();
    let forward = scan(vec![
        PieceSpec::ground(0.2, 0.9, 0.0),
        PieceSpec::ground(0.9, 1.2, 0.3),
    ]);
    // From y = 0.2 to 1.2: a step up at 0.9 m, seen up to 1.2, inside the cell [1.0, 1.25].
    let changes = map.observe(&forward, |y| Interval::new(y, y));
    let spans: Vec<_> = changes.iter().map(|c| (c.span.lo, c.span.hi)).collect();
    assert_eq!(spans, vec![(0.9, 1.0), (1.0, 1.2)]);
    assert!(map.is_seen(Interval::new(0.2, 1.2)));
    assert!(!map.is_seen(Interval::new(1.1, 1.3)));
    let p = map.pieces();
    // The cells [0, 0.25] and [0.25, 0.5] unchanged; the rest [0.75, 0.9] of the cell cut by
    // the step joins the cell beside it of its height, [0.5, 0.75] (the step stays at 0.9);
    // the correction; the rest [1.2, 1.25] of the frontier cell joins the next cell; beyond,
    // the cells as they were.
    assert_eq!(p[1], PieceSpec::ground(0.25, 0.5, 0.0));
    assert_eq!(p[2], PieceSpec::ground(0.5, 0.9, 0.0));
    assert_eq!(p[3], PieceSpec::ground(0.9, 1.2, 0.3));
    assert_eq!(p[4], PieceSpec::ground(1.2, 1.5, 0.0));
    assert_eq!(p[5], PieceSpec::ground(1.5, 1.75, 0.0));
    assert_eq!(p[6], PieceSpec::ground(1.75, 2.0, 0.0));
    // The step goes on to 1.6: the pieces it covers join the correction, the rest [1.6, 1.75]
    // of the cell it ends in joins the next cell.
    let changes = map.observe(
        &scan(vec![
            PieceSpec::ground(0.6, 0.9, 0.0),
            PieceSpec::ground(0.9, 1.6, 0.3),
        ]),
        |y| Interval::new(y, y),
    );
    let spans: Vec<_> = changes.iter().map(|c| (c.span.lo, c.span.hi)).collect();
    assert_eq!(spans, vec![(1.2, 1.5), (1.5, 1.6)]);
    let p = map.pieces();
    assert_eq!(p[3], PieceSpec::ground(0.9, 1.6, 0.3));
    assert_eq!(p[4], PieceSpec::ground(1.6, 2.0, 0.0));
    assert_eq!(p[5], PieceSpec::ground(2.0, 2.25, 0.0));
    // A dip to the map's end: the rest [2.9, 3.0] has no ground of its height beyond it and
    // joins the correction; the rest [2.0, 2.1] joins the piece before it.
    let changes = map.observe(&scan(vec![PieceSpec::ground(2.1, 2.9, -0.3)]), |y| {
        Interval::new(y, y)
    });
    let spans: Vec<_> = changes.iter().map(|c| (c.span.lo, c.span.hi)).collect();
    assert_eq!(
        spans,
        vec![(2.1, 2.25), (2.25, 2.5), (2.5, 2.75), (2.75, 3.0)]
    );
    assert_eq!(map.pieces()[4], PieceSpec::ground(1.6, 2.1, 0.0));
    assert_eq!(map.pieces()[5], PieceSpec::ground(2.1, 3.0, -0.3));
    // Off the lattice (`Map::new`) the first scan moves the start of the flat piece beyond it.
    let mut merged = Map::new(&prior, options).unwrap();
    merged.observe(&forward, |y| Interval::new(y, y));
    assert_eq!(merged.pieces()[2], PieceSpec::ground(1.2, 3.0, 0.0));
}

/// A flat map, as when nothing is known (3 m).
fn unknown_flat() -> Terrain {
    Terrain::new(&[PieceSpec::ground(0.0, 3.0, 0.0)]).unwrap()
}

/// A scan that sees a hole whole writes it whole. A short rest of a map piece used to join the
/// correction even inside the scan: the hole `[2.1, 2.4]` seen inside the guessed ground
/// `[0, 2.5]` came out stretched to `[2.1, 2.5]` (the 0.1 m of ground after it, which the same
/// scan saw, written over), and chains of such writes shortened or erased holes; on the
/// fig9-like courses of a mapping audit 42 runs livelocked or crashed into a hole so.
#[test]
fn a_hole_seen_whole_is_written_whole() {
    let prior = Terrain::new(&[
        PieceSpec::ground(0.0, 2.5, 0.0),
        PieceSpec::ground(2.5, 4.0, 0.3),
    ])
    .unwrap();
    let fresh = || {
        let options = MapOptions {
            tolerance: 0.01,
            min_piece: 0.25,
        };
        Map::new(&prior, options).unwrap()
    };
    let mut map = fresh();
    let changes = map.observe(
        &scan(vec![
            PieceSpec::ground(1.0, 2.1, 0.0),
            PieceSpec::hole(2.1, 2.4, -1.0),
            PieceSpec::ground(2.4, 2.5, 0.0),
            PieceSpec::ground(2.5, 3.0, 0.3),
        ]),
        |y| Interval::new(y, y),
    );
    assert_eq!(changes.len(), 1, "{changes:?}");
    let holes: Vec<_> = map
        .pieces()
        .iter()
        .filter(|p| p.surface == Surface::Hole)
        .map(|p| (p.start, p.end))
        .collect();
    assert_eq!(holes, vec![(2.1, 2.4)], "{:?}", map.pieces());
    // Outside the scan a short rest still joins the correction (no stub without a section).
    let mut map = fresh();
    map.observe(&scan(vec![PieceSpec::ground(0.1, 1.0, -0.2)]), |y| {
        Interval::new(y, y)
    });
    assert_eq!(map.pieces()[0], PieceSpec::ground(0.0, 1.0, -0.2));
}

/// With `tolerance: 0` a touchdown's felt height, the ground's to round-off, changes nothing
/// (every touchdown wrote a 1e-17 m step, a wall to the model, and the run livelocked); a real
/// difference of a micrometre still does.
#[test]
fn a_zero_tolerance_ignores_round_off() {
    let prior = Terrain::new(&[PieceSpec::ground(0.0, 2.0, 0.1)]).unwrap();
    let options = MapOptions {
        tolerance: 0.0,
        min_piece: 0.25,
    };
    let mut map = Map::new(&prior, options).unwrap();
    let felt = 0.1 + 0.4 - 0.4;
    assert_ne!(felt, 0.1);
    let touchdown = |height| Observation::Touchdown { y: 1.0, height };
    let footprint = |y: f64| Interval::new(y - 0.125, y + 0.125);
    assert!(map.observe(&touchdown(felt), footprint).is_empty());
    assert_eq!(map.pieces(), &[PieceSpec::ground(0.0, 2.0, 0.1)]);
    assert_eq!(map.observe(&touchdown(0.1 + 1e-6), footprint).len(), 1);
}

/// A scan whose end creeps less than `BOUNDARY_CREEP` past the last one's into a wrong prior
/// changes nothing (on fig9-off-m20 with a 0.5 m scan each apex's scan reached a few
/// micrometres farther, 13 map changes of 182 policies each, 32 hops instead of 12); one that
/// reaches farther still corrects the map, and so does a short piece seen at another height.
#[test]
fn a_scan_end_that_creeps_changes_nothing() {
    use hop_mapping::BOUNDARY_CREEP;
    let prior = Terrain::new(&[PieceSpec::ground(0.0, 2.0, 0.0)]).unwrap();
    let options = MapOptions {
        tolerance: 0.01,
        min_piece: 0.25,
    };
    let mut map = Map::on_lattice(&prior, &sections(&prior), options).unwrap();
    let at = |end: f64| scan(vec![PieceSpec::ground(0.2, end, -0.2)]);
    let point = |y: f64| Interval::new(y, y);
    assert!(!map.observe(&at(0.7), point).is_empty());
    let creep = 0.7 + 0.5 * BOUNDARY_CREEP;
    assert!(
        map.observe(&at(creep), point).is_empty(),
        "{:?}",
        map.pieces()
    );
    assert_eq!(map.terrain().height_at(0.7 + 0.4 * BOUNDARY_CREEP), 0.0);
    let farther = 0.7 + 2.0 * BOUNDARY_CREEP;
    let changes = map.observe(&at(farther), point);
    assert_eq!(changes.len(), 1, "{changes:?}");
    assert_eq!(map.terrain().height_at(0.7 + 1.5 * BOUNDARY_CREEP), -0.2);
    // A piece shorter than the creep at another height than both neighbours is still written.
    let bump = PieceSpec::ground(1.5, 1.5 + 0.5 * BOUNDARY_CREEP, 0.3);
    let seen = Observation::Scan {
        span: Interval::new(1.4, 1.6),
        pieces: vec![
            PieceSpec::ground(1.4, 1.5, 0.0),
            bump,
            PieceSpec::ground(bump.end, 1.6, 0.0),
        ],
    };
    assert_eq!(map.observe(&seen, point).len(), 1, "{:?}", map.pieces());
}
