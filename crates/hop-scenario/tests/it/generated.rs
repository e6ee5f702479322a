//! `terrain_generator`: a seeded terrain appended to the given pieces.

use hop_terrain::{Surface, TerrainGenerator};

use crate::{load_with, problems, root};

#[test]
fn the_generator_appends_its_terrain_to_the_given_pieces() {
    let s = load_with(&[(
        "terrain_generator",
        "(seed: 4, length: 20.0, steps: 0.2, holes: 0.2, walls: 0.1)",
    )]);
    let (_, end) = s.actual.extent();
    assert!((end - 24.0).abs() < 1e-9, "ends at {end}");
    // The three written pieces first, then exactly the generator's pieces from y = 4.
    let generated = TerrainGenerator {
        seed: 4,
        length: 20.0,
        section: 0.25,
        steps: 0.2,
        holes: 0.2,
        walls: 0.1,
    }
    .pieces(4.0)
    .unwrap();
    let pieces = s.actual.pieces();
    let tail = &pieces[pieces.len() - generated.len()..];
    for (p, g) in tail.iter().zip(&generated) {
        assert_eq!((p.start, p.end, p.surface), (g.start, g.end, g.surface));
        if g.surface == Surface::Ground {
            assert_eq!(p.height, g.height);
        }
    }
    assert_eq!(
        s.sensed, s.actual,
        "the sensed terrain defaults to the actual one"
    );
}

#[test]
fn a_generated_terrain_alone_is_a_scenario() {
    let s = load_with(&[
        ("terrain", "[]"),
        ("terrain_generator", "(seed: 1, length: 10.0)"),
        ("goal", "(y: 9.0, z: 0.7, yd: 0.0)"),
    ]);
    assert_eq!(s.actual.extent(), (0.0, 10.0));
    assert!(s.ground_sections() > 20);
}

#[test]
fn bad_generator_parameters_name_their_field() {
    let m = problems(&[("terrain_generator", "(seed: 1, length: 1.0)")]);
    assert!(
        m.contains("terrain_generator.length = 1.0: must be at least 4 m"),
        "{m}"
    );
    let m = problems(&[("terrain_generator", "(holes: 0.7, walls: 0.7)")]);
    assert!(m.contains("terrain_generator.walls = 0.7"), "{m}");
    let m = problems(&[("terrain_generator", "(steps: 2.0)")]);
    assert!(m.contains("terrain_generator.steps = 2.0"), "{m}");
    // Went out of memory generating 10^302 sections.
    let m = problems(&[(
        "terrain_generator",
        "(seed: 1, length: 100.0, section: 1e-300)",
    )]);
    assert!(
        m.contains("terrain_generator.section = 1e-300: must be at least length / 1,000,000"),
        "{m}"
    );
}

#[test]
fn the_long_scenarios_load_with_their_sizes() {
    for (file, sections) in [("long-100m.ron", 350..420), ("long-1km.ron", 3500..4200)] {
        let path = root().join("scenarios").join(file);
        let s = hop_scenario::load(file, &std::fs::read_to_string(path).unwrap()).unwrap();
        let n = s.ground_sections();
        assert!(sections.contains(&n), "{file}: {n} sections");
        let (_, end) = s.actual.extent();
        assert!(s.goal.y > end - 2.0, "{file}: goal at the far end");
    }
}
