//! Configuration of a simulation: disturbances, goal tolerance, limits.

use hop_dynamics::{Apex, Real};

use crate::{Error, Result};

/// Largest accepted number of gust sinusoids ([`Wind::gust_components`]).
pub const MAX_GUST_COMPONENTS: usize = 1024;

/// `Ok` when `value` is finite and `>= 0`, else [`Error::InvalidDisturbance`] naming `field`.
fn non_negative(field: &'static str, value: Real) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidDisturbance { field, value })
    }
}

/// Horizontal wind force on the body during flight: `F(t) = constant + gust(t)`, N (east positive).
///
/// The gust is a sum of `gust_components` sinusoids of amplitude `gust_amplitude / gust_components`
/// each, with periods drawn uniformly in `gust_period` (s) and phases uniformly, from the seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Wind {
    /// Constant part, N.
    pub constant: Real,
    /// Total gust amplitude, N (0 for no gusts).
    pub gust_amplitude: Real,
    /// Range of gust periods, s.
    pub gust_period: (Real, Real),
    /// Number of sinusoids in the gust.
    pub gust_components: usize,
}

impl Default for Wind {
    fn default() -> Self {
        Self {
            constant: 0.0,
            gust_amplitude: 0.0,
            gust_period: (0.5, 3.0),
            gust_components: 3,
        }
    }
}

impl Wind {
    /// `true` when the gust part is switched on: `gust_amplitude != 0` and `gust_components > 0`.
    #[inline]
    pub fn has_gusts(&self) -> bool {
        self.gust_amplitude != 0.0 && self.gust_components > 0
    }

    /// Checks the wind: finite constant, finite non-negative gust amplitude with at least one
    /// component when it is positive and, when gusts are on, a period range `0 < lo <= hi < inf` and at most [`MAX_GUST_COMPONENTS`] components.
    pub fn validate(&self) -> Result<()> {
        if !self.constant.is_finite() {
            return Err(Error::InvalidDisturbance {
                field: "wind.constant",
                value: self.constant,
            });
        }
        non_negative("wind.gust_amplitude", self.gust_amplitude)?;
        if self.gust_amplitude > 0.0 && self.gust_components == 0 {
            return Err(Error::GustWithoutComponents {
                amplitude: self.gust_amplitude,
            });
        }
        if self.has_gusts() {
            let (lo, hi) = self.gust_period;
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi) {
                return Err(Error::InvalidGustPeriod { lo, hi });
            }
            if self.gust_components > MAX_GUST_COMPONENTS {
                return Err(Error::TooManyGustComponents {
                    count: self.gust_components,
                    max: MAX_GUST_COMPONENTS,
                });
            }
        }
        Ok(())
    }
}

/// Gaussian noise on the apex state the controller sees (standard deviations).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeasurementNoise {
    /// On `y`, m.
    pub y: Real,
    /// On `z`, m.
    pub z: Real,
    /// On `yd`, m/s.
    pub yd: Real,
}

impl MeasurementNoise {
    /// Checks that every standard deviation is finite and non-negative.
    pub fn validate(&self) -> Result<()> {
        non_negative("measurement.y", self.y)?;
        non_negative("measurement.z", self.z)?;
        non_negative("measurement.yd", self.yd)
    }
}

/// Gaussian actuation error (model uncertainty) on the applied control (standard deviations).
///
/// The applied control is `k (1 + e_k)`, `theta + e_theta`, `dy + e_dy`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ActuationError {
    /// Relative error on `k`.
    pub k: Real,
    /// Absolute error on `theta`, rad.
    pub theta: Real,
    /// Absolute error on `dy`, m.
    pub dy: Real,
}

impl ActuationError {
    /// Checks that every standard deviation is finite and non-negative.
    pub fn validate(&self) -> Result<()> {
        non_negative("actuation.k", self.k)?;
        non_negative("actuation.theta", self.theta)?;
        non_negative("actuation.dy", self.dy)
    }
}

/// Every disturbance of a run, with the seed that makes it reproducible.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Disturbances {
    /// Wind force.
    pub wind: Wind,
    /// Measurement noise.
    pub measurement: MeasurementNoise,
    /// Actuation error.
    pub actuation: ActuationError,
    /// Seed of every random draw.
    pub seed: u64,
}

impl Disturbances {
    /// Checks the wind, the measurement noise and the actuation error.
    pub fn validate(&self) -> Result<()> {
        self.wind.validate()?;
        self.measurement.validate()?;
        self.actuation.validate()
    }
}

/// How close an apex must come to the goal to count as reached (per coordinate, absolute).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// On `y`, m.
    pub y: Real,
    /// On `z`, m.
    pub z: Real,
    /// On `yd`, m/s.
    pub yd: Real,
}

impl Default for Tolerance {
    fn default() -> Self {
        Self {
            y: 0.05,
            z: 0.05,
            yd: 0.05,
        }
    }
}

impl Tolerance {
    /// Checks that every tolerance is a non-negative number (`+inf` allowed: "any").
    pub fn validate(&self) -> Result<()> {
        for (field, value) in [("y", self.y), ("z", self.z), ("yd", self.yd)] {
            if value.is_nan() || value < 0.0 {
                return Err(Error::InvalidTolerance { field, value });
            }
        }
        Ok(())
    }

    /// `apex` is within tolerance of `goal`: `|y - y*| <= tol_y`, `|z - z*| <= tol_z`,
    /// `|yd - yd*| <= tol_yd`.
    pub fn accepts(&self, apex: &Apex, goal: &Apex) -> bool {
        (apex.y - goal.y).abs() <= self.y
            && (apex.z - goal.z).abs() <= self.z
            && (apex.yd - goal.yd).abs() <= self.yd
    }
}

/// Run limits and the goal of a simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// The goal apex; the run ends when an apex is within `tolerance` of it.
    pub goal: Apex,
    /// Goal tolerance.
    pub tolerance: Tolerance,
    /// Largest number of hops before the run ends as out of hops.
    pub max_hops: usize,
    /// Integration step of the flight, s.
    pub time_step: Real,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            goal: Apex::default(),
            tolerance: Tolerance::default(),
            max_hops: 60,
            time_step: 1e-3,
        }
    }
}

impl SimConfig {
    /// Checks the time step (finite, positive) and the tolerance; any goal and hop limit are valid
    /// (a non-finite goal is never reached).
    pub fn validate(&self) -> Result<()> {
        if !(self.time_step.is_finite() && self.time_step > 0.0) {
            return Err(Error::InvalidTimeStep(self.time_step));
        }
        self.tolerance.validate()
    }
}
