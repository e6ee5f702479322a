//! `height_at` / `is_free` around every edge (upper semicontinuous), `max_height_over` and
//! `stretch_is_free` on both sides of every edge, and a sampled cross-check on random terrains.

use hop_dynamics::Real;
use hop_terrain::Terrain;

use crate::common::{Rng, all_pieces, next_down, next_up, random_terrain, showcase};

/// `(edge, left height, right height)` for every edge of the map, the two map ends included.
fn edges(t: &Terrain) -> Vec<(Real, Real, Real)> {
    let all = all_pieces(t);
    all.windows(2).map(|w| (w[0].1, w[0].2, w[1].2)).collect()
}

#[test]
fn height_at_both_sides_and_on_each_edge() {
    let t = showcase();
    let e = edges(&t);
    assert_eq!(e.len(), 13);
    for (y, hl, hr) in e {
        for dy in [1e-6, 1e-9] {
            assert_eq!(t.height_at(y - dy), hl, "left of {y}");
            assert_eq!(t.height_at(y + dy), hr, "right of {y}");
        }
        assert_eq!(t.height_at(next_down(y)), hl, "just left of {y}");
        assert_eq!(t.height_at(next_up(y)), hr, "just right of {y}");
        assert_eq!(t.height_at(y), hl.max(hr), "on {y}: the higher neighbour");
        // Free space is z >= h: touching allowed, one ulp below not.
        let h = hl.max(hr);
        assert!(t.is_free(y, h) && !t.is_free(y, next_down(h)), "on {y}");
        assert!(t.is_free(next_down(y), hl) && !t.is_free(next_down(y), next_down(hl)));
        assert!(t.is_free(next_up(y), hr) && !t.is_free(next_up(y), next_down(hr)));
    }
    // Far away: the off-map floor.
    assert_eq!(t.height_at(-1e6), -1.5);
    assert_eq!(t.height_at(1e6), -1.5);
    assert_eq!(t.height_at(f64::NEG_INFINITY), -1.5);
    assert_eq!(t.height_at(f64::INFINITY), -1.5);
}

#[test]
fn max_height_over_both_sides_of_each_edge() {
    let t = showcase();
    for (y, hl, hr) in edges(&t) {
        for d in [1e-6, 1e-9] {
            // Closed intervals ending just before / exactly on / just after the edge.
            assert_eq!(t.max_height_over(y - d - 0.01, y - d), hl, "[.., {y}-]");
            assert_eq!(t.max_height_over(y + d, y + d + 0.01), hr, "[{y}+, ..]");
            assert_eq!(t.max_height_over(y - 0.01, y), hl.max(hr), "[.., {y}]");
            assert_eq!(t.max_height_over(y, y + 0.01), hl.max(hr), "[{y}, ..]");
            assert_eq!(t.max_height_over(y, y), hl.max(hr), "[{y}, {y}]");
            // Order of the arguments does not matter.
            assert_eq!(t.max_height_over(y, y - d), t.max_height_over(y - d, y));
            assert_eq!(t.max_height_over(next_down(y), next_down(y)), hl);
            assert_eq!(t.max_height_over(next_up(y), next_up(y)), hr);

            let h = hl.max(hr);
            assert!(
                t.stretch_is_free(y - 0.01, y, h) && !t.stretch_is_free(y - 0.01, y, next_down(h))
            );
            assert!(
                t.stretch_is_free(y - 0.01, y - d, hl)
                    && !t.stretch_is_free(y - 0.01, y - d, hl - 1e-9)
            );
            assert!(
                t.stretch_is_free(y + d, y + 0.01, hr)
                    && !t.stretch_is_free(y + d, y + 0.01, hr - 1e-9)
            );
        }
    }
    // Across the thin wall and the tall wall.
    assert_eq!(t.max_height_over(5.0, 7.0), 1.5);
    assert_eq!(t.max_height_over(6.0 + 1e-9, 6.05 - 1e-9), 1.5);
    assert_eq!(t.max_height_over(6.05 + 1e-9, 8.0 - 1e-9), 0.2);
    assert_eq!(t.max_height_over(-5.0, 20.0), 3.0);
    assert_eq!(t.max_height_over(-5.0, -1.0), -1.5);
    assert!(t.stretch_is_free(13.0 + 1e-12, 16.5, 0.0));
    assert!(!t.stretch_is_free(11.5, 12.0, 2.9));
}

/// Against dense sampling of `height_at` on random terrains and random stretches.
#[test]
fn max_height_over_matches_sampling() {
    let mut rng = Rng::new(7);
    for _ in 0..200 {
        let t = random_terrain(&mut rng);
        let (lo, hi) = t.extent();
        let a = rng.range(lo - 1.0, hi + 1.0);
        let b = a + rng.range(-3.0, 3.0);
        let (l, r) = (a.min(b), a.max(b));
        let n = 20_000;
        let mut sampled = Real::NEG_INFINITY;
        for i in 0..=n {
            sampled = sampled.max(t.height_at(l + (r - l) * i as Real / n as Real));
        }
        // A piece inside [l, r] but narrower than the sample spacing cannot exist (>= 0.05 m).
        for (s, e, _, _) in all_pieces(&t) {
            for y in [s, e] {
                if l <= y && y <= r {
                    sampled = sampled.max(t.height_at(y));
                }
            }
        }
        sampled = sampled.max(t.height_at(l)).max(t.height_at(r));
        assert_eq!(t.max_height_over(a, b), sampled, "[{l}, {r}] on {t:?}");
        let z = rng.range(-2.5, 2.5);
        assert_eq!(t.stretch_is_free(a, b, z), sampled <= z);
    }
}
