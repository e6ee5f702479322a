//! The controller interface the simulator calls at every apex, and two simple controllers.

use hop_dynamics::{Apex, Control, Real};
use hop_slip::SlipControl;

use crate::Observation;

/// A control decision at one apex: the control input `u = (k, theta, dy)` and an optional label.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// The control input to apply at the next bounce.
    pub control: Control,
    /// Opaque label of the policy that chose it (e.g. a policy index); `None` when there is none.
    pub policy: Option<usize>,
    /// The goal apex `G_s` the control aims at, when a policy chose it.
    pub goal: Option<Apex>,
    /// Height `z_v` of the virtual surface the control was computed for (the section's ground
    /// plus `l0`), when known.
    pub surface: Option<Real>,
    /// The SLIP control for a SLIP plant (ignored by the ball).
    pub slip: Option<SlipCommand>,
}

/// A SLIP control with how well the gait controller solved for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipCommand {
    /// Touchdown angle and stiffnesses.
    pub control: SlipControl,
    /// Deadbeat residual `max |F_slip(X~, u) - G_s|` over `(y, z, yd)` on flat ground (0 for a
    /// replayed control).
    pub residual: Real,
    /// Gauss-Newton iterations of the deadbeat (0 for a replayed control).
    pub iterations: usize,
    /// A recovery hop of the SLIP gait (`hop_executive::SlipGait`): the control aims the next
    /// apex into a domain of the plan instead of at the goal point, because no domain held the
    /// measured apex (`policy` is then `None`), or no control found handed over and the chosen
    /// one would end the run, or the recovery hands over further along the plan.
    pub recovery: bool,
}

impl Command {
    /// A command without a policy label.
    #[inline]
    pub const fn new(control: Control) -> Self {
        Self {
            control,
            policy: None,
            goal: None,
            surface: None,
            slip: None,
        }
    }

    /// A command labelled with `policy`.
    #[inline]
    pub const fn with_policy(control: Control, policy: usize) -> Self {
        Self {
            control,
            policy: Some(policy),
            goal: None,
            surface: None,
            slip: None,
        }
    }

    /// A command that only carries a SLIP control (the ball part is the symmetric hop).
    pub const fn slip(control: SlipControl) -> Self {
        Self {
            control: Control::SYMMETRIC,
            policy: None,
            goal: None,
            surface: None,
            slip: Some(SlipCommand {
                control,
                residual: 0.0,
                iterations: 0,
                recovery: false,
            }),
        }
    }
}

/// Anything that picks a control from the measured apex state: `u_n = C(X~_n)`.
pub trait Controller {
    /// The command for the next bounce given the measured apex `X~_n`; `None` when no policy applies
    /// (the run then ends as [`crate::Outcome::NoPolicy`]).
    fn decide(&mut self, measured: &Apex) -> Option<Command>;

    /// What the hopper sensed of the terrain (see [`crate::Sensing`]): called after each
    /// touchdown and at each apex before [`Controller::decide`]. Ignored by default.
    fn observe(&mut self, _observation: &Observation) {}
}

impl<C: Controller + ?Sized> Controller for &mut C {
    fn decide(&mut self, measured: &Apex) -> Option<Command> {
        (**self).decide(measured)
    }
    fn observe(&mut self, observation: &Observation) {
        (**self).observe(observation);
    }
}

impl<C: Controller + ?Sized> Controller for Box<C> {
    fn decide(&mut self, measured: &Apex) -> Option<Command> {
        (**self).decide(measured)
    }
    fn observe(&mut self, observation: &Observation) {
        (**self).observe(observation);
    }
}

/// Open-loop controller: replays a fixed control sequence, `u_n = controls[n]`, ignoring the state.
///
/// Returns `None` once the sequence is exhausted. This is the paper's "control inputs computed
/// offline" baseline.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayController {
    controls: Vec<Control>,
    next: usize,
}

impl ReplayController {
    /// A controller that will replay `controls` in order.
    pub fn new(controls: Vec<Control>) -> Self {
        Self { controls, next: 0 }
    }

    /// How many controls were replayed so far.
    #[inline]
    pub fn replayed(&self) -> usize {
        self.next
    }

    /// How many controls are left.
    #[inline]
    pub fn remaining(&self) -> usize {
        self.controls.len().saturating_sub(self.next)
    }
}

impl Controller for ReplayController {
    fn decide(&mut self, _measured: &Apex) -> Option<Command> {
        let control = *self.controls.get(self.next)?;
        self.next += 1;
        Some(Command::new(control))
    }
}

/// A controller made of a closure `FnMut(&Apex) -> Option<Command>`.
pub struct FnController<F>(pub F);

impl<F> std::fmt::Debug for FnController<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("FnController(..)")
    }
}

impl<F: FnMut(&Apex) -> Option<Command>> Controller for FnController<F> {
    fn decide(&mut self, measured: &Apex) -> Option<Command> {
        (self.0)(measured)
    }
}
