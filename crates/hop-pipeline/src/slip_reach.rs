//! Policies for a SLIP plant whose limits `U` are checked against the SLIP's joint reach: one
//! generation per energy level, forward-speed band and kind (`hop_slip::joint_reach`).

use hop_dynamics::{ControlBounds, Interval, Params, Real};
use hop_regions::{GenerationParams, Kind, ShiftSign};
use hop_slip::{JointReach, SlipParams, StepEnvelope};
use rayon::prelude::*;

use crate::{Error, Result};

/// One generation of [`slip_reach_generations`]: the policies of one kind, energy level and
/// forward-speed band, with `U` the box of ball controls the SLIP was checked to realise.
#[derive(Debug, Clone)]
pub struct ReachGeneration {
    /// The kind whose policies belong to this generation (it makes all six; the others' `U`
    /// was not checked).
    pub kind: Kind,
    /// One energy level, the band's forward speeds, the box as `k`, `theta` and the kind's
    /// stance shift, the shift sign `Travel` (never widened), sections half the box's shift
    /// range long.
    pub generation: GenerationParams,
    /// The box and its check, in the kind's own frame (`None`: no box passed; the generation
    /// then keeps the ball's limits and is not to be used).
    pub reach: Option<JointReach>,
}

/// How [`slip_reach_generations`] picks each box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ReachBox {
    /// The largest scale whose box the SLIP deadbeat is checked to realise to `tolerance`
    /// ([`hop_slip::joint_reach`]).
    Checked {
        /// Residual a checked step must reach, (m, m, m/s).
        tolerance: Real,
    },
    /// The SLIP hops' spread at a fixed `scale`, not checked ([`hop_slip::joint_reach_unchecked`]):
    /// what the check buys, measured against it.
    Unchecked {
        /// The fraction of the 10-90 % spread (above 1: wider, clipped to the ball's limits).
        scale: Real,
    },
}

/// Per energy level of `g` and per band of `bands` equal forward-speed bands over
/// `[0, forward_speed.hi]`, the kinds `ff`, `fb` (and their mirrors `bb`, `bf`), and per
/// energy level the stopping kinds `fs`, `bs` (speeds up to `stop_speed`): a box of ball
/// controls inside the SLIP's joint reach over the kind's states and goals
/// ([`hop_slip::joint_reach`], `ReachBox::Checked`; or not checked, `ReachBox::Unchecked`),
/// then a generation with that box as `U` and
/// sections half its stance-shift range long (a goal of `G_f` must be reached from every
/// touchdown of a section), between `min_section` and `g.section_length`. Runs the checks on
/// rayon's pool; the result does not depend on the thread count. For measuring the deadbeat
/// (`xtask slip-deadbeat`); too many policies for the prepares graph.
///
/// # Errors
///
/// [`Error::Banded`] naming the argument when `bands` is not in `1..=`[`MAX_BANDS`](crate::MAX_BANDS), or
/// `min_section` is not finite and positive or longer than `g.section_length`, or the box's
/// `tolerance` or `scale` is not finite and positive.
pub fn slip_reach_generations(
    params: &Params,
    slip: &SlipParams,
    g: &GenerationParams,
    bands: usize,
    min_section: Real,
    reach_box: ReachBox,
) -> Result<Vec<ReachGeneration>> {
    crate::check_bands(g, bands, min_section)?;
    let (name, value) = match reach_box {
        ReachBox::Checked { tolerance } => ("tolerance", tolerance),
        ReachBox::Unchecked { scale } => ("scale", scale),
    };
    if !(value.is_finite() && value > 0.0) {
        return Err(Error::Banded(format!(
            "{name} = {}: must be finite and > 0",
            hop_scenario::sig(value)
        )));
    }
    let top = g.forward_speed.hi.max(0.0);
    let mut jobs: Vec<(Interval, Interval, Kind)> = Vec::new();
    for level in &g.energy_levels {
        for j in 0..bands {
            let band = Interval::new(
                top * j as Real / bands as Real,
                top * (j + 1) as Real / bands as Real,
            );
            jobs.push((*level, band, Kind::Ff));
            jobs.push((*level, band, Kind::Fb));
        }
        jobs.push((*level, g.forward_speed, Kind::Fs));
    }
    let found: Vec<(Interval, Interval, Kind, Option<JointReach>)> = jobs
        .into_par_iter()
        .map(|(level, band, kind)| {
            let banded = GenerationParams {
                forward_speed: band,
                ..g.clone()
            };
            let (incoming, outgoing, _) = banded.ranges(kind);
            let ball_dy = if kind.is_stop() {
                g.stop_shift
            } else {
                g.exit_shift.hull(&g.exit_shift.mirrored())
            };
            let envelope = StepEnvelope {
                height: g.apex_height,
                energy: level,
                incoming,
                outgoing,
            };
            let ball = ControlBounds {
                k: g.k,
                theta: g.theta,
                dy: ball_dy,
            };
            let reach = match reach_box {
                ReachBox::Checked { tolerance } => {
                    hop_slip::joint_reach(params, slip, &envelope, &ball, tolerance)
                }
                ReachBox::Unchecked { scale } => {
                    hop_slip::joint_reach_unchecked(params, slip, &envelope, &ball, scale)
                }
            };
            (level, band, kind, reach)
        })
        .collect();
    let mut out = Vec::new();
    for (level, band, kind, reach) in found {
        let mirrored = match kind {
            Kind::Ff => Kind::Bb,
            Kind::Fb => Kind::Bf,
            _ => Kind::Bs,
        };
        for (k, flip) in [(kind, false), (mirrored, true)] {
            let mut generation = GenerationParams {
                forward_speed: band,
                energy_levels: vec![level],
                shift_sign: ShiftSign::Travel,
                ..g.clone()
            };
            let reach = reach.map(|r| {
                let b = r.bounds;
                let bounds = if flip {
                    ControlBounds {
                        k: b.k,
                        theta: b.theta.mirrored(),
                        dy: b.dy.mirrored(),
                    }
                } else {
                    b
                };
                JointReach { bounds, ..r }
            });
            if let Some(r) = &reach {
                let b = r.bounds;
                generation.k = b.k;
                generation.theta = b.theta;
                // `ranges`: ff and bf take `exit_shift`, bb and fb its mirror, stops `stop_shift`.
                match k {
                    Kind::Ff | Kind::Bf => generation.exit_shift = b.dy,
                    Kind::Bb | Kind::Fb => generation.exit_shift = b.dy.mirrored(),
                    Kind::Fs | Kind::Bs => generation.stop_shift = b.dy,
                }
                generation.section_length =
                    (0.5 * b.dy.width()).clamp(min_section, g.section_length);
            }
            out.push(ReachGeneration {
                kind: k,
                generation,
                reach,
            });
        }
    }
    Ok(out)
}
