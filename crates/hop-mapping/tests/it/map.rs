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
