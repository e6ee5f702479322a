//! The versioned JSON trace of a scenario's policies and runs (schema: `docs/trace.md`).

use hop_dynamics::{Apex, Control, Real, Vector2};
use hop_regions::Policy;
use hop_sim::{CrashCause, Outcome, Run};
use serde::{Deserialize, Serialize};

use crate::table::{Num, num, range};

/// Version of the trace schema written by [`trace_json`]. Bumped on any incompatible change;
/// adding a field is compatible.
pub const TRACE_VERSION: u32 = 1;

/// How the planner instantiated a policy: its priority, chosen goal and the policy it prepares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InstanceInfo {
    /// Priority `P` (cost to the global goal; lower is tried first).
    pub priority: Real,
    /// The goal point `G_s` chosen for the instance.
    pub goal: Apex,
    /// Id of the policy the instance prepares (`None` for a goal policy).
    pub prepares: Option<usize>,
}

/// Everything a trace is made of.
#[derive(Debug, Clone, Copy)]
pub struct TraceInput<'a> {
    /// Scenario name.
    pub scenario: &'a str,
    /// Every policy, `id` = index.
    pub policies: &'a [Policy],
    /// The planner's instances by policy id (`None`, or a short slice, for uninstantiated ones).
    pub instances: &'a [Option<InstanceInfo>],
    /// The runs, each with its controller's name (`"reactive"`, `"open_loop"`, ...).
    pub runs: &'a [(&'a str, &'a Run)],
}

/// The whole trace (schema version [`TRACE_VERSION`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    /// Schema version, [`TRACE_VERSION`].
    pub version: u32,
    /// Scenario name.
    pub scenario: String,
    /// The plant of the runs: `ball` or `slip` (absent in older traces: `ball`).
    #[serde(default = "ball_plant")]
    pub plant: String,
    /// Every policy.
    pub policies: Vec<TracePolicy>,
    /// Every run.
    pub runs: Vec<TraceRun>,
}

/// A policy of the trace.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TracePolicy {
    /// Dense id.
    pub id: usize,
    /// Readable name `s<section>.<kind>.e<level>`.
    pub name: String,
    /// Kind: `ff`, `bb`, `fb`, `bf`, `fs`, `bs`.
    pub kind: String,
    /// Energy level index.
    pub level: usize,
    /// Section index.
    pub section: usize,
    /// Left end of the section, m.
    pub y_start: Num,
    /// Right end of the section, m.
    pub y_end: Num,
    /// Real ground height of the section, m.
    pub height: Num,
    /// `R_V`, m/s.
    pub speed_in: [Num; 2],
    /// Outgoing speed range, m/s.
    pub speed_out: [Num; 2],
    /// `R_E` as equivalent height above the virtual surface, m.
    pub energy: [Num; 2],
    /// Minimum apex height above the virtual surface, m.
    pub h_min: Num,
    /// Allowed gain.
    pub k: [Num; 2],
    /// Allowed surface angle, rad.
    pub theta: [Num; 2],
    /// Allowed stance shift, m.
    pub dy: [Num; 2],
    /// Whether `G_f` is exact.
    pub goal_exact: bool,
    /// Instance priority; `null` when not instantiated.
    pub priority: Num,
    /// Instance goal `[y, z, yd]`; `null` when not instantiated.
    pub goal: Option<[Num; 3]>,
    /// Id of the prepared policy; `null` for a goal policy or when not instantiated.
    pub prepares: Option<usize>,
}

/// A crash of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TraceCrash {
    /// Where, `[y, z]`: the ball's body on the virtual terrain, a SLIP's foot (see
    /// `hop_sim::Outcome::Crashed`).
    pub point: [Num; 2],
    /// Human-readable cause.
    pub cause: String,
    /// Machine-readable cause: `wall`, `hole`, `off_map`, `stance_shift`, `no_liftoff`,
    /// `start_inside`, and for a SLIP `leg_in_terrain`, `leg_bottomed_out`, `fell_over`,
    /// `stance_blocked`, `no_compression`, `stance_stalled`.
    pub kind: String,
    /// Piece index for `wall` and `hole`, else `null`.
    pub piece: Option<usize>,
}

/// One apex of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TraceApex {
    /// Apex time, s.
    pub time: Num,
    /// True state `[y, z, yd]`.
    pub state: [Num; 3],
    /// Measured state `[y, z, yd]`.
    pub measured: [Num; 3],
    /// Id of the policy that chose the control; `null` without one (open loop, final apex).
    pub policy: Option<usize>,
    /// The *applied* control `[k, theta, dy]` (after actuation error); `null` when none.
    pub control: Option<[Num; 3]>,
    /// The *commanded* control `[k, theta, dy]` (the controller's output); `null` when none.
    pub commanded: Option<[Num; 3]>,
    /// Touchdown point `[y, z]` of the following bounce; `null` when none.
    pub touchdown: Option<[Num; 2]>,
    /// Liftoff point `[y, z]` of the following bounce; `null` when none.
    pub liftoff: Option<[Num; 2]>,
    /// SLIP plant only (`null` for the ball and at the final apex; absent in older traces): the
    /// stance of the following bounce.
    #[serde(default)]
    pub slip: Option<TraceSlip>,
}

/// The SLIP stance of one bounce (for a SLIP, `touchdown` and `liftoff` are body positions).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TraceSlip {
    /// Applied `[touchdown angle (rad), K_c (N/m), K_d (N/m)]`.
    pub control: [Num; 3],
    /// Foot position `[y, z]` on the real ground.
    pub foot: [Num; 2],
    /// Stance duration, s.
    pub stance_duration: Num,
    /// Shortest leg during stance, m.
    pub min_leg: Num,
    /// Leg angle at the end of the stance, rad.
    pub liftoff_angle: Num,
    /// Deadbeat residual of the gait controller (flat ground), `null` for a replayed control.
    pub residual: Num,
    /// Deadbeat iterations, `null` for a replayed control.
    pub iterations: Option<usize>,
    /// Ground height the gait controller solved for, `null` when unknown.
    pub planned_ground: Num,
    /// A recovery hop of the gait controller (its next apex aimed into a domain of the plan,
    /// not at the goal point); `false` when absent (older traces).
    #[serde(default)]
    pub recovery: bool,
}

/// One run of the trace.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TraceRun {
    /// Controller name (`reactive`, `open_loop`, ...).
    pub controller: String,
    /// `reached_goal`, `crashed`, `no_policy`, `out_of_hops` or `invalid`.
    pub outcome: String,
    /// Human-readable outcome.
    pub message: String,
    /// The crash; `null` unless `outcome` is `crashed`.
    pub crash: Option<TraceCrash>,
    /// Bounces made.
    pub hops: usize,
    /// Every apex, the start first.
    pub apexes: Vec<TraceApex>,
}

fn vec2(v: Vector2) -> [Num; 2] {
    [num(v.x), num(v.y)]
}

fn apex3(a: &Apex) -> [Num; 3] {
    [num(a.y), num(a.z), num(a.yd)]
}

fn control3(u: &Control) -> [Num; 3] {
    [num(u.k), num(u.theta), num(u.dy)]
}

fn crash(outcome: &Outcome) -> Option<TraceCrash> {
    let Outcome::Crashed { point, cause } = outcome else {
        return None;
    };
    let (kind, piece) = match cause {
        CrashCause::Wall { piece } => ("wall", Some(*piece)),
        CrashCause::Hole { piece } => ("hole", Some(*piece)),
        CrashCause::OffMap => ("off_map", None),
        CrashCause::StanceShift => ("stance_shift", None),
        CrashCause::NoLiftoff => ("no_liftoff", None),
        CrashCause::StartInside => ("start_inside", None),
        CrashCause::LegInTerrain => ("leg_in_terrain", None),
        CrashCause::LegBottomedOut => ("leg_bottomed_out", None),
        CrashCause::FellOver => ("fell_over", None),
        CrashCause::StanceBlocked => ("stance_blocked", None),
        CrashCause::NoCompression => ("no_compression", None),
        CrashCause::StanceStalled => ("stance_stalled", None),
    };
    Some(TraceCrash {
        point: vec2(*point),
        cause: cause.to_string(),
        kind: kind.to_string(),
        piece,
    })
}

impl TracePolicy {
    fn new(p: &Policy, instance: Option<&InstanceInfo>) -> Self {
        let s = p.section();
        let u = p.controls();
        Self {
            id: p.id(),
            name: p.name().to_string(),
            kind: p.kind().name().to_string(),
            level: p.level(),
            section: s.index,
            y_start: num(s.start),
            y_end: num(s.end),
            height: num(s.height),
            speed_in: range(p.speed_in()),
            speed_out: range(p.speed_out()),
            energy: range(p.energy()),
            h_min: num(p.min_height()),
            k: range(u.k),
            theta: range(u.theta),
            dy: range(u.dy),
            goal_exact: p.goal_is_exact(),
            priority: instance.and_then(|i| num(i.priority)),
            goal: instance.map(|i| apex3(&i.goal)),
            prepares: instance.and_then(|i| i.prepares),
        }
    }
}

impl TraceRun {
    /// The trace of one run driven by `controller`.
    pub fn new(controller: &str, run: &Run) -> Self {
        let apexes = run
            .apexes
            .iter()
            .map(|r| TraceApex {
                time: num(r.time),
                state: apex3(&r.state),
                measured: apex3(&r.measured),
                policy: r.command.and_then(|c| c.policy),
                control: r.applied.as_ref().map(control3),
                commanded: r.command.as_ref().map(|c| control3(&c.control)),
                touchdown: r.touchdown.map(vec2),
                liftoff: r.liftoff.map(vec2),
                slip: r.slip.as_ref().map(|s| {
                    let solve = r.command.and_then(|c| c.slip).filter(|c| c.iterations > 0);
                    TraceSlip {
                        control: [
                            num(s.control.touchdown_angle),
                            num(s.control.compression),
                            num(s.control.decompression),
                        ],
                        foot: vec2(s.foot),
                        stance_duration: num(s.stance_duration),
                        min_leg: num(s.min_leg),
                        liftoff_angle: num(s.liftoff_angle),
                        residual: solve.and_then(|c| num(c.residual)),
                        iterations: solve.map(|c| c.iterations),
                        planned_ground: s.planned_ground.and_then(num),
                        recovery: r.command.and_then(|c| c.slip).is_some_and(|c| c.recovery),
                    }
                }),
            })
            .collect();
        Self {
            controller: controller.to_string(),
            outcome: run.outcome.name().to_string(),
            message: run.outcome.to_string(),
            crash: crash(&run.outcome),
            hops: run.hops(),
            apexes,
        }
    }
}

fn ball_plant() -> String {
    "ball".to_string()
}

/// The typed trace of `input`.
pub fn trace(input: &TraceInput<'_>) -> Trace {
    let policies = input
        .policies
        .iter()
        .map(|p| {
            let instance = input.instances.get(p.id()).and_then(Option::as_ref);
            TracePolicy::new(p, instance)
        })
        .collect();
    let runs = input
        .runs
        .iter()
        .map(|(controller, run)| TraceRun::new(controller, run))
        .collect();
    let slip = input
        .runs
        .iter()
        .any(|(_, r)| r.apexes.iter().any(|a| a.slip.is_some()));
    Trace {
        version: TRACE_VERSION,
        scenario: input.scenario.to_string(),
        plant: if slip { "slip" } else { "ball" }.to_string(),
        policies,
        runs,
    }
}

/// The trace of `input` as pretty-printed JSON (schema in `docs/trace.md`). Non-finite numbers
/// are written as `null`.
pub fn trace_json(input: &TraceInput<'_>) -> String {
    // Serialising these plain structs cannot fail (no maps, no custom serialisers).
    serde_json::to_string_pretty(&trace(input)).unwrap_or_default()
}
