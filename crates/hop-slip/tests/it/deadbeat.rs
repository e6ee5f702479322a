//! The SLIP deadbeat on reachable goals.

use hop_dynamics::Apex;
use hop_slip::{DeadbeatOptions, SlipControl, from_ball, hop, solve};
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
