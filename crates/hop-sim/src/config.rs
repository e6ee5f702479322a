//! Configuration of a simulation: disturbances, goal tolerance, limits.

use hop_dynamics::{Apex, Real};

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
        Self { constant: 0.0, gust_amplitude: 0.0, gust_period: (0.5, 3.0), gust_components: 3 }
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
        Self { y: 0.05, z: 0.05, yd: 0.05 }
    }
}

impl Tolerance {
    /// `apex` is within tolerance of `goal`.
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
        Self { goal: Apex::default(), tolerance: Tolerance::default(), max_hops: 60, time_step: 1e-3 }
    }
}
