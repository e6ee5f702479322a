//! The box of ball controls inside the SLIP's joint reach (`joint_reach`): its ball steps, from
//! states and with controls drawn inside it (not only the corners and grid it was checked on),
//! are goals the SLIP deadbeat reaches; the ball's own limits are not.

use hop_dynamics::{Apex, Control, ControlBounds, Interval};
use hop_slip::{
    DeadbeatOptions, StepEnvelope, from_ball, joint_reach, joint_reach_unchecked, solve,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::{params, slip};

/// Of `n` random ball steps from the envelope's states with controls in `bounds` whose goal is
/// in the envelope: (steps, reached by the SLIP to 1e-6).
fn reached(envelope: &StepEnvelope, bounds: &ControlBounds, n: usize, seed: u64) -> (usize, usize) {
    let (params, slip) = (params(), slip());
    let g = params.gravity();
    let z_v = params.leg_length();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut steps, mut ok) = (0, 0);
    let mut draws = 0;
    while steps < n && draws < 2000 * n {
        draws += 1;
        let v = envelope.incoming.lerp(rng.random());
        let h = envelope.energy.lerp(rng.random()) - v * v / (2.0 * g);
        if !envelope.height.contains(h) {
            continue;
        }
        let x = Apex::new(0.0, z_v + h, v);
        let u = Control::new(
            bounds.k.lerp(rng.random()),
            bounds.theta.lerp(rng.random()),
            bounds.dy.lerp(rng.random()),
        );
        let Some(goal) = hop_dynamics::return_map(&params, &x, &u, z_v) else {
            continue;
        };
        if !envelope.holds_goal(&params, &goal) {
            continue;
        }
        steps += 1;
        let start = from_ball(&params, &slip, &x, &u);
        let sol = solve(
            &params,
            &slip,
            &x,
            &goal,
            0.0,
            &start,
            &DeadbeatOptions::default(),
        );
        if sol.residual <= 1e-6 {
            ok += 1;
        }
    }
    (steps, ok)
}

/// The share of 60 random ball steps with controls in `bounds` (seed 11, as [`reached`]) that
/// the SLIP reaches, at least 40 of them with a goal in the envelope.
fn reached_share(envelope: &StepEnvelope, bounds: &ControlBounds) -> f64 {
    let (steps, ok) = reached(envelope, bounds, 60, 11);
    assert!(
        steps >= 40,
        "only {steps} steps with a goal in the envelope"
    );
    ok as f64 / steps as f64
}

#[test]
fn the_joint_reach_box_holds_steps_it_was_not_checked_on() {
    let envelope = StepEnvelope {
        height: Interval::new(0.05, 3.5),
        energy: Interval::new(0.2, 0.7),
        incoming: Interval::new(1.0, 1.25),
        outgoing: Interval::new(1.0, 1.25),
    };
    let ball = ControlBounds {
        k: Interval::new(0.5, 2.0),
        theta: Interval::new(-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2),
        dy: Interval::new(-0.5, 0.5),
    };
    let reach = joint_reach(&params(), &slip(), &envelope, &ball, 1e-8).expect("a box");
    assert!(reach.checked >= 9, "checked {}", reach.checked);
    // The SLIP hops' own spread is not inside the joint reach here: the check shrank it.
    assert!(reach.scale < 1.0, "scale {}", reach.scale);
    let b = reach.bounds;
    assert!(
        b.dy.hi > b.dy.lo && b.k.hi > b.k.lo,
        "a box with width: {b:?}"
    );
    let share = reached_share(&envelope, &b);
    assert!(
        share >= 0.95,
        "the SLIP reached {share} of the goals of the box {b:?}"
    );
    // Without the check, the SLIP hops' 10-90 % spread itself: the same test fails on it.
    let unchecked =
        joint_reach_unchecked(&params(), &slip(), &envelope, &ball, 1.0).expect("a box");
    assert_eq!((unchecked.checked, unchecked.scale), (0, 1.0));
    let u = unchecked.bounds;
    for (inner, outer) in [(b.k, u.k), (b.theta, u.theta), (b.dy, u.dy)] {
        assert!(
            outer.lo <= inner.lo && inner.hi <= outer.hi,
            "{inner:?} not in {outer:?}"
        );
    }
    let share = reached_share(&envelope, &u);
    assert!(
        share < 0.95,
        "the SLIP reached {share} of the goals of the unchecked box {u:?}: no check needed here"
    );
    // The ball's own limits over the same envelope: most of their goals are out of reach.
    let share = reached_share(&envelope, &ball);
    assert!(
        share < 0.5,
        "the SLIP reached {share} of the goals of the ball's limits"
    );
}

#[test]
fn no_box_without_slip_hops_into_the_envelope() {
    // Goals faster than any state the energy level allows: no SLIP hop lands there.
    let envelope = StepEnvelope {
        height: Interval::new(0.05, 3.5),
        energy: Interval::new(0.05, 0.1),
        incoming: Interval::new(0.0, 0.25),
        outgoing: Interval::new(2.0, 2.5),
    };
    let ball = ControlBounds {
        k: Interval::new(0.5, 2.0),
        theta: Interval::new(-1.5, 1.5),
        dy: Interval::new(-0.5, 0.5),
    };
    assert_eq!(
        joint_reach(&params(), &slip(), &envelope, &ball, 1e-8),
        None
    );
}
