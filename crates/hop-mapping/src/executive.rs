//! The replanning executive: the reactive executive over a map that it corrects as it runs.
//!
//! At every apex it first writes what was sensed since the last apex (the touchdown, the scan)
//! into the map; if the map changed it repairs the policies and the graph, plans again for the
//! goal (a full Dijkstra: about a millisecond, cheaper than tracking which priorities can change)
//! and rebuilds the domain index; then it decides as the reactive executive does: the instance of
//! lowest priority whose domain holds the measured apex, and the deadbeat control to its goal.

use std::time::{Duration, Instant};

use hop_dynamics::flight::touchdown;
use hop_dynamics::map::{liftoff_position, liftoff_velocity};
use hop_dynamics::{Apex, Interval, Real};
use hop_executive::{Decision, DomainIndex, HandOver, PlanView};
use hop_graph::GraphOptions;
use hop_planner::{Plan, PlannerOptions};
use hop_regions::GenerationParams;
use hop_sim::{Command, Controller, Observation};
use hop_terrain::Terrain;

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
    /// Nothing is known but what was observed (`unknown_beyond`): commit only to hops whose
    /// descent, stance, ascent to the goal point and the descent after it (onto the policy the
    /// goal prepares) lie in observed terrain, when any holding instance has one
    /// (`MappingExecutive::hop_is_observed`). The map elsewhere is a guess the planner plans
    /// over, never one the hopper lands on.
    pub observed_only: bool,
}

/// How much nearer the goal (in `y`) a scouting hop's goal point must be than the apex, m
/// (`MappingExecutive`'s observed-only rule).
const SCOUT_STEP: Real = 0.05;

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
    /// With [`MappingSetup::observed_only`]: `true` when no hand-over of a holding policy stayed
    /// over observed terrain, so the hop chosen (the plan's) lands on or flies over a guess.
    pub unobserved: bool,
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
    /// Per decision: the span of the selected policy's section.
    sections: Vec<Option<Interval>>,
    /// Priority of the last instance chosen under the current plan.
    last_priority: Option<Real>,
}

impl MappingExecutive {
    /// Deploys over `network` (built on the prior map) with its `plan`.
    pub fn new(network: Network, plan: Plan, setup: MappingSetup) -> Result<Self> {
        // The map keeps the prior's section lattice where nothing changed, so a repair keeps
        // the policies there (`Map::on_lattice`).
        let map = Map::on_lattice(
            network.model.ground(),
            &network.generated.sections,
            setup.map,
        )?;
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
            sections: Vec::new(),
            last_priority: None,
        })
    }

    /// The current plan's queries (`None` when planning failed on the current map).
    pub fn view(&self) -> Option<PlanView<'_>> {
        Some(PlanView {
            model: &self.network.model,
            policies: &self.network.generated.policies,
            plan: self.plan.as_ref()?,
            index: &self.index,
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

    /// Per decision: the span of the selected policy's section (its policy ids change at every
    /// repair, so the span is kept, not the id).
    pub fn sections(&self) -> &[Option<Interval>] {
        &self.sections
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
        // The last choice's policy, by what survives a repair's renumbering: its section's ends
        // and its kind and level.
        let last_policy = self
            .decisions
            .last()
            .copied()
            .flatten()
            .and_then(|d| self.network.generated.policies.get(d.policy))
            .map(|p| (p.section().span(), p.kind(), p.level()));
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
        // Progress is measured against the last choice's priority under the new plan (the old
        // plan's numbers mean nothing to it): its policy's instance priority, the least value of
        // its hand-overs; none when that policy is no instance any more.
        self.last_priority = self.plan.as_ref().and_then(|plan| {
            let (span, kind, level) = last_policy?;
            let p =
                n.generated.policies.iter().find(|p| {
                    p.section().span() == span && p.kind() == kind && p.level() == level
                })?;
            plan.instance(p.id()).map(|i| i.priority)
        });
        if let Some(plan) = &self.plan {
            self.index = DomainIndex::new(&n.generated.policies, plan, 0.25);
        }
        log
    }

    /// Whether the hop of policy `p` from `measured` to the goal point `goal`, followed by the
    /// descent onto the section of `next` (none for a goal instance), stays over observed
    /// terrain: the stretch from the apex over the touchdown point, the stance shift to the
    /// liftoff point, the ascent to `goal` and the descent from there to the next touchdown.
    /// Every arc of a hop is monotone in `y` and the stance shift runs along the surface, so the
    /// hull of those points holds all the terrain the hop can meet up to the next landing.
    fn hop_is_observed(&self, p: usize, measured: &Apex, goal: &Apex, next: Option<usize>) -> bool {
        let policies = &self.network.generated.policies;
        let Some(p) = policies.get(p) else {
            return false;
        };
        let params = self.network.model.params();
        let Some(td) = touchdown(params, measured, p.surface_height()) else {
            return false;
        };
        let Some(v) = liftoff_velocity(params, goal, p.surface_height()) else {
            return false;
        };
        let liftoff = liftoff_position(params, goal, v);
        let (mut lo, mut hi) = (measured.y.min(td.y), measured.y.max(td.y));
        for y in [liftoff, goal.y] {
            (lo, hi) = (lo.min(y), hi.max(y));
        }
        if let Some(next) = next {
            let Some(td_next) = policies
                .get(next)
                .and_then(|q| touchdown(params, goal, q.surface_height()))
            else {
                return false;
            };
            (lo, hi) = (lo.min(td_next.y), hi.max(td_next.y));
        }
        lo <= hi && self.map.is_seen(Interval::new(lo, hi))
    }

    /// The hand-overs from policy `id` under the current plan, as `(goal point, next policy,
    /// value)` with `value = cost + P(next)` (the goal instance: the goal, none, 0). The plan's
    /// own instance is the one of least value; the others are every edge to an instance.
    fn options(&self, plan: &Plan, id: usize) -> Vec<(Apex, Option<usize>, Real)> {
        let mut out = Vec::new();
        if let Some(instance) = plan.instance(id) {
            if instance.prepares.is_none() {
                out.push((instance.goal, None, instance.priority));
            }
        }
        let edges = self.network.graph.edges();
        let first = edges.partition_point(|e| e.from < id);
        for e in edges[first..].iter().take_while(|e| e.from == id) {
            if let Some(next) = plan.instance(e.to) {
                out.push((
                    e.witness,
                    Some(e.to),
                    self.setup.planner.cost(e) + next.priority,
                ));
            }
        }
        out
    }

    /// The decision at `measured` over the current plan, with the policy it hands over to.
    fn decide_at(&self, measured: &Apex) -> Option<(Decision, Option<usize>)> {
        let view = self.view()?;
        let plan = view.plan;
        let n = &self.network;
        let policies = &n.generated.policies;
        let holds = |id: &usize| view.holds(*id, measured);
        let candidates = self.index.candidates(measured.y);
        let last = self.last_priority.unwrap_or(Real::INFINITY);
        let decide = |id: usize, goal: Apex, next: Option<usize>, value: Real| {
            let control = policies.get(id)?.control(&n.model, measured, &goal)?;
            Some((
                Decision {
                    policy: id,
                    goal,
                    priority: value,
                    control,
                },
                next,
            ))
        };
        if self.setup.observed_only {
            // Every hand-over of every holding policy whose hop stays over observed terrain: the
            // least value among those that make progress (value below the last choice's, so
            // that the choice cannot loop while the plan stands); else the least value among
            // those that scout (the goal point at least `SCOUT_STEP` nearer the goal than the
            // apex: the next scan reaches farther, and each such hop gains ground, so they
            // cannot loop either); else the least value.
            let to_goal = |y: Real| (y - self.setup.goal.y).abs();
            let scouts = |goal: &Apex| to_goal(goal.y) < to_goal(measured.y) - SCOUT_STEP;
            let mut progress: Option<(Real, usize, Apex, Option<usize>)> = None;
            let mut scout: Option<(Real, usize, Apex, Option<usize>)> = None;
            let mut any: Option<(Real, usize, Apex, Option<usize>)> = None;
            let beaten = |best: &Option<(Real, usize, Apex, Option<usize>)>, value: Real| {
                best.is_some_and(|(v, ..)| v <= value)
            };
            for id in candidates.iter().copied().filter(|id| holds(id)) {
                for (goal, next, value) in self.options(plan, id) {
                    if beaten(&any, value)
                        && (value >= last || beaten(&progress, value))
                        && (!scouts(&goal) || beaten(&scout, value))
                    {
                        continue;
                    }
                    if !self.hop_is_observed(id, measured, &goal, next) {
                        continue;
                    }
                    let option = Some((value, id, goal, next));
                    if !beaten(&any, value) {
                        any = option;
                    }
                    if value < last && !beaten(&progress, value) {
                        progress = option;
                    }
                    if scouts(&goal) && !beaten(&scout, value) {
                        scout = option;
                    }
                }
            }
            if let Some((value, id, goal, next)) = progress.or(scout).or(any) {
                return decide(id, goal, next, value);
            }
        }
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
        let mut holding = candidates.iter().copied().filter(|id| holds(id));
        let id = if self.setup.observed_handover {
            // Only instances that make progress along this plan (priority below the last one's),
            // so that preferring observed ground cannot loop; the best of them by observed steps.
            let progress = |id: &usize| plan.instance(*id).is_some_and(|i| i.priority < last);
            let first = view.select(measured);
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
        decide(id, instance.goal, instance.prepares, instance.priority)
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
        let chosen = self.decide_at(measured);
        if let (true, Some((d, next))) = (self.setup.observed_only, chosen) {
            let unobserved = !self.hop_is_observed(d.policy, measured, &d.goal, next);
            if let Some(log) = self.log.last_mut() {
                log.unobserved = unobserved;
            }
        }
        let decision = chosen.map(|(d, _)| d);
        let policies = &self.network.generated.policies;
        let name = |id: usize| policies.get(id).map(|p| p.name().to_string());
        let next = chosen.and_then(|(_, next)| next).and_then(name);
        self.names
            .push((decision.and_then(|d| name(d.policy)), next));
        self.sections.push(
            decision
                .and_then(|d| policies.get(d.policy))
                .map(|p| p.section().span()),
        );
        self.decisions.push(decision);
        self.last_priority = decision.map(|d| d.priority);
        decision.map(|d| Command {
            goal: Some(d.goal),
            surface: policies.get(d.policy).map(|p| p.surface_height()),
            ..Command::with_policy(d.control, d.policy)
        })
    }
}

/// What a SLIP gait asks of the plan ([`hop_executive::SlipGait`]): the current plan's answers
/// over the current network, and the current map as the gait's map. `selected_at` is the
/// reactive executive's choice (the highest-priority domain holding the apex), an approximation
/// of this executive's own, which over unknown terrain may prefer an observed hand-over.
impl HandOver for MappingExecutive {
    fn hand_over_depth(&self, from: usize, x: &Apex) -> Option<Real> {
        self.view()?.hand_over_depth(from, x)
    }

    fn is_goal_instance(&self, from: usize) -> bool {
        self.view().is_some_and(|v| v.is_goal_instance(from))
    }

    fn selected_at(&self, x: &Apex) -> Option<(Real, Real)> {
        self.view()?.selected_at(x)
    }

    fn priority(&self, id: usize) -> Option<Real> {
        self.plan.as_ref()?.instance(id).map(|i| i.priority)
    }

    fn gait_terrain(&self) -> Option<&Terrain> {
        Some(self.map.terrain())
    }
}
