//! Ballistic flight between the virtual surface and the apex (gravity only, the planner's model).
//!
//! Descent from apex `(y, z, yd)` onto a surface at `z_v < z`:
//! `t_d = sqrt(2 (z - z_v) / g)`, `y_td = y + yd t_d`, touchdown velocity `v = (yd, -g t_d)`.
//! Ascent from liftoff `(y_lo, z_v)` with velocity `(vy', s)`, `s > 0`:
//! `y_apex = y_lo + vy' s / g`, `z_apex = z_v + s^2 / (2 g)`, `yd_apex = vy'`.

use crate::{Apex, Params, Real, Vector2};

/// The touchdown event on the virtual surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touchdown {
    /// Horizontal touchdown position `y_td`, m.
    pub y: Real,
    /// Height of the virtual surface `z_v` where it happens, m.
    pub z: Real,
    /// Touchdown velocity `v = (vy, vz)`, `vz <= 0`.
    pub velocity: Vector2,
}

/// The liftoff event on the virtual surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Liftoff {
    /// Horizontal liftoff position `y_lo = y_td + dy`, m.
    pub y: Real,
    /// Height of the virtual surface, m.
    pub z: Real,
    /// Liftoff velocity `v' = (vy', vz')`.
    pub velocity: Vector2,
}

/// Fall time from height `z` to `z_v`: `t_d = sqrt(2 (z - z_v) / g)`; `None` when `z < z_v`.
#[inline]
pub fn fall_time(params: &Params, z: Real, z_v: Real) -> Option<Real> {
    let drop = z - z_v;
    (drop >= 0.0).then(|| (2.0 * drop / params.gravity()).sqrt())
}

/// Vertical touchdown speed after falling from `z` to `z_v`: `w = sqrt(2 g (z - z_v))`.
#[inline]
pub fn impact_speed(params: &Params, z: Real, z_v: Real) -> Option<Real> {
    let drop = z - z_v;
    (drop >= 0.0).then(|| (2.0 * params.gravity() * drop).sqrt())
}

/// Ballistic descent from `apex` onto the surface `z_v`; `None` when the apex is below it.
#[inline]
pub fn touchdown(params: &Params, apex: &Apex, z_v: Real) -> Option<Touchdown> {
    let t_d = fall_time(params, apex.z, z_v)?;
    Some(Touchdown {
        y: apex.y + apex.yd * t_d,
        z: z_v,
        velocity: Vector2::new(apex.yd, -params.gravity() * t_d),
    })
}

/// The apex reached from `liftoff`; `None` unless the liftoff velocity points up (`vz' > 0`).
#[inline]
pub fn apex_after(params: &Params, liftoff: &Liftoff) -> Option<Apex> {
    let s = liftoff.velocity.y;
    if s.is_nan() || s <= 0.0 {
        return None;
    }
    let g = params.gravity();
    Some(Apex {
        y: liftoff.y + liftoff.velocity.x * s / g,
        z: liftoff.z + s * s / (2.0 * g),
        yd: liftoff.velocity.x,
    })
}

/// Position `(y, z)` at time `t` after the apex on the ballistic arc (any sign of `t`).
#[inline]
pub fn position_after_apex(params: &Params, apex: &Apex, t: Real) -> Vector2 {
    Vector2::new(
        apex.y + apex.yd * t,
        apex.z - 0.5 * params.gravity() * t * t,
    )
}
