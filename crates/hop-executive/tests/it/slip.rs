//! The SLIP gait controller turns the inner controller's goal apex into SLIP controls.

use hop_dynamics::{Apex, Control, Params};
use hop_executive::{HandOver, SlipGait, SlipOpenLoop, sensed_hop};
use hop_sim::{Command, Controller, FnController};
use hop_slip::{SlipControl, SlipParams, apex_map};
use hop_terrain::{PieceSpec, Terrain};

#[test]
fn slip_gait_solves_the_inner_goal_and_keeps_the_policy() {
    let params = Params::default();
    let slip = SlipParams::default();
    let x = Apex::new(0.3, 1.3, 1.1);
    let goal = apex_map(
        &params,
        &slip,
        &x,
        &SlipControl::new(0.15, 3500.0, 4800.0),
        0.0,
    )
    .unwrap();
    let ball = hop_dynamics::deadbeat(&params, &x, &goal, 0.4).unwrap();
    let inner = FnController(move |_: &Apex| {
        Some(Command {
            goal: Some(goal),
            surface: Some(0.4),
            ..Command::with_policy(ball, 7)
        })
    });
    let mut gait = SlipGait::new(inner, params, slip);
    let command = gait.decide(&x).unwrap();
    assert_eq!(command.policy, Some(7));
    assert_eq!(command.control, ball);
    let s = command.slip.expect("a SLIP control");
    assert!(s.residual < 1e-9, "residual {}", s.residual);
    let reached = apex_map(&params, &slip, &x, &s.control, 0.0).unwrap();
    assert!(reached.max_abs_diff(&goal) < 1e-9);
    assert_eq!(gait.solves().len(), 1);
    // Without a goal the command passes through untouched.
    let mut bare = SlipGait::new(
        FnController(|_: &Apex| Some(Command::new(Control::SYMMETRIC))),
        params,
        slip,
    );
    assert_eq!(bare.decide(&x).unwrap().slip, None);
    // The open loop replays, then hops neutrally.
    let mut open = SlipOpenLoop::new(vec![s.control], &slip);
    assert_eq!(open.decide(&x).unwrap().slip.unwrap().control, s.control);
    assert_eq!(
        open.decide(&x).unwrap().slip.unwrap().control,
        slip.neutral()
    );
}

/// An inner controller with an out-of-reach goal and one later "domain": apexes with `y` in
/// `[lo, hi]`, depth growing linearly to 0.5 at the middle.
struct BandHandOver {
    goal: Apex,
    lo: f64,
    hi: f64,
}

impl Controller for BandHandOver {
    fn decide(&mut self, _measured: &Apex) -> Option<Command> {
        Some(Command {
            goal: Some(self.goal),
            surface: Some(0.4),
            ..Command::with_policy(Control::SYMMETRIC, 3)
        })
    }
}

impl HandOver for BandHandOver {
    fn hand_over_depth(&self, _from: usize, x: &Apex) -> Option<f64> {
        (x.y >= self.lo && x.y <= self.hi)
            .then(|| (x.y - self.lo).min(self.hi - x.y) / (self.hi - self.lo))
    }
}

#[test]
fn slip_gait_hands_over_to_a_later_domain_when_the_goal_is_out_of_reach() {
    let params = Params::default();
    let slip = SlipParams::default();
    let x = Apex::new(0.3, 1.3, 1.1);
    // 3 m ahead in one hop at 1.1 m/s: far out of the SLIP's reach.
    let goal = Apex::new(3.3, 1.3, 1.1);
    let (lo, hi) = (0.9, 1.2);
    let mut plain = SlipGait::new(
        FnController(move |_: &Apex| {
            Some(Command {
                goal: Some(goal),
                surface: Some(0.4),
                ..Command::with_policy(Control::SYMMETRIC, 3)
            })
        }),
        params,
        slip,
    );
    let plain_u = plain.decide(&x).unwrap().slip.unwrap().control;
    let plain_apex = apex_map(&params, &slip, &x, &plain_u, 0.0).unwrap();
    let depth = |a: &Apex| BandHandOver { goal, lo, hi }.hand_over_depth(3, a);
    assert!(
        depth(&plain_apex).is_none_or(|d| d < SlipGait::<BandHandOver>::HAND_OVER_MARGIN),
        "the plain deadbeat already hands over: {plain_apex:?}"
    );
    let mut gait = SlipGait::new(BandHandOver { goal, lo, hi }, params, slip);
    let s = gait.decide(&x).unwrap().slip.unwrap();
    let next = apex_map(&params, &slip, &x, &s.control, 0.0).unwrap();
    let d = depth(&next).expect("the next apex lies in the later domain");
    assert!(d >= SlipGait::<BandHandOver>::HAND_OVER_MARGIN, "depth {d}");
    // The reported residual is the miss of G_s of the control chosen.
    assert!((s.residual - (next.to_vec3() - goal.to_vec3()).abs().max_element()).abs() < 1e-12);
}

/// Ground `[0, 2.5]` at 0.25 then a hole `[2.5, 3]` and ground `[3, 5]` at 0.1: the step before
/// the hole of the fig9 terrain.
fn edge_terrain() -> Terrain {
    Terrain::new(&[
        PieceSpec::ground(0.0, 2.5, 0.25),
        PieceSpec::hole(2.5, 3.0, -1.0),
        PieceSpec::ground(3.0, 5.0, 0.1),
    ])
    .unwrap()
}

#[test]
fn sensed_hop_is_the_flat_map_where_the_foot_lands_on_its_ground() {
    let params = Params::default();
    let slip = SlipParams::default();
    let flat = Terrain::new(&[PieceSpec::ground(-5.0, 5.0, 0.0)]).unwrap();
    let x = Apex::new(0.3, 1.3, 1.1);
    for (phi, kc, kd) in [
        (0.15, 3500.0, 4800.0),
        (-0.1, 9000.0, 2500.0),
        (0.3, 2000.0, 16000.0),
    ] {
        let u = SlipControl::new(phi, kc, kd);
        let a = apex_map(&params, &slip, &x, &u, 0.0).unwrap();
        assert_eq!(sensed_hop(&params, &slip, &flat, &x, &u), Some(a));
    }
    // On the step before the hole: the same where the foot lands on the step's top.
    let t = edge_terrain();
    let x = Apex::new(1.0, 1.2, 1.0);
    let u = SlipControl::new(0.1, 4000.0, 4000.0);
    let a = apex_map(&params, &slip, &x, &u, 0.25).unwrap();
    assert_eq!(sensed_hop(&params, &slip, &t, &x, &u), Some(a));
}

#[test]
fn sensed_hop_rules_out_a_foot_in_a_hole_and_a_leg_into_a_wall() {
    let params = Params::default();
    let slip = SlipParams::default();
    let t = edge_terrain();
    // The state the unmapped dip of fig9-slip left after its first hop: the body reaches the
    // step's top at its far edge, and a foot held ahead of it lands in the hole.
    let x = Apex::new(1.475214409903426, 1.6730489873903907, 2.235438300877743);
    let ahead = SlipControl::new(0.138, 11833.0, 12308.0);
    let td = hop_slip::map::touchdown(&params, &x, ahead.touchdown_angle, 0.25).unwrap();
    assert!(
        td.foot.x > 2.5,
        "the flat map puts the foot at {}",
        td.foot.x
    );
    assert!(apex_map(&params, &slip, &x, &ahead, 0.25).is_some());
    assert_eq!(sensed_hop(&params, &slip, &t, &x, &ahead), None);
    // Held behind the body, the foot lands on the step.
    let behind = SlipControl::new(-0.1, 11833.0, 12308.0);
    assert!(sensed_hop(&params, &slip, &t, &x, &behind).is_some());
    // A leg swung into a wall at the apex.
    let wall = Terrain::new(&[
        PieceSpec::ground(0.0, 1.0, 0.0),
        PieceSpec::ground(1.0, 2.0, 1.0),
    ])
    .unwrap();
    let x = Apex::new(0.9, 1.2, 0.5);
    let u = SlipControl::new(0.5, 4000.0, 4000.0);
    assert!(apex_map(&params, &slip, &x, &u, 0.0).is_some());
    assert_eq!(sensed_hop(&params, &slip, &wall, &x, &u), None);
}

#[test]
fn slip_gait_on_the_sensed_map_keeps_the_foot_out_of_the_hole() {
    let params = Params::default();
    let slip = SlipParams::default();
    let x = Apex::new(1.475214409903426, 1.6730489873903907, 2.235438300877743);
    // A goal the flat-ground deadbeat reaches exactly with the foot over the hole.
    let goal = apex_map(
        &params,
        &slip,
        &x,
        &SlipControl::new(0.138, 11833.0, 12308.0),
        0.25,
    )
    .unwrap();
    let inner = move || {
        FnController(move |_: &Apex| {
            Some(Command {
                goal: Some(goal),
                surface: Some(0.65),
                ..Command::with_policy(Control::SYMMETRIC, 3)
            })
        })
    };
    let t = edge_terrain();
    let mut flat = SlipGait::new(inner(), params, slip);
    let u = flat.decide(&x).unwrap().slip.unwrap();
    assert!(u.residual < 1e-9, "flat residual {}", u.residual);
    assert_eq!(sensed_hop(&params, &slip, &t, &x, &u.control), None);
    let mut sensed = SlipGait::new(inner(), params, slip).with_terrain(t.clone());
    let s = sensed.decide(&x).unwrap().slip.unwrap();
    let next = sensed_hop(&params, &slip, &t, &x, &s.control).expect("a hop on the sensed map");
    // The residual is the chosen control's miss of the goal on the sensed map.
    assert!((s.residual - (next.to_vec3() - goal.to_vec3()).abs().max_element()).abs() < 1e-12);
}

/// A later "domain" of apexes with `y` in `[lo, hi]`, depth growing linearly to 0.5 at the middle.
struct Band {
    goal: Apex,
    lo: f64,
    hi: f64,
}

impl Controller for Band {
    fn decide(&mut self, _measured: &Apex) -> Option<Command> {
        Some(Command {
            goal: Some(self.goal),
            surface: Some(0.4),
            ..Command::with_policy(Control::SYMMETRIC, 3)
        })
    }
}

impl HandOver for Band {
    fn hand_over_depth(&self, _from: usize, x: &Apex) -> Option<f64> {
        (x.y >= self.lo && x.y <= self.hi)
            .then(|| (x.y - self.lo).min(self.hi - x.y) / (self.hi - self.lo))
    }
}

#[test]
fn the_ground_band_makes_the_hand_over_hold_with_the_ground_off_its_map() {
    let params = Params::default();
    let slip = SlipParams::default();
    let x = Apex::new(0.3, 1.3, 1.1);
    let goal = Apex::new(3.3, 1.3, 1.1);
    let (lo, hi) = (0.9, 1.3);
    let band = SlipGait::<Band>::GROUND_BAND;
    let margin = SlipGait::<Band>::HAND_OVER_MARGIN;
    let depth = |a: &Apex| Band { goal, lo, hi }.hand_over_depth(3, a);
    // Without the band the search stops at the margin over the ground as mapped, and a ground
    // `band` lower loses it.
    let mut bare = SlipGait::new(Band { goal, lo, hi }, params, slip).with_ground_band(0.0);
    let u = bare.decide(&x).unwrap().slip.unwrap().control;
    let next = apex_map(&params, &slip, &x, &u, 0.0).unwrap();
    assert!(depth(&next).is_some_and(|d| d >= margin));
    let lower = apex_map(&params, &slip, &x, &u, -band).unwrap();
    assert!(depth(&lower).is_none_or(|d| d < margin), "{lower:?}");
    let mut gait = SlipGait::new(Band { goal, lo, hi }, params, slip);
    let u = gait.decide(&x).unwrap().slip.unwrap().control;
    // With the ground as mapped, band lower and band higher, the next apex hands over.
    for dz in [0.0, -band, band] {
        let next = apex_map(&params, &slip, &x, &u, dz).unwrap();
        let d = depth(&next).unwrap_or(-1.0);
        assert!(d >= margin, "depth {d} with the ground moved by {dz}");
    }
}

#[test]
fn the_actuation_band_makes_the_hand_over_hold_with_the_control_off() {
    let params = Params::default();
    let slip = SlipParams::default();
    let x = Apex::new(0.3, 1.3, 1.1);
    let goal = Apex::new(3.3, 1.3, 1.1);
    let (lo, hi) = (0.9, 1.3);
    let (angle, stiffness) = (0.03, 0.03);
    let margin = SlipGait::<Band>::HAND_OVER_MARGIN;
    let depth = |a: &Apex| Band { goal, lo, hi }.hand_over_depth(3, a);
    let off = |u: &SlipControl| {
        [
            SlipControl::new(u.touchdown_angle - angle, u.compression, u.decompression),
            SlipControl::new(u.touchdown_angle + angle, u.compression, u.decompression),
            SlipControl::new(
                u.touchdown_angle,
                u.compression * (1.0 - stiffness),
                u.decompression * (1.0 + stiffness),
            ),
            SlipControl::new(
                u.touchdown_angle,
                u.compression * (1.0 + stiffness),
                u.decompression * (1.0 - stiffness),
            ),
        ]
    };
    let worst = |u: &SlipControl| {
        off(u)
            .iter()
            .map(|v| {
                apex_map(&params, &slip, &x, v, 0.0)
                    .and_then(|n| depth(&n))
                    .unwrap_or(-1.0)
            })
            .fold(f64::INFINITY, f64::min)
    };
    // Without the band the chosen control loses the margin when the actuator errs.
    let mut bare = SlipGait::new(Band { goal, lo, hi }, params, slip).with_ground_band(0.0);
    let u = bare.decide(&x).unwrap().slip.unwrap().control;
    assert!(worst(&u) < margin, "worst depth {}", worst(&u));
    // With it, the next apex hands over with the margin under every error of the band.
    let mut gait = SlipGait::new(Band { goal, lo, hi }, params, slip)
        .with_ground_band(0.0)
        .with_actuation_band(angle, stiffness);
    let u = gait.decide(&x).unwrap().slip.unwrap().control;
    let next = apex_map(&params, &slip, &x, &u, 0.0).unwrap();
    assert!(depth(&next).is_some_and(|d| d >= margin));
    assert!(worst(&u) >= margin, "worst depth {}", worst(&u));
}
