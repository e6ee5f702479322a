//! The SLIP apex map over flat ground at height `h` (no wind): closed-form flights around the
//! integrated stance.
//!
//! Descent from the apex `(y, z, yd)` with the leg held at `phi`: the foot
//! `(y + l0 sin phi, z - l0 cos phi)` reaches `h` after `t = sqrt(2 (z - l0 cos phi - h) / g)`;
//! the body is then at `(y + yd t, h + l0 cos phi)` with velocity `(yd, -g t)` and the foot at
//! `y_f = y + yd t + l0 sin phi`. Ascent from liftoff `(y_lo, z_lo)` with `(vy, vz)`, `vz > 0`:
//! `apex = (y_lo + vy vz / g, z_lo + vz^2 / (2 g), vy)`.

use hop_dynamics::{Apex, Params, Real, Vector2};

use crate::stance::{self, Stance, StanceFailure};
use crate::{SlipControl, SlipParams};

/// Body and foot at the touchdown of a descent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipTouchdown {
    /// Time from the apex, s.
    pub time: Real,
    /// Body position `(y, h + l0 cos phi)`.
    pub body: Vector2,
    /// Body velocity `(yd, -g t)`.
    pub velocity: Vector2,
    /// Foot position `(y_f, h)`.
    pub foot: Vector2,
}

/// The descent from `apex` with the leg at `phi` onto flat ground at `h`; `None` when the foot is
/// already below the ground at the apex.
pub fn touchdown(params: &Params, apex: &Apex, phi: Real, ground: Real) -> Option<SlipTouchdown> {
    let l0 = params.leg_length();
    let g = params.gravity();
    let (s, c) = phi.sin_cos();
    let drop = apex.z - l0 * c - ground;
    if !(drop >= 0.0) {
        return None;
    }
    let t = (2.0 * drop / g).sqrt();
    let body = Vector2::new(apex.y + apex.yd * t, ground + l0 * c);
    Some(SlipTouchdown {
        time: t,
        body,
        velocity: Vector2::new(apex.yd, -g * t),
        foot: Vector2::new(body.x + l0 * s, ground),
    })
}

/// The apex after a liftoff at `body` with `velocity` (`vz > 0`), gravity only.
pub fn apex_after(params: &Params, body: Vector2, velocity: Vector2) -> Option<Apex> {
    if !(velocity.y > 0.0) {
        return None;
    }
    let g = params.gravity();
    Some(Apex::new(
        body.x + velocity.x * velocity.y / g,
        body.y + velocity.y * velocity.y / (2.0 * g),
        velocity.x,
    ))
}

/// Why a hop of the apex map failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HopFailure {
    /// The foot is below the ground at the apex (no descent).
    NoTouchdown,
    /// The stance failed.
    Stance(StanceFailure),
}

/// One hop of the apex map: touchdown, stance, next apex.
#[derive(Debug, Clone, PartialEq)]
pub struct Hop {
    /// The touchdown.
    pub touchdown: SlipTouchdown,
    /// The stance.
    pub stance: Stance,
    /// The next apex.
    pub apex: Apex,
}

/// The SLIP apex map `X_{n+1} = F_slip(X_n, u)` over flat ground at `ground`.
pub fn hop(
    params: &Params,
    slip: &SlipParams,
    apex: &Apex,
    u: &SlipControl,
    ground: Real,
    record: bool,
) -> Result<Hop, HopFailure> {
    let td = touchdown(params, apex, u.touchdown_angle, ground).ok_or(HopFailure::NoTouchdown)?;
    let st = stance::integrate(params, slip, u, td.foot, td.velocity, &|_, _| true, record);
    if let Some(why) = st.failure {
        return Err(HopFailure::Stance(why));
    }
    let next = apex_after(params, st.end_body(), st.end_velocity())
        .ok_or(HopFailure::Stance(StanceFailure::NoLiftoff))?;
    Ok(Hop {
        touchdown: td,
        stance: st,
        apex: next,
    })
}

/// The next apex only (see [`hop`]).
pub fn apex_map(
    params: &Params,
    slip: &SlipParams,
    apex: &Apex,
    u: &SlipControl,
    ground: Real,
) -> Option<Apex> {
    hop(params, slip, apex, u, ground, false)
        .ok()
        .map(|h| h.apex)
}
