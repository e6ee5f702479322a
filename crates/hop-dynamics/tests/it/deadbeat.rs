//! The apex return map and the deadbeat controller (model.md "Deadbeat controller").
//!
//! Existence and uniqueness. For touchdown velocity `v` (`vz <= 0`) and liftoff velocity `v'`
//! (`vz' > 0`), `v' = v - (1+k)(v.n)n` forces `n` parallel to `d = v' - v`, which fixes `theta`
//! modulo `pi` (and `theta`, `theta + pi` give the same map, see `stance.rs`); since `d_z > 0`,
//! taking `theta` in `(-pi/2, pi/2)` makes `n = d/|d|` and `theta = atan2(-d_y, d_z)` unique. Then
//! `k = -(v'.n)/(v.n) = (|v'|^2 - v.v') / (|v|^2 - v.v')`. The denominator `D = |v|^2 - v.v' =
//! -(v.d)` is positive exactly when `1 + k > 0`; when `D <= 0` the only solution has `k < -1` (or
//! none, `D = 0`), which is not a bounce, and the crate returns `None`. `D <= 0` does happen inside
//! the ranges of the brief (slow drops, fast goal speed): see `deadbeat_needs_positive_denominator`.
//! When `D > 0` but `|v'|^2 < v.v'`, the solution has `-1 < k < 0`; the crate returns it (any
//! allowed set `U` with `k_lo > 0` rejects it).

use hop_dynamics::map::bounce_for;
use hop_dynamics::{Apex, Control, Real, Vector2, deadbeat, return_map};
use proptest::prelude::*;

use crate::common::{assert_close, bounce, params_g, sim_hop};

const G: Real = 9.81;

/// The model's closed forms, written out from model.md (not calling the crate).
fn model_deadbeat(apex: &Apex, goal: &Apex, z_v: Real, g: Real) -> (Real, Real, Real, Real) {
    let w = (2.0 * g * (apex.z - z_v)).sqrt();
    let s = (2.0 * g * (goal.z - z_v)).sqrt();
    let t_d = (2.0 * (apex.z - z_v) / g).sqrt();
    let y_td = apex.y + apex.yd * t_d;
    let th = (-(goal.yd - apex.yd)).atan2(s + w);
    let v = Vector2::new(apex.yd, -w);
    let vp = Vector2::new(goal.yd, s);
    let denom = v.length_squared() - v.dot(vp);
    let k = (vp.length_squared() - v.dot(vp)) / denom;
    let dy = (goal.y - goal.yd * s / g) - y_td;
    (k, th, dy, denom)
}

proptest! {
    /// `return_map(X, deadbeat(X, X_g)) == X_g` to 1e-9 in every coordinate, and the simulated hop
    /// with that control reaches `X_g` too. `deadbeat` is `None` exactly when `D <= 0`.
    #[test]
    fn return_map_of_deadbeat_is_the_goal(
        y in -5.0..15.0f64,
        dz in 0.05..4.0f64,
        yd in -3.0..3.0f64,
        yg in -5.0..15.0f64,
        dzg in 0.05..4.0f64,
        ydg in -3.0..3.0f64,
        z_v in -2.0..5.0f64,
    ) {
        let p = params_g(G);
        let apex = Apex::new(y, z_v + dz, yd);
        let goal = Apex::new(yg, z_v + dzg, ydg);
        let (_, _, _, denom) = model_deadbeat(&apex, &goal, z_v, G);
        // Stay off the boundary D = 0 where k blows up (round-off decides there).
        prop_assume!(denom.abs() > 1e-6);
        let Some(u) = deadbeat(&p, &apex, &goal, z_v) else {
            prop_assert!(denom < 0.0, "deadbeat refused although D = {denom} > 0");
            return Ok(());
        };
        prop_assert!(denom > 0.0, "deadbeat answered although D = {denom} <= 0");
        prop_assert!(u.is_finite());
        prop_assert!(u.theta.abs() < std::f64::consts::FRAC_PI_2);
        prop_assert!(u.k > -1.0);
        let next = return_map(&p, &apex, &u, z_v).expect("deadbeat control lifts off");
        prop_assert!(next.max_abs_diff(&goal) <= 1e-9, "reached {next:?}, goal {goal:?}");
        let (sy, sz, syd) = sim_hop((apex.y, apex.z, apex.yd), z_v, G, (u.k, u.theta, u.dy))
            .expect("simulated hop lifts off");
        prop_assert!((sy - goal.y).abs() <= 1e-9, "simulated y {sy} vs {}", goal.y);
        prop_assert!((sz - goal.z).abs() <= 1e-9, "simulated z {sz} vs {}", goal.z);
        prop_assert!((syd - goal.yd).abs() <= 1e-9, "simulated yd {syd} vs {}", goal.yd);
    }

    /// `deadbeat(X, return_map(X, u)) == u` to 1e-9 for `k` in [0.3, 3], `theta` in [-1.4, 1.4],
    /// `dy` in [-1, 1], wherever the return map exists (`vz' > 0`; where it does not,
    /// `return_map` must say so). The liftoff speed `s` is recovered from the apex height as
    /// `sqrt(2 g (z' - z_v))`, which loses accuracy like `eps |z| / s`: the 1e-9 comparison is made
    /// for `s >= 0.01` m/s.
    #[test]
    fn deadbeat_of_return_map_is_the_control(
        g in prop_oneof![Just(G), 2.0..20.0f64],
        y in -5.0..15.0f64,
        dz in 0.05..4.0f64,
        yd in -3.0..3.0f64,
        z_v in -2.0..5.0f64,
        k in 0.3..3.0f64,
        theta in -1.4..1.4f64,
        dy in -1.0..1.0f64,
    ) {
        let p = params_g(g);
        let apex = Apex::new(y, z_v + dz, yd);
        let u = Control::new(k, theta, dy);
        let v = Vector2::new(yd, -(2.0 * g * dz).sqrt());
        let vp = bounce(v, k, theta);
        let Some(next) = return_map(&p, &apex, &u, z_v) else {
            prop_assert!(vp.y <= 1e-12, "no apex although vz' = {}", vp.y);
            return Ok(());
        };
        prop_assert!(vp.y > -1e-12, "apex although vz' = {}", vp.y);
        prop_assume!(vp.y >= 0.01);
        let back = deadbeat(&p, &apex, &next, z_v).expect("the goal was reached, so it exists");
        assert_close(back.k, k, 1e-9, "k");
        assert_close(back.theta, theta, 1e-9, "theta");
        assert_close(back.dy, dy, 1e-9, "dy");
    }

    /// Outside `(-pi/2, pi/2)` the same liftoff is produced by `theta -+ pi`, which is what the
    /// deadbeat returns.
    #[test]
    fn deadbeat_returns_the_angle_modulo_pi(
        y in -5.0..15.0f64,
        dz in 0.05..4.0f64,
        yd in -3.0..3.0f64,
        k in 0.3..3.0f64,
        theta in -1.4..1.4f64,
        dy in -1.0..1.0f64,
    ) {
        let p = params_g(G);
        let apex = Apex::new(y, 0.4 + dz, yd);
        let flipped = theta + if theta > 0.0 { -std::f64::consts::PI } else { std::f64::consts::PI };
        let Some(next) = return_map(&p, &apex, &Control::new(k, flipped, dy), 0.4) else {
            return Ok(());
        };
        prop_assume!(next.z - 0.4 >= 1e-4);
        let back = deadbeat(&p, &apex, &next, 0.4).expect("reached");
        assert_close(back.theta, theta, 1e-9, "theta wrapped into (-pi/2, pi/2)");
        assert_close(back.k, k, 1e-9, "k");
    }

    /// model.md's closed forms, each checked on its own: the crate's deadbeat equals them, `n` is
    /// parallel to `v' - v`, the tangential part of `v` is kept and the normal one scaled by `-k`
    /// (so `k` is right), and the shift `dy` puts the liftoff where the ascent reaches `y*`.
    #[test]
    fn model_closed_forms_are_the_inverse(
        g in prop_oneof![Just(G), 2.0..20.0f64],
        y in -5.0..15.0f64,
        dz in 0.05..4.0f64,
        yd in -3.0..3.0f64,
        yg in -5.0..15.0f64,
        dzg in 0.05..4.0f64,
        ydg in -3.0..3.0f64,
        z_v in -2.0..5.0f64,
    ) {
        let p = params_g(g);
        let apex = Apex::new(y, z_v + dz, yd);
        let goal = Apex::new(yg, z_v + dzg, ydg);
        let (k, th, dy, denom) = model_deadbeat(&apex, &goal, z_v, g);
        prop_assume!(denom > 1e-6);
        let u = deadbeat(&p, &apex, &goal, z_v).expect("D > 0");
        assert_close(u.k, k, 1e-9 * k.abs().max(1.0), "k formula");
        assert_close(u.theta, th, 1e-12, "theta formula");
        assert_close(u.dy, dy, 1e-12, "dy formula");

        let w = (2.0 * g * dz).sqrt();
        let s = (2.0 * g * dzg).sqrt();
        let v = Vector2::new(yd, -w);
        let vp = Vector2::new(ydg, s);
        let n = Vector2::new(-th.sin(), th.cos());
        let d = vp - v;
        assert_close(n.perp_dot(d), 0.0, 1e-12 * d.length(), "n parallel to v' - v");
        prop_assert!(n.dot(d) > 0.0);
        let t = Vector2::new(th.cos(), th.sin());
        assert_close(vp.dot(t), v.dot(t), 1e-12, "tangential component kept");
        assert_close(vp.dot(n), -k * v.dot(n), 1e-9, "normal component scaled by -k");
        // Independent bounce with the model's (k, th) gives v'.
        let b = bounce(v, k, th);
        assert_close(b.x, vp.x, 1e-9, "bounce vy'");
        assert_close(b.y, vp.y, 1e-9, "bounce vz'");
        // dy: touchdown at y + yd t_d, liftoff at y_td + dy, ascent covers yd* s / g.
        let y_td = y + yd * (2.0 * dz / g).sqrt();
        assert_close(y_td + dy + ydg * s / g, yg, 1e-9, "dy formula");
    }
}

/// `D = |v|^2 - v.v' <= 0` inside the brief's ranges: a 5 cm drop at 1.5 m/s to a 5 cm goal apex
/// at 3 m/s. The model's `k` is then negative (below -1) — it still solves the stance equation
/// exactly, but is no bounce — and the crate's deadbeat returns `None`. model.md's "always unique"
/// holds; existence of a bounce (`k > -1`, let alone `k > 0`) needs `D > 0`.
#[test]
fn deadbeat_needs_positive_denominator() {
    let p = params_g(G);
    let (z_v, apex, goal) = (0.4, Apex::new(0.0, 0.45, 1.5), Apex::new(1.0, 0.45, 3.0));
    let (k, th, _, denom) = model_deadbeat(&apex, &goal, z_v, G);
    assert!(denom < 0.0, "D = {denom}");
    assert!(k < -1.0, "k = {k}");
    let w = (2.0 * G * 0.05).sqrt();
    let b = bounce(Vector2::new(1.5, -w), k, th);
    assert_close(b.x, 3.0, 1e-12, "the k < -1 'bounce' reaches vy'");
    assert_close(b.y, w, 1e-12, "the k < -1 'bounce' reaches vz'");
    assert_eq!(deadbeat(&p, &apex, &goal, z_v), None);
    assert_eq!(
        bounce_for(Vector2::new(1.5, -w), Vector2::new(3.0, w)),
        None
    );
}

/// `D > 0` but `|v'|^2 < v.v'`: the exact inverse has `-1 < k < 0`; the crate returns it.
#[test]
fn deadbeat_may_return_a_negative_gain() {
    let p = params_g(G);
    let (z_v, apex, goal) = (0.4, Apex::new(0.0, 0.45, -3.0), Apex::new(1.0, 0.45, -1.5));
    let (k, _, _, denom) = model_deadbeat(&apex, &goal, z_v, G);
    assert!(
        denom > 0.0 && (-1.0..0.0).contains(&k),
        "D = {denom}, k = {k}"
    );
    let u = deadbeat(&p, &apex, &goal, z_v).expect("D > 0");
    assert_close(u.k, k, 1e-12, "k");
    let next = return_map(&p, &apex, &u, z_v).expect("lifts off");
    assert!(next.max_abs_diff(&goal) <= 1e-9);
}

/// Without a touchdown or without a goal above the surface there is no control.
#[test]
fn deadbeat_needs_apex_and_goal_above_surface() {
    let p = params_g(G);
    let above = Apex::new(0.0, 1.0, 0.5);
    let below = Apex::new(0.0, 0.3, 0.5);
    let on = Apex::new(0.0, 0.4, 0.5);
    assert!(deadbeat(&p, &below, &above, 0.4).is_none());
    assert!(deadbeat(&p, &above, &below, 0.4).is_none());
    assert!(
        deadbeat(&p, &above, &on, 0.4).is_none(),
        "goal apex on the surface: s = 0"
    );
    assert!(return_map(&p, &below, &Control::SYMMETRIC, 0.4).is_none());
    // The symmetric hop returns to the same height and speed, `2 yd t_d` further on.
    let x = return_map(&p, &above, &Control::SYMMETRIC, 0.4).expect("lifts off");
    let t_d = (2.0 * 0.6 / G).sqrt();
    assert_close(x.y, 2.0 * 0.5 * t_d, 1e-12, "y");
    assert_close(x.z, 1.0, 1e-12, "z");
    assert_close(x.yd, 0.5, 1e-15, "yd");
    let u = deadbeat(&p, &above, &x, 0.4).expect("exists");
    assert_close(u.k, 1.0, 1e-12, "k");
    assert_close(u.theta, 0.0, 1e-12, "theta");
    assert_close(u.dy, 0.0, 1e-12, "dy");
}

/// With `k = 1` the apex energy over the surface is conserved by a whole hop, any angle.
#[test]
fn unit_gain_hop_conserves_energy() {
    let p = params_g(G);
    for i in 0..200 {
        let f = i as Real / 200.0;
        let apex = Apex::new(3.0 * f, 0.4 + 0.1 + 3.0 * f, -2.0 + 4.0 * (f * 7.3).fract());
        let th = -1.4 + 2.8 * (f * 3.1).fract();
        let Some(next) = return_map(&p, &apex, &Control::new(1.0, th, 0.3), 0.4) else {
            continue;
        };
        let e0 = G * (apex.z - 0.4) + 0.5 * apex.yd * apex.yd;
        let e1 = G * (next.z - 0.4) + 0.5 * next.yd * next.yd;
        assert_close(e1, e0, 1e-10, "apex energy");
    }
}
