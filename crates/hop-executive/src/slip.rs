//! The SLIP gait controller: the executive's choice of policy and goal apex, realised by a SLIP.
//!
//! [`SlipGait`] wraps any [`Controller`] that names a goal apex `G_s` and the virtual surface of
//! the section it aims at (the [`Executive`](crate::Executive) does). At every measured apex `X~`
//! it takes the inner controller's command, starts from the ball's control through the
//! correspondences (`hop_slip::from_ball`) and solves the SLIP deadbeat
//! `F_slip(X~, u) = G_s` over flat ground at the section's height (`z_v - l0`) within the SLIP
//! limits; the command then carries the SLIP control with the solve's residual and iterations.
//! The policy choice is the inner controller's, unchanged: the ball's domains still decide.
//!
//! When `G_s` is out of the SLIP's reach, what the reactive loop needs is that the next apex lies
//! in the domain of a later instance of the plan ([`HandOver`]). If the deadbeat misses `G_s`
//! (on flat ground), a search over the controls (a grid over the limits, then a compass search) minimises the miss of `G_s`
//! subject to `hand_over_depth(X') >= margin` ([`SlipGait::HAND_OVER_MARGIN`], 0 from a goal
//! instance, whose goal is the plan's); failing that it takes the deepest hand-over found,
//! and failing that the deadbeat's control.

use hop_dynamics::{Apex, Params, Real, Vector3};
use hop_sim::{Command, Controller, FnController, SlipCommand};
use hop_slip::{DeadbeatOptions, DeadbeatSolution, SlipControl, SlipParams, apex_map};

use crate::Executive;

/// Where a next apex hands over to: the depth of the best later domain holding it.
pub trait HandOver {
    /// The safety depth (`<= 0.5`) of the deepest domain of an instance after `from` holding
    /// `x`; `None` when none holds it (or the controller knows no domains).
    fn hand_over_depth(&self, from: usize, x: &Apex) -> Option<Real>;

    /// `true` when `from` is a goal instance: its next apex only has to stay in a goal domain
    /// (any depth), the miss of the goal is what counts.
    fn is_goal_instance(&self, _from: usize) -> bool {
        false
    }
}

impl HandOver for Executive<'_> {
    fn hand_over_depth(&self, from: usize, x: &Apex) -> Option<Real> {
        Executive::hand_over_depth(self, from, x)
    }

    fn is_goal_instance(&self, from: usize) -> bool {
        Executive::is_goal_instance(self, from)
    }
}

impl<F> HandOver for FnController<F> {
    fn hand_over_depth(&self, _from: usize, _x: &Apex) -> Option<Real> {
        None
    }
}

/// A candidate control with its next apex, miss of `G_s` and hand-over depth.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    x: Vector3,
    apex: Apex,
    miss: Real,
    depth: Option<Real>,
}

impl Candidate {
    /// `true` when `self` is better than `other` with the margin `margin`: a hand-over with the
    /// margin beats none, then the smaller miss; without the margin, the deeper hand-over.
    fn better(&self, other: &Candidate, margin: Real) -> bool {
        let ok = |c: &Candidate| c.depth.is_some_and(|d| d >= margin);
        match (ok(self), ok(other)) {
            (true, false) => true,
            (false, true) => false,
            (true, true) => self.miss < other.miss,
            (false, false) => {
                let d = |c: &Candidate| c.depth.unwrap_or(Real::NEG_INFINITY);
                d(self) > d(other)
            }
        }
    }
}

/// The SLIP gait controller around an inner (ball) controller.
#[derive(Debug)]
pub struct SlipGait<C> {
    inner: C,
    params: Params,
    slip: SlipParams,
    options: DeadbeatOptions,
    solves: Vec<DeadbeatSolution>,
}

impl<C> SlipGait<C> {
    /// Smallest safety depth of the next domain the search accepts without preferring depth.
    pub const HAND_OVER_MARGIN: Real = 0.2;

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

impl<C: HandOver> SlipGait<C> {
    /// The hand-over margin from `from`: [`Self::HAND_OVER_MARGIN`], 0 from a goal instance.
    fn margin(&self, from: usize) -> Real {
        if self.inner.is_goal_instance(from) {
            0.0
        } else {
            Self::HAND_OVER_MARGIN
        }
    }

    fn candidate(
        &self,
        measured: &Apex,
        goal: &Apex,
        ground: Real,
        from: usize,
        x: Vector3,
    ) -> Option<Candidate> {
        let u = SlipControl::new(x.x, x.y.exp(), x.z.exp());
        let apex = apex_map(&self.params, &self.slip, measured, &u, ground)?;
        let miss = (apex.to_vec3() - goal.to_vec3()).abs().max_element();
        if !miss.is_finite() {
            return None;
        }
        let depth = self.inner.hand_over_depth(from, &apex);
        Some(Candidate {
            x,
            apex,
            miss,
            depth,
        })
    }

    /// The search for a control whose next apex hands over (module doc), from the deadbeat's
    /// best `start`; `None` when no control found hands over at all.
    fn hand_over_search(
        &self,
        measured: &Apex,
        goal: &Apex,
        ground: Real,
        from: usize,
        start: Candidate,
    ) -> Option<Candidate> {
        let margin = self.margin(from);
        let a = self.slip.limits.touchdown_angle;
        let k = self.slip.limits.stiffness;
        let lo = Vector3::new(a.lo, k.lo.ln(), k.lo.ln());
        let hi = Vector3::new(a.hi, k.hi.ln(), k.hi.ln());
        let mut best = start;
        // Grid: touchdown angle around the deadbeat's, stiffnesses over their limits.
        const PHI: usize = 13;
        const K: usize = 5;
        let phi_lo = (start.x.x - 0.3).max(lo.x);
        let phi_hi = (start.x.x + 0.3).min(hi.x);
        for i in 0..PHI {
            let phi = phi_lo + (phi_hi - phi_lo) * i as Real / (PHI - 1) as Real;
            for c in 0..K {
                for d in 0..K {
                    let kc = lo.y + (hi.y - lo.y) * c as Real / (K - 1) as Real;
                    let kd = lo.z + (hi.z - lo.z) * d as Real / (K - 1) as Real;
                    if let Some(cand) =
                        self.candidate(measured, goal, ground, from, Vector3::new(phi, kc, kd))
                        && cand.better(&best, margin)
                    {
                        best = cand;
                    }
                }
            }
        }
        best.depth?;
        // Compass search around the best grid point, halving the step.
        let mut step = Vector3::new(
            (phi_hi - phi_lo) / (PHI - 1) as Real,
            (hi.y - lo.y) / (K - 1) as Real,
            (hi.z - lo.z) / (K - 1) as Real,
        ) * 0.5;
        for _ in 0..6 {
            let mut improved = true;
            while improved {
                improved = false;
                for axis in 0..3 {
                    for sign in [-1.0, 1.0] {
                        let mut x = best.x;
                        x[axis] += sign * step[axis];
                        let x = x.clamp(lo, hi);
                        if let Some(cand) = self.candidate(measured, goal, ground, from, x)
                            && cand.better(&best, margin)
                        {
                            best = cand;
                            improved = true;
                        }
                    }
                }
            }
            step *= 0.5;
        }
        Some(best)
    }
}

impl<C: Controller + HandOver> Controller for SlipGait<C> {
    fn decide(&mut self, measured: &Apex) -> Option<Command> {
        let mut command = self.inner.decide(measured)?;
        let (Some(goal), Some(surface)) = (command.goal, command.surface) else {
            return Some(command);
        };
        let ground = surface - self.params.leg_length();
        let start = hop_slip::from_ball(&self.params, &self.slip, measured, &command.control);
        let mut solution = hop_slip::solve(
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
        if let (Some(from), Some(apex)) = (command.policy, solution.apex) {
            let u = solution.control;
            let x = Vector3::new(u.touchdown_angle, u.compression.ln(), u.decompression.ln());
            let depth = self.inner.hand_over_depth(from, &apex);
            let deadbeat = Candidate {
                x,
                apex,
                miss: solution.residual,
                depth,
            };
            if solution.residual > self.options.tolerance
                && let Some(best) = self.hand_over_search(measured, &goal, ground, from, deadbeat)
            {
                solution.control =
                    self.slip
                        .clamp(&SlipControl::new(best.x.x, best.x.y.exp(), best.x.z.exp()));
                solution.apex = Some(best.apex);
                solution.residual = best.miss;
            }
        }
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
