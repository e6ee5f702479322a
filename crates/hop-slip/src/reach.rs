//! What a SLIP hop looks like to the ball, and the policy limits `U` derived from it.
//!
//! The ball's equivalent of a SLIP hop from the apex `X` to `X' = F_slip(X, u)` over ground at
//! `h` is the ball control that makes the same apex-to-apex step on the virtual surface
//! `z_v = h + l0`: `u_ball = F_a^{-1}(X, X')` (`hop_dynamics::deadbeat`). The table samples apex
//! states over the policies' forward envelope and, for each, measures the equivalent controls
//! the SLIP reaches within its limits:
//! - `dy` of the steady gait (`yd' = yd`, `K_c = K_d`, equivalent `k = 1`, `theta` near 0) at
//!   the stiffest and at the softest allowed leg: the range of stance shift the SLIP offers
//!   while keeping its speed (the average stiffness is what stretches the stance's span);
//! - `k` at the largest and smallest stiffness ratio `K_d / K_c` from the steady angle;
//! - `theta` at the extreme touchdown angles that still give a hop.
//!
//! [`derived_limits`] then keeps of the ball's limits only what every sampled state can reach:
//! `k` and `theta` are cut to the intersection over states (`theta` made symmetric, as the
//! backward kinds mirror it); the forward stance shift to
//! `[max_X dy_stiff(X), min_X dy_soft(X)]`, and when that is empty (the SLIP's stance shift grows
//! with speed, so slow and fast states share no band), to the band between the medians of the
//! two; the stopping shift to `+-` the softest slow-state shift. See `docs/slip.md`.
//!
//! [`joint_reach`] instead checks a whole box of ball controls against the SLIP: every ball step
//! from a grid of states with a corner of the box must be a goal the SLIP deadbeat reaches.

use hop_dynamics::{Apex, Control, ControlBounds, Interval, Params, Real};

use crate::map::apex_map;
use crate::{SlipControl, SlipParams};

/// One sampled apex state and what the SLIP reaches from it, in ball terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachRow {
    /// Apex height above the virtual surface, m.
    pub height: Real,
    /// Apex speed, m/s.
    pub speed: Real,
    /// Steady-gait touchdown angle at the nominal stiffness, rad (`None`: no steady gait).
    pub steady_angle: Option<Real>,
    /// Equivalent `dy` of the steady gait with the stiffest leg, m.
    pub dy_stiff: Option<Real>,
    /// Equivalent `dy` of the steady gait with the softest leg, m.
    pub dy_soft: Option<Real>,
    /// Equivalent `k` range from the steady angle over the stiffness ratios.
    pub k: Option<Interval>,
    /// Equivalent `theta` range over the touchdown angles, rad.
    pub theta: Option<Interval>,
}

/// The ball-equivalent control of the SLIP hop `u` from `apex` over flat ground at 0.
fn equivalent(
    params: &Params,
    slip: &SlipParams,
    apex: &Apex,
    u: &SlipControl,
) -> Option<hop_dynamics::Control> {
    let next = apex_map(params, slip, apex, u, 0.0)?;
    hop_dynamics::deadbeat(params, apex, &next, params.leg_length())
}

/// The touchdown angle of the steady gait (`yd' = yd`) with `K_c = K_d = k`, by the secant method.
pub fn steady_angle(params: &Params, slip: &SlipParams, apex: &Apex, k: Real) -> Option<Real> {
    let error = |phi: Real| {
        apex_map(params, slip, apex, &SlipControl::new(phi, k, k), 0.0).map(|n| n.yd - apex.yd)
    };
    let sweep = apex.yd * slip.half_period(params, k) / (2.0 * params.leg_length());
    let mut a = sweep.clamp(-0.9, 0.9).asin();
    let mut b = a + 0.02;
    let mut fa = error(a)?;
    let mut fb = error(b)?;
    for _ in 0..40 {
        if fb.abs() < 1e-10 {
            return slip.limits.touchdown_angle.contains(b).then_some(b);
        }
        let c = b - fb * (b - a) / (fb - fa);
        if !c.is_finite() {
            return None;
        }
        (a, fa) = (b, fb);
        b = c;
        fb = error(b)?;
    }
    None
}

/// One row of the table for the apex `height` above the virtual surface at `speed`.
pub fn reach_row(params: &Params, slip: &SlipParams, height: Real, speed: Real) -> ReachRow {
    let apex = Apex::new(0.0, params.leg_length() + height, speed);
    let k = slip.limits.stiffness;
    let steady = |stiffness: Real| {
        let phi = steady_angle(params, slip, &apex, stiffness)?;
        equivalent(
            params,
            slip,
            &apex,
            &SlipControl::new(phi, stiffness, stiffness),
        )
        .map(|u| u.dy)
    };
    let steady_angle = steady_angle(params, slip, &apex, slip.stiffness);
    let k_range = steady_angle.and_then(|phi| {
        let n = slip.stiffness;
        let ratio = (k.hi / k.lo).sqrt();
        let up = SlipControl::new(phi, (n / ratio).max(k.lo), (n * ratio).min(k.hi));
        let down = SlipControl::new(phi, (n * ratio).min(k.hi), (n / ratio).max(k.lo));
        let hi = equivalent(params, slip, &apex, &up)?.k;
        let lo = equivalent(params, slip, &apex, &down)?.k;
        Some(Interval::new(lo.min(hi), lo.max(hi)))
    });
    // Theta: the extreme touchdown angles that still hop, on a grid of 41 angles.
    let a = slip.limits.touchdown_angle;
    let thetas: Vec<Real> = (0..=40)
        .filter_map(|i| {
            let phi = a.lerp(i as Real / 40.0);
            let u = SlipControl::new(phi, slip.stiffness, slip.stiffness);
            equivalent(params, slip, &apex, &u).map(|u| u.theta)
        })
        .collect();
    let theta = (!thetas.is_empty()).then(|| {
        Interval::new(
            thetas.iter().copied().fold(Real::INFINITY, Real::min),
            thetas.iter().copied().fold(Real::NEG_INFINITY, Real::max),
        )
    });
    ReachRow {
        height,
        speed,
        steady_angle,
        dy_stiff: steady(k.hi),
        dy_soft: steady(k.lo),
        k: k_range,
        theta,
    }
}

/// The table over `heights` (above the virtual surface) x `speeds`.
pub fn reach_table(
    params: &Params,
    slip: &SlipParams,
    heights: &[Real],
    speeds: &[Real],
) -> Vec<ReachRow> {
    heights
        .iter()
        .flat_map(|&h| speeds.iter().map(move |&s| (h, s)))
        .map(|(h, s)| reach_row(params, slip, h, s))
        .collect()
}

/// Policy limits for a SLIP plant: the ball's limits cut to what the SLIP reaches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DerivedLimits {
    /// Velocity gain range.
    pub k: Interval,
    /// Surface angle range, rad.
    pub theta: Interval,
    /// Stance shift of forward exits, m.
    pub exit_shift: Interval,
    /// Stance shift of stopping steps, m.
    pub stop_shift: Interval,
}

fn median(mut v: Vec<Real>) -> Option<Real> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(Real::total_cmp);
    Some(v[v.len() / 2])
}

/// Derives the limits from the table (see the module doc). `moving` are the rows of the forward
/// envelope, `slow` those of the stopping speeds; the ball's ranges bound the result.
pub fn derived_limits(
    moving: &[ReachRow],
    slow: &[ReachRow],
    ball_k: Interval,
    ball_theta: Interval,
    ball_exit: Interval,
    ball_stop: Interval,
) -> DerivedLimits {
    let fold = |f: &dyn Fn(&ReachRow) -> Option<Interval>| -> Option<Interval> {
        moving.iter().filter_map(f).try_fold(
            Interval::new(Real::NEG_INFINITY, Real::INFINITY),
            |acc, i| acc.intersect(&i),
        )
    };
    let k = fold(&|r| r.k)
        .and_then(|i| i.intersect(&ball_k))
        .unwrap_or(Interval::new(1.0, 1.0));
    // Backward kinds mirror the angle, so the range is made symmetric.
    let theta = fold(&|r| r.theta)
        .map(|i| {
            let w = (-i.lo).min(i.hi).max(0.0);
            Interval::new(-w, w)
        })
        .and_then(|i| i.intersect(&ball_theta))
        .unwrap_or(Interval::new(0.0, 0.0));
    let stiff: Vec<Real> = moving.iter().filter_map(|r| r.dy_stiff).collect();
    let soft: Vec<Real> = moving.iter().filter_map(|r| r.dy_soft).collect();
    let lo = stiff.iter().copied().fold(Real::NEG_INFINITY, Real::max);
    let hi = soft.iter().copied().fold(Real::INFINITY, Real::min);
    let band = if lo <= hi && lo.is_finite() {
        Interval::new(lo, hi)
    } else {
        match (median(stiff), median(soft)) {
            (Some(a), Some(b)) => Interval::new(a.min(b), a.max(b)),
            _ => Interval::new(0.0, 0.0),
        }
    };
    let exit_shift = band
        .intersect(&ball_exit)
        .unwrap_or(Interval::new(ball_exit.lo, ball_exit.lo));
    let stop = slow
        .iter()
        .filter_map(|r| r.dy_soft.map(Real::abs))
        .fold(0.0, Real::max);
    let stop_shift = Interval::new(-stop, stop)
        .intersect(&ball_stop)
        .unwrap_or(Interval::new(0.0, 0.0));
    DerivedLimits {
        k,
        theta,
        exit_shift,
        stop_shift,
    }
}

/// The one-hop steps a box of ball controls is checked on: apex states and goals over flat
/// ground at 0 (virtual surface at `l0`), by apex height above the virtual surface, energy
/// `H = (z - l0) + yd^2 / (2 g)` and signed speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepEnvelope {
    /// Apex height range above the virtual surface, m.
    pub height: Interval,
    /// Energy range of the states and of the goals (one energy level), m.
    pub energy: Interval,
    /// Speed range of the states, m/s.
    pub incoming: Interval,
    /// Speed range of the goals, m/s.
    pub outgoing: Interval,
}

impl StepEnvelope {
    /// The energy `H = (z - l0) + yd^2 / (2 g)` of an apex over ground at 0.
    fn energy_of(params: &Params, apex: &Apex) -> Real {
        apex.z - params.leg_length() + apex.yd * apex.yd / (2.0 * params.gravity())
    }

    /// `goal` lies in the goal envelope (speed, energy and height).
    pub fn holds_goal(&self, params: &Params, goal: &Apex) -> bool {
        self.outgoing.contains(goal.yd)
            && self.energy.contains(Self::energy_of(params, goal))
            && self.height.contains(goal.z - params.leg_length())
    }

    /// Apex states at `y = 0` on a grid of `speeds` x `energies` (ends included) whose height is
    /// in the envelope.
    pub fn states(&self, params: &Params, speeds: usize, energies: usize) -> Vec<Apex> {
        let at = |i: usize, n: usize| {
            if n < 2 {
                0.5
            } else {
                i as Real / (n - 1) as Real
            }
        };
        let mut out = Vec::new();
        for i in 0..speeds {
            let v = self.incoming.lerp(at(i, speeds));
            for j in 0..energies {
                let h = self.energy.lerp(at(j, energies)) - v * v / (2.0 * params.gravity());
                if self.height.contains(h) {
                    out.push(Apex::new(0.0, params.leg_length() + h, v));
                }
            }
        }
        out
    }
}

/// A box of ball controls inside the SLIP's joint reach over a [`StepEnvelope`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointReach {
    /// The box: every ball step from the checked states with a control at a corner (or the
    /// centre) whose goal is in the envelope is a goal the SLIP deadbeat reaches.
    pub bounds: ControlBounds,
    /// The fraction of the SLIP hops' spread the box kept (1: the 10-90 % quantiles).
    pub scale: Real,
    /// Ball steps checked by SLIP deadbeat solves for the box returned.
    pub checked: usize,
}

/// The decompression-to-compression stiffness ratios of [`joint_reach`]'s grid of SLIP hops
/// (near 1: a hop that keeps its energy level).
pub const STIFFNESS_RATIOS: [Real; 9] = [0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.25, 1.4, 1.6];

/// The fewest ball steps whose goals lie in the envelope for a box of [`joint_reach`] to pass:
/// as many as the states it checks from (a box whose corners mostly leave the envelope says
/// too little about the SLIP, and is shrunk instead).
pub const MIN_CHECKED_STEPS: usize = 9;

/// The scales [`joint_reach`] tries, largest first.
pub const JOINT_REACH_SCALES: [Real; 9] = [1.0, 0.7, 0.5, 0.35, 0.25, 0.18, 0.125, 0.09, 0.0625];

fn quantile(sorted: &[Real], q: Real) -> Real {
    sorted[((sorted.len() - 1) as Real * q).round() as usize]
}

/// A box of ball controls `U` whose ball steps the SLIP realises, over the states of `envelope`.
///
/// 1. The SLIP's own hops: from three states (the slowest, a middle and the fastest of the
///    envelope's grid of 5 speeds x 3 energies), a grid of 41 touchdown angles over the limits
///    times 4 compression stiffnesses times the ratios [`STIFFNESS_RATIOS`] (`K_d` in the
///    limits); each hop whose next apex is in the goal envelope gives its ball equivalent
///    `u = F_a^{-1}(X, X')` (kept when inside `ball`).
/// 2. The candidate box at scale `s`: per control, from the median `c` towards the 10 % and
///    90 % quantiles `q`, `c + s (q - c)`.
/// 3. The check: from each state of a 3 x 3 grid of the envelope, the ball step with each
///    corner and the centre of the box; every one whose goal `F_a(X, u)` is in the goal
///    envelope must be reached by the SLIP deadbeat (from the correspondences) to `tolerance`,
///    and at least [`MIN_CHECKED_STEPS`] of them must be in it.
///
/// The largest scale of [`JOINT_REACH_SCALES`] that passes; `None` when the SLIP makes no hop
/// into the envelope or no scale passes. Corners and a grid of states, not every state: the
/// measurement (`xtask slip-deadbeat`) samples states and goals independently of this check.
pub fn joint_reach(
    params: &Params,
    slip: &SlipParams,
    envelope: &StepEnvelope,
    ball: &ControlBounds,
    tolerance: Real,
) -> Option<JointReach> {
    let spread = hop_spread(params, slip, envelope, ball)?;
    let states = envelope.states(params, 3, 3);
    let options = crate::DeadbeatOptions::default();
    let z_v = params.leg_length();
    for &scale in &JOINT_REACH_SCALES {
        let Some(bounds) = box_at(&spread, scale, ball) else {
            continue;
        };
        let mut controls = vec![Control::new(
            bounds.k.mid(),
            bounds.theta.mid(),
            bounds.dy.mid(),
        )];
        for corner in 0..8 {
            let end = |i: Interval, bit: usize| if corner >> bit & 1 == 0 { i.lo } else { i.hi };
            controls.push(Control::new(
                end(bounds.k, 0),
                end(bounds.theta, 1),
                end(bounds.dy, 2),
            ));
        }
        let mut checked = 0;
        let passes = states.iter().all(|x| {
            controls.iter().all(|u| {
                let Some(goal) = hop_dynamics::return_map(params, x, u, z_v) else {
                    return true;
                };
                if !envelope.holds_goal(params, &goal) {
                    return true;
                }
                checked += 1;
                let start = crate::from_ball(params, slip, x, u);
                crate::solve(params, slip, x, &goal, 0.0, &start, &options).residual <= tolerance
            })
        });
        if passes && checked >= MIN_CHECKED_STEPS {
            return Some(JointReach {
                bounds,
                scale,
                checked,
            });
        }
    }
    None
}

/// [`joint_reach`]'s candidate box at a fixed `scale` of the SLIP hops' spread, not checked
/// (`checked` is 0): what the check buys, measured against it (`xtask slip-deadbeat
/// --reach-scale`). `None` when the SLIP makes no hop into the envelope, or the box misses
/// `ball`; a scale above 1 widens the spread beyond its 10-90 % quantiles, clipped to `ball`.
pub fn joint_reach_unchecked(
    params: &Params,
    slip: &SlipParams,
    envelope: &StepEnvelope,
    ball: &ControlBounds,
    scale: Real,
) -> Option<JointReach> {
    let spread = hop_spread(params, slip, envelope, ball)?;
    let bounds = box_at(&spread, scale, ball)?;
    Some(JointReach {
        bounds,
        scale,
        checked: 0,
    })
}

/// Per control (`ln k`, `theta`, `dy`), the 10 %, 50 % and 90 % quantiles of the ball
/// equivalents of the SLIP's hops from three states of `envelope` into its goals (step 1 of
/// [`joint_reach`]); `None` without such a hop.
fn hop_spread(
    params: &Params,
    slip: &SlipParams,
    envelope: &StepEnvelope,
    ball: &ControlBounds,
) -> Option<[(Real, Real, Real); 3]> {
    let z_v = params.leg_length();
    let grid = envelope.states(params, 5, 3);
    if grid.is_empty() {
        return None;
    }
    let picks = [0, grid.len() / 2, grid.len() - 1];
    let a = slip.limits.touchdown_angle;
    let k = slip.limits.stiffness;
    let stiffness = |i: usize| k.lo * (k.hi / k.lo).powf(i as Real / 3.0);
    let mut seen: [Vec<Real>; 3] = Default::default();
    for &p in &picks {
        let apex = &grid[p];
        for i in 0..=40 {
            let phi = a.lerp(i as Real / 40.0);
            for c in 0..4 {
                for &ratio in &STIFFNESS_RATIOS {
                    let compression = stiffness(c);
                    let decompression = compression * ratio;
                    if !k.contains(decompression) {
                        continue;
                    }
                    let u = SlipControl::new(phi, compression, decompression);
                    let Some(next) = apex_map(params, slip, apex, &u, 0.0) else {
                        continue;
                    };
                    if !envelope.holds_goal(params, &next) {
                        continue;
                    }
                    let Some(eq) = hop_dynamics::deadbeat(params, apex, &next, z_v) else {
                        continue;
                    };
                    if ball.contains(&eq) {
                        seen[0].push(eq.k.ln());
                        seen[1].push(eq.theta);
                        seen[2].push(eq.dy);
                    }
                }
            }
        }
    }
    if seen[0].is_empty() {
        return None;
    }
    Some(seen.map(|mut v| {
        v.sort_by(Real::total_cmp);
        (quantile(&v, 0.1), quantile(&v, 0.5), quantile(&v, 0.9))
    }))
}

/// The candidate box at `scale` (step 2 of [`joint_reach`]): per control from the median `c`
/// towards the quantiles `q`, `c + scale (q - c)`, intersected with `ball`.
fn box_at(
    spread: &[(Real, Real, Real); 3],
    scale: Real,
    ball: &ControlBounds,
) -> Option<ControlBounds> {
    let range = |&(lo, c, hi): &(Real, Real, Real)| {
        Interval::new(c + scale * (lo - c), c + scale * (hi - c))
    };
    let lnk = range(&spread[0]);
    let bounds = ControlBounds {
        k: Interval::new(lnk.lo.exp(), lnk.hi.exp()),
        theta: range(&spread[1]),
        dy: range(&spread[2]),
    };
    intersect_bounds(&bounds, ball)
}

fn intersect_bounds(a: &ControlBounds, b: &ControlBounds) -> Option<ControlBounds> {
    Some(ControlBounds {
        k: a.k.intersect(&b.k)?,
        theta: a.theta.intersect(&b.theta)?,
        dy: a.dy.intersect(&b.dy)?,
    })
}
