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

use hop_dynamics::{Apex, Interval, Params, Real};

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
