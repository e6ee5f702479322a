//! `arc_is_free` and `first_contact` against brute force on random terrains and random arcs.
//!
//! The brute force samples the parabola `(y0 + yd t, z0 - g t^2 / 2)` at `N = 10^5` evenly spaced
//! times and asks `is_free` at each sample. It also samples the times where the arc crosses a
//! piece boundary (with `y` set exactly to the boundary): over the interior of a flat piece the arc
//! is monotone, so between consecutive samples its clearance is smallest at the later one, and with
//! the boundaries sampled the sampled clearance is the exact one — a missed sliver of non-free arc
//! (grazing a corner) is impossible. The first contact is then located by bisection on `is_free`
//! between the last free and the first non-free sample.

use hop_dynamics::Real;
use hop_terrain::{ContactKind, Surface, Terrain};

use crate::common::{G, Rng, all_pieces, random_terrain};

const N: usize = 100_000;

/// Random terrains per test (8 arcs each); `HOP_BRUTE_TERRAINS` raises it for a longer soak.
fn terrains() -> usize {
    std::env::var("HOP_BRUTE_TERRAINS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(30)
}

/// Sample times on `[0, t_end]` (evenly spaced) plus boundary crossings, sorted, as
/// `(t, y, z)`.
fn samples(t: &Terrain, y0: Real, z0: Real, yd: Real, t_end: Real) -> Vec<(Real, Real, Real)> {
    let mut out: Vec<(Real, Real, Real)> = (0..=N)
        .map(|i| {
            let s = t_end * i as Real / N as Real;
            (s, y0 + yd * s, z0 - 0.5 * G * s * s)
        })
        .collect();
    if yd != 0.0 {
        for (_, end, _, _) in all_pieces(t) {
            if end.is_finite() {
                let s = (end - y0) / yd;
                if s > 0.0 && s < t_end {
                    out.push((s, end, z0 - 0.5 * G * s * s));
                }
            }
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Smallest clearance `z - h(y)` over the arc from the apex down to `z_end`.
fn brute_clearance(t: &Terrain, y0: Real, z0: Real, yd: Real, z_end: Real) -> Real {
    let t_end = (2.0 * (z0 - z_end) / G).sqrt();
    samples(t, y0, z0, yd, t_end)
        .iter()
        .map(|&(_, y, z)| z - t.height_at(y))
        .fold(Real::INFINITY, Real::min)
}

/// The first point where the descent leaves free space: `(t, y, z)`, `None` if the apex is not
/// free. The descent is sampled down to below the off-map floor (the lowest surface).
fn brute_first_contact(t: &Terrain, y0: Real, z0: Real, yd: Real) -> Option<(Real, Real, Real)> {
    if !t.is_free(y0, z0) {
        return None;
    }
    let t_max = (2.0 * (z0 - t.off_map_height()) / G).sqrt() * 1.01 + 1e-3;
    let s = samples(t, y0, z0, yd, t_max);
    let i = s
        .iter()
        .position(|&(_, y, z)| !t.is_free(y, z))
        .expect("the descent ends below everything");
    assert!(i > 0);
    let at = |s: Real| (y0 + yd * s, z0 - 0.5 * G * s * s);
    let (mut lo, mut hi) = (s[i - 1].0, s[i].0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let (y, z) = at(mid);
        if t.is_free(y, z) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let (y, z) = at(hi);
    Some((hi, y, z))
}

/// What the brute force says was hit: probe the arc slightly after the contact time.
fn brute_kind(t: &Terrain, y0: Real, yd: Real, tc: Real, zc: Real) -> ContactKind {
    let probe = y0 + yd * (tc + 1e-7);
    let (h, index) = match t.piece_index_at(probe) {
        Some(j) => (t.pieces()[j].height, Some(j)),
        None => (t.off_map_height(), None),
    };
    if (zc - h).abs() <= 1e-7 {
        match index {
            None => ContactKind::OffMap,
            Some(j) => match t.pieces()[j].surface {
                Surface::Ground => ContactKind::Ground(j),
                Surface::Hole => ContactKind::Hole(j),
            },
        }
    } else {
        assert!(zc < h, "contact above the surface it is on");
        match index {
            None => ContactKind::OffMap,
            Some(j) => ContactKind::Wall(j),
        }
    }
}

fn random_speed(rng: &mut Rng) -> Real {
    let u = rng.unit();
    if u < 0.1 {
        0.0
    } else if u < 0.2 {
        rng.range(1e-4, 1e-2) * if rng.chance(0.5) { 1.0 } else { -1.0 }
    } else {
        rng.range(-3.0, 3.0)
    }
}

#[test]
fn arc_is_free_matches_brute_force() {
    let mut rng = Rng::new(2024);
    let (mut free, mut blocked, mut ambiguous) = (0, 0, 0);
    for _ in 0..terrains() {
        let t = random_terrain(&mut rng);
        let (lo, hi) = t.extent();
        for _ in 0..8 {
            let y0 = rng.range(lo - 1.5, hi + 1.5);
            let z0 = t.height_at(y0) + rng.range(0.0, 4.0);
            let yd = random_speed(&mut rng);
            let z_end = rng.range(t.off_map_height() - 0.3, z0);
            let clearance = brute_clearance(&t, y0, z0, yd, z_end);
            let exact = t.arc_is_free(y0, z0, yd, z_end, G);
            let ctx = format!(
                "apex ({y0}, {z0}), yd {yd}, z_end {z_end}, clearance {clearance:e} on {t:?}"
            );
            if clearance > 1e-9 {
                free += 1;
                assert!(exact, "free with margin but arc_is_free = false: {ctx}");
            } else if clearance < -1e-9 {
                blocked += 1;
                assert!(!exact, "blocked but arc_is_free = true: {ctx}");
            } else {
                ambiguous += 1;
            }
        }
    }
    assert!(
        free > 40 && blocked > 40 && ambiguous * 50 < free + blocked,
        "{free} free, {blocked} blocked, {ambiguous} ambiguous"
    );
}

#[test]
fn first_contact_matches_brute_force() {
    let mut rng = Rng::new(99);
    let mut inside = 0;
    for _ in 0..terrains() {
        let t = random_terrain(&mut rng);
        let (lo, hi) = t.extent();
        for _ in 0..8 {
            let y0 = rng.range(lo - 1.5, hi + 1.5);
            let z0 = t.height_at(y0)
                + if rng.chance(0.05) {
                    -0.1
                } else {
                    rng.range(0.0, 4.0)
                };
            let yd = random_speed(&mut rng);
            let c = t.first_contact(y0, z0, yd, G);
            let ctx = format!("apex ({y0}, {z0}), yd {yd}: {c:?} on {t:?}");
            let Some((tc, y, z)) = brute_first_contact(&t, y0, z0, yd) else {
                inside += 1;
                assert_eq!(c.kind, ContactKind::Inside, "{ctx}");
                assert_eq!((c.point.x, c.point.y), (y0, z0), "{ctx}");
                continue;
            };
            assert!((c.point.x - y).abs() <= 1e-9, "y: brute {y}, {ctx}");
            assert!((c.point.y - z).abs() <= 1e-9, "z: brute {z}, {ctx}");
            assert_eq!(c.kind, brute_kind(&t, y0, yd, tc, z), "{ctx}");
            // Consistency of the two queries: free down to a level iff the contact is not above it.
            for dz in [1e-6, -1e-6] {
                let level = z + dz;
                if level <= z0 {
                    assert_eq!(
                        t.arc_is_free(y0, z0, yd, level, G),
                        dz > 0.0,
                        "level {level}, {ctx}"
                    );
                }
            }
        }
    }
    assert!(
        inside > 0 && inside * 5 < terrains() * 8,
        "{inside} apexes inside"
    );
}
