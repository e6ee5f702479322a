//! The SLIP deadbeat on reachable goals.

use hop_dynamics::Apex;
use hop_slip::{DeadbeatOptions, SlipControl, from_ball, hop, solve, solve_restarted, start_grid};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::{params, slip};

#[test]
fn the_deadbeat_recovers_reachable_goals() {
    let p = params();
    let s = slip();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let options = DeadbeatOptions::default();
    let mut solved = 0;
    let total = 40;
    for _ in 0..total {
        let apex = Apex::new(0.0, rng.random_range(0.8..2.5), rng.random_range(0.0..2.5));
        let truth = SlipControl::new(
            rng.random_range(0.0..0.4),
            rng.random_range(3000.0..6000.0),
            rng.random_range(3000.0..6000.0),
        );
        let Ok(h) = hop(&p, &s, &apex, &truth, 0.0, false) else {
            continue;
        };
        let ball = hop_dynamics::deadbeat(&p, &apex, &h.apex, 0.4).unwrap();
        let start = from_ball(&p, &s, &apex, &ball);
        let sol = solve(&p, &s, &apex, &h.apex, 0.0, &start, &options);
        assert!(s.contains(&sol.control));
        if sol.residual <= 1e-9 {
            solved += 1;
        }
    }
    assert!(solved >= total * 9 / 10, "solved {solved} of {total}");
}

#[test]
fn restarts_over_the_limits_recover_goals_a_bad_start_misses() {
    let p = params();
    let s = slip();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let options = DeadbeatOptions::default();
    let grid = start_grid(&s, 7, 3);
    assert_eq!(grid.len(), 63);
    assert!(grid.iter().all(|u| s.contains(u)));
    let a = s.limits.touchdown_angle;
    assert!(grid.iter().any(|u| u.touchdown_angle == a.lo));
    assert!(grid.iter().any(|u| u.touchdown_angle == a.hi));
    // Backwards, on the wrong bound of every control: far from any forward goal.
    let bad = SlipControl::new(a.lo, s.limits.stiffness.hi, s.limits.stiffness.lo);
    let starts: Vec<SlipControl> = std::iter::once(bad).chain(grid).collect();
    let (mut single, mut restarted, mut total) = (0, 0, 0);
    while total < 30 {
        let apex = Apex::new(0.0, rng.random_range(0.8..2.5), rng.random_range(0.5..2.5));
        let truth = SlipControl::new(
            rng.random_range(0.1..0.4),
            rng.random_range(3000.0..6000.0),
            rng.random_range(3000.0..6000.0),
        );
        let Ok(h) = hop(&p, &s, &apex, &truth, 0.0, false) else {
            continue;
        };
        total += 1;
        let one = solve(&p, &s, &apex, &h.apex, 0.0, &bad, &options);
        let best = solve_restarted(&p, &s, &apex, &h.apex, 0.0, &starts, &options);
        assert!(best.residual <= one.residual, "{best:?} worse than {one:?}");
        assert!(best.evaluations >= one.evaluations);
        assert!(s.contains(&best.control));
        let either = one.or_better(best);
        assert_eq!(either.residual, one.residual.min(best.residual));
        assert_eq!(either.evaluations, one.evaluations + best.evaluations);
        let none = solve_restarted(&p, &s, &apex, &h.apex, 0.0, &[], &options);
        assert!(none.apex.is_none() && none.residual.is_infinite() && none.evaluations == 0);
        single += usize::from(one.residual <= 1e-9);
        restarted += usize::from(best.residual <= 1e-9);
    }
    eprintln!("single {single}, restarted {restarted} of {total}");
    assert!(
        restarted >= total * 9 / 10,
        "restarted {restarted} of {total}"
    );
    assert!(single < restarted, "single {single}, restarted {restarted}");
}
