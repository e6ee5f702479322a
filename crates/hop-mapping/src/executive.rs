//! The replanning executive: the reactive executive over a map that it corrects as it runs.
//!
//! At every apex it first writes what was sensed since the last apex (the touchdown, the scan)
//! into the map; if the map changed it repairs the policies and the graph, plans again for the
//! goal (a full Dijkstra: about a millisecond, cheaper than tracking which priorities can change)
//! and rebuilds the domain index; then it decides as the reactive executive does: the instance of
//! lowest priority whose domain holds the measured apex, and the deadbeat control to its goal.

use std::time::{Duration, Instant};

use hop_dynamics::{Apex, Interval, Real};
use hop_executive::{Decision, DomainIndex};
use hop_graph::GraphOptions;
use hop_planner::{Plan, PlannerOptions};
use hop_regions::GenerationParams;
use hop_sim::{Command, Controller, Observation};

use crate::Result;
use crate::map::{Map, MapOptions};
use crate::repair::{Network, RepairStats, repair};

/// Everything the executive needs besides the network: how to regenerate, search and plan.
#[derive(Debug, Clone)]
pub struct MappingSetup {
    /// Policy generation parameters.
    pub generation: GenerationParams,
    /// Graph construction options.
    pub graph: GraphOptions,
    /// Planner weights.
    pub planner: PlannerOptions,
    /// The goal apex.
    pub goal: Apex,
    /// Map update options.
    pub map: MapOptions,
    /// Hand over only onto observed ground when possible (a hopper with a forward scan): among
    /// the instances whose domain holds the apex, the first by priority whose prepared policy's
    /// section was observed, else the first.
    pub observed_handover: bool,
}

/// The stretch a touchdown at `y` stands for: the section under it, else `half` either side.
fn footprint(sections: &[hop_regions::Section], half: Real, y: Real) -> Interval {
    let i = sections.partition_point(|s| s.end < y);
    match sections.get(i) {
        Some(s) if s.start <= y => s.span(),
        _ => Interval::new(y - half, y + half),
    }
}

/// What the executive did at one apex.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HopLog {
    /// Apex index in the run.
    pub hop: usize,
    /// Stretches of the map changed by what was sensed since the last apex.
    pub map_changes: usize,
    /// The repair (all zero when the map did not change).
    pub repair: RepairStats,
    /// Time of the replanning (zero when the map did not change).
    pub plan_time: Duration,
    /// `true` when the planner failed on the new map (no instance is left).
    pub plan_failed: bool,
}

/// The mapping executive, a [`Controller`].
#[derive(Debug)]
pub struct MappingExecutive {
    setup: MappingSetup,
    map: Map,
    network: Network,
    plan: Option<Plan>,
    index: DomainIndex,
    pending: Vec<Observation>,
    log: Vec<HopLog>,
    decisions: Vec<Option<Decision>>,
    /// Per decision: the selected policy's name and the name of the one it prepares.
    names: Vec<(Option<String>, Option<String>)>,
    /// Priority of the last instance chosen under the current plan.
    last_priority: Option<Real>,
}

impl MappingExecutive {
    /// Deploys over `network` (built on the prior map) with its `plan`.
    pub fn new(network: Network, plan: Plan, setup: MappingSetup) -> Result<Self> {
        let map = Map::new(network.model.ground(), setup.map)?;
        let index = DomainIndex::new(&network.generated.policies, &plan, 0.25);
        Ok(Self {
            setup,
            map,
            network,
            plan: Some(plan),
            index,
            pending: Vec::new(),
            log: Vec::new(),
            decisions: Vec::new(),
            names: Vec::new(),
            last_priority: None,
        })
    }

    /// The current map.
    pub fn map(&self) -> &Map {
        &self.map
    }

    /// The current policies and graph.
    pub fn network(&self) -> &Network {
        &self.network
    }

    /// The current plan (`None` after the planner failed on a new map).
    pub fn plan(&self) -> Option<&Plan> {
        self.plan.as_ref()
    }

    /// One entry per apex decided.
    pub fn log(&self) -> &[HopLog] {
        &self.log
    }

    /// Per decision: the selected policy's name and that of the policy it hands over to (names,
    /// not ids: ids change with every repair).
    pub fn names(&self) -> &[(Option<String>, Option<String>)] {
        &self.names
    }

    /// Every decision, in order (`None`: no policy).
    pub fn decisions(&self) -> &[Option<Decision>] {
        &self.decisions
    }

    /// Writes the pending observations; repairs and replans when the map changed.
    fn update(&mut self, hop: usize) -> HopLog {
        let mut log = HopLog {
            hop,
            ..HopLog::default()
        };
        let pending = std::mem::take(&mut self.pending);
        let sections = &self.network.generated.sections;
        let half = 0.5 * self.setup.generation.section_length;
        for o in &pending {
            let changes = self.map.observe(o, |y| footprint(sections, half, y));
            log.map_changes += changes.len();
        }
        if log.map_changes == 0 {
            return log;
        }
        let s = &self.setup;
        match repair(&self.network, self.map.terrain(), &s.generation, &s.graph) {
            Ok((network, stats)) => {
                self.network = network;
                log.repair = stats;
            }
            Err(e) => {
                tracing::warn!(%e, "repair failed");
                log.plan_failed = true;
                self.plan = None;
                return log;
            }
        }
        self.last_priority = None;
        let t = Instant::now();
        let n = &self.network;
        self.plan = hop_planner::plan(
            &n.model,
            &n.generated.policies,
            &n.graph,
            &s.goal,
            &s.planner,
        )
        .ok();
        log.plan_time = t.elapsed();
        log.plan_failed = self.plan.is_none();
        if let Some(plan) = &self.plan {
            self.index = DomainIndex::new(&n.generated.policies, plan, 0.25);
        }
        log
    }

    /// The decision at `measured` over the current plan.
    fn decide_at(&self, measured: &Apex) -> Option<Decision> {
        let plan = self.plan.as_ref()?;
        let n = &self.network;
        let policies = &n.generated.policies;
        let holds = |id: &usize| {
            policies.get(*id).is_some_and(|p| {
                p.domain_box().is_some_and(|b| b.contains(measured))
                    && p.domain_contains(&n.model, measured)
            })
        };
        // How many hand-overs along the plan from `id` land on observed ground (at most 2; a
        // goal instance ends the chain on the ground it stands on).
        let observed_steps = |id: usize| {
            let mut steps = 0;
            let mut at = id;
            while steps < 2 {
                let Some(next) = plan.instance(at).and_then(|inst| inst.prepares) else {
                    return 2;
                };
                if !policies
                    .get(next)
                    .is_some_and(|p| self.map.is_seen(p.section().span()))
                {
                    break;
                }
                steps += 1;
                at = next;
            }
            steps
        };
        let mut holding = self
            .index
            .candidates(measured.y)
            .iter()
            .copied()
            .filter(|id| holds(id));
        let id = if self.setup.observed_handover {
            // Only instances that make progress along this plan (priority below the last one's),
            // so that preferring observed ground cannot loop; the best of them by observed steps.
            let last = self.last_priority.unwrap_or(Real::INFINITY);
            let progress = |id: &usize| plan.instance(*id).is_some_and(|i| i.priority < last);
            let first = self
                .index
                .candidates(measured.y)
                .iter()
                .copied()
                .find(|id| holds(id));
            let mut best: Option<(usize, usize)> = None;
            for id in holding.filter(progress) {
                let steps = observed_steps(id);
                if best.is_none_or(|(s, _)| steps > s) {
                    best = Some((steps, id));
                }
                if steps == 2 {
                    break;
                }
            }
            best.map(|(_, id)| id).or(first)?
        } else {
            holding.next()?
        };
        let instance = plan.instance(id)?;
        let control = policies[id].control(&n.model, measured, &instance.goal)?;
        Some(Decision {
            policy: id,
            goal: instance.goal,
            priority: instance.priority,
            control,
        })
    }
}

impl Controller for MappingExecutive {
    fn observe(&mut self, observation: &Observation) {
        self.pending.push(observation.clone());
    }

    fn decide(&mut self, measured: &Apex) -> Option<Command> {
        let hop = self.decisions.len();
        let log = self.update(hop);
        self.log.push(log);
        let decision = self.decide_at(measured);
        let policies = &self.network.generated.policies;
        let name = |id: usize| policies.get(id).map(|p| p.name().to_string());
        let next = decision
            .and_then(|d| self.plan.as_ref()?.instance(d.policy)?.prepares)
            .and_then(name);
        self.names
            .push((decision.and_then(|d| name(d.policy)), next));
        self.decisions.push(decision);
        self.last_priority = decision.map(|d| d.priority);
        decision.map(|d| Command::with_policy(d.control, d.policy))
    }
}
