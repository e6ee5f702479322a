//! Seeded random streams and the wind force they draw.
//!
//! Every disturbance has its own ChaCha8 stream of the run's seed, so switching one disturbance on
//! or off does not change the draws of another.

use std::f64::consts::TAU;

use hop_dynamics::Real;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::config::Wind;

/// The independent random streams of one run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stream {
    /// Gust periods and phases (drawn once per run).
    Wind = 1,
    /// Measurement noise (three normals per apex).
    Measurement = 2,
    /// Actuation error (three normals per bounce).
    Actuation = 3,
    /// Sensed terrain heights (one normal per touchdown or scanned piece).
    Sensing = 4,
}

/// The ChaCha8 generator of `stream` for `seed`: `ChaCha8Rng::seed_from_u64(seed)` on its own stream.
pub(crate) fn stream_rng(seed: u64, stream: Stream) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream as u64);
    rng
}

/// Three independent standard normal draws `(n1, n2, n3)`.
pub(crate) fn normal3(rng: &mut ChaCha8Rng) -> [Real; 3] {
    [
        rng.sample(StandardNormal),
        rng.sample(StandardNormal),
        rng.sample(StandardNormal),
    ]
}

/// One gust sinusoid: `a sin(omega t + phi)`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct GustComponent {
    amplitude: Real,
    angular_frequency: Real,
    phase: Real,
}

/// The horizontal wind force of one run: `F(t) = F_0 + sum_i (A / n) sin(2 pi t / T_i + phi_i)`.
///
/// Periods `T_i ~ U[T_lo, T_hi]` and phases `phi_i ~ U[0, 2 pi)` are drawn once from the run's
/// wind stream; `t` is the absolute simulation time.
#[derive(Debug, Clone, PartialEq)]
pub struct WindForce {
    constant: Real,
    gusts: Vec<GustComponent>,
}

impl WindForce {
    /// Draws the gusts of `wind` from the wind stream of `seed` (no draws when gusts are off).
    ///
    /// Expects a validated `wind` ([`Wind::validate`]); with an invalid period range the periods
    /// are whatever `T_lo + u (T_hi - T_lo)` gives, never a panic.
    pub fn new(wind: &Wind, seed: u64) -> Self {
        let mut gusts = Vec::new();
        if wind.has_gusts() {
            let mut rng = stream_rng(seed, Stream::Wind);
            let count = wind.gust_components.min(crate::config::MAX_GUST_COMPONENTS);
            let amplitude = wind.gust_amplitude / count as Real;
            let (lo, hi) = wind.gust_period;
            for _ in 0..count {
                let period = lo + rng.random::<Real>() * (hi - lo);
                let phase = rng.random::<Real>() * TAU;
                gusts.push(GustComponent {
                    amplitude,
                    angular_frequency: TAU / period,
                    phase,
                });
            }
        }
        Self {
            constant: wind.constant,
            gusts,
        }
    }

    /// A constant force `F(t) = F_0` without gusts.
    pub fn constant(force: Real) -> Self {
        Self {
            constant: force,
            gusts: Vec::new(),
        }
    }

    /// The force at absolute time `t`: `F(t) = F_0 + sum_i a_i sin(omega_i t + phi_i)`, N.
    #[inline]
    pub fn force(&self, t: Real) -> Real {
        self.gusts.iter().fold(self.constant, |f, g| {
            f + g.amplitude * (g.angular_frequency * t + g.phase).sin()
        })
    }

    /// `true` when the force is zero at all times (no constant part, no gusts).
    #[inline]
    pub fn is_calm(&self) -> bool {
        self.constant == 0.0 && self.gusts.is_empty()
    }

    /// The gust periods drawn for this run, s (empty without gusts).
    pub fn gust_periods(&self) -> Vec<Real> {
        self.gusts
            .iter()
            .map(|g| TAU / g.angular_frequency)
            .collect()
    }

    /// The gust phases drawn for this run, rad (empty without gusts).
    pub fn gust_phases(&self) -> Vec<Real> {
        self.gusts.iter().map(|g| g.phase).collect()
    }
}
