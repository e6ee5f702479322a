//! model.md "Flight (ballistic)": fall time, touchdown position and velocity, apex after liftoff,
//! checked against the numerical integrator of `common` and against the defining equations.

use hop_dynamics::flight::{
    Liftoff, apex_after, fall_time, impact_speed, position_after_apex, touchdown,
};
use hop_dynamics::map::{liftoff_for, liftoff_position, liftoff_velocity};
use hop_dynamics::{Apex, Params, Vector2};
use proptest::prelude::*;

use crate::common::{assert_close, params_g, sim_fall, sim_rise};

proptest! {
    /// `t_d = sqrt(2 (z - z_v) / g)`: the defining equation `z - g t^2 / 2 = z_v` holds, and the
    /// simulated fall takes the same time; `y_td = y + yd t_d`, `v = (yd, -w)`, `w = g t_d`.
    #[test]
    fn fall_time_and_touchdown_match_simulation(
        g in 1.0..25.0f64,
        y in -5.0..15.0f64,
        z_v in -2.0..5.0f64,
        drop in 0.0..4.0f64,
        yd in -3.0..3.0f64,
    ) {
        let p = params_g(g);
        let z = z_v + drop;
        let t_d = fall_time(&p, z, z_v).expect("apex above the surface");
        prop_assert!(t_d >= 0.0);
        assert_close(z - 0.5 * g * t_d * t_d, z_v, 1e-12, "z(t_d) = z_v");

        let (t_sim, s) = sim_fall(y, z, yd, z_v, g);
        assert_close(t_d, t_sim, 1e-10, "fall time vs simulation");

        let w = impact_speed(&p, z, z_v).expect("apex above the surface");
        assert_close(w, g * t_d, 1e-12, "w = g t_d");
        assert_close(w * w, 2.0 * g * drop, 1e-10, "w^2 = 2 g (z - z_v)");
        assert_close(w, -s.vz, 1e-9, "w vs simulated vertical speed");

        let td = touchdown(&p, &Apex::new(y, z, yd), z_v).expect("apex above the surface");
        assert_close(td.y, y + yd * t_d, 1e-12, "y_td = y + yd t_d");
        assert_close(td.y, s.y, 1e-9, "y_td vs simulation");
        prop_assert_eq!(td.z, z_v);
        assert_close(td.velocity.x, yd, 0.0, "vy = yd");
        assert_close(td.velocity.y, -w, 1e-12, "vz = -w");
        assert_close(td.velocity.y, s.vz, 1e-9, "vz vs simulation");
    }

    /// Below the surface there is no fall.
    #[test]
    fn no_fall_from_below(g in 1.0..25.0f64, z_v in -2.0..5.0f64, below in 1e-9..4.0f64) {
        let p = params_g(g);
        prop_assert!(fall_time(&p, z_v - below, z_v).is_none());
        prop_assert!(impact_speed(&p, z_v - below, z_v).is_none());
        prop_assert!(touchdown(&p, &Apex::new(0.0, z_v - below, 1.0), z_v).is_none());
    }

    /// From liftoff `(y_lo, z_v)` with `(vy', s)`: apex `y = y_lo + vy' s / g`,
    /// `z = z_v + s^2 / (2 g)`, `yd = vy'` (simulated rise to `vz = 0`).
    #[test]
    fn apex_after_liftoff_matches_simulation(
        g in 1.0..25.0f64,
        y_lo in -5.0..15.0f64,
        z_v in -2.0..5.0f64,
        vy in -3.0..3.0f64,
        s in 0.01..9.0f64,
    ) {
        let p = params_g(g);
        let a = apex_after(&p, &Liftoff { y: y_lo, z: z_v, velocity: Vector2::new(vy, s) })
            .expect("upward liftoff");
        let (_, sim) = sim_rise(y_lo, z_v, vy, s, g);
        assert_close(a.y, y_lo + vy * s / g, 1e-12, "y formula");
        assert_close(a.z, z_v + s * s / (2.0 * g), 1e-12, "z formula");
        assert_close(a.yd, vy, 0.0, "yd formula");
        assert_close(a.y, sim.y, 1e-9, "y vs simulation");
        assert_close(a.z, sim.z, 1e-9, "z vs simulation");
        assert_close(a.yd, sim.vy, 1e-12, "yd vs simulation");
    }

    /// The inverse of the ascent: the liftoff computed for a goal apex rises to that apex.
    #[test]
    fn liftoff_for_goal_rises_to_goal(
        g in 1.0..25.0f64,
        yg in -5.0..15.0f64,
        z_v in -2.0..5.0f64,
        dz in 0.05..4.0f64,
        ydg in -3.0..3.0f64,
    ) {
        let p = params_g(g);
        let goal = Apex::new(yg, z_v + dz, ydg);
        let lo = liftoff_for(&p, &goal, z_v).expect("goal above the surface");
        let v = liftoff_velocity(&p, &goal, z_v).expect("goal above the surface");
        prop_assert_eq!(lo.velocity, v);
        prop_assert_eq!(lo.y, liftoff_position(&p, &goal, v));
        prop_assert_eq!(lo.z, z_v);
        let (_, sim) = sim_rise(lo.y, z_v, v.x, v.y, g);
        assert_close(sim.y, yg, 1e-9, "apex y");
        assert_close(sim.z, goal.z, 1e-9, "apex z");
        assert_close(sim.vy, ydg, 1e-12, "apex yd");
    }

    /// `position_after_apex` is the simulated arc, before and after the apex.
    #[test]
    fn position_after_apex_matches_simulation(
        g in 1.0..25.0f64,
        y in -5.0..15.0f64,
        z in -2.0..5.0f64,
        yd in -3.0..3.0f64,
        t in 0.0..1.5f64,
    ) {
        let p = params_g(g);
        let apex = Apex::new(y, z, yd);
        let after = position_after_apex(&p, &apex, t);
        let (_, s) = sim_fall(y, z, yd, z - 0.5 * g * t * t, g);
        assert_close(after.x, s.y, 1e-9, "y(t)");
        assert_close(after.y, s.z, 1e-9, "z(t)");
        // Before the apex (negative time) the arc is the mirror image.
        let before = position_after_apex(&p, &apex, -t);
        assert_close(before.x, 2.0 * y - after.x, 1e-12, "mirror y");
        assert_close(before.y, after.y, 1e-12, "mirror z");
    }
}

#[test]
fn touchdown_from_the_surface_itself_is_immediate() {
    let p = Params::default();
    assert_eq!(fall_time(&p, 1.5, 1.5), Some(0.0));
    let td = touchdown(&p, &Apex::new(2.0, 1.5, -1.0), 1.5).expect("on the surface");
    assert_eq!((td.y, td.velocity), (2.0, Vector2::new(-1.0, 0.0)));
}

#[test]
fn no_apex_without_upward_liftoff() {
    let p = Params::default();
    for s in [0.0, -0.0, -1e-12, -3.0, f64::NAN] {
        let lo = Liftoff {
            y: 0.0,
            z: 0.4,
            velocity: Vector2::new(1.0, s),
        };
        assert!(apex_after(&p, &lo).is_none(), "vz' = {s}");
    }
    assert!(
        liftoff_velocity(&p, &Apex::new(0.0, 0.4, 1.0), 0.4).is_none(),
        "goal on the surface"
    );
    assert!(
        liftoff_for(&p, &Apex::new(0.0, 0.3, 1.0), 0.4).is_none(),
        "goal below the surface"
    );
}
