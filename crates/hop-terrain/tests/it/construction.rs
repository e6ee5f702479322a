//! `Terrain::new` validation, gap filling, extent, off-map floor and `raised`.

use hop_terrain::{Error, HOLE_DEPTH, Piece, Surface, Terrain};

use crate::common::{ground, hole, showcase};

#[test]
fn rejects_empty_and_holes_only() {
    assert_eq!(Terrain::new(&[]), Err(Error::Empty));
    assert_eq!(
        Terrain::new(&[hole(0.0, 1.0, 0.0), hole(1.0, 2.0, 0.5)]),
        Err(Error::NoGround)
    );
    assert!(Terrain::new(&[hole(0.0, 1.0, 0.0), ground(1.0, 2.0, 0.5)]).is_ok());
}

#[test]
fn rejects_non_finite_values() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for (field, spec) in [
            ("start", ground(bad, 1.0, 0.0)),
            ("end", ground(0.0, bad, 0.0)),
            ("height", ground(0.0, 1.0, bad)),
        ] {
            let specs = [ground(-2.0, -1.0, 0.0), spec];
            match Terrain::new(&specs) {
                Err(Error::NonFinite {
                    index: 1,
                    field: f,
                    value,
                }) => {
                    assert_eq!(f, field);
                    assert!(value == bad || (value.is_nan() && bad.is_nan()));
                }
                other => panic!("{field} = {bad}: {other:?}"),
            }
        }
    }
}

#[test]
fn rejects_non_positive_length() {
    assert_eq!(
        Terrain::new(&[ground(1.0, 1.0, 0.0)]),
        Err(Error::NonPositiveLength {
            index: 0,
            start: 1.0,
            end: 1.0
        })
    );
    assert_eq!(
        Terrain::new(&[ground(0.0, 1.0, 0.0), ground(2.0, 1.5, 0.0)]),
        Err(Error::NonPositiveLength {
            index: 1,
            start: 2.0,
            end: 1.5
        })
    );
}

#[test]
fn rejects_unsorted_and_overlapping() {
    assert_eq!(
        Terrain::new(&[ground(0.0, 1.0, 0.0), ground(-2.0, -1.0, 0.0)]),
        Err(Error::Unsorted {
            index: 1,
            start: -2.0,
            previous_start: 0.0
        })
    );
    // Starting just before the previous start is "unsorted" too.
    assert_eq!(
        Terrain::new(&[ground(0.0, 1.0, 0.0), ground(-1e-9, 0.5, 0.0)]),
        Err(Error::Unsorted {
            index: 1,
            start: -1e-9,
            previous_start: 0.0
        })
    );
    assert_eq!(
        Terrain::new(&[ground(0.0, 2.0, 0.0), ground(1.0, 3.0, 0.0)]),
        Err(Error::Overlap {
            index: 1,
            start: 1.0,
            previous_end: 2.0
        })
    );
    // The same start as the previous piece is an overlap (not "unsorted").
    assert_eq!(
        Terrain::new(&[ground(0.0, 2.0, 0.0), ground(0.0, 3.0, 0.0)]),
        Err(Error::Overlap {
            index: 1,
            start: 0.0,
            previous_end: 2.0
        })
    );
    // Touching is fine; one ulp of overlap is not.
    assert!(Terrain::new(&[ground(0.0, 2.0, 0.0), ground(2.0, 3.0, 1.0)]).is_ok());
    assert!(matches!(
        Terrain::new(&[
            ground(0.0, 2.0, 0.0),
            ground(crate::common::next_down(2.0), 3.0, 1.0)
        ]),
        Err(Error::Overlap { index: 1, .. })
    ));
}

#[test]
fn fills_gaps_with_holes_below_the_lower_neighbour() {
    let t = Terrain::new(&[
        ground(0.0, 1.0, 0.5),
        ground(2.0, 3.0, 0.2),
        hole(3.5, 4.0, 2.0),
    ])
    .expect("valid");
    let expected = [
        Piece {
            start: 0.0,
            end: 1.0,
            height: 0.5,
            surface: Surface::Ground,
        },
        Piece {
            start: 1.0,
            end: 2.0,
            height: 0.2 - HOLE_DEPTH,
            surface: Surface::Hole,
        },
        Piece {
            start: 2.0,
            end: 3.0,
            height: 0.2,
            surface: Surface::Ground,
        },
        Piece {
            start: 3.0,
            end: 3.5,
            height: 0.2 - HOLE_DEPTH,
            surface: Surface::Hole,
        },
        Piece {
            start: 3.5,
            end: 4.0,
            height: 2.0,
            surface: Surface::Hole,
        },
    ];
    assert_eq!(t.pieces(), &expected);
    assert_eq!(t.extent(), (0.0, 4.0));
    // Off the map: HOLE_DEPTH below the lowest given piece.
    assert_eq!(t.off_map_height(), 0.2 - HOLE_DEPTH);
    assert_eq!(t.height_range(), (0.2 - HOLE_DEPTH, 2.0));
    assert_eq!(HOLE_DEPTH, 1.0);
}

#[test]
fn contiguous_pieces_are_kept_as_given() {
    let specs = [
        ground(-1.0, 0.5, 0.3),
        hole(0.5, 0.7, -0.2),
        ground(0.7, 9.0, 1.1),
    ];
    let t = Terrain::new(&specs).expect("valid");
    assert_eq!(t.pieces().len(), 3);
    for (p, s) in t.pieces().iter().zip(specs) {
        assert_eq!(
            (p.start, p.end, p.height, p.surface),
            (s.start, s.end, s.height, s.surface)
        );
    }
    assert_eq!(t.extent(), (-1.0, 9.0));
    assert_eq!(t.off_map_height(), -1.2);
    assert_eq!(t.pieces()[1].length(), 0.7 - 0.5);
    assert_eq!(t.pieces()[2].centre(), 4.85);
}

#[test]
fn showcase_layout() {
    let t = showcase();
    assert_eq!(t.pieces().len(), 12);
    assert_eq!(
        t.pieces()[5],
        Piece {
            start: 8.0,
            end: 9.0,
            height: 0.2 - 1.0,
            surface: Surface::Hole
        }
    );
    assert_eq!(t.off_map_height(), -1.5);
    assert_eq!(t.extent(), (0.0, 16.0));
}

#[test]
fn raised_shifts_every_height_only() {
    let t = showcase();
    let r = t.raised(0.4);
    assert_eq!(r.extent(), t.extent());
    assert_eq!(r.off_map_height(), t.off_map_height() + 0.4);
    assert_eq!(r.pieces().len(), t.pieces().len());
    for (a, b) in t.pieces().iter().zip(r.pieces()) {
        assert_eq!((a.start, a.end, a.surface), (b.start, b.end, b.surface));
        assert_eq!(b.height, a.height + 0.4);
    }
    for i in -200..=1800 {
        let y = i as f64 / 100.0;
        assert_eq!(r.height_at(y), t.height_at(y) + 0.4, "y = {y}");
    }
    // Raising by zero is the identity; raising back down undoes it up to round-off.
    assert_eq!(t.raised(0.0), t);
    let back = r.raised(-0.4);
    for (a, b) in t.pieces().iter().zip(back.pieces()) {
        assert!((a.height - b.height).abs() < 1e-15);
    }
}

#[test]
fn piece_index_at_takes_the_right_piece_at_a_boundary() {
    let t = showcase();
    assert_eq!(t.piece_index_at(-1e-9), None);
    assert_eq!(t.piece_index_at(0.0), Some(0));
    assert_eq!(t.piece_index_at(2.0), Some(1));
    assert_eq!(t.piece_index_at(1.999), Some(0));
    assert_eq!(t.piece_index_at(8.5), Some(5));
    assert_eq!(t.piece_index_at(15.999), Some(11));
    assert_eq!(t.piece_index_at(16.0), None);
}

/// `Terrain::joined` of a terrain cut at random points inside its pieces: the pieces of the
/// original again, and the same answer to every query, bit for bit.
#[test]
fn a_terrain_cut_into_parts_and_joined_again_answers_every_query_the_same() {
    use crate::common::{G, Rng, random_terrain};
    use hop_terrain::PieceSpec;
    let mut rng = Rng::new(7);
    for _ in 0..200 {
        let t = random_terrain(&mut rng);
        let mut cut = Vec::new();
        for &p in t.pieces() {
            let whole = PieceSpec::from(p);
            let mut start = p.start;
            for _ in 0..(rng.next_u64() % 4) {
                let at = rng.range(start, p.end);
                if at > start && at < p.end {
                    cut.push(PieceSpec {
                        start,
                        end: at,
                        ..whole
                    });
                    start = at;
                }
            }
            cut.push(PieceSpec { start, ..whole });
        }
        let parts = Terrain::new(&cut).unwrap();
        let joined = parts.joined();
        assert_eq!(joined.pieces().len(), t.joined().pieces().len());
        assert_eq!(joined.extent(), t.extent());
        let (lo, hi) = t.extent();
        for _ in 0..200 {
            let y = rng.range(lo - 0.5, hi + 0.5);
            // Boundaries too: the height there is the higher neighbour's.
            let y = if rng.chance(0.2) {
                cut[(rng.next_u64() as usize) % cut.len()].start
            } else {
                y
            };
            let z = rng.range(-1.5, 3.0);
            let yd = rng.range(-3.0, 3.0);
            let z_end = z - rng.range(0.0, 2.0);
            assert_eq!(joined.height_at(y).to_bits(), parts.height_at(y).to_bits());
            assert_eq!(joined.is_free(y, z), parts.is_free(y, z));
            assert_eq!(
                joined.arc_is_free(y, z, yd, z_end, G),
                parts.arc_is_free(y, z, yd, z_end, G),
                "arc from ({y}, {z}), yd {yd}, down to {z_end}"
            );
            let (a, b) = (
                joined.first_contact(y, z, yd, G),
                parts.first_contact(y, z, yd, G),
            );
            assert_eq!(a.point, b.point, "contact from ({y}, {z}), yd {yd}");
            let y2 = y + rng.range(0.0, 2.0);
            assert_eq!(
                joined.max_height_between(y, y2, true, false).to_bits(),
                parts.max_height_between(y, y2, true, false).to_bits()
            );
        }
    }
}
