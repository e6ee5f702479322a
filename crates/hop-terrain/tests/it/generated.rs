//! The seeded terrain generator: valid, reproducible, as long as asked, with the pieces it names.

use hop_terrain::{Surface, Terrain, TerrainGenerator};

fn generator(seed: u64, length: f64) -> TerrainGenerator {
    TerrainGenerator {
        seed,
        length,
        section: 0.25,
        steps: 0.2,
        holes: 0.15,
        walls: 0.1,
    }
}

#[test]
fn generated_terrains_are_valid_reproducible_and_as_long_as_asked() {
    for seed in 0..20 {
        for length in [4.0, 12.0, 100.0] {
            let g = generator(seed, length);
            let pieces = g.pieces(1.0).unwrap();
            assert_eq!(
                pieces,
                g.pieces(1.0).unwrap(),
                "seed {seed}: not reproducible"
            );
            let terrain = Terrain::new(&pieces).unwrap();
            let (start, end) = terrain.extent();
            assert_eq!(start, 1.0);
            assert!(
                (end - (1.0 + length)).abs() < 1e-9 || (length < 8.0 && end >= 1.0 + length),
                "seed {seed}, {length} m: ends at {end}"
            );
            for pair in pieces.windows(2) {
                assert_eq!(pair[0].end, pair[1].start, "seed {seed}: not contiguous");
                assert!(
                    !(pair[0].surface == Surface::Hole && pair[1].surface == Surface::Hole),
                    "seed {seed}: two holes in a row"
                );
                if pair[0].surface == Surface::Ground && pair[1].surface == Surface::Ground {
                    assert_ne!(
                        pair[0].height, pair[1].height,
                        "seed {seed}: equal neighbours"
                    );
                }
            }
            for p in &pieces {
                let sections = (p.end - p.start) / 0.25;
                assert!(
                    (sections - sections.round()).abs() < 1e-9,
                    "seed {seed}: a piece of {sections} sections"
                );
                if p.surface == Surface::Ground {
                    assert!(p.height.abs() <= 1.0, "seed {seed}: height {}", p.height);
                }
            }
            // Flat start and goal stretches at height 0.
            let (first, last) = (pieces[0], pieces[pieces.len() - 1]);
            assert!(first.surface == Surface::Ground && first.height == 0.0);
            assert!(first.end - first.start >= 2.0);
            assert!(last.surface == Surface::Ground && last.height == 0.0);
            assert!(last.end - last.start >= 2.0);
        }
    }
}

#[test]
fn the_frequencies_show_in_the_pieces() {
    let count = |g: &TerrainGenerator| {
        let pieces = g.pieces(0.0).unwrap();
        let holes = pieces.iter().filter(|p| p.surface == Surface::Hole).count();
        // Steps up of 0.3 m or more (the last, onto the goal stretch at 0, aside).
        let walls = pieces[..pieces.len() - 1]
            .windows(2)
            .filter(|w| {
                w[0].surface == Surface::Ground
                    && w[1].surface == Surface::Ground
                    && w[1].height - w[0].height >= 0.3
            })
            .count();
        (holes, walls, pieces.len())
    };
    let flat = TerrainGenerator {
        holes: 0.0,
        walls: 0.0,
        ..generator(3, 200.0)
    };
    let (holes, walls, _) = count(&flat);
    assert_eq!((holes, walls), (0, 0));
    let rough = TerrainGenerator {
        holes: 0.3,
        walls: 0.2,
        ..generator(3, 200.0)
    };
    let (holes, walls, n) = count(&rough);
    println!("{n} pieces, {holes} holes, {walls} walls");
    assert!(holes >= 10 && walls >= 10, "{holes} holes, {walls} walls");
    // Another seed, another terrain.
    assert_ne!(
        generator(1, 50.0).pieces(0.0),
        generator(2, 50.0).pieces(0.0)
    );
}

#[test]
fn bad_parameters_are_named_not_panicked_on() {
    let good = generator(0, 20.0);
    for (bad, field) in [
        (
            TerrainGenerator {
                length: 1.0,
                ..good
            },
            "length",
        ),
        (
            TerrainGenerator {
                length: f64::NAN,
                ..good
            },
            "length",
        ),
        (
            TerrainGenerator {
                length: 1e9,
                ..good
            },
            "length",
        ),
        (
            TerrainGenerator {
                section: 0.0,
                ..good
            },
            "section",
        ),
        (
            TerrainGenerator {
                steps: -0.1,
                ..good
            },
            "steps",
        ),
        (TerrainGenerator { holes: 1.5, ..good }, "holes"),
        (
            TerrainGenerator {
                holes: 0.6,
                walls: 0.6,
                ..good
            },
            "walls",
        ),
    ] {
        assert_eq!(bad.check().map(|(f, _)| f), Some(field), "{bad:?}");
        assert!(bad.pieces(0.0).is_none());
    }
    assert!(good.check().is_none());
    assert!(good.pieces(f64::INFINITY).is_none());
}
