//! Physical parameters of the hopper.

use crate::{Error, Real, Result};

/// Mass, gravity and leg rest length of the hopper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    mass: Real,
    gravity: Real,
    leg_length: Real,
}

impl Params {
    /// Builds validated parameters: every value finite and strictly positive.
    pub fn new(mass: Real, gravity: Real, leg_length: Real) -> Result<Self> {
        for (field, value) in [
            ("mass", mass),
            ("gravity", gravity),
            ("leg_length", leg_length),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::InvalidParameter { field, value });
            }
        }
        Ok(Self {
            mass,
            gravity,
            leg_length,
        })
    }

    /// Mass `m` in kg.
    #[inline]
    pub fn mass(&self) -> Real {
        self.mass
    }

    /// Gravitational acceleration `g` in m/s^2.
    #[inline]
    pub fn gravity(&self) -> Real {
        self.gravity
    }

    /// Leg rest length `l0` in m: the virtual surface is the terrain raised by it.
    #[inline]
    pub fn leg_length(&self) -> Real {
        self.leg_length
    }

    /// Height of the virtual surface over ground of height `z_g`: `z_v = z_g + l0`.
    #[inline]
    pub fn virtual_height(&self, ground_height: Real) -> Real {
        ground_height + self.leg_length
    }
}

impl Default for Params {
    /// 1 kg, 9.81 m/s^2, 0.4 m leg (the defaults the scenarios use).
    fn default() -> Self {
        Self {
            mass: 1.0,
            gravity: 9.81,
            leg_length: 0.4,
        }
    }
}
