//! Dijkstra and FIFO versions of the priority planner.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, VecDeque};

use hop_dynamics::{Apex, Real};
use hop_graph::{Edge, PreparesGraph};
use hop_regions::{GlobalDomain, Model, Policy};

/// What can go wrong when planning.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// No policy's feasible goal set holds the goal.
    #[error(
        "no policy can reach the goal (y = {:?}, z = {:?}, yd = {:?}): it lies in no feasible goal set",
        .goal.y, .goal.z, .goal.yd
    )]
    GoalNotFeasible {
        /// The goal apex.
        goal: Apex,
    },
    /// The options are meaningless.
    #[error("planner option `{field}` must be finite and {rule}, got {value}")]
    InvalidOption {
        /// The option's name.
        field: &'static str,
        /// What it must be.
        rule: &'static str,
        /// The offending value.
        value: Real,
    },
    /// The graph was built over another policy table.
    #[error("the graph has {graph} nodes but there are {policies} policies")]
    GraphMismatch {
        /// Nodes of the graph.
        graph: usize,
        /// Policies given.
        policies: usize,
    },
}

/// The planner crate's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Weights of the cost function `C = step_cost + safety_weight (1 - 2 depth) + height_weight h`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerOptions {
    /// Cost of every hop (> 0).
    pub step_cost: Real,
    /// Extra cost of a hand-over at the edge of the next domain (>= 0).
    pub safety_weight: Real,
    /// Cost per metre of flight height `h` of the hand-over above the next surface (>= 0): high,
    /// long flights let disturbances grow before the next correction.
    pub height_weight: Real,
}

impl Default for PlannerOptions {
    fn default() -> Self {
        Self {
            step_cost: 1.0,
            safety_weight: 16.0,
            height_weight: 1.0,
        }
    }
}

impl PlannerOptions {
    fn validate(&self) -> Result<()> {
        if !(self.step_cost.is_finite() && self.step_cost > 0.0) {
            return Err(Error::InvalidOption {
                field: "step_cost",
                rule: "> 0",
                value: self.step_cost,
            });
        }
        for (field, value) in [
            ("safety_weight", self.safety_weight),
            ("height_weight", self.height_weight),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::InvalidOption {
                    field,
                    rule: ">= 0",
                    value,
                });
            }
        }
        Ok(())
    }

    /// Cost of the hand-over along `edge`.
    #[inline]
    pub fn cost(&self, edge: &Edge) -> Real {
        self.step_cost
            + self.safety_weight * (1.0 - 2.0 * edge.depth).max(0.0)
            + self.height_weight * edge.height.max(0.0)
    }
}

/// A policy instance `Phi^(G_s)`: the policy driven to one goal point, with its priority.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Instance {
    /// The policy's id.
    pub policy: usize,
    /// The goal point `G_s` the deadbeat control drives to.
    pub goal: Apex,
    /// Priority `P` (lower runs first); `0` for goal policies.
    pub priority: Real,
    /// The policy this instance prepares (`None` for goal policies).
    pub prepares: Option<usize>,
}

/// The planner's result: an instance per reachable policy and their total order.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    goal: Apex,
    instances: Vec<Option<Instance>>,
    order: Vec<usize>,
}

impl Plan {
    /// The goal apex planned for.
    #[inline]
    pub fn goal(&self) -> Apex {
        self.goal
    }

    /// The instance of policy `id`, `None` when it cannot reach the goal.
    #[inline]
    pub fn instance(&self, id: usize) -> Option<&Instance> {
        self.instances.get(id).and_then(Option::as_ref)
    }

    /// All instances by policy id.
    #[inline]
    pub fn instances(&self) -> &[Option<Instance>] {
        &self.instances
    }

    /// Instantiated policy ids by increasing priority (ties by id): the total order.
    #[inline]
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    /// Number of instantiated policies.
    #[inline]
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// `true` when no policy was instantiated (never the case for a successful plan).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// The global domain: the union of the instantiated policies' domains.
    pub fn global_domain(&self, policies: &[Policy]) -> GlobalDomain {
        GlobalDomain::new(policies, self.order.iter().copied())
    }

    /// `x` lies in the global domain (some instantiated policy's domain holds it; exact). For many
    /// queries build [`Plan::global_domain`] once.
    pub fn in_global_domain(&self, model: &Model, policies: &[Policy], x: &Apex) -> bool {
        self.global_domain(policies).contains(model, policies, x)
    }

    fn from_instances(goal: Apex, instances: Vec<Option<Instance>>) -> Self {
        let mut order: Vec<usize> = instances.iter().flatten().map(|i| i.policy).collect();
        order.sort_by(|&a, &b| {
            let (pa, pb) = (
                instances[a].map_or(Real::INFINITY, |i| i.priority),
                instances[b].map_or(Real::INFINITY, |i| i.priority),
            );
            pa.total_cmp(&pb).then(a.cmp(&b))
        });
        Self {
            goal,
            instances,
            order,
        }
    }
}

/// Goal policies instantiated at the goal (Table I, lines 3-8).
fn goal_instances(
    model: &Model,
    policies: &[Policy],
    graph: &PreparesGraph,
    goal: &Apex,
) -> Result<Vec<Option<Instance>>> {
    if graph.policy_count() != policies.len() {
        return Err(Error::GraphMismatch {
            graph: graph.policy_count(),
            policies: policies.len(),
        });
    }
    let instances: Vec<Option<Instance>> = policies
        .iter()
        .map(|p| {
            p.goal_contains(model, goal).then_some(Instance {
                policy: p.id(),
                goal: *goal,
                priority: 0.0,
                prepares: None,
            })
        })
        .collect();
    if instances.iter().all(Option::is_none) {
        return Err(Error::GoalNotFeasible { goal: *goal });
    }
    Ok(instances)
}

/// Relaxes the edge `j -> i` (Table I, lines 13-17); returns `true` when `P(j)` fell.
fn relax(instances: &mut [Option<Instance>], edge: &Edge, options: &PlannerOptions) -> bool {
    let Some(prepared) = instances[edge.to] else {
        return false;
    };
    let candidate = prepared.priority + options.cost(edge);
    let current = instances[edge.from].map_or(Real::INFINITY, |i| i.priority);
    if candidate < current {
        instances[edge.from] = Some(Instance {
            policy: edge.from,
            goal: edge.witness,
            priority: candidate,
            prepares: Some(edge.to),
        });
        true
    } else {
        false
    }
}

#[derive(Debug, PartialEq)]
struct Queued(Real, usize);

impl Eq for Queued {}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        // Min-heap on priority, then on id.
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Plans for `goal` with a priority queue (Dijkstra): each policy is settled once.
pub fn plan(
    model: &Model,
    policies: &[Policy],
    graph: &PreparesGraph,
    goal: &Apex,
    options: &PlannerOptions,
) -> Result<Plan> {
    options.validate()?;
    let mut instances = goal_instances(model, policies, graph, goal)?;
    let mut heap: BinaryHeap<Queued> = instances
        .iter()
        .flatten()
        .map(|i| Queued(i.priority, i.policy))
        .collect();
    let mut settled = vec![false; policies.len()];
    while let Some(Queued(priority, i)) = heap.pop() {
        if settled[i] || instances[i].is_none_or(|inst| inst.priority < priority) {
            continue;
        }
        settled[i] = true;
        for edge in graph.preparing(i) {
            if !settled[edge.from] && relax(&mut instances, edge, options) {
                if let Some(inst) = instances[edge.from] {
                    heap.push(Queued(inst.priority, edge.from));
                }
            }
        }
    }
    let plan = Plan::from_instances(*goal, instances);
    tracing::debug!(instantiated = plan.len(), "plan built");
    Ok(plan)
}

/// Plans for `goal` exactly as the paper's Table I: a FIFO of instances, re-pushed whenever their
/// priority falls (label correcting). Same priorities as [`plan`], more work.
pub fn plan_fifo(
    model: &Model,
    policies: &[Policy],
    graph: &PreparesGraph,
    goal: &Apex,
    options: &PlannerOptions,
) -> Result<Plan> {
    options.validate()?;
    let mut instances = goal_instances(model, policies, graph, goal)?;
    let mut fifo: VecDeque<usize> = instances.iter().flatten().map(|i| i.policy).collect();
    while let Some(i) = fifo.pop_front() {
        for edge in graph.preparing(i) {
            if relax(&mut instances, edge, options) {
                fifo.push_back(edge.from);
            }
        }
    }
    Ok(Plan::from_instances(*goal, instances))
}
