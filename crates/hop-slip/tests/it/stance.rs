//! The stance: energy, the touchdown reset, mirror symmetry, events on their guards.

use hop_dynamics::{Apex, Params, Real, Vector2};
use hop_slip::stance::{self, Polar};
use hop_slip::{SlipControl, SlipParams, StanceFailure, hop};

use crate::common::{free, params, secant, slip, velocity};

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
    secant(|phi| asymmetry(p, s, v, phi, k), 0.05, 0.3)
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

/// Stiffnesses no validated limits allow, passed straight to the library: the stance ends (as
/// stalled) after at most `MAX_STANCE_STEPS` steps instead of integrating a 1e-300 N/m spring's
/// half period in steps sized for a 1e15 N/m one (a `run` hung there before the step cap).
#[test]
fn a_stance_with_absurd_stiffnesses_ends() {
    let p = params();
    let s = slip();
    for (compression, decompression) in [(1e15, 1e-300), (1e-300, 1e15), (1e15, 1e15)] {
        let u = SlipControl::new(0.1, compression, decompression);
        let st = stance::integrate(&p, &s, &u, Vector2::ZERO, velocity(1.0, 0.8), &free, false);
        assert!(
            st.failure.is_some() || st.duration > 0.0,
            "{compression} {decompression}: {st:?}"
        );
    }
    let u = SlipControl::new(0.1, 1e15, 1e-300);
    let st = stance::integrate(&p, &s, &u, Vector2::ZERO, velocity(1.0, 0.8), &free, false);
    assert_eq!(st.failure, Some(StanceFailure::Stalled), "{st:?}");
}
