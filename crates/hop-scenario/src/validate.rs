//! Validation: every rule of `docs/scenarios.md`, collecting all problems of a file.

use std::f64::consts::FRAC_PI_2;

use hop_dynamics::{Apex, Interval, Params, Real};
use hop_planner::PlannerOptions;
use hop_regions::GenerationParams;
use hop_sim::{
    ActuationError, Disturbances, MeasurementNoise, Plant, Sensing, SimConfig, Tolerance, Wind,
};
use hop_slip::{SlipLimits, SlipParams};
use hop_terrain::{HOLE_DEPTH, PieceSpec, Surface, Terrain};

use crate::format::{num, range};
use crate::rules::{self, Limits, THETA_SLACK, WorkEstimate};
use crate::scenario::{ControllerKind, SensingConfig};
use crate::schema::{
    ControllerDef, PieceDef, PlantDef, PoliciesDef, PolicyLimitsDef, Range, ScenarioDef, StateDef,
};
use crate::{Problem, Result, Scenario, ScenarioError};

/// The largest `policies.k` upper bound (see the message where it is checked).
pub const MAX_GAIN: Real = 8.0;

/// Largest number of gust sinusoids the simulator accepts (mirrors hop-sim's limit).
const MAX_GUST_COMPONENTS: usize = 1024;

/// Slack for comparisons against bounds the user writes as decimals (pi/2, section lengths).
const SLACK: Real = 1e-12;

/// The largest magnitudes a scenario's values may have: far beyond any hopper's, far below where
/// sums overflow, figures lose their axes or a flight takes forever (`docs/scenarios.md`,
/// "Limits").
pub mod magnitude {
    use hop_dynamics::Real;
    /// Horizontal positions (terrain pieces, start, goal), m.
    pub const POSITION: Real = 1e6;
    /// Heights (ground, hole floors, start, goal, the unknown map's guess), m.
    pub const HEIGHT: Real = 1e4;
    /// Speeds (start, goal, the policies' speed ranges), m/s.
    pub const SPEED: Real = 1e3;
    /// Wind forces (constant, gust amplitude), N per kg of the hopper.
    pub const WIND_PER_KG: Real = 1e3;
    /// Errors of the sensed map (`sensed_height_error`, `sensed_error`) and measurement noise, m
    /// or m/s.
    pub const ERROR: Real = 100.0;
    /// The integration time step, s.
    pub const TIME_STEP: Real = 1.0;
    /// Planner weights and step cost.
    pub const WEIGHT: Real = 1e6;
}

/// Collects problems (and notes: what was accepted with a change, such as rounding).
#[derive(Debug, Default)]
pub(crate) struct Checker {
    pub(crate) problems: Vec<Problem>,
    pub(crate) notes: Vec<Problem>,
}

impl Checker {
    /// A note: accepted, but said.
    pub(crate) fn note(
        &mut self,
        field: impl Into<String>,
        value: impl Into<String>,
        message: impl Into<String>,
    ) {
        self.notes.push(Problem::new(field, value, message));
    }

    pub(crate) fn push(
        &mut self,
        field: impl Into<String>,
        value: impl Into<String>,
        message: impl Into<String>,
    ) {
        self.problems.push(Problem::new(field, value, message));
    }

    /// `v` is finite.
    fn finite(&mut self, field: &str, v: Real) -> bool {
        if v.is_finite() {
            true
        } else {
            self.push(field, num(v), "must be a finite number");
            false
        }
    }

    /// `v` is finite and `> 0`.
    fn positive(&mut self, field: &str, v: Real) -> bool {
        if !self.finite(field, v) {
            false
        } else if v <= 0.0 {
            self.push(field, num(v), "must be positive");
            false
        } else {
            true
        }
    }

    /// `v` is finite and `>= 0`; `what` names it in the message.
    fn non_negative(&mut self, field: &str, v: Real, what: &str) -> bool {
        if !self.finite(field, v) {
            false
        } else if v < 0.0 {
            self.push(field, num(v), format!("{what} must not be negative"));
            false
        } else {
            true
        }
    }

    /// `v` is finite and `|v| <= max`; `unit` follows the bound in the message.
    fn within(&mut self, field: &str, v: Real, max: Real, unit: &str) -> bool {
        if !self.finite(field, v) {
            false
        } else if v.abs() > max {
            self.push(
                field,
                num(v),
                format!(
                    "must be at most {}{} in magnitude",
                    num(max),
                    unit_suffix(unit)
                ),
            );
            false
        } else {
            true
        }
    }

    /// [`Checker::positive`] and at most `max`.
    fn positive_within(&mut self, field: &str, v: Real, max: Real, unit: &str) -> bool {
        self.positive(field, v) && self.within(field, v, max, unit)
    }

    /// [`Checker::non_negative`] and at most `max`.
    fn non_negative_within(
        &mut self,
        field: &str,
        v: Real,
        what: &str,
        max: Real,
        unit: &str,
    ) -> bool {
        self.non_negative(field, v, what) && self.within(field, v, max, unit)
    }

    /// [`Checker::range`], each bound at most `max` in magnitude.
    fn range_within(&mut self, field: &str, r: Range, max: Real, unit: &str) -> Option<Interval> {
        let checked = self.range(field, r)?;
        if checked.lo.abs().max(checked.hi.abs()) > max {
            self.push(
                field,
                range(r),
                format!(
                    "bounds must be at most {}{} in magnitude",
                    num(max),
                    unit_suffix(unit)
                ),
            );
            return None;
        }
        Some(checked)
    }

    /// `r` has finite bounds with `lo <= hi`.
    fn range(&mut self, field: &str, r: Range) -> Option<Interval> {
        let (lo, hi) = r;
        if !(lo.is_finite() && hi.is_finite()) {
            self.push(field, range(r), "bounds must be finite numbers");
            None
        } else if lo > hi {
            self.push(field, range(r), "inverted range (lo > hi)");
            None
        } else {
            Some(Interval::new(lo, hi))
        }
    }
}

/// Validates the raw schema into a [`Scenario`], or lists every problem.
pub(crate) fn validate(source_name: &str, def: &ScenarioDef) -> Result<Scenario> {
    let mut c = Checker::default();

    if def.name.trim().is_empty() {
        c.push("name", format!("{:?}", def.name), "must not be empty");
    }
    rules::text_fields(&mut c, def);
    let params = model(&mut c, def);
    let actual = terrain(&mut c, "terrain", &def.terrain);
    let sensed = match &def.sensed_terrain {
        Some(pieces) => terrain(&mut c, "sensed_terrain", pieces),
        None => actual.clone(),
    };
    let policies = policies(&mut c, &def.policies);

    let start_ok = state(&mut c, "start", def.start);
    let goal_ok = state(&mut c, "goal", def.goal);
    if let (Some(params), Some(actual), Some(sensed)) = (&params, &actual, &sensed) {
        let mut views = vec![("terrain", actual)];
        if def.sensed_terrain.is_some() {
            views.push(("sensed terrain", sensed));
        }
        let l0 = params.leg_length();
        if start_ok {
            start_checks(&mut c, def.start, l0, &views);
        }
        if goal_ok && goal_checks(&mut c, def.goal, l0, &views) {
            let label = if def.sensed_terrain.is_some() {
                "sensed terrain"
            } else {
                "terrain"
            };
            planner_goal_checks(&mut c, def.goal, l0, sensed, label, &policies);
        }
    }

    let t = &def.goal_tolerance;
    for (field, v) in [
        ("goal_tolerance.y", t.y),
        ("goal_tolerance.z", t.z),
        ("goal_tolerance.yd", t.yd),
    ] {
        c.positive(field, v);
    }
    disturbances(&mut c, def);
    c.positive_within(
        "planner.step_cost",
        def.planner.step_cost,
        magnitude::WEIGHT,
        "",
    );
    for (field, v) in [
        ("planner.safety_weight", def.planner.safety_weight),
        ("planner.height_weight", def.planner.height_weight),
    ] {
        c.non_negative_within(field, v, "a weight", magnitude::WEIGHT, "");
    }
    if def.max_hops == 0 {
        c.push("max_hops", "0", "must be at least 1");
    } else if def.max_hops > MAX_HOPS {
        c.push(
            "max_hops",
            def.max_hops.to_string(),
            format!("must be at most {MAX_HOPS} (a run of that many hops takes minutes)"),
        );
    }
    c.positive_within("time_step", def.time_step, magnitude::TIME_STEP, "s");
    let plant = params.as_ref().and_then(|p| plant(&mut c, &def.plant, p));
    sensing_checks(&mut c, def);

    let sensed_field = if def.sensed_terrain.is_some() {
        "sensed_terrain"
    } else {
        "terrain"
    };
    let invalid = |problems| ScenarioError::Invalid {
        source_name: source_name.to_owned(),
        problems,
    };
    match (params, actual, sensed, plant) {
        (Some(params), Some(actual), Some(sensed), Some(plant)) if c.problems.is_empty() => {
            // Bounded work, then the libraries' own first steps (see `rules`).
            let work = rules::work(
                &mut c,
                def,
                params.gravity(),
                params.leg_length(),
                (&actual, &sensed),
                sensed_field,
            );
            if !c.problems.is_empty() {
                return Err(invalid(c.problems));
            }
            let mut scenario = build(def, params, actual, sensed, plant, work, c.notes);
            let problems = rules::dry_run(&mut scenario, sensed_field);
            if problems.is_empty() {
                Ok(scenario)
            } else {
                Err(invalid(problems))
            }
        }
        _ => Err(invalid(c.problems)),
    }
}

/// The largest `max_hops` a scenario may ask for.
pub const MAX_HOPS: usize = 10_000;

/// Assembles the library values of a scenario whose every value was checked.
fn build(
    def: &ScenarioDef,
    params: Params,
    actual: Terrain,
    sensed: Terrain,
    plant: Plant,
    work: WorkEstimate,
    notes: Vec<Problem>,
) -> Scenario {
    let iv = |(lo, hi): Range| Interval::new(lo, hi);
    let p = &def.policies;
    let generation = GenerationParams {
        section_length: p.section_length,
        forward_speed: iv(p.forward_speed),
        stop_speed: p.stop_speed,
        apex_height: iv(p.apex_height),
        energy_levels: p.energy_levels.iter().copied().map(iv).collect(),
        k: iv(p.k),
        // Bounds beyond pi/2 by rounding only (see `rules::theta_rounding`) are taken as pi/2.
        theta: Interval::new(p.theta.0.max(-FRAC_PI_2), p.theta.1.min(FRAC_PI_2)),
        exit_shift: iv(p.exit_shift),
        stop_shift: iv(p.stop_shift),
        shift_sign: p.shift_sign.into(),
    };
    let apex = |s: StateDef| Apex::new(s.y, s.z, s.yd);
    let goal = apex(def.goal);
    let t = def.goal_tolerance;
    let sim = SimConfig {
        goal,
        tolerance: Tolerance {
            y: t.y,
            z: t.z,
            yd: t.yd,
        },
        max_hops: def.max_hops,
        time_step: def.time_step,
    };
    let d = &def.disturbances;
    let (w, n, a) = (d.wind, d.measurement_noise, d.actuation_error);
    let disturbances = Disturbances {
        wind: Wind {
            constant: w.constant,
            gust_amplitude: w.gust_amplitude,
            gust_period: w.gust_period,
            gust_components: w.gust_components,
        },
        measurement: MeasurementNoise {
            y: n.y,
            z: n.z,
            yd: n.yd,
        },
        actuation: ActuationError {
            k: a.k,
            theta: a.theta,
            dy: a.dy,
        },
        seed: d.seed,
    };
    let planner = PlannerOptions {
        step_cost: def.planner.step_cost,
        safety_weight: def.planner.safety_weight,
        height_weight: def.planner.height_weight,
    };
    let sensing = def
        .sensing
        .map_or(SensingConfig::default(), |d| SensingConfig {
            sensor: Sensing {
                touchdown: d.touchdown,
                horizon: d.horizon,
            },
            unknown_beyond: d.unknown_beyond,
            unknown_height: d.unknown_height,
            tolerance: d.tolerance.unwrap_or_else(|| {
                crate::schema::default_map_tolerance(def.disturbances.measurement_noise.z)
            }),
        });
    let controller = match def.controller {
        ControllerDef::Reactive => ControllerKind::Reactive,
        ControllerDef::Mapping => ControllerKind::Mapping,
    };
    let sensed = if sensing.unknown_beyond {
        let (lo, hi) = sensed.extent();
        Terrain::new(&[PieceSpec::ground(lo, hi, sensing.unknown_height)]).unwrap_or(sensed)
    } else {
        sensed
    };
    Scenario {
        controller,
        sensing,
        sensed_error: def.sensed_error,
        planner,
        name: def.name.clone(),
        description: def.description.clone(),
        params,
        actual,
        sensed,
        sensed_given: def.sensed_terrain.is_some(),
        generation,
        start: apex(def.start),
        goal,
        sim,
        disturbances,
        sensed_height_error: d.sensed_height_error,
        limits: Limits {
            policies: def.limits.policies,
            simulation_steps: def.limits.simulation_steps,
        },
        work,
        notes,
        plant,
        slip_policy_limits: matches!(
            def.plant,
            PlantDef::Slip {
                policy_limits: PolicyLimitsDef::Derived,
                ..
            }
        ),
        slip_recovery: !matches!(
            def.plant,
            PlantDef::Slip {
                recovery: false,
                ..
            }
        ),
    }
}

/// The plant: `Ball`, or a SLIP whose parameters `hop_slip::SlipParams::validate` accepts (its
/// field names prefixed with `plant.`).
fn plant(c: &mut Checker, def: &PlantDef, params: &Params) -> Option<Plant> {
    let PlantDef::Slip {
        stiffness,
        damping,
        limits,
        min_leg_fraction,
        ..
    } = *def
    else {
        return Some(Plant::Ball);
    };
    let angle = c.range("plant.limits.touchdown_angle", limits.touchdown_angle);
    let k = c.range("plant.limits.stiffness", limits.stiffness);
    let (angle, k) = (angle?, k?);
    let slip = SlipParams {
        stiffness,
        damping,
        limits: SlipLimits {
            touchdown_angle: angle,
            stiffness: k,
        },
        min_leg_fraction,
    };
    match slip.validate(params) {
        Ok(()) => Some(Plant::Slip(slip)),
        Err(hop_slip::Error::InvalidParameter {
            field,
            expected,
            value,
        }) => {
            c.push(format!("plant.{field}"), num(value), expected);
            None
        }
        Err(hop_slip::Error::InvalidRange {
            field,
            expected,
            lo,
            hi,
        }) => {
            c.push(format!("plant.{field}"), range((lo, hi)), expected);
            None
        }
        Err(hop_slip::Error::StiffnessOutsideLimits { value, lo, hi }) => {
            c.push(
                "plant.stiffness",
                num(value),
                format!(
                    "must lie within plant.limits.stiffness = {} N/m (the neutral gait's leg)",
                    range((lo, hi))
                ),
            );
            None
        }
    }
}

fn model(c: &mut Checker, def: &ScenarioDef) -> Option<Params> {
    let m = def.model;
    let mut ok = true;
    for (field, v) in [
        ("model.mass", m.mass),
        ("model.gravity", m.gravity),
        ("model.leg_length", m.leg_length),
    ] {
        ok &= c.positive(field, v);
    }
    if !ok {
        return None;
    }
    match Params::new(m.mass, m.gravity, m.leg_length) {
        Ok(p) => Some(p),
        Err(e) => {
            c.push("model", "", e.to_string());
            None
        }
    }
}

/// Checks the pieces of a terrain (all of them, every problem) and builds it.
fn terrain(c: &mut Checker, field: &str, defs: &[PieceDef]) -> Option<Terrain> {
    let before = c.problems.len();
    let mut previous: Option<(usize, Real, Real)> = None;
    for (i, p) in defs.iter().enumerate() {
        let path = format!("{field}[{i}]");
        let (start, end) = p.span();
        let mut ok = c.within(&format!("{path}.start"), start, magnitude::POSITION, "m");
        ok &= c.within(&format!("{path}.end"), end, magnitude::POSITION, "m");
        if let Some(h) = p.height() {
            let field = format!("{path}.{}", p.height_field());
            ok &= c.within(&field, h, magnitude::HEIGHT, "m");
        }
        if !ok {
            previous = None;
            continue;
        }
        if end <= start {
            c.push(
                format!("{path}.end"),
                num(end),
                format!("piece must be longer than zero (start {})", num(start)),
            );
        }
        if let Some((j, prev_start, prev_end)) = previous {
            if start < prev_start {
                c.push(
                    format!("{path}.start"),
                    num(start),
                    format!(
                        "pieces must be sorted by start, but {field}[{j}] starts later, at {}",
                        num(prev_start)
                    ),
                );
            } else if start < prev_end {
                c.push(
                    format!("{path}.start"),
                    num(start),
                    format!(
                        "piece overlaps {field}[{j}], which ends at {}",
                        num(prev_end)
                    ),
                );
            }
        }
        previous = Some((i, start, end));
    }
    if c.problems.len() > before {
        return None;
    }
    let (specs, index) = piece_specs(defs);
    match Terrain::new(&specs) {
        Ok(t) => Some(t),
        Err(e) => {
            c.problems.push(terrain_problem(field, defs, &index, &e));
            None
        }
    }
}

/// The [`PieceSpec`]s of a terrain and, for each, the index of its piece in the file.
///
/// A hole without floor between two other pieces is left out (the terrain fills the gap with a
/// hole [`HOLE_DEPTH`] below the lower neighbour); at either end of the map it is kept, with its
/// floor [`HOLE_DEPTH`] below its one neighbour, so the map keeps its extent.
fn piece_specs(defs: &[PieceDef]) -> (Vec<PieceSpec>, Vec<usize>) {
    let first = defs.iter().position(|p| !p.is_gap());
    let last = defs.iter().rposition(|p| !p.is_gap());
    let height_of = |i: Option<usize>| {
        i.and_then(|i| defs.get(i))
            .and_then(PieceDef::height)
            .unwrap_or(0.0)
    };
    let (first_h, last_h) = (height_of(first), height_of(last));
    let mut specs = Vec::with_capacity(defs.len());
    let mut index = Vec::with_capacity(defs.len());
    for (i, p) in defs.iter().enumerate() {
        let (start, end) = p.span();
        let spec = match *p {
            PieceDef::Ground { height, .. } => PieceSpec {
                start,
                end,
                height,
                surface: Surface::Ground,
            },
            PieceDef::Hole {
                floor: Some(floor), ..
            } => PieceSpec {
                start,
                end,
                height: floor,
                surface: Surface::Hole,
            },
            PieceDef::Hole { floor: None, .. } => {
                let edge_height = match (first, last) {
                    (Some(f), _) if i < f => first_h,
                    (_, Some(l)) if i > l => last_h,
                    (None, None) => 0.0,
                    _ => continue, // an interior gap: the terrain fills it
                };
                PieceSpec {
                    start,
                    end,
                    height: edge_height - HOLE_DEPTH,
                    surface: Surface::Hole,
                }
            }
        };
        specs.push(spec);
        index.push(i);
    }
    (specs, index)
}

/// Names the file's field behind an error of [`Terrain::new`].
fn terrain_problem(
    field: &str,
    defs: &[PieceDef],
    index: &[usize],
    e: &hop_terrain::Error,
) -> Problem {
    use hop_terrain::Error as E;
    let at = |i: usize| index.get(i).copied().unwrap_or(i);
    match *e {
        E::Empty => Problem::new(field, "[]", "needs at least one piece"),
        E::NoGround => Problem::new(
            field,
            "",
            "has no Ground piece (only holes): the hopper has nowhere to land",
        ),
        E::NonFinite {
            index,
            field: f,
            value,
        } => {
            let i = at(index);
            let f = if f == "height" {
                defs.get(i).map_or(f, PieceDef::height_field)
            } else {
                f
            };
            Problem::new(
                format!("{field}[{i}].{f}"),
                num(value),
                "must be a finite number",
            )
        }
        E::NonPositiveLength { index, start, end } => Problem::new(
            format!("{field}[{}].end", at(index)),
            num(end),
            format!("piece must be longer than zero (start {})", num(start)),
        ),
        E::Unsorted {
            index,
            start,
            previous_start,
        } => Problem::new(
            format!("{field}[{}].start", at(index)),
            num(start),
            format!(
                "pieces must be sorted by start, but the previous piece starts later, at {}",
                num(previous_start)
            ),
        ),
        E::Overlap {
            index,
            start,
            previous_end,
        } => Problem::new(
            format!("{field}[{}].start", at(index)),
            num(start),
            format!(
                "piece overlaps the previous piece, which ends at {}",
                num(previous_end)
            ),
        ),
    }
}

/// Checks the policy parameters; returns the checked ranges the goal checks use.
fn policies(c: &mut Checker, p: &PoliciesDef) -> CheckedPolicies {
    let section = c
        .positive_within(
            "policies.section_length",
            p.section_length,
            magnitude::POSITION,
            "m",
        )
        .then_some(p.section_length);

    let forward_speed = c.range_within(
        "policies.forward_speed",
        p.forward_speed,
        magnitude::SPEED,
        "m/s",
    );
    if let Some(r) = forward_speed {
        if r.lo < 0.0 {
            c.push(
                "policies.forward_speed",
                range(p.forward_speed),
                "must not be negative (backward motion uses its mirror image)",
            );
        }
    }
    let stop_speed = c
        .non_negative_within(
            "policies.stop_speed",
            p.stop_speed,
            "a speed",
            magnitude::SPEED,
            "m/s",
        )
        .then_some(p.stop_speed);

    let apex_height = c
        .range_within(
            "policies.apex_height",
            p.apex_height,
            magnitude::HEIGHT,
            "m",
        )
        .filter(|r| {
            let ok = r.lo > 0.0;
            if !ok {
                c.push(
                    "policies.apex_height",
                    range(p.apex_height),
                    "the minimum apex height (lo) must be positive",
                );
            }
            ok
        });

    if p.energy_levels.is_empty() {
        c.push(
            "policies.energy_levels",
            "[]",
            "needs at least one energy level",
        );
    }
    rules::energy_levels_non_negative(c, p);
    for (i, &level) in p.energy_levels.iter().enumerate() {
        let field = format!("policies.energy_levels[{i}]");
        if let (Some(r), Some(h)) = (
            c.range_within(&field, level, magnitude::HEIGHT, "m"),
            apex_height,
        ) {
            if r.hi < h.lo {
                c.push(
                    field,
                    range(level),
                    format!(
                        "lies entirely below the minimum apex height policies.apex_height.lo = {}: no apex has so little energy",
                        num(h.lo)
                    ),
                );
            }
        }
    }

    if let Some(r) = c.range("policies.k", p.k) {
        if r.lo <= 0.0 {
            c.push(
                "policies.k",
                range(p.k),
                "the smallest gain (lo) must be positive",
            );
        } else if r.hi > MAX_GAIN {
            c.push(
                "policies.k",
                range(p.k),
                format!(
                    "the largest gain (hi) must be at most {MAX_GAIN}: larger gains make the goal \
                     sets so tall that the witness search's grid over them (64 nodes per axis) \
                     misses hand-overs (fig9: 94,909 edges with k up to 2, 121,638 up to 6, \
                     112,822 up to 10, 61,784 up to 20, 1,290 up to 100)"
                ),
            );
        }
    }
    if let Some(r) = c.range("policies.theta", p.theta) {
        if r.lo < -FRAC_PI_2 - THETA_SLACK || r.hi > FRAC_PI_2 + THETA_SLACK {
            c.push(
                "policies.theta",
                range(p.theta),
                format!(
                    "must lie within [-pi/2, pi/2] = (-1.5707963267948966, 1.5707963267948966), up to a rounding slack of {}",
                    num(THETA_SLACK)
                ),
            );
        } else {
            rules::theta_rounding(c, p);
        }
    }
    for (field, shift) in [
        ("policies.exit_shift", p.exit_shift),
        ("policies.stop_shift", p.stop_shift),
    ] {
        if let (Some(r), Some(l)) = (
            c.range_within(field, shift, magnitude::POSITION, "m"),
            section,
        ) {
            if r.width() < l - SLACK {
                c.push(
                    field,
                    range(shift),
                    format!(
                        "narrower than policies.section_length = {}: no liftoff point is reachable from the whole section (needs hi - lo >= section_length)",
                        num(l)
                    ),
                );
            }
        }
    }
    CheckedPolicies {
        forward_speed,
        stop_speed,
        apex_height,
    }
}

/// The policy values the goal checks need, when valid.
#[derive(Debug)]
struct CheckedPolicies {
    forward_speed: Option<Interval>,
    stop_speed: Option<Real>,
    apex_height: Option<Interval>,
}

/// Every coordinate of a state is finite.
fn state(c: &mut Checker, which: &str, s: StateDef) -> bool {
    let mut ok = true;
    for (coord, v, max, unit) in [
        ("y", s.y, magnitude::POSITION, "m"),
        ("z", s.z, magnitude::HEIGHT, "m"),
        ("yd", s.yd, magnitude::SPEED, "m/s"),
    ] {
        ok &= c.within(&format!("{which}.{coord}"), v, max, unit);
    }
    ok
}

/// `y` lies on the map of `t`, else a problem.
fn on_map(c: &mut Checker, field: &str, y: Real, label: &str, t: &Terrain) -> bool {
    let (a, b) = t.extent();
    let ok = a <= y && y <= b;
    if !ok {
        c.push(
            field,
            num(y),
            format!("outside the {label}, which spans {} to {}", num(a), num(b)),
        );
    }
    ok
}

/// The start lies over the map and is not inside the virtual terrain (actual, and sensed if given).
fn start_checks(c: &mut Checker, s: StateDef, l0: Real, views: &[(&str, &Terrain)]) {
    for &(label, t) in views {
        if !on_map(c, "start.y", s.y, label, t) {
            continue;
        }
        let v = t.height_at(s.y) + l0;
        if s.z < v {
            c.push(
                "start.z",
                num(s.z),
                format!(
                    "start state inside the {label} (virtual surface at {} at y = {})",
                    num(v),
                    num(s.y)
                ),
            );
        }
    }
}

/// The goal lies over the map and not below the virtual ground (actual, and sensed if given).
/// Returns `true` when every check passed.
fn goal_checks(c: &mut Checker, g: StateDef, l0: Real, views: &[(&str, &Terrain)]) -> bool {
    let mut ok = true;
    for &(label, t) in views {
        if !on_map(c, "goal.y", g.y, label, t) {
            ok = false;
            continue;
        }
        let v = t.height_at(g.y) + l0;
        if g.z < v {
            ok = false;
            c.push(
                "goal.z",
                num(g.z),
                format!("goal below the virtual ground of the {label} (virtual surface at {} at y = {})", num(v), num(g.y)),
            );
        }
    }
    ok
}

/// The goal is one the planner's policies can reach on the sensed terrain (`label` names it): at a
/// speed within `policies.forward_speed`, and a stopping goal (`|yd| <= policies.stop_speed`) over
/// ground, at an apex height within `policies.apex_height` above that ground's virtual surface.
fn planner_goal_checks(
    c: &mut Checker,
    g: StateDef,
    l0: Real,
    sensed: &Terrain,
    label: &str,
    p: &CheckedPolicies,
) {
    if let Some(fs) = p.forward_speed {
        if g.yd.abs() > fs.hi {
            c.push(
                "goal.yd",
                num(g.yd),
                format!(
                    "faster than policies.forward_speed allows ({} m/s either way)",
                    num(fs.hi)
                ),
            );
        }
    }
    let Some(eps) = p.stop_speed else { return };
    if g.yd.abs() > eps {
        return;
    }
    let Some(piece) = sensed
        .piece_index_at(g.y)
        .and_then(|i| sensed.pieces().get(i))
    else {
        return;
    };
    match piece.surface {
        Surface::Hole => c.push(
            "goal.y",
            num(g.y),
            format!(
                "a stopping goal (|yd| <= policies.stop_speed = {}) above a hole of the {label} ({} to {}): no policy can stop there",
                num(eps),
                num(piece.start),
                num(piece.end)
            ),
        ),
        Surface::Ground => {
            let Some(h) = p.apex_height else { return };
            let v = piece.height + l0;
            let above = g.z - v;
            if above < h.lo - SLACK || above > h.hi + SLACK {
                c.push(
                    "goal.z",
                    num(g.z),
                    format!(
                        "a stopping goal {} m above the virtual surface of the {label} ({} at y = {}), outside policies.apex_height = {}",
                        num(above),
                        num(v),
                        num(g.y),
                        range((h.lo, h.hi))
                    ),
                );
            }
        }
    }
}

fn disturbances(c: &mut Checker, def: &ScenarioDef) {
    let d = &def.disturbances;
    let w = d.wind;
    // Bounded per kg of a valid mass (an invalid one is its own problem).
    let mass = def.model.mass;
    let wind_max = if mass.is_finite() && mass > 0.0 {
        magnitude::WIND_PER_KG * mass
    } else {
        Real::INFINITY
    };
    let unit = "N (1000 N per kg of model.mass)";
    c.within("disturbances.wind.constant", w.constant, wind_max, unit);
    let amplitude_ok = c.non_negative_within(
        "disturbances.wind.gust_amplitude",
        w.gust_amplitude,
        "an amplitude",
        wind_max,
        unit,
    );
    if let Some(r) = c.range("disturbances.wind.gust_period", w.gust_period) {
        if r.lo <= 0.0 {
            c.push(
                "disturbances.wind.gust_period",
                range(w.gust_period),
                "gust periods must be positive",
            );
        }
    }
    if amplitude_ok && w.gust_amplitude > 0.0 && w.gust_components == 0 {
        c.push(
            "disturbances.wind.gust_components",
            "0",
            format!(
                "must be at least 1 while gust_amplitude > 0 (gust_amplitude {})",
                num(w.gust_amplitude)
            ),
        );
    }
    if w.gust_components > MAX_GUST_COMPONENTS {
        c.push(
            "disturbances.wind.gust_components",
            w.gust_components.to_string(),
            format!(
                "more gust sinusoids than the simulator accepts (at most {MAX_GUST_COMPONENTS})"
            ),
        );
    }
    let n = d.measurement_noise;
    let a = d.actuation_error;
    for (field, v) in [
        ("disturbances.measurement_noise.y", n.y),
        ("disturbances.measurement_noise.z", n.z),
        ("disturbances.measurement_noise.yd", n.yd),
        ("disturbances.actuation_error.k", a.k),
        ("disturbances.actuation_error.theta", a.theta),
        ("disturbances.actuation_error.dy", a.dy),
    ] {
        c.non_negative_within(field, v, "a standard deviation", magnitude::ERROR, "");
    }
    c.non_negative_within(
        "disturbances.sensed_height_error",
        d.sensed_height_error,
        "an error bound",
        magnitude::ERROR,
        "m",
    );
}

/// The `sensing` section and `sensed_error`: finite values, a positive horizon, a horizon when
/// nothing is known beyond it.
fn sensing_checks(c: &mut Checker, def: &ScenarioDef) {
    c.non_negative_within(
        "sensed_error",
        def.sensed_error,
        "a standard deviation",
        magnitude::ERROR,
        "m",
    );
    if def.sensed_error > 0.0 && def.disturbances.sensed_height_error > 0.0 {
        // Two draws of one error, each from its own stream: which one a study varies would be
        // anyone's guess.
        c.push(
            "sensed_error",
            def.sensed_error.to_string(),
            format!(
                "and disturbances.sensed_height_error ({}) both perturb the sensed map: set one \
                 (sensed_error: normal with this sd, a new map per seed of `cargo xtask study`; \
                 disturbances.sensed_height_error: uniform within the bound, a new map per \
                 trial of `cargo xtask sweep`)",
                def.disturbances.sensed_height_error
            ),
        );
    }
    let Some(s) = def.sensing else {
        return;
    };
    if let Some(h) = s.horizon {
        c.positive("sensing.horizon", h);
    } else if s.unknown_beyond {
        c.push(
            "sensing.unknown_beyond",
            "true",
            "needs a sensing.horizon (nothing would ever be known)",
        );
    }
    c.within(
        "sensing.unknown_height",
        s.unknown_height,
        magnitude::HEIGHT,
        "m",
    );
    if let Some(t) = s.tolerance {
        c.non_negative("sensing.tolerance", t, "a tolerance");
    }
}

/// ` unit`, or nothing for a number without unit.
fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}
