//! Prioritised inclusion test and deadbeat control.

use hop_dynamics::{Apex, Control, Real};
use hop_planner::Plan;
use hop_regions::{Model, Policy};
use hop_sim::{Command, Controller};

/// Instances binned by apex position, each bin in priority order.
#[derive(Debug, Clone, PartialEq)]
pub struct DomainIndex {
    origin: Real,
    bin_width: Real,
    /// Policy ids per bin, by increasing priority.
    bins: Vec<Vec<usize>>,
}

impl DomainIndex {
    /// Bins of `bin_width` metres over the domain boxes of the plan's instances.
    pub fn new(policies: &[Policy], plan: &Plan, bin_width: Real) -> Self {
        let boxes: Vec<_> = plan
            .order()
            .iter()
            .filter_map(|&id| {
                policies
                    .get(id)
                    .and_then(|p| p.domain_box())
                    .map(|b| (id, b))
            })
            .collect();
        let lo = boxes
            .iter()
            .map(|(_, b)| b.y.lo)
            .fold(Real::INFINITY, Real::min);
        let hi = boxes
            .iter()
            .map(|(_, b)| b.y.hi)
            .fold(Real::NEG_INFINITY, Real::max);
        let bin_width = if bin_width.is_finite() && bin_width > 0.0 {
            bin_width
        } else {
            0.25
        };
        if !(lo.is_finite() && hi.is_finite()) {
            return Self {
                origin: 0.0,
                bin_width,
                bins: Vec::new(),
            };
        }
        let count = (((hi - lo) / bin_width).floor() as usize) + 1;
        let mut bins = vec![Vec::new(); count];
        // `plan.order()` is by priority, so pushing in that order keeps every bin sorted.
        for (id, b) in &boxes {
            let first = ((b.y.lo - lo) / bin_width).floor() as usize;
            let last = (((b.y.hi - lo) / bin_width).floor() as usize).min(count - 1);
            for bin in &mut bins[first..=last] {
                bin.push(*id);
            }
        }
        Self {
            origin: lo,
            bin_width,
            bins,
        }
    }

    /// The candidates for a state at `y`, by increasing priority.
    pub fn candidates(&self, y: Real) -> &[usize] {
        let t = (y - self.origin) / self.bin_width;
        if !(t >= 0.0) {
            return &[];
        }
        self.bins.get(t.floor() as usize).map_or(&[], Vec::as_slice)
    }

    /// Number of bins.
    pub fn len(&self) -> usize {
        self.bins.len()
    }

    /// `true` without bins (no instance).
    pub fn is_empty(&self) -> bool {
        self.bins.is_empty()
    }
}

/// A deployed plan's queries: its policies and model, the plan and a [`DomainIndex`] over it
/// (what [`Executive`] answers with, and any executive that keeps its own plan).
#[derive(Debug, Clone, Copy)]
pub struct PlanView<'a> {
    /// The planner's model.
    pub model: &'a Model,
    /// The policies the plan was made over.
    pub policies: &'a [Policy],
    /// The plan.
    pub plan: &'a Plan,
    /// The index over the plan's instances.
    pub index: &'a DomainIndex,
}

impl PlanView<'_> {
    /// The highest-priority instance whose domain holds `x`, through the index.
    pub fn select(&self, x: &Apex) -> Option<usize> {
        self.index
            .candidates(x.y)
            .iter()
            .copied()
            .find(|&id| self.holds(id, x))
    }

    /// `x` is in the domain of policy `id` (exact).
    pub fn holds(&self, id: usize, x: &Apex) -> bool {
        self.policies.get(id).is_some_and(|p| {
            p.domain_box().is_some_and(|b| b.contains(x)) && p.domain_contains(self.model, x)
        })
    }

    /// How safely the apex `x` hands over from the instance of `from` to a later one: the largest
    /// [`Policy::safety_depth`] over the instances whose domain holds `x` and whose priority is
    /// lower than `from`'s (for a goal instance, priority 0, any goal instance); `None` when no
    /// such domain holds `x`. `x` in one of them makes the next hop progress along the plan.
    pub fn hand_over_depth(&self, from: usize, x: &Apex) -> Option<Real> {
        let current = self.plan.instance(from)?.priority;
        self.index
            .candidates(x.y)
            .iter()
            .copied()
            .filter(|&id| {
                self.plan
                    .instance(id)
                    .is_some_and(|i| i.priority < current || (current <= 0.0 && i.priority <= 0.0))
            })
            .filter(|&id| self.holds(id, x))
            .map(|id| self.policies[id].safety_depth(self.model, x))
            .max_by(Real::total_cmp)
    }

    /// The instance [`PlanView::select`] picks at `x`, as its priority and the safety depth of
    /// `x` in its domain ([`Policy::safety_depth`]); `None` when no domain holds `x`.
    pub fn selected_at(&self, x: &Apex) -> Option<(Real, Real)> {
        let id = self.select(x)?;
        let priority = self.plan.instance(id)?.priority;
        Some((priority, self.policies[id].safety_depth(self.model, x)))
    }

    /// `true` when `id` has a goal instance (priority 0, preparing no other policy).
    pub fn is_goal_instance(&self, id: usize) -> bool {
        self.plan.instance(id).is_some_and(|i| i.prepares.is_none())
    }
}

/// What the executive chose at one apex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    /// The policy whose instance runs.
    pub policy: usize,
    /// Its goal point.
    pub goal: Apex,
    /// Its priority.
    pub priority: Real,
    /// The deadbeat control to the goal point.
    pub control: Control,
}

/// The reactive controller deployed from a plan.
#[derive(Debug)]
pub struct Executive<'a> {
    model: &'a Model,
    policies: &'a [Policy],
    plan: &'a Plan,
    index: DomainIndex,
    decisions: Vec<Option<Decision>>,
}

impl<'a> Executive<'a> {
    /// Deploys `plan` (made over `policies` and `model`).
    pub fn new(model: &'a Model, policies: &'a [Policy], plan: &'a Plan) -> Self {
        let index = DomainIndex::new(policies, plan, 0.25);
        Self {
            model,
            policies,
            plan,
            index,
            decisions: Vec::new(),
        }
    }

    /// The plan's queries over this executive's index.
    pub fn view(&self) -> PlanView<'_> {
        PlanView {
            model: self.model,
            policies: self.policies,
            plan: self.plan,
            index: &self.index,
        }
    }

    /// The highest-priority instance whose domain holds `measured`, through the index.
    pub fn select(&self, measured: &Apex) -> Option<usize> {
        self.view().select(measured)
    }

    /// The same choice by a plain scan of the whole order (the reference for tests).
    pub fn select_by_scan(&self, measured: &Apex) -> Option<usize> {
        let view = self.view();
        self.plan
            .order()
            .iter()
            .copied()
            .find(|&id| view.holds(id, measured))
    }

    /// The full decision at `measured`: instance, goal point, priority and control.
    pub fn decide_at(&self, measured: &Apex) -> Option<Decision> {
        let id = self.select(measured)?;
        let instance = self.plan.instance(id)?;
        let control = self.policies[id].control(self.model, measured, &instance.goal)?;
        Some(Decision {
            policy: id,
            goal: instance.goal,
            priority: instance.priority,
            control,
        })
    }

    /// [`PlanView::hand_over_depth`].
    pub fn hand_over_depth(&self, from: usize, x: &Apex) -> Option<Real> {
        self.view().hand_over_depth(from, x)
    }

    /// [`PlanView::selected_at`].
    pub fn selected_at(&self, x: &Apex) -> Option<(Real, Real)> {
        self.view().selected_at(x)
    }

    /// The plan deployed.
    pub fn plan(&self) -> &Plan {
        self.plan
    }

    /// `true` when `id` has a goal instance (priority 0, preparing no other policy).
    pub fn is_goal_instance(&self, id: usize) -> bool {
        self.view().is_goal_instance(id)
    }

    /// Every decision taken through the [`Controller`] interface, in order (`None`: no policy).
    pub fn decisions(&self) -> &[Option<Decision>] {
        &self.decisions
    }
}

impl Controller for Executive<'_> {
    fn decide(&mut self, measured: &Apex) -> Option<Command> {
        let decision = self.decide_at(measured);
        match &decision {
            Some(d) => tracing::debug!(policy = d.policy, priority = d.priority, "selected"),
            None => tracing::info!(?measured, "no policy's domain holds the measured state"),
        }
        self.decisions.push(decision);
        decision.map(|d| Command {
            control: d.control,
            policy: Some(d.policy),
            goal: Some(d.goal),
            surface: self.policies.get(d.policy).map(Policy::surface_height),
            slip: None,
        })
    }
}

/// The open-loop baseline (the paper's red trajectories): replays a fixed control sequence
/// whatever the state, then keeps hopping in place with the symmetric control `k = 1, theta = 0,
/// dy = 0` (what the ideal run does once at its goal).
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoop {
    controls: Vec<Control>,
    next: usize,
}

impl OpenLoop {
    /// Replays `controls` in order.
    pub fn new(controls: Vec<Control>) -> Self {
        Self { controls, next: 0 }
    }

    /// How many controls of the sequence were replayed.
    pub fn replayed(&self) -> usize {
        self.next.min(self.controls.len())
    }
}

impl Controller for OpenLoop {
    fn decide(&mut self, _measured: &Apex) -> Option<Command> {
        let control = self
            .controls
            .get(self.next)
            .copied()
            .unwrap_or(Control::SYMMETRIC);
        self.next += 1;
        Some(Command::new(control))
    }
}
