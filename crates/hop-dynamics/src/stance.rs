//! The stance map of the simplified hopper (the paper's eq. 3, corrected).
//!
//! `X_lo = A X_td + B` with the position block of `A` the identity (the paper prints zeros) and
//! `B = (dy, 0, 0, 0)`. The velocity block is a bounce off a surface tilted by `theta` with
//! restitution `k`:
//! ```text
//! [vy']   [1 - (1+k) sin^2(th)     0.5 (1+k) sin(2 th)] [vy]
//! [vz'] = [0.5 (1+k) sin(2 th)     1 - (1+k) cos^2(th)] [vz]
//! ```
//! i.e. `v' = v - (1 + k) (v . n) n` with the unit normal `n = (-sin th, cos th)`: the tangential
//! component is kept and the normal one is multiplied by `-k`.

use crate::flight::{Liftoff, Touchdown};
use crate::math::Matrix2;
use crate::{Control, Vector2};

/// The velocity block of the stance matrix `A` for gain `k` and angle `theta` (column major).
pub fn stance_matrix(k: f64, theta: f64) -> Matrix2 {
    let (s, c) = theta.sin_cos();
    let off = 0.5 * (1.0 + k) * (2.0 * theta).sin();
    Matrix2::from_cols(
        Vector2::new(1.0 - (1.0 + k) * s * s, off),
        Vector2::new(off, 1.0 - (1.0 + k) * c * c),
    )
}

/// Unit normal of the bounce surface: `n = (-sin theta, cos theta)`.
#[inline]
pub fn surface_normal(theta: f64) -> Vector2 {
    let (s, c) = theta.sin_cos();
    Vector2::new(-s, c)
}

/// Applies the stance map to a touchdown: `y_lo = y_td + dy`, `v' = v - (1 + k)(v . n) n`.
#[inline]
pub fn stance(touchdown: &Touchdown, u: &Control) -> Liftoff {
    let n = surface_normal(u.theta);
    let v = touchdown.velocity;
    Liftoff {
        y: touchdown.y + u.dy,
        z: touchdown.z,
        velocity: v - (1.0 + u.k) * v.dot(n) * n,
    }
}
