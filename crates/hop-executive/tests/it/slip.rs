//! The SLIP gait controller turns the inner controller's goal apex into SLIP controls.

use hop_dynamics::{Apex, Control, Params};
use hop_executive::{HandOver, SlipGait, SlipOpenLoop};
use hop_sim::{Command, Controller, FnController};
use hop_slip::{SlipControl, SlipParams, apex_map};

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
