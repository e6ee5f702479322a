//! The apex return map `F_a(X, u)` and its closed-form inverse, the deadbeat controller.
//!
//! Deadbeat, from apex `X_n` to goal `X_g = (y*, z*, yd*)` over the surface `z_v`, with
//! `v = (yd, -w)`, `w = sqrt(2 g (z_n - z_v))`:
//! ```text
//! s   = sqrt(2 g (z* - z_v))                      (needs z* > z_v)
//! th  = atan2(-(yd* - yd), s + w)                  (n parallel to v' - v; th in (-pi/2, pi/2))
//! k   = (|v'|^2 - v.v') / (|v|^2 - v.v')           v' = (yd*, s)
//! dy  = (y* - yd* s / g) - y_td
//! ```

use crate::flight::{Liftoff, apex_after, touchdown};
use crate::stance::stance;
use crate::{Apex, Control, Params, Real, Vector2};

/// The apex return map `X_{n+1} = F_a(X_n, u)` for one bounce on the surface `z_v`.
///
/// `None` when the apex is below `z_v` or the liftoff velocity does not point up.
pub fn return_map(params: &Params, apex: &Apex, u: &Control, z_v: Real) -> Option<Apex> {
    let td = touchdown(params, apex, z_v)?;
    apex_after(params, &stance(&td, u))
}

/// Liftoff velocity that reaches the apex `goal` from the surface `z_v`: `v' = (yd*, s)`.
#[inline]
pub fn liftoff_velocity(params: &Params, goal: &Apex, z_v: Real) -> Option<Vector2> {
    let drop = goal.z - z_v;
    (drop > 0.0).then(|| Vector2::new(goal.yd, (2.0 * params.gravity() * drop).sqrt()))
}

/// Liftoff position that reaches the apex `goal` with liftoff velocity `v'`: `y* - yd* s / g`.
#[inline]
pub fn liftoff_position(params: &Params, goal: &Apex, liftoff_velocity: Vector2) -> Real {
    goal.y - goal.yd * liftoff_velocity.y / params.gravity()
}

/// The liftoff event that reaches `goal` from the surface `z_v`.
pub fn liftoff_for(params: &Params, goal: &Apex, z_v: Real) -> Option<Liftoff> {
    let velocity = liftoff_velocity(params, goal, z_v)?;
    Some(Liftoff {
        y: liftoff_position(params, goal, velocity),
        z: z_v,
        velocity,
    })
}

/// Gain and angle `(k, theta)` that turn touchdown velocity `v` into liftoff velocity `v'`.
///
/// `theta = atan2(-(v'_y - v_y), v'_z - v_z)`, `k = (|v'|^2 - v.v') / (|v|^2 - v.v')`.
/// `None` unless `v_z <= 0 < v'_z` and `v != 0`.
pub fn bounce_for(touchdown_velocity: Vector2, liftoff_velocity: Vector2) -> Option<(Real, Real)> {
    let (v, vp) = (touchdown_velocity, liftoff_velocity);
    if !(v.y <= 0.0 && vp.y > 0.0) {
        return None;
    }
    let theta = (-(vp.x - v.x)).atan2(vp.y - v.y);
    let denom = v.length_squared() - v.dot(vp);
    if denom.is_nan() || denom <= 0.0 {
        return None;
    }
    let k = (vp.length_squared() - v.dot(vp)) / denom;
    Some((k, theta))
}

/// The deadbeat controller `u = F_a^{-1}(X_n, X_g)`: the unique control with `F_a(X_n, u) = X_g`.
///
/// `None` when the apex or the goal is not above `z_v` (no such control exists).
pub fn deadbeat(params: &Params, apex: &Apex, goal: &Apex, z_v: Real) -> Option<Control> {
    let td = touchdown(params, apex, z_v)?;
    let lo = liftoff_for(params, goal, z_v)?;
    let (k, theta) = bounce_for(td.velocity, lo.velocity)?;
    Some(Control {
        k,
        theta,
        dy: lo.y - td.y,
    })
}
