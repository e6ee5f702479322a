//! The SLIP gait controller: the executive's choice of policy and goal apex, realised by a SLIP.
//!
//! [`SlipGait`] wraps any [`Controller`] that names a goal apex `G_s` and the virtual surface of
//! the section it aims at (the [`Executive`](crate::Executive) does). At every measured apex `X~`
//! it takes the inner controller's command, starts from the ball's control through the
//! correspondences (`hop_slip::from_ball`) and solves the SLIP deadbeat
//! `F_slip(X~, u) = G_s` over flat ground at the section's height (`z_v - l0`) within the SLIP
//! limits; the command then carries the SLIP control with the solve's residual and iterations.
//! The policy choice is the inner controller's, unchanged: the ball's domains still decide.

use hop_dynamics::{Apex, Params};
use hop_sim::{Command, Controller, SlipCommand};
use hop_slip::{DeadbeatOptions, DeadbeatSolution, SlipControl, SlipParams};

/// The SLIP gait controller around an inner (ball) controller.
#[derive(Debug)]
pub struct SlipGait<C> {
    inner: C,
    params: Params,
    slip: SlipParams,
    options: DeadbeatOptions,
    solves: Vec<DeadbeatSolution>,
}

impl<C: Controller> SlipGait<C> {
    /// Wraps `inner` for the SLIP `slip` on the hopper `params`.
    pub fn new(inner: C, params: Params, slip: SlipParams) -> Self {
        Self {
            inner,
            params,
            slip,
            options: DeadbeatOptions::default(),
            solves: Vec::new(),
        }
    }

    /// The wrapped controller.
    pub fn inner(&self) -> &C {
        &self.inner
    }

    /// Every deadbeat solve made, in order.
    pub fn solves(&self) -> &[DeadbeatSolution] {
        &self.solves
    }
}

impl<C: Controller> Controller for SlipGait<C> {
    fn decide(&mut self, measured: &Apex) -> Option<Command> {
        let mut command = self.inner.decide(measured)?;
        let (Some(goal), Some(surface)) = (command.goal, command.surface) else {
            return Some(command);
        };
        let ground = surface - self.params.leg_length();
        let start = hop_slip::from_ball(&self.params, &self.slip, measured, &command.control);
        let solution = hop_slip::solve(
            &self.params,
            &self.slip,
            measured,
            &goal,
            ground,
            &start,
            &self.options,
        );
        tracing::debug!(
            residual = solution.residual,
            iterations = solution.iterations,
            "SLIP deadbeat"
        );
        self.solves.push(solution);
        command.slip = Some(SlipCommand {
            control: solution.control,
            residual: solution.residual,
            iterations: solution.iterations,
        });
        Some(command)
    }
}

/// The SLIP open-loop baseline: replays SLIP controls whatever the state, then hops in place with
/// the neutral control (`phi = 0`, `K_c = K_d = K`).
#[derive(Debug, Clone, PartialEq)]
pub struct SlipOpenLoop {
    controls: Vec<SlipControl>,
    neutral: SlipControl,
    next: usize,
}

impl SlipOpenLoop {
    /// Replays `controls` in order, then `slip.neutral()`.
    pub fn new(controls: Vec<SlipControl>, slip: &SlipParams) -> Self {
        Self {
            controls,
            neutral: slip.neutral(),
            next: 0,
        }
    }
}

impl Controller for SlipOpenLoop {
    fn decide(&mut self, _measured: &Apex) -> Option<Command> {
        let u = self
            .controls
            .get(self.next)
            .copied()
            .unwrap_or(self.neutral);
        self.next += 1;
        Some(Command::slip(u))
    }
}
