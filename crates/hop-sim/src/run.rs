//! The record of one simulated run: apexes, outcome and drawn path.

use std::fmt;

use hop_dynamics::{Apex, Control, Real, Vector2};
use hop_terrain::ContactKind;

use hop_slip::SlipControl;

use crate::{Command, Error, Plant};

/// Why a run crashed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CrashCause {
    /// The body hit the vertical face of a higher piece (index into `Terrain::pieces`).
    Wall {
        /// Index of the piece whose face was hit.
        piece: usize,
    },
    /// The body touched the floor of a hole.
    Hole {
        /// Index of the hole piece.
        piece: usize,
    },
    /// The body touched the ground off the map (or its face).
    OffMap,
    /// The stance shift `y_td -> y_lo` at height `z_v` went through the terrain.
    StanceShift,
    /// The liftoff velocity does not point up: `vz' <= 0`.
    NoLiftoff,
    /// The start apex lies below the virtual surface.
    StartInside,
    /// SLIP: the leg, swung to its touchdown angle at the apex, reaches into the terrain.
    LegInTerrain,
    /// SLIP: the leg compressed to its minimum length during stance.
    LegBottomedOut,
    /// SLIP: the body fell to the foot's height during stance.
    FellOver,
    /// SLIP: the body or the leg met the terrain during stance (a wall next to the foot).
    StanceBlocked,
    /// SLIP: the touchdown velocity does not compress the leg.
    NoCompression,
    /// SLIP: the stance did not end within its time budget.
    StanceStalled,
}

impl CrashCause {
    /// The cause of touching the terrain as `kind` anywhere except a touchdown on a ground top.
    pub(crate) fn from_contact(kind: ContactKind) -> Self {
        match kind {
            ContactKind::Hole(piece) => CrashCause::Hole { piece },
            // A ground top can only be met from above (a touchdown); met otherwise it is a face.
            ContactKind::Wall(piece) | ContactKind::Ground(piece) => CrashCause::Wall { piece },
            ContactKind::OffMap => CrashCause::OffMap,
            ContactKind::Inside => CrashCause::StartInside,
        }
    }
}

impl fmt::Display for CrashCause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CrashCause::Wall { piece } => write!(f, "hit the wall face of piece {piece}"),
            CrashCause::Hole { piece } => write!(f, "fell onto the floor of hole {piece}"),
            CrashCause::OffMap => f.write_str("left the map"),
            CrashCause::StanceShift => {
                f.write_str("the stance shift carried the body into the terrain")
            }
            CrashCause::NoLiftoff => f.write_str("the liftoff velocity does not point up"),
            CrashCause::StartInside => f.write_str("started inside the terrain"),
            CrashCause::LegInTerrain => f.write_str("the leg swung into the terrain at the apex"),
            CrashCause::LegBottomedOut => f.write_str("the leg bottomed out"),
            CrashCause::FellOver => f.write_str("the body fell over during stance"),
            CrashCause::StanceBlocked => {
                f.write_str("the body or the leg met the terrain during stance")
            }
            CrashCause::NoCompression => f.write_str("the touchdown did not compress the leg"),
            CrashCause::StanceStalled => f.write_str("the stance did not end"),
        }
    }
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// An apex came within tolerance of the goal.
    ReachedGoal,
    /// The body met the terrain other than by a touchdown on a ground top, at `point` `(y, z)`.
    Crashed {
        /// Where, `(y, z)`: for the ball the body's point on the virtual terrain; for the SLIP the
        /// foot's point on the real terrain, or the body's where a stance fails (see
        /// [`Outcome::crash_contact`] for the point on the real terrain for both).
        point: Vector2,
        /// Why.
        cause: CrashCause,
    },
    /// The controller found no policy for the measured apex.
    NoPolicy,
    /// The hop limit was reached before the goal.
    OutOfHops,
    /// The run could not start or go on: invalid input (see [`Error`]), not a physical event.
    Invalid(Error),
}

impl Outcome {
    /// Short machine-readable name: `reached_goal`, `crashed`, `no_policy`, `out_of_hops`,
    /// `invalid`.
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::ReachedGoal => "reached_goal",
            Outcome::Crashed { .. } => "crashed",
            Outcome::NoPolicy => "no_policy",
            Outcome::OutOfHops => "out_of_hops",
            Outcome::Invalid(_) => "invalid",
        }
    }

    /// `true` for [`Outcome::ReachedGoal`].
    #[inline]
    pub fn is_success(&self) -> bool {
        matches!(self, Outcome::ReachedGoal)
    }

    /// Where a crashed run met the real terrain (`None` for other outcomes).
    ///
    /// The ball's crash point is its body on the virtual terrain (the real one raised by
    /// `leg_length`), so its foot met the real terrain `leg_length` below:
    /// `(y, z - l0)`. A SLIP's crash point is already the foot's contact, or the body where the
    /// stance itself fails (leg bottomed out, fell over, leg blocked).
    pub fn crash_contact(&self, plant: &Plant, leg_length: Real) -> Option<Vector2> {
        match (self, plant) {
            (Outcome::Crashed { point, .. }, Plant::Ball) => {
                Some(Vector2::new(point.x, point.y - leg_length))
            }
            (Outcome::Crashed { point, .. }, Plant::Slip(_)) => Some(*point),
            _ => None,
        }
    }
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Outcome::ReachedGoal => f.write_str("reached the goal"),
            Outcome::Crashed { point, cause } => {
                write!(
                    f,
                    "crashed at (y {:.4}, z {:.4}): {cause}",
                    point.x, point.y
                )
            }
            Outcome::NoPolicy => f.write_str("no policy applies"),
            Outcome::OutOfHops => f.write_str("out of hops"),
            Outcome::Invalid(e) => write!(f, "invalid input: {e}"),
        }
    }
}

/// One apex reached by the run and the bounce that follows it.
#[derive(Debug, Clone, PartialEq)]
pub struct ApexRecord {
    /// The true apex state `X_n`.
    pub state: Apex,
    /// The measured apex `X~_n = X_n + noise` (the controller's input).
    pub measured: Apex,
    /// The controller's decision (`None` at the final apex or when no policy applies).
    pub command: Option<Command>,
    /// The control actually applied, `(k (1 + e_k), theta + e_theta, dy + e_dy)`.
    pub applied: Option<Control>,
    /// Touchdown point `(y_td, z_v)` of the next bounce, if it got there.
    pub touchdown: Option<Vector2>,
    /// Liftoff point `(y_lo, z_v)`, `y_lo = y_td + dy`, if the stance shift was free.
    pub liftoff: Option<Vector2>,
    /// Absolute time of the apex, s.
    pub time: Real,
    /// Absolute time of the touchdown (= of the liftoff: stance is instantaneous), s.
    pub touchdown_time: Option<Real>,
    /// Touchdown velocity `v = (vy, vz)`, from the numerical flight.
    pub touchdown_velocity: Option<Vector2>,
    /// Liftoff velocity `v' = v - (1 + k) (v . n) n` with the applied control.
    pub liftoff_velocity: Option<Vector2>,
    /// SLIP plant only: the stance of the bounce (for the ball `None`). For a SLIP, `touchdown`
    /// and `liftoff` above are the *body* positions at those events.
    pub slip: Option<SlipRecord>,
}

/// What a SLIP stance did.
#[derive(Debug, Clone, PartialEq)]
pub struct SlipRecord {
    /// The SLIP control applied (after actuation error).
    pub control: SlipControl,
    /// Foot position `(y_f, h)` on the real ground.
    pub foot: Vector2,
    /// Stance duration, s.
    pub stance_duration: Real,
    /// Shortest leg length during stance, m.
    pub min_leg: Real,
    /// Leg angle at the end of the stance, rad.
    pub liftoff_angle: Real,
    /// Leg length at the end of the stance, m.
    pub liftoff_leg: Real,
    /// Ground height the gait controller solved for (the policy's section), when known.
    pub planned_ground: Option<Real>,
    /// Body positions along the stance arc.
    pub arc: Vec<Vector2>,
}

impl ApexRecord {
    /// A record of the apex `state` seen as `measured` at `time`, nothing decided yet.
    pub(crate) fn new(state: Apex, measured: Apex, time: Real) -> Self {
        Self {
            state,
            measured,
            command: None,
            applied: None,
            touchdown: None,
            liftoff: None,
            time,
            touchdown_time: None,
            touchdown_velocity: None,
            liftoff_velocity: None,
            slip: None,
        }
    }
}

/// A whole simulated run.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Every apex reached, the start first and the final one last (whose command is `None`).
    pub apexes: Vec<ApexRecord>,
    /// How it ended.
    pub outcome: Outcome,
    /// `(y, z)` samples of the trajectory for drawing: one every 10 ms plus every event point.
    pub path: Vec<Vector2>,
}

impl Run {
    /// Number of bounces made: records with a liftoff.
    pub fn hops(&self) -> usize {
        self.apexes.iter().filter(|r| r.liftoff.is_some()).count()
    }

    /// The last apex reached (the start when no bounce completed); `None` for an invalid run.
    pub fn final_apex(&self) -> Option<&ApexRecord> {
        self.apexes.last()
    }

    /// The policy labels used, in order (`None` for commands without one).
    pub fn policies(&self) -> Vec<Option<usize>> {
        self.apexes
            .iter()
            .filter_map(|r| r.command.map(|c| c.policy))
            .collect()
    }
}
