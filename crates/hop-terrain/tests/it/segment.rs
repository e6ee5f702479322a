//! `segment_is_free` (the SLIP leg) against sampling, and `shifted` against the original terrain.

use hop_dynamics::{Real, Vector2};

use crate::common::{Rng, random_terrain};

/// Samples the segment densely and at every piece boundary it spans.
fn sampled_free(t: &hop_terrain::Terrain, a: Vector2, b: Vector2) -> bool {
    let mut ys: Vec<Real> = (0..=2000)
        .map(|i| a.x + (b.x - a.x) * i as Real / 2000.0)
        .collect();
    for p in t.pieces() {
        for edge in [p.start, p.end] {
            if (edge - a.x) * (edge - b.x) <= 0.0 {
                ys.push(edge);
            }
        }
    }
    ys.iter().all(|&y| {
        let z = if b.x == a.x {
            a.y.min(b.y)
        } else {
            a.y + (b.y - a.y) * (y - a.x) / (b.x - a.x)
        };
        t.is_free(y, z)
    })
}

#[test]
fn segment_is_free_matches_sampling() {
    let mut rng = Rng::new(11);
    let mut blocked = 0;
    for _ in 0..200 {
        let t = random_terrain(&mut rng);
        for _ in 0..10 {
            let a = Vector2::new(rng.range(-4.0, 10.0), rng.range(-1.0, 2.0));
            let b = a + Vector2::new(rng.range(-0.5, 0.5), rng.range(0.0, 0.6));
            let exact = t.segment_is_free(a, b);
            // Sampling can only miss a blocked sliver, never invent one.
            assert!(!exact || sampled_free(&t, a, b), "{a} {b}");
            if !exact {
                blocked += 1;
                assert!(
                    !sampled_free(&t, a, b),
                    "exact says blocked, sampling free: {a} {b}"
                );
            }
        }
    }
    assert!(blocked > 100, "too few blocked segments to test: {blocked}");
}

#[test]
fn shifted_moves_every_point() {
    let mut rng = Rng::new(5);
    for _ in 0..50 {
        let t = random_terrain(&mut rng);
        let (dy, dz) = (rng.range(-0.5, 0.5), rng.range(-0.5, 0.5));
        let s = t.shifted(dy, dz);
        for _ in 0..50 {
            let (y, z) = (rng.range(-4.0, 10.0), rng.range(-1.5, 2.0));
            assert_eq!(t.is_free(y, z), s.is_free(y + dy, z + dz), "({y}, {z})");
        }
    }
}
