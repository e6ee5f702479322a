//! The SLIP gait controller turns the inner controller's goal apex into SLIP controls.

use hop_dynamics::{Apex, Control, Params};
use hop_executive::{SlipGait, SlipOpenLoop};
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
