//! SLIP parameters, limits and controls.

use hop_dynamics::{Interval, Params, Real};

use crate::{Error, Result};

/// Default leg stiffness `K`, N/m: at the highest energy level of the default policies (3 m above
/// the virtual surface at 2.5 m/s, touchdown speed about 8 m/s) a 1 kg body compresses the 0.4 m
/// leg by `delta` with `K delta^2 / 2 = m v^2 / 2 + m g delta`, i.e. 0.13 m (under half the leg);
/// at the lower stiffness limit 0.18 m.
pub const DEFAULT_STIFFNESS: Real = 4000.0;

/// The stiffest leg a SLIP may have, N/m per kg of the body (a radial half period of 3.1 ms):
/// the stance's step follows the stiffer spring, its time budget the softer one.
pub const MAX_STIFFNESS_PER_KG: Real = 1e6;

/// The allowed SLIP controls: touchdown angle and the two stiffnesses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipLimits {
    /// Touchdown angle `phi` from the vertical, rad (positive: foot ahead in `+y`).
    pub touchdown_angle: Interval,
    /// Compression and decompression stiffness `K_c`, `K_d`, N/m.
    pub stiffness: Interval,
}

impl Default for SlipLimits {
    /// `phi` in `[-pi/3, pi/3]`, `K` in `[2000, 16000]` N/m.
    fn default() -> Self {
        Self {
            touchdown_angle: Interval::new(
                -std::f64::consts::FRAC_PI_3,
                std::f64::consts::FRAC_PI_3,
            ),
            stiffness: Interval::new(2000.0, 16000.0),
        }
    }
}

/// Parameters of the SLIP plant (mass, gravity and rest length `l0` come from [`Params`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipParams {
    /// Nominal stiffness `K`, N/m: the neutral gait's `K_c = K_d`.
    pub stiffness: Real,
    /// Radial damping `d`, N s/m (leg force `K (l0 - r) - d r'`).
    pub damping: Real,
    /// Control limits.
    pub limits: SlipLimits,
    /// Shortest leg before it bottoms out, as a fraction of `l0` (0.5).
    pub min_leg_fraction: Real,
}

impl Default for SlipParams {
    fn default() -> Self {
        Self {
            stiffness: DEFAULT_STIFFNESS,
            damping: 0.0,
            limits: SlipLimits::default(),
            min_leg_fraction: 0.5,
        }
    }
}

fn range(field: &'static str, i: &Interval) -> Result<()> {
    if i.lo.is_finite() && i.hi.is_finite() && i.lo <= i.hi {
        Ok(())
    } else {
        Err(Error::InvalidRange {
            field,
            expected: "must have finite bounds with lo <= hi",
            lo: i.lo,
            hi: i.hi,
        })
    }
}

/// What the nominal stiffness and the lower stiffness limit must satisfy: at least the body's
/// weight per unit of leg length, `k >= m g / l0`.
const HOLDS_THE_BODY: &str =
    "must be at least m g / l0 (a softer leg cannot hold the body up at full compression)";

impl SlipParams {
    /// Checks the parameters for the hopper `params`.
    ///
    /// Rules: `K > 0` finite and inside the stiffness limits (the neutral gait `K_c = K_d = K`);
    /// stiffness limits positive; touchdown-angle limits inside `(-pi/2, pi/2)` and holding 0 (the
    /// neutral gait in place); `d >= 0` with damping ratio `zeta = d / (2 sqrt(K m)) < 1` and a
    /// radial restitution `e = exp(-pi zeta / sqrt(1 - zeta^2))` that the largest stiffness ratio
    /// can make up for, `e^2 K_hi / K_lo >= 1` (otherwise every hop loses energy: the damping
    /// stops the hop); `min_leg_fraction` in `(0, 1)`.
    pub fn validate(&self, params: &Params) -> Result<()> {
        if !(self.stiffness.is_finite() && self.stiffness > 0.0) {
            return Err(Error::InvalidParameter {
                field: "stiffness",
                expected: "must be a finite positive number (N/m)",
                value: self.stiffness,
            });
        }
        let weight_per_leg = params.mass() * params.gravity() / params.leg_length();
        if !(self.stiffness >= weight_per_leg) {
            return Err(Error::InvalidParameter {
                field: "stiffness",
                expected: HOLDS_THE_BODY,
                value: self.stiffness,
            });
        }
        range("limits.stiffness", &self.limits.stiffness)?;
        range("limits.touchdown_angle", &self.limits.touchdown_angle)?;
        let k = self.limits.stiffness;
        if !(k.lo > 0.0) {
            return Err(Error::InvalidRange {
                field: "limits.stiffness",
                expected: "must be positive",
                lo: k.lo,
                hi: k.hi,
            });
        }
        if !(k.lo >= weight_per_leg) {
            return Err(Error::InvalidRange {
                field: "limits.stiffness",
                expected: HOLDS_THE_BODY,
                lo: k.lo,
                hi: k.hi,
            });
        }
        if !(k.hi <= MAX_STIFFNESS_PER_KG * params.mass()) {
            return Err(Error::InvalidRange {
                field: "limits.stiffness",
                expected: "must be at most 1e6 N/m per kg of the body (a stiffer leg's stance \
                           needs more integration steps than a run can afford)",
                lo: k.lo,
                hi: k.hi,
            });
        }
        if !k.contains(self.stiffness) {
            return Err(Error::StiffnessOutsideLimits {
                value: self.stiffness,
                lo: k.lo,
                hi: k.hi,
            });
        }
        let a = self.limits.touchdown_angle;
        let half_pi = std::f64::consts::FRAC_PI_2;
        if !(a.lo > -half_pi && a.hi < half_pi && a.contains(0.0)) {
            return Err(Error::InvalidRange {
                field: "limits.touchdown_angle",
                expected: "must lie inside (-pi/2, pi/2) and hold 0 (the neutral gait in place)",
                lo: a.lo,
                hi: a.hi,
            });
        }
        if !(self.damping.is_finite() && self.damping >= 0.0) {
            return Err(Error::InvalidParameter {
                field: "damping",
                expected: "must be a finite non-negative number (N s/m)",
                value: self.damping,
            });
        }
        let zeta = self.damping_ratio(params);
        let restitution = if zeta < 1.0 {
            (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp()
        } else {
            0.0
        };
        if !(restitution * restitution * k.hi / k.lo >= 1.0) {
            return Err(Error::InvalidParameter {
                field: "damping",
                expected: "stops the hop: the stiffness limits cannot make up its energy loss",
                value: self.damping,
            });
        }
        if !(self.min_leg_fraction > 0.0 && self.min_leg_fraction < 1.0) {
            return Err(Error::InvalidParameter {
                field: "min_leg_fraction",
                expected: "must lie in (0, 1)",
                value: self.min_leg_fraction,
            });
        }
        Ok(())
    }

    /// Damping ratio at the nominal stiffness: `zeta = d / (2 sqrt(K m))`.
    pub fn damping_ratio(&self, params: &Params) -> Real {
        self.damping / (2.0 * (self.stiffness * params.mass()).sqrt())
    }

    /// Half period of the radial oscillation at stiffness `k`: `pi sqrt(m / k)`, s.
    pub fn half_period(&self, params: &Params, k: Real) -> Real {
        std::f64::consts::PI * (params.mass() / k).sqrt()
    }

    /// The neutral control: `phi = 0`, `K_c = K_d = K`.
    pub fn neutral(&self) -> SlipControl {
        SlipControl::new(0.0, self.stiffness, self.stiffness)
    }

    /// `u` clamped into the limits.
    pub fn clamp(&self, u: &SlipControl) -> SlipControl {
        let a = self.limits.touchdown_angle;
        let k = self.limits.stiffness;
        SlipControl::new(
            u.touchdown_angle.clamp(a.lo, a.hi),
            u.compression.clamp(k.lo, k.hi),
            u.decompression.clamp(k.lo, k.hi),
        )
    }

    /// `u` lies inside the limits.
    pub fn contains(&self, u: &SlipControl) -> bool {
        self.limits.touchdown_angle.contains(u.touchdown_angle)
            && self.limits.stiffness.contains(u.compression)
            && self.limits.stiffness.contains(u.decompression)
    }
}

/// The SLIP control of one hop: touchdown angle and the two stiffnesses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipControl {
    /// Touchdown angle `phi` from the vertical, rad (positive: foot ahead in `+y`).
    pub touchdown_angle: Real,
    /// Stiffness `K_c` until maximum compression, N/m.
    pub compression: Real,
    /// Stiffness `K_d` after maximum compression, N/m (`K_d / K_c > 1` injects energy).
    pub decompression: Real,
}

impl SlipControl {
    /// Builds a control.
    #[inline]
    pub const fn new(touchdown_angle: Real, compression: Real, decompression: Real) -> Self {
        Self {
            touchdown_angle,
            compression,
            decompression,
        }
    }

    /// `true` when all three inputs are finite.
    pub fn is_finite(&self) -> bool {
        self.touchdown_angle.is_finite()
            && self.compression.is_finite()
            && self.decompression.is_finite()
    }
}
