//! Checks of the SLIP dynamics that can fail: energy, mirror symmetry, a fixed point of the apex
//! map, events on their guards, the stiff-leg limit against the ball, and the deadbeat.

use hop_dynamics::{Apex, Control, Params, Real, Vector2};
use hop_slip::stance::{self, Polar};
use hop_slip::{DeadbeatOptions, SlipControl, SlipParams, StanceFailure, from_ball, hop, solve};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn params() -> Params {
    Params::default()
}

fn slip() -> SlipParams {
    SlipParams::default()
}

fn free(_: Vector2, _: Vector2) -> bool {
    true
}

/// Touchdown velocity after falling from `height` above the touchdown height at speed `yd`.
fn velocity(yd: Real, height: Real) -> Vector2 {
    Vector2::new(yd, -(2.0 * 9.81 * height).sqrt())
}

#[test]
fn energy_is_conserved_without_damping_and_with_equal_stiffness() {
    let p = params();
    let s = slip();
    for (yd, height, phi, k) in [
        (1.5, 0.8, 0.2, 4000.0),
        (0.0, 0.3, 0.0, 2000.0),
        (2.5, 2.5, 0.35, 16000.0),
        (-1.0, 1.2, -0.15, 6000.0),
    ] {
        let u = SlipControl::new(phi, k, k);
        let v = velocity(yd, height);
        let st = stance::integrate(&p, &s, &u, Vector2::ZERO, v, &free, false);
        assert_eq!(st.failure, None);
        let e0 = st.touchdown.energy(&p, k);
        // Continuity of the touchdown reset: the polar kinetic energy is the Cartesian one.
        let cartesian = 0.5 * v.length_squared() + 9.81 * 0.4 * phi.cos();
        assert!(
            (e0 - cartesian).abs() <= 1e-12 * cartesian,
            "{e0} vs {cartesian}"
        );
        for state in [st.max_compression.unwrap(), st.end] {
            let e = state.energy(&p, k);
            let rel = (e - e0).abs() / e0;
            assert!(
                rel <= 1e-9,
                "relative energy error {rel:e} (yd {yd}, phi {phi}, k {k})"
            );
        }
    }
}

#[test]
fn touchdown_reset_is_continuous() {
    let v = Vector2::new(1.3, -2.7);
    let phi = 0.31;
    let polar = Polar::at_touchdown(0.4, phi, v);
    assert!((polar.body_velocity() - v).length() < 1e-14);
    let offset = polar.body_offset();
    assert!((offset - Vector2::new(-0.4 * phi.sin(), 0.4 * phi.cos())).length() < 1e-15);
}

/// Liftoff angle plus touchdown angle: zero for a symmetric stance.
fn asymmetry(p: &Params, s: &SlipParams, v: Vector2, phi: Real, k: Real) -> Real {
    let u = SlipControl::new(phi, k, k);
    let st = stance::integrate(p, s, &u, Vector2::ZERO, v, &free, false);
    st.end.theta + phi
}

/// The neutral angle for touchdown velocity `v` by the secant method.
fn neutral_angle(p: &Params, s: &SlipParams, v: Vector2, k: Real) -> Real {
    let (mut a, mut b) = (0.05, 0.3);
    let (mut fa, mut fb) = (asymmetry(p, s, v, a, k), asymmetry(p, s, v, b, k));
    for _ in 0..50 {
        if fb.abs() < 1e-14 {
            break;
        }
        let c = b - fb * (b - a) / (fb - fa);
        (a, fa) = (b, fb);
        b = c;
        fb = asymmetry(p, s, v, b, k);
    }
    b
}

#[test]
fn a_symmetric_touchdown_gives_a_mirror_symmetric_stance() {
    let p = params();
    let s = slip();
    for (yd, height, k) in [(1.5, 0.8, 4000.0), (2.5, 2.0, 2500.0), (0.8, 0.4, 9000.0)] {
        let v = velocity(yd, height);
        let phi = neutral_angle(&p, &s, v, k);
        let u = SlipControl::new(phi, k, k);
        let st = stance::integrate(&p, &s, &u, Vector2::ZERO, v, &free, false);
        assert!(
            (st.end.theta + phi).abs() < 1e-9,
            "liftoff angle {} vs {}",
            st.end.theta,
            -phi
        );
        let v_lo = st.end_velocity();
        assert!((v_lo.x - v.x).abs() < 1e-9, "vy {} vs {}", v_lo.x, v.x);
        assert!((v_lo.y + v.y).abs() < 1e-9, "vz {} vs {}", v_lo.y, -v.y);
        // Maximum compression half way, under the foot.
        let mc = st.max_compression.unwrap();
        assert!(
            mc.theta.abs() < 1e-6,
            "angle at max compression {}",
            mc.theta
        );
        assert!((st.compression_time.unwrap() - st.duration / 2.0).abs() < 1e-6);
    }
}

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
    let (mut a, mut b) = (0.05, 0.2);
    let (mut fa, mut fb) = (speed_error(a), speed_error(b));
    for _ in 0..50 {
        if fb.abs() < 1e-14 {
            break;
        }
        let c = b - fb * (b - a) / (fb - fa);
        (a, fa) = (b, fb);
        b = c;
        fb = speed_error(b);
    }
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
fn events_land_on_their_guards() {
    let p = params();
    let s = slip();
    let l0 = p.leg_length();
    // Touchdown: the foot at the ground height.
    let apex = Apex::new(0.3, 1.1, 1.4);
    let u = SlipControl::new(0.25, 3000.0, 5000.0);
    let h = hop(&p, &s, &apex, &u, 0.2, false).unwrap();
    let foot_z = h.touchdown.body.y - l0 * u.touchdown_angle.cos();
    assert!((foot_z - 0.2).abs() < 1e-9 && (h.touchdown.foot.y - 0.2).abs() < 1e-15);
    // Maximum compression: r' = 0; liftoff: zero leg force.
    let mc = h.stance.max_compression.unwrap();
    assert!(mc.r_dot.abs() < 1e-9, "r' at max compression {}", mc.r_dot);
    let force = h.stance.end_force(&p, &s, &u);
    assert!(force.abs() < 1e-9, "leg force at liftoff {force}");
    // With damping the leg lifts off short of l0, force zero, never pulling.
    let damped = SlipParams { damping: 4.0, ..s };
    let hd = hop(&p, &damped, &apex, &u, 0.2, false).unwrap();
    let force = hd.stance.end_force(&p, &damped, &u);
    assert!(force.abs() < 1e-9, "damped liftoff force {force}");
    assert!(
        hd.stance.end.r < l0 - 1e-6,
        "damped liftoff at r {}",
        hd.stance.end.r
    );
    // Bottoming out: a soft leg at a high drop.
    let soft = SlipControl::new(0.0, 200.0, 200.0);
    let v = velocity(0.0, 3.0);
    let st = stance::integrate(&p, &s, &soft, Vector2::ZERO, v, &free, false);
    assert_eq!(st.failure, Some(StanceFailure::BottomedOut));
    assert!(
        (st.end.r - s.min_leg_fraction * l0).abs() < 1e-9,
        "r {}",
        st.end.r
    );
    // Falling over: slow and steep.
    let steep = SlipControl::new(1.0, 1000.0, 1000.0);
    let st = stance::integrate(
        &p,
        &s,
        &steep,
        Vector2::ZERO,
        Vector2::new(1.0, -3.0),
        &free,
        false,
    );
    assert_eq!(st.failure, Some(StanceFailure::FellOver), "{st:?}");
    assert!(
        st.end.theta.cos().abs() < 1e-9,
        "cos theta {}",
        st.end.theta.cos()
    );
    // A terrain guard: a wall 11 cm behind the foot that the body reaches while sweeping back.
    let wall = -0.11;
    let guard = move |_foot: Vector2, body: Vector2| body.x >= wall;
    let back = SlipControl::new(0.2, 4000.0, 4000.0);
    let st = stance::integrate(
        &p,
        &s,
        &back,
        Vector2::ZERO,
        Vector2::new(-1.0, -2.0),
        &guard,
        false,
    );
    assert_eq!(st.failure, Some(StanceFailure::Blocked));
    let body = st.end_body();
    assert!(
        (body.x - wall).abs() < 1e-9,
        "body at {} vs wall {wall}",
        body.x
    );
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
fn bad_parameters_name_their_field() {
    let p = params();
    let field = |s: SlipParams| match s.validate(&p) {
        Err(hop_slip::Error::InvalidParameter { field, .. })
        | Err(hop_slip::Error::InvalidRange { field, .. }) => field,
        Ok(()) => "ok",
    };
    assert_eq!(field(slip()), "ok");
    assert_eq!(
        field(SlipParams {
            stiffness: -1.0,
            ..slip()
        }),
        "stiffness"
    );
    assert_eq!(
        field(SlipParams {
            stiffness: 1e5,
            ..slip()
        }),
        "limits.stiffness"
    );
    assert_eq!(
        field(SlipParams {
            damping: Real::NAN,
            ..slip()
        }),
        "damping"
    );
    // Damping ratio 0.5: restitution 0.16, far beyond what a stiffness ratio of 8 makes up.
    assert_eq!(
        field(SlipParams {
            damping: 63.0,
            ..slip()
        }),
        "damping"
    );
    let mut no_neutral = slip();
    no_neutral.limits.touchdown_angle = hop_dynamics::Interval::new(0.1, 0.5);
    assert_eq!(field(no_neutral), "limits.touchdown_angle");
}
