//! The touchdown-velocity set's extreme values against brute force.

use hop_dynamics::{Interval, Vector2};
use hop_regions::TouchdownSet;
use rand::{Rng, SeedableRng};

/// Dense points of the set: a fine grid plus fine samples of every boundary curve.
fn dense_points(
    speed: Interval,
    w_min: f64,
    r_lo: f64,
    r_hi: f64,
    set: &TouchdownSet,
) -> Vec<Vector2> {
    let mut pts = Vec::new();
    let n = 400;
    for i in 0..=n {
        let vy = speed.lerp(i as f64 / n as f64);
        // Vertical line at vy: every point, then the two ends of the column exactly.
        let lo = w_min.max((r_lo * r_lo - vy * vy).max(0.0).sqrt());
        let hi = (r_hi * r_hi - vy * vy).max(0.0).sqrt();
        if lo > hi {
            continue;
        }
        for j in 0..=n {
            pts.push(Vector2::new(vy, lo + (hi - lo) * j as f64 / n as f64));
        }
    }
    pts.retain(|p| {
        set.contains(*p) || {
            // Keep boundary points that round-off pushed out by a hair.
            let q = *p;
            (q.length() - r_hi).abs() < 1e-12 || (q.length() - r_lo).abs() < 1e-12
        }
    });
    pts
}

#[test]
fn extremes_match_brute_force() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let mut checked = 0;
    for _ in 0..60 {
        let a: f64 = rng.random_range(-3.0..2.0);
        let speed = Interval::new(a, a + rng.random_range(0.05..3.0));
        let w_min = rng.random_range(0.5..3.0);
        let r_lo = rng.random_range(0.5..6.0);
        let r_hi = r_lo + rng.random_range(0.2..4.0);
        let set = TouchdownSet::new(speed, w_min, r_lo, r_hi);
        let pts = dense_points(speed, w_min, r_lo, r_hi, &set);
        assert_eq!(
            set.is_empty(),
            pts.is_empty(),
            "emptiness of {speed:?} {w_min} {r_lo} {r_hi}"
        );
        if pts.is_empty() {
            continue;
        }
        for _ in 0..20 {
            let p = Vector2::new(rng.random_range(-8.0..8.0), rng.random_range(-8.0..8.0));
            let l = Vector2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            let brute_min = pts
                .iter()
                .map(|v| (*v - p).length())
                .fold(f64::INFINITY, f64::min);
            let brute_max = pts
                .iter()
                .map(|v| (*v - p).length())
                .fold(f64::NEG_INFINITY, f64::max);
            let brute_lin = pts
                .iter()
                .map(|v| v.dot(l))
                .fold(f64::NEG_INFINITY, f64::max);
            // The grid step is below 0.02 in both coordinates.
            let tol = 0.02;
            let (min, max, lin) = (set.min_distance(p), set.max_distance(p), set.max_linear(l));
            assert!(
                min <= brute_min + 1e-9 && brute_min <= min + tol,
                "min {min} vs {brute_min}"
            );
            assert!(
                max >= brute_max - 1e-9 && brute_max >= max - tol,
                "max {max} vs {brute_max}"
            );
            assert!(
                lin >= brute_lin - 1e-9 && brute_lin >= lin - tol,
                "lin {lin} vs {brute_lin}"
            );
            checked += 1;
        }
    }
    assert!(checked > 400, "too few non-empty sets: {checked}");
}

#[test]
fn ranges_hold_every_point() {
    let set = TouchdownSet::new(Interval::new(0.0, 2.5), 1.98, 2.2, 3.7);
    let vy = set.speed_range().unwrap();
    let w = set.downward_speed_range().unwrap();
    let n = set.norm_range().unwrap();
    let pts = dense_points(Interval::new(0.0, 2.5), 1.98, 2.2, 3.7, &set);
    for p in &pts {
        assert!(vy.contains_with(p.x, 1e-12) && w.contains_with(p.y, 1e-12));
        assert!(n.contains_with(p.length(), 1e-12));
    }
    // Every range is reached.
    let reach = |f: &dyn Fn(&Vector2) -> f64, target: f64| {
        pts.iter()
            .map(|p| (f(p) - target).abs())
            .fold(f64::INFINITY, f64::min)
            < 1e-2
    };
    assert!(reach(&|p| p.y, w.lo) && reach(&|p| p.y, w.hi));
    assert!(reach(&|p| p.length(), n.lo) && reach(&|p| p.length(), n.hi));
}
