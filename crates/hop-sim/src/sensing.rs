//! What the hopper senses of the actual terrain: the ground height at each touchdown and,
//! optionally, a forward range scan at each apex.
//!
//! Both are reported to the controller through [`crate::Controller::observe`]; without a
//! [`Sensing`] configuration (the default) nothing is sensed and a run is exactly as before.
//! Sensed heights carry the measurement noise model's height error: `h~ = h + s_z n` with a
//! standard normal `n` from the run's own sensing stream (so sensing leaves the other streams'
//! draws unchanged).

use hop_dynamics::{Interval, Real};
use hop_terrain::{PieceSpec, Surface, Terrain};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// What the hopper senses (`Sensing::default()` is [`Sensing::NOTHING`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sensing {
    /// Report the ground height under the foot at each touchdown.
    pub touchdown: bool,
    /// Range of the forward scan at each apex, m (`None`: no scan). The scan covers
    /// `[y, y + horizon]` when the apex speed is `> 0`, `[y - horizon, y]` when it is `< 0`,
    /// and both ways, `[y - horizon, y + horizon]`, at rest.
    pub horizon: Option<Real>,
}

impl Sensing {
    /// Nothing sensed, as a constant (for a `World` that outlives its statement).
    pub const NOTHING: Sensing = Sensing {
        touchdown: false,
        horizon: None,
    };

    /// `true` when nothing is sensed.
    pub fn is_off(&self) -> bool {
        !self.touchdown && self.horizon.is_none()
    }
}

/// One observation of the actual terrain.
#[derive(Debug, Clone, PartialEq)]
pub enum Observation {
    /// The foot touched ground at `y`; the ground there is at `height` (real, not raised), noisy.
    Touchdown {
        /// Horizontal position of the contact, m.
        y: Real,
        /// Sensed ground height, m.
        height: Real,
    },
    /// The forward scan at an apex: the actual terrain over `span`, pieces clipped to it, each
    /// height noisy (off the map: a hole at the off-map floor).
    Scan {
        /// The stretch scanned.
        span: Interval,
        /// The terrain seen, sorted, contiguous over `span`.
        pieces: Vec<PieceSpec>,
    },
}

fn noisy(height: Real, sigma: Real, rng: &mut ChaCha8Rng) -> Real {
    if sigma > 0.0 {
        let n: Real = StandardNormal.sample(rng);
        height + sigma * n
    } else {
        height
    }
}

/// The touchdown observation at `(y, z_v)` on the virtual surface of a hopper with leg `l0`.
pub(crate) fn touchdown(
    y: Real,
    virtual_height: Real,
    leg_length: Real,
    sigma: Real,
    rng: &mut ChaCha8Rng,
) -> Observation {
    foot_contact(y, virtual_height - leg_length, sigma, rng)
}

/// The touchdown observation of a foot that met the ground at `(y, height)` (the SLIP's).
pub(crate) fn foot_contact(
    y: Real,
    height: Real,
    sigma: Real,
    rng: &mut ChaCha8Rng,
) -> Observation {
    Observation::Touchdown {
        y,
        height: noisy(height, sigma, rng),
    }
}

/// The scan of `actual` over `span`: the pieces met, clipped, with noisy heights.
pub(crate) fn scan(
    actual: &Terrain,
    span: Interval,
    sigma: Real,
    rng: &mut ChaCha8Rng,
) -> Observation {
    let (first, last) = actual.extent();
    let off_map = actual.off_map_height();
    let mut pieces = Vec::new();
    let mut push = |start: Real, end: Real, height: Real, surface: Surface| {
        let (start, end) = (start.max(span.lo), end.min(span.hi));
        if end > start {
            pieces.push(PieceSpec {
                start,
                end,
                height,
                surface,
            });
        }
    };
    push(Real::NEG_INFINITY, first, off_map, Surface::Hole);
    for p in actual.pieces() {
        if p.end <= span.lo || p.start >= span.hi {
            continue;
        }
        push(p.start, p.end, p.height, p.surface);
    }
    push(last, Real::INFINITY, off_map, Surface::Hole);
    for p in &mut pieces {
        p.height = noisy(p.height, sigma, rng);
    }
    Observation::Scan { span, pieces }
}
