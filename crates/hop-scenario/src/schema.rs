//! The RON schema of a scenario file, as plain serde structs.
//!
//! These types mirror the file one to one and hold unvalidated numbers; [`crate::load`] turns them
//! into the library types. Every optional section has a `Default` built from the library's own
//! defaults, and every field of an optional section defaults on its own, so a file only spells out
//! what it changes. Ranges are RON tuples `(lo, hi)`.
//!
//! To add a section (say `planner: (...)`): add a `*Def` struct here with
//! `#[serde(default, deny_unknown_fields)]` and a `Default` impl, add the field to
//! [`ScenarioDef`] with `#[serde(default)]`, validate it in `validate.rs` and document it in
//! `docs/scenarios.md`.

use hop_dynamics::Real;
use hop_planner::PlannerOptions;
use hop_regions::GenerationParams;
use hop_sim::{ActuationError, Disturbances, MeasurementNoise, SimConfig, Tolerance, Wind};
use serde::Deserialize;

/// A closed range `(lo, hi)` as written in the file.
pub type Range = (Real, Real);

/// The whole file: `Scenario(...)`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename = "Scenario", deny_unknown_fields)]
pub struct ScenarioDef {
    /// Short name of the scenario.
    pub name: String,
    /// Free text (default empty).
    #[serde(default)]
    pub description: String,
    /// Physical parameters of the hopper.
    pub model: ModelDef,
    /// The actual terrain, pieces sorted by start (may be empty when `terrain_generator` is given).
    #[serde(default)]
    pub terrain: Vec<PieceDef>,
    /// The terrain the planner sees (default: the actual terrain).
    #[serde(default)]
    pub sensed_terrain: Option<Vec<PieceDef>>,
    /// Policy-generation parameters (default: the paper's values).
    #[serde(default)]
    pub policies: PoliciesDef,
    /// The initial apex state.
    pub start: StateDef,
    /// The goal apex state.
    pub goal: StateDef,
    /// How close to the goal counts as reached.
    #[serde(default)]
    pub goal_tolerance: ToleranceDef,
    /// Disturbances of the simulation (default: none).
    #[serde(default)]
    pub disturbances: DisturbancesDef,
    /// Weights of the planner's cost function (default: step 1, safety 0.5).
    #[serde(default)]
    pub planner: PlannerDef,
    /// Largest number of hops of a run.
    #[serde(default = "default_max_hops")]
    pub max_hops: usize,
    /// Integration step of the simulator, s.
    #[serde(default = "default_time_step")]
    pub time_step: Real,
    /// Bounds on the work the scenario may ask for (default: [`LimitsDef::default`]).
    #[serde(default)]
    pub limits: LimitsDef,
    /// A seeded rough terrain appended to `terrain` (from its end, or from 0 when it is empty).
    #[serde(default)]
    pub terrain_generator: Option<GeneratorDef>,
    /// The simulated plant: `Ball` (default) or `Slip(...)`.
    #[serde(default)]
    pub plant: PlantDef,
    /// The controller of the closed-loop run (default `Reactive`).
    #[serde(default)]
    pub controller: ControllerDef,
    /// What the hopper senses while it runs and how the map follows (default: nothing sensed).
    #[serde(default)]
    pub sensing: Option<SensingDef>,
    /// Standard deviation of a random error added to every ground piece's height of the sensed
    /// terrain, drawn from the disturbance seed (a new map per seed), m (default 0).
    #[serde(default)]
    pub sensed_error: Real,
}

/// `limits: (policies: 20000, simulation_steps: 100000000)`: how much work validation lets a
/// scenario ask for. Raise them knowingly: the defaults keep `cargo xtask run` within about a
/// minute and a gigabyte.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename = "Limits", default, deny_unknown_fields)]
pub struct LimitsDef {
    /// Largest estimated number of policies (sections x 6 kinds x energy levels).
    pub policies: u64,
    /// Largest estimated number of integration steps of a run: the ideal, reactive and open-loop
    /// runs of `max_hops` hops of the longest possible flight each.
    pub simulation_steps: u64,
}

impl LimitsDef {
    /// Default of `limits.policies`.
    pub const POLICIES: u64 = 20_000;
    /// Default of `limits.simulation_steps`.
    pub const SIMULATION_STEPS: u64 = 100_000_000;
}

impl Default for LimitsDef {
    fn default() -> Self {
        Self {
            policies: Self::POLICIES,
            simulation_steps: Self::SIMULATION_STEPS,
        }
    }
}

/// `terrain_generator: (seed: 1, length: 100.0, ...)`: see `hop_terrain::TerrainGenerator`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename = "Generator", default, deny_unknown_fields)]
pub struct GeneratorDef {
    /// Seed of the random draws.
    pub seed: u64,
    /// Length of the generated terrain, m.
    pub length: Real,
    /// Every piece is a whole number of sections of this length, m (default: the policies'
    /// section length, 0.25).
    pub section: Real,
    /// Largest height change between neighbouring grounds, m.
    pub steps: Real,
    /// Probability that a piece is a hole.
    pub holes: Real,
    /// Probability that a piece is a wall.
    pub walls: Real,
}

impl Default for GeneratorDef {
    fn default() -> Self {
        Self {
            seed: 0,
            length: 100.0,
            section: GenerationParams::default().section_length,
            steps: 0.2,
            holes: 0.15,
            walls: 0.05,
        }
    }
}

impl GeneratorDef {
    /// The library's generator.
    pub fn generator(&self) -> hop_terrain::TerrainGenerator {
        hop_terrain::TerrainGenerator {
            seed: self.seed,
            length: self.length,
            section: self.section,
            steps: self.steps,
            holes: self.holes,
            walls: self.walls,
        }
    }
}

/// `plant: Ball` or `plant: Slip(stiffness: .., damping: .., limits: (..), min_leg_fraction: ..,
/// policy_limits: .., recovery: ..)`;
/// every field of `Slip` defaults on its own (`hop_slip::SlipParams::default()`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(rename = "Plant", deny_unknown_fields)]
pub enum PlantDef {
    /// The planner's controllable ball.
    #[default]
    Ball,
    /// A spring-loaded inverted pendulum.
    Slip {
        /// Nominal leg stiffness `K`, N/m (the neutral gait's `K_c = K_d`).
        #[serde(default = "default_slip_stiffness")]
        stiffness: Real,
        /// Radial damping, N s/m.
        #[serde(default)]
        damping: Real,
        /// Control limits.
        #[serde(default)]
        limits: SlipLimitsDef,
        /// Shortest leg before it bottoms out, as a fraction of the rest length.
        #[serde(default = "default_min_leg_fraction")]
        min_leg_fraction: Real,
        /// `Ball` (default): the `policies` section's limits, as for the ball; `Derived`: the
        /// policies' limits `U` cut to what the SLIP reaches (`docs/slip.md`: with the default
        /// terrain this empties too many goal sets to plan).
        #[serde(default)]
        policy_limits: PolicyLimitsDef,
        /// Recovery hops of the gait controller (default `true`): at an apex no domain holds, or
        /// when the chosen control would end the run, a hop into a domain of the plan
        /// (`docs/slip.md`, "Recovery hops"); `false` is the method as is.
        #[serde(default = "default_true")]
        recovery: bool,
    },
}

fn default_true() -> bool {
    true
}

/// Where a SLIP plant's policy limits come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename = "PolicyLimits")]
pub enum PolicyLimitsDef {
    /// The ball's (the `policies` section).
    #[default]
    Ball,
    /// Derived from the SLIP's reachable stance travel and energy changes.
    Derived,
}

fn default_slip_stiffness() -> Real {
    hop_slip::SlipParams::default().stiffness
}

fn default_min_leg_fraction() -> Real {
    hop_slip::SlipParams::default().min_leg_fraction
}

/// `limits: (touchdown_angle: (lo, hi), stiffness: (lo, hi))` of a SLIP plant.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename = "SlipLimits", default, deny_unknown_fields)]
pub struct SlipLimitsDef {
    /// Touchdown angle from the vertical, rad.
    pub touchdown_angle: Range,
    /// Compression and decompression stiffness, N/m.
    pub stiffness: Range,
}

impl Default for SlipLimitsDef {
    fn default() -> Self {
        let l = hop_slip::SlipLimits::default();
        Self {
            touchdown_angle: (l.touchdown_angle.lo, l.touchdown_angle.hi),
            stiffness: (l.stiffness.lo, l.stiffness.hi),
        }
    }
}

/// `controller: Reactive` or `controller: Mapping`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
pub enum ControllerDef {
    /// The reactive executive over the fixed sensed map.
    #[default]
    Reactive,
    /// The mapping executive: corrects the map from what it senses, repairs and replans.
    Mapping,
}

/// `sensing: (touchdown: true, horizon: Some(2.0), unknown_beyond: false, tolerance: 0.05,
/// unknown_height: 0.0)` (`tolerance` a bare number; left out, it follows the height noise).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename = "Sensing", deny_unknown_fields)]
pub struct SensingDef {
    /// Sense the ground height at each touchdown (default true).
    #[serde(default = "yes")]
    pub touchdown: bool,
    /// Range of the forward scan at each apex, m (default none).
    #[serde(default)]
    pub horizon: Option<Real>,
    /// Nothing is known beyond the first scan: the prior map is flat ground at `unknown_height`
    /// over the sensed terrain's extent (default false).
    #[serde(default)]
    pub unknown_beyond: bool,
    /// Height assumed for unknown ground, m (default 0).
    #[serde(default)]
    pub unknown_height: Real,
    /// A sensed height that differs from the map by more than this changes it, m (default:
    /// three times the height noise, at least 1 µm).
    #[serde(default, deserialize_with = "bare_number")]
    pub tolerance: Option<Real>,
}

/// An optional number written bare (`tolerance: 0.05`, not `Some(0.05)`).
fn bare_number<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<Real>, D::Error> {
    Real::deserialize(d).map(Some)
}

/// The map-update tolerance when the file gives none: three standard deviations of the sensed
/// heights' noise (`disturbances.measurement_noise.z`; 99.7 % of the noise stays under it), at
/// least 1 µm. Every step up the hopper meets in a stance shift is a wall to the model, however
/// small, so a tolerance above the noise hides real steps (a 4 cm one under a 5 cm tolerance
/// crashed a mapping run over unknown terrain); without noise the map takes what it senses.
pub fn default_map_tolerance(height_noise: Real) -> Real {
    (3.0 * height_noise).max(1e-6)
}

fn yes() -> bool {
    true
}

fn default_max_hops() -> usize {
    SimConfig::default().max_hops
}

fn default_time_step() -> Real {
    SimConfig::default().time_step
}

/// `model: (mass: 1.0, gravity: 9.81, leg_length: 0.4)`; every field required.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename = "Model", deny_unknown_fields)]
pub struct ModelDef {
    /// Mass, kg.
    pub mass: Real,
    /// Gravitational acceleration, m/s^2.
    pub gravity: Real,
    /// Leg rest length `l0`, m.
    pub leg_length: Real,
}

/// One terrain piece: `Ground(start, end, height)` or `Hole(start, end, floor?)`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename = "Piece", deny_unknown_fields)]
pub enum PieceDef {
    /// Flat ground, a foothold.
    Ground {
        /// Left end, m.
        start: Real,
        /// Right end, m.
        end: Real,
        /// Height of the ground, m.
        height: Real,
    },
    /// A hole, no foothold. Without a floor it is a gap: its floor is `HOLE_DEPTH` below the lower
    /// neighbour.
    Hole {
        /// Left end, m.
        start: Real,
        /// Right end, m.
        end: Real,
        /// Height of the hole's floor, m (optional).
        #[serde(default)]
        floor: Option<Real>,
    },
}

impl PieceDef {
    /// `(start, end)`.
    pub fn span(&self) -> (Real, Real) {
        match *self {
            PieceDef::Ground { start, end, .. } | PieceDef::Hole { start, end, .. } => (start, end),
        }
    }

    /// The given height: the ground's height or the hole's floor (`None` for a gap).
    pub fn height(&self) -> Option<Real> {
        match *self {
            PieceDef::Ground { height, .. } => Some(height),
            PieceDef::Hole { floor, .. } => floor,
        }
    }

    /// The name of the height field in the file: `height` or `floor`.
    pub fn height_field(&self) -> &'static str {
        match self {
            PieceDef::Ground { .. } => "height",
            PieceDef::Hole { .. } => "floor",
        }
    }

    /// `true` for a hole without floor.
    pub fn is_gap(&self) -> bool {
        matches!(self, PieceDef::Hole { floor: None, .. })
    }
}

/// An apex state `(y: .., z: .., yd: ..)`; every field required.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename = "State", deny_unknown_fields)]
pub struct StateDef {
    /// Horizontal position, m.
    pub y: Real,
    /// Height of the centre of mass (absolute), m.
    pub z: Real,
    /// Horizontal speed, m/s.
    pub yd: Real,
}

/// `policies: (...)`, the policy-generation parameters.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename = "Policies", default, deny_unknown_fields)]
pub struct PoliciesDef {
    /// Length of a foothold section, m.
    pub section_length: Real,
    /// Apex speed range of forward motion, m/s.
    pub forward_speed: Range,
    /// Top speed of the slow motion the stopping policies accept, m/s.
    pub stop_speed: Real,
    /// Apex flight-height range above the section's virtual surface, m.
    pub apex_height: Range,
    /// Energy levels as equivalent heights above the section's virtual surface, m.
    pub energy_levels: Vec<Range>,
    /// Allowed velocity gain.
    pub k: Range,
    /// Allowed surface angle, rad.
    pub theta: Range,
    /// Stance shift of steps that leave forward, m.
    pub exit_shift: Range,
    /// Stance shift of stopping steps, m.
    pub stop_shift: Range,
    /// Sign of the stance shift of leaving steps: `Travel` (the paper's), `Needed`, `Either`.
    pub shift_sign: ShiftSignDef,
}

/// `policies.shift_sign`: which sign a leaving step's stance shift may take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
pub enum ShiftSignDef {
    /// The paper's convention: in the direction of travel only.
    Travel,
    /// Either sign where the travel-signed shift is blocked (a wall ahead).
    #[default]
    Needed,
    /// Either sign for every leaving step.
    Either,
}

impl From<ShiftSignDef> for hop_regions::ShiftSign {
    fn from(d: ShiftSignDef) -> Self {
        match d {
            ShiftSignDef::Travel => hop_regions::ShiftSign::Travel,
            ShiftSignDef::Needed => hop_regions::ShiftSign::Needed,
            ShiftSignDef::Either => hop_regions::ShiftSign::Either,
        }
    }
}

impl Default for PoliciesDef {
    fn default() -> Self {
        let g = GenerationParams::default();
        let r = |i: hop_dynamics::Interval| (i.lo, i.hi);
        Self {
            section_length: g.section_length,
            forward_speed: r(g.forward_speed),
            stop_speed: g.stop_speed,
            apex_height: r(g.apex_height),
            energy_levels: g.energy_levels.iter().copied().map(r).collect(),
            k: r(g.k),
            theta: r(g.theta),
            exit_shift: r(g.exit_shift),
            stop_shift: r(g.stop_shift),
            shift_sign: ShiftSignDef::default(),
        }
    }
}

/// `planner: (step_cost: 1.0, safety_weight: 0.5)`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename = "Planner", default, deny_unknown_fields)]
pub struct PlannerDef {
    /// Cost of every hop (> 0).
    pub step_cost: Real,
    /// Extra cost of handing over at the edge of the next domain (>= 0).
    pub safety_weight: Real,
    /// Cost per metre of flight height of the hand-over (>= 0).
    pub height_weight: Real,
}

impl Default for PlannerDef {
    fn default() -> Self {
        let o = PlannerOptions::default();
        Self {
            step_cost: o.step_cost,
            safety_weight: o.safety_weight,
            height_weight: o.height_weight,
        }
    }
}

/// `goal_tolerance: (y: .., z: .., yd: ..)`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename = "Tolerance", default, deny_unknown_fields)]
pub struct ToleranceDef {
    /// On `y`, m.
    pub y: Real,
    /// On `z`, m.
    pub z: Real,
    /// On `yd`, m/s.
    pub yd: Real,
}

impl Default for ToleranceDef {
    fn default() -> Self {
        let t = Tolerance::default();
        Self {
            y: t.y,
            z: t.z,
            yd: t.yd,
        }
    }
}

/// `disturbances: (...)`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename = "Disturbances", default, deny_unknown_fields)]
pub struct DisturbancesDef {
    /// Seed of every random draw.
    pub seed: u64,
    /// Horizontal wind force.
    pub wind: WindDef,
    /// Noise on the measured apex state.
    pub measurement_noise: NoiseDef,
    /// Error on the applied control.
    pub actuation_error: ActuationDef,
    /// Bound of a random error of the sensed height of every ground piece, m: each piece's sensed
    /// height is shifted by an amount drawn uniformly in `[-e, e]` from the seed (0: none).
    pub sensed_height_error: Real,
}

impl Default for DisturbancesDef {
    fn default() -> Self {
        let d = Disturbances::default();
        Self {
            seed: d.seed,
            wind: WindDef::default(),
            measurement_noise: NoiseDef::default(),
            actuation_error: ActuationDef::default(),
            sensed_height_error: 0.0,
        }
    }
}

/// `wind: (...)`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename = "Wind", default, deny_unknown_fields)]
pub struct WindDef {
    /// Constant force, N.
    pub constant: Real,
    /// Total gust amplitude, N.
    pub gust_amplitude: Real,
    /// Range of gust periods, s.
    pub gust_period: Range,
    /// Number of sinusoids in the gust.
    pub gust_components: usize,
}

impl Default for WindDef {
    fn default() -> Self {
        let w = Wind::default();
        Self {
            constant: w.constant,
            gust_amplitude: w.gust_amplitude,
            gust_period: w.gust_period,
            gust_components: w.gust_components,
        }
    }
}

/// `measurement_noise: (...)`, standard deviations.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename = "MeasurementNoise", default, deny_unknown_fields)]
pub struct NoiseDef {
    /// On `y`, m.
    pub y: Real,
    /// On `z`, m.
    pub z: Real,
    /// On `yd`, m/s.
    pub yd: Real,
}

impl Default for NoiseDef {
    fn default() -> Self {
        let n = MeasurementNoise::default();
        Self {
            y: n.y,
            z: n.z,
            yd: n.yd,
        }
    }
}

/// `actuation_error: (...)`, standard deviations.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename = "ActuationError", default, deny_unknown_fields)]
pub struct ActuationDef {
    /// Relative error on `k`.
    pub k: Real,
    /// Absolute error on `theta`, rad.
    pub theta: Real,
    /// Absolute error on `dy`, m.
    pub dy: Real,
}

impl Default for ActuationDef {
    fn default() -> Self {
        let a = ActuationError::default();
        Self {
            k: a.k,
            theta: a.theta,
            dy: a.dy,
        }
    }
}
