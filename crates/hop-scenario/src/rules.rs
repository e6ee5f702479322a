//! Rules that make validation the one gate: what the libraries would reject later is rejected
//! here first, with its field path, and the work a scenario asks for is estimated and bounded.
//!
//! - text fields hold no control characters (they end up in file contents and figures);
//! - energy levels have a non-negative lower end (as policy generation requires);
//! - the work estimate (policies; integration steps of a run) stays within `limits`;
//! - a dry run of policy generation and the planner's goal test (`X_g in G_f` of some policy),
//!   the very library calls `run` makes, so `check` and `run` cannot disagree on them.

use hop_dynamics::{Apex, Real};
use hop_regions::{Model, generate};
use hop_sim::MAX_FLIGHT_STEPS;
use hop_terrain::{Surface, Terrain};

use crate::format::{count, num, range, sig};
use crate::schema::{PoliciesDef, ScenarioDef};
use crate::validate::Checker;
use crate::{Problem, Scenario};

/// Largest amount by which a `theta` bound may exceed pi/2 and be taken as pi/2 (a note says
/// so): `1.5707963267949` is how people write pi/2.
pub const THETA_SLACK: Real = 1e-9;

/// Largest number of policies policy generation makes (mirrors `hop_regions`'s own limit, which
/// the dry run enforces in any case).
pub const MAX_GENERATED_POLICIES: u64 = 1_000_000;

/// Runs of a scenario whose steps the estimate counts: ideal, reactive and open loop.
const RUNS: Real = 3.0;

/// Kinds of policy per section and energy level.
const KINDS: Real = 6.0;

/// The work a scenario asks for, estimated before any of it is done.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WorkEstimate {
    /// Policies: metres of sensed ground / section length x 6 kinds x energy levels (the
    /// estimate policy generation itself uses).
    pub policies: Real,
    /// Longest possible flight, s: up from the lowest floor to the highest apex and back,
    /// `2 sqrt(2 (z_top - z_low) / g)`.
    pub flight_duration: Real,
    /// Integration steps of that flight: `flight_duration / time_step`.
    pub steps_per_flight: Real,
    /// Integration steps of `cargo xtask run`: 3 runs x `max_hops` x `steps_per_flight`.
    pub steps: Real,
}

/// The limits a scenario runs under (its `limits` section).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Largest [`WorkEstimate::policies`].
    pub policies: u64,
    /// Largest [`WorkEstimate::steps`].
    pub simulation_steps: u64,
}

/// `name` and `description` hold no control characters (a description may hold line breaks and
/// tabs).
pub(crate) fn text_fields(c: &mut Checker, def: &ScenarioDef) {
    if let Some(bad) = def.name.chars().find(|ch| ch.is_control()) {
        c.push(
            "name",
            format!("{:?}", def.name),
            format!(
                "must not contain control characters (found {})",
                bad.escape_unicode()
            ),
        );
    }
    if let Some(bad) = def
        .description
        .chars()
        .find(|ch| ch.is_control() && !matches!(ch, '\n' | '\t'))
    {
        c.push(
            "description",
            "",
            format!(
                "must not contain control characters other than line breaks and tabs (found {})",
                bad.escape_unicode()
            ),
        );
    }
}

/// Every energy level starts at zero or above: an equivalent height below the virtual surface
/// is no energy a hopping apex can have, and policy generation rejects it.
pub(crate) fn energy_levels_non_negative(c: &mut Checker, p: &PoliciesDef) {
    for (i, &(lo, hi)) in p.energy_levels.iter().enumerate() {
        if lo.is_finite() && hi.is_finite() && lo <= hi && lo < 0.0 {
            c.push(
                format!("policies.energy_levels[{i}]"),
                range((lo, hi)),
                "the lower end must not be negative (an energy level is a height above the virtual surface)",
            );
        }
    }
}

/// A `theta` bound beyond pi/2 by at most [`THETA_SLACK`] is rounding: noted, and taken as pi/2.
pub(crate) fn theta_rounding(c: &mut Checker, p: &PoliciesDef) {
    let half_pi = std::f64::consts::FRAC_PI_2;
    let (lo, hi) = p.theta;
    for (end, v) in [("lo", -lo), ("hi", hi)] {
        let excess = v - half_pi;
        if excess > 0.0 && excess <= THETA_SLACK {
            c.note(
                "policies.theta",
                // As written: rounded to a few digits it would read as pi/2 already.
                format!("({lo:?}, {hi:?})"),
                format!(
                    "{end} exceeds {}pi/2 by {} (within the rounding slack {}): taken as {}pi/2",
                    if end == "lo" { "-" } else { "" },
                    sig(excess),
                    sig(THETA_SLACK),
                    if end == "lo" { "-" } else { "" },
                ),
            );
        }
    }
}

/// Estimates the work of the scenario and refuses what exceeds `limits` (and the libraries' own
/// hard limits). Needs checked model, terrains and policy values; `label` names the sensed
/// terrain's field.
pub(crate) fn work(
    c: &mut Checker,
    def: &ScenarioDef,
    gravity: Real,
    leg_length: Real,
    terrains: (&Terrain, &Terrain),
    sensed_field: &str,
) -> WorkEstimate {
    let (actual, sensed) = terrains;
    let p = &def.policies;
    let limits = def.limits;
    let hard = MAX_GENERATED_POLICIES;
    if limits.policies > hard {
        c.push(
            "limits.policies",
            limits.policies.to_string(),
            format!("policy generation makes at most {hard} policies"),
        );
    }
    let ground: Real = sensed
        .pieces()
        .iter()
        .filter(|piece| piece.surface == Surface::Ground)
        .map(|piece| piece.length())
        .sum();
    let levels = p.energy_levels.len() as Real;
    let policies = ground / p.section_length * KINDS * levels;
    if !(policies <= limits.policies as Real) {
        c.push(
            sensed_field,
            "",
            format!(
                "{} m of ground in sections of {} m x 6 kinds x {} energy levels make about {} policies, more than limits.policies = {}: use longer sections, or raise limits.policies knowingly (the time and memory of the prepares graph grow with the policy count)",
                num(ground),
                num(p.section_length),
                p.energy_levels.len(),
                count(policies),
                limits.policies
            ),
        );
    }

    // The longest flight: from the lowest floor up to the highest apex and back down.
    let (mut z_low, mut top_ground) = (Real::INFINITY, Real::NEG_INFINITY);
    for t in [actual, sensed] {
        let (lo, hi) = t.height_range();
        z_low = z_low.min(lo).min(t.off_map_height());
        top_ground = top_ground.max(hi);
    }
    let top_energy = p
        .energy_levels
        .iter()
        .map(|&(_, hi)| hi)
        .fold(0.0, Real::max);
    let z_top = (top_ground + leg_length + top_energy).max(def.start.z);
    let flight_duration = 2.0 * (2.0 * (z_top - z_low).max(0.0) / gravity).sqrt();
    let steps_per_flight = flight_duration / def.time_step;
    let steps = RUNS * def.max_hops as Real * steps_per_flight;
    if !(steps_per_flight <= MAX_FLIGHT_STEPS as Real) {
        c.push(
            "time_step",
            num(def.time_step),
            format!(
                "a flight may last {} s, {} steps of this size, more than the simulator's {MAX_FLIGHT_STEPS} steps per flight",
                num(flight_duration),
                count(steps_per_flight)
            ),
        );
    } else if !(steps <= limits.simulation_steps as Real) {
        c.push(
            "time_step",
            num(def.time_step),
            format!(
                "a run may take about {} integration steps (3 runs x max_hops {} x {} steps of a flight of up to {} s), more than limits.simulation_steps = {}: use a larger time_step or fewer max_hops, or raise limits.simulation_steps knowingly",
                count(steps),
                def.max_hops,
                count(steps_per_flight),
                num(flight_duration),
                limits.simulation_steps
            ),
        );
    }
    WorkEstimate {
        policies,
        flight_duration,
        steps_per_flight,
        steps,
    }
}

/// The library calls `run` starts with, done once: policy generation over the sensed terrain
/// and the planner's goal test. Every problem is returned with its field path; a start that no
/// policy's domain holds is a note on `start` (the run ends at once without a policy, which a
/// scenario may mean to show; with `controller: Mapping` the first scan may still give it one).
pub(crate) fn dry_run(scenario: &mut Scenario, sensed_field: &str) -> Vec<Problem> {
    let model = Model::new(scenario.params, &scenario.sensed);
    // The limits `run` generates with: a SLIP's own with `policy_limits: Derived`.
    let (generation, limits) = match scenario.plant {
        hop_sim::Plant::Slip(slip) if scenario.slip_policy_limits => (
            crate::slip_generation(&scenario.params, &slip, &scenario.generation).0,
            "the SLIP-derived k, theta and shifts (plant.policy_limits: Derived)",
        ),
        _ => (
            scenario.generation.clone(),
            "policies.k, theta and the shifts",
        ),
    };
    let generated = match generate(&model, &generation) {
        Ok(g) => g,
        Err(hop_regions::Error::InvalidParameter { field, value }) => {
            return vec![Problem::new(
                format!("policies.{field}"),
                value,
                "rejected by policy generation",
            )];
        }
        Err(hop_regions::Error::TooManyPolicies { estimate, limit }) => {
            return vec![Problem::new(
                sensed_field,
                "",
                format!(
                    "would make about {} policies, more than policy generation's limit of {limit}",
                    count(estimate)
                ),
            )];
        }
    };
    if generated.policies.is_empty() {
        return vec![Problem::new(
            "policies.section_length",
            num(scenario.generation.section_length),
            format!("no ground piece of the {sensed_field} is that long: no policies at all"),
        )];
    }
    let start = scenario.start;
    if !generated
        .policies
        .iter()
        .any(|p| p.domain_contains(&model, &start))
    {
        scenario.notes.push(Problem::new(
            "start",
            apex(&start),
            format!(
                "lies in no domain of the {} policies of the {sensed_field}: the ideal and reactive runs end at once with no_policy (its height above the ground, its speed or a touchdown off every section; with controller: Mapping the first scan may still give it one)",
                generated.policies.len()
            ),
        ));
    }
    let goal = scenario.goal;
    if generated
        .policies
        .iter()
        .any(|p| p.goal_contains(&model, &goal))
    {
        return Vec::new();
    }
    let kind = if goal.yd.abs() <= scenario.generation.stop_speed {
        "a stopping goal"
    } else {
        "a moving goal"
    };
    vec![Problem::new(
        "goal",
        apex(&goal),
        format!(
            "{kind} that lies in no feasible goal set of the {} policies of the {sensed_field}: no policy can reach it (a goal apex must be reachable from a whole domain with a control within {limits})",
            generated.policies.len()
        ),
    )]
}

fn apex(a: &Apex) -> String {
    format!("(y: {}, z: {}, yd: {})", num(a.y), num(a.z), num(a.yd))
}
