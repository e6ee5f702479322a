//! The apex state.

use crate::{Real, Vector3};

/// The state at an apex event: `X = (y, z, yd)`, vertical speed zero.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Apex {
    /// Horizontal position of the centre of mass, m.
    pub y: Real,
    /// Height of the centre of mass (absolute), m.
    pub z: Real,
    /// Horizontal speed, m/s.
    pub yd: Real,
}

impl Apex {
    /// Builds an apex state from its three coordinates.
    #[inline]
    pub const fn new(y: Real, z: Real, yd: Real) -> Self {
        Self { y, z, yd }
    }

    /// The state as the vector `(y, z, yd)`.
    #[inline]
    pub fn to_vec3(self) -> Vector3 {
        Vector3::new(self.y, self.z, self.yd)
    }

    /// The state from the vector `(y, z, yd)`.
    #[inline]
    pub fn from_vec3(v: Vector3) -> Self {
        Self::new(v.x, v.y, v.z)
    }

    /// `true` when all three coordinates are finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.y.is_finite() && self.z.is_finite() && self.yd.is_finite()
    }

    /// Energy per unit mass relative to the height `z_ref`: `e = g (z - z_ref) + yd^2 / 2`.
    #[inline]
    pub fn specific_energy(&self, gravity: Real, z_ref: Real) -> Real {
        gravity * (self.z - z_ref) + 0.5 * self.yd * self.yd
    }

    /// Largest coordinate-wise distance to `other`: `max(|dy|, |dz|, |dyd|)`.
    #[inline]
    pub fn max_abs_diff(&self, other: &Apex) -> Real {
        (self.to_vec3() - other.to_vec3()).abs().max_element()
    }
}
