//! The apex map: a fixed point of the neutral gait, the stiff-leg limit against the ball.

use hop_dynamics::{Apex, Control, Real};
use hop_slip::{SlipControl, SlipParams, hop};

use crate::common::{params, secant, slip};

#[test]
fn the_apex_map_has_a_fixed_point_for_a_neutral_gait() {
    let p = params();
    let s = slip();
    let ground = 0.0;
    let start = Apex::new(0.0, 0.9, 1.2);
    let k = s.stiffness;
    // Newton (secant) on phi for yd' = yd; with K_c = K_d and d = 0 the energy fixes z'.
    let speed_error = |phi: Real| {
        let h = hop(&p, &s, &start, &SlipControl::new(phi, k, k), ground, false).unwrap();
        h.apex.yd - start.yd
    };
    let b = secant(speed_error, 0.05, 0.2);
    let h = hop(&p, &s, &start, &SlipControl::new(b, k, k), ground, false).unwrap();
    assert!((h.apex.yd - start.yd).abs() < 1e-9, "yd {}", h.apex.yd);
    assert!((h.apex.z - start.z).abs() < 1e-9, "z {}", h.apex.z);
    assert!(h.apex.y > start.y, "the gait moves forward");
    // And it is a fixed point: the next hop from there repeats it.
    let h2 = hop(&p, &s, &h.apex, &SlipControl::new(b, k, k), ground, false).unwrap();
    assert!((h2.apex.z - h.apex.z).abs() < 1e-9 && (h2.apex.yd - h.apex.yd).abs() < 1e-9);
    assert!(((h2.apex.y - h.apex.y) - (h.apex.y - start.y)).abs() < 1e-9);
}

#[test]
fn a_very_stiff_leg_approaches_the_ball_bounce() {
    let p = params();
    let apex = Apex::new(0.0, 1.0, 1.5);
    let phi: Real = 0.15;
    let ground = 0.0;
    let z_v = ground + p.leg_length() * phi.cos();
    let ball = hop_dynamics::return_map(&p, &apex, &Control::new(1.0, phi, 0.0), z_v).unwrap();
    let mut last = Real::INFINITY;
    for k in [1e4, 1e5, 1e6, 1e7] {
        let s = SlipParams {
            stiffness: k,
            limits: hop_slip::SlipLimits {
                stiffness: hop_dynamics::Interval::new(k, k),
                ..Default::default()
            },
            ..slip()
        };
        let h = hop(&p, &s, &apex, &SlipControl::new(phi, k, k), ground, false).unwrap();
        let err = h.apex.max_abs_diff(&ball);
        // The stance lasts pi sqrt(m / K): the error falls like K^(-1/2), 3.16 per decade.
        assert!(err < last / 2.5, "error {err} at k {k} after {last}");
        last = err;
    }
    assert!(last < 1e-2, "stiff-leg error {last}");
}
