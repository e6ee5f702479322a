//! The rasteriser: merged rectangles cover exactly the inside cells; policy cross sections.

use hop_dynamics::{Apex, Interval};
use hop_regions::Policy;
use hop_report::raster::{
    CROSS_SECTION_CELL, Grid, domain_raster, domain_union_raster, goal_raster, goal_union_raster,
    rasterize,
};

use crate::common::fixture;

fn disc(y: f64, z: f64) -> bool {
    (y - 0.3).powi(2) + (z - 0.2).powi(2) < 0.04
}

#[test]
fn rectangles_cover_exactly_the_inside_cells() {
    let grid = Grid::new(Interval::new(0.0, 0.6), Interval::new(0.0, 0.5), 30, 25).unwrap();
    let raster = rasterize(&grid, disc);
    let mut inside = 0;
    for row in 0..grid.rows {
        for column in 0..grid.columns {
            let (y, z) = grid.centre(column, row);
            let hits = raster.rects.iter().filter(|r| r.contains(y, z)).count();
            if disc(y, z) {
                inside += 1;
                assert_eq!(
                    hits, 1,
                    "inside cell ({column}, {row}) covered {hits} times"
                );
            } else {
                assert_eq!(hits, 0, "outside cell ({column}, {row}) covered");
            }
        }
    }
    assert_eq!(raster.cells, inside);
    assert!((raster.area() - inside as f64 * grid.cell_area()).abs() < 1e-12);
    // Rows merge into runs: far fewer rectangles than cells.
    assert!(
        raster.rects.len() <= grid.rows,
        "{} rects",
        raster.rects.len()
    );
    // A full grid is one rectangle.
    let full = rasterize(&grid, |_, _| true);
    assert_eq!(full.rects.len(), 1);
    assert_eq!(full.rects[0].y, grid.y_range());
    assert_eq!(full.rects[0].z, grid.z_range());
    assert!(rasterize(&grid, |_, _| false).rects.is_empty());
}

#[test]
fn grids_reject_bad_input_and_align() {
    let i = Interval::new(0.0, 1.0);
    assert!(Grid::new(Interval::new(f64::NAN, 1.0), i, 10, 10).is_none());
    assert!(Grid::new(Interval::new(1.0, 1.0), i, 10, 10).is_none());
    assert!(Grid::new(i, i, 0, 10).is_none());
    assert!(Grid::new(i, i, 100_000, 100_000).is_none());
    assert!(Grid::aligned(i, i, 0.0).is_none());
    assert!(Grid::aligned(i, i, f64::NAN).is_none());
    assert!(Grid::aligned(Interval::new(0.0, 1e9), i, 1e-3).is_none());
    let g = Grid::aligned(
        Interval::new(0.013, 0.251),
        Interval::new(-0.031, 0.4),
        0.02,
    )
    .unwrap();
    assert!((g.y0 - 0.0).abs() < 1e-12 && (g.z0 + 0.04).abs() < 1e-12);
    assert!(g.y_range().hi >= 0.251 && g.z_range().hi >= 0.4);
}

fn some_policy(kind: &str, level: usize, section: usize) -> &'static Policy {
    fixture()
        .generated
        .policies
        .iter()
        .find(|p| p.kind().name() == kind && p.level() == level && p.section().index == section)
        .unwrap()
}

#[test]
fn domain_cross_section_holds_the_points_the_policy_accepts() {
    let f = fixture();
    for (p, speed) in [
        (some_policy("ff", 1, 2), 1.0),
        (some_policy("bb", 0, 5), -0.7),
        (some_policy("fs", 0, 6), 0.0),
    ] {
        let raster = domain_raster(&f.model, p, speed, CROSS_SECTION_CELL).unwrap();
        assert!(raster.cells > 0, "{} empty at {speed}", p.name());
        let g = raster.grid;
        // Every accepted cell centre is drawn, every drawn cell centre is accepted.
        for row in 0..g.rows {
            for column in 0..g.columns {
                let (y, z) = g.centre(column, row);
                let accepted = p.domain_contains(&f.model, &Apex::new(y, z, speed));
                assert_eq!(
                    raster.contains(y, z),
                    accepted,
                    "{} at ({y}, {z})",
                    p.name()
                );
            }
        }
        // Any accepted point (not only cell centres) lies in a drawn rectangle or within one
        // cell of one (the boundary cells are decided at their centres).
        let b = p.domain_box().unwrap();
        let mut checked = 0;
        for i in 0..=40 {
            for j in 0..=40 {
                let x = Apex::new(b.y.lerp(i as f64 / 40.0), b.z.lerp(j as f64 / 40.0), speed);
                if !p.domain_contains(&f.model, &x) {
                    continue;
                }
                checked += 1;
                let near = raster
                    .rects
                    .iter()
                    .any(|r| r.y.contains_with(x.y, g.dy) && r.z.contains_with(x.z, g.dz));
                assert!(
                    near,
                    "{} accepts ({}, {}) far from every rectangle",
                    p.name(),
                    x.y,
                    x.z
                );
            }
        }
        assert!(checked > 0);
    }
    // Outside the speed range: nothing.
    assert!(domain_raster(&f.model, some_policy("ff", 1, 2), -1.0, 0.02).is_none());
}

#[test]
fn goal_cross_section_matches_goal_contains() {
    let f = fixture();
    let p = some_policy("ff", 1, 1);
    let speed = 1.2;
    let raster = goal_raster(&f.model, p, speed, 0.03).unwrap();
    assert!(raster.cells > 0);
    let g = raster.grid;
    for row in 0..g.rows {
        for column in 0..g.columns {
            let (y, z) = g.centre(column, row);
            let accepted = p.goal_contains(&f.model, &Apex::new(y, z, speed));
            assert_eq!(raster.contains(y, z), accepted);
        }
    }
}

#[test]
fn indexed_unions_match_brute_force() {
    let f = fixture();
    let policies = &f.generated.policies;
    let grid = Grid::new(Interval::new(-0.5, 3.0), Interval::new(0.4, 3.8), 70, 34).unwrap();
    for speed in [-1.5, 0.0, 0.3, 1.0] {
        let domains = domain_union_raster(&f.model, policies, &grid, speed);
        let goals = goal_union_raster(&f.model, policies, &grid, speed);
        assert!(domains.cells > 0);
        for row in 0..grid.rows {
            for column in 0..grid.columns {
                let (y, z) = grid.centre(column, row);
                let x = Apex::new(y, z, speed);
                let in_d = policies.iter().any(|p| p.domain_contains(&f.model, &x));
                let in_g = in_d && policies.iter().any(|p| p.goal_contains(&f.model, &x));
                assert_eq!(domains.contains(y, z), in_d, "D_g at ({y}, {z}, {speed})");
                assert_eq!(goals.contains(y, z), in_g, "G_g at ({y}, {z}, {speed})");
            }
        }
        assert!(goals.cells <= domains.cells);
    }
}
