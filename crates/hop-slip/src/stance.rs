//! The SLIP stance in polar coordinates around the fixed foot, with an explicit mode machine.
//!
//! Foot at `(y_f, h)`, leg length `r`, leg angle `theta` from the vertical (body at
//! `(y_f - r sin theta, h + r cos theta)`):
//! ```text
//! r''     = r theta'^2 - g cos theta + (K / m) (l0 - r) - (d / m) r'
//! theta'' = (g / r) sin theta - 2 r' theta' / r
//! ```
//! Modes: `Compression` (`K = K_c`) until maximum compression (`r'` crosses 0 upwards), then
//! `Decompression` (`K = K_d`) until liftoff, when the leg force `K_d (l0 - r) - d r'` falls to
//! zero. Failures end the stance: the leg bottoms out (`r <= r_min`), the body falls over
//! (`cos theta <= 0`, the body at the foot's height), the body or the leg meets the terrain (the
//! caller's guard), or the stance lasts absurdly long. Each event is located on its guard (see
//! [`crate::dopri`]); guards are armed only in their mode, so none fires again right after a reset.

use hop_dynamics::{Params, Real, Vector2};

use crate::dopri::{self, State, Tolerances};
use crate::{SlipControl, SlipParams};

/// Polar stance state `(r, theta, r', theta')`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Polar {
    /// Leg length, m.
    pub r: Real,
    /// Leg angle from the vertical, rad (positive: foot ahead of the body in `+y`).
    pub theta: Real,
    /// Leg length rate, m/s.
    pub r_dot: Real,
    /// Leg angle rate, rad/s.
    pub theta_dot: Real,
}

impl Polar {
    fn to_state(self) -> State {
        [self.r, self.theta, self.r_dot, self.theta_dot]
    }

    fn from_state(s: &State) -> Self {
        Self {
            r: s[0],
            theta: s[1],
            r_dot: s[2],
            theta_dot: s[3],
        }
    }

    /// Touchdown reset: `r = l0`, `theta = phi`, `r' = -vy sin phi + vz cos phi`,
    /// `theta' = -(vy cos phi + vz sin phi) / l0`.
    pub fn at_touchdown(l0: Real, phi: Real, velocity: Vector2) -> Self {
        let (s, c) = phi.sin_cos();
        Self {
            r: l0,
            theta: phi,
            r_dot: -velocity.x * s + velocity.y * c,
            theta_dot: -(velocity.x * c + velocity.y * s) / l0,
        }
    }

    /// Body position relative to the foot: `(-r sin theta, r cos theta)`.
    pub fn body_offset(&self) -> Vector2 {
        let (s, c) = self.theta.sin_cos();
        Vector2::new(-self.r * s, self.r * c)
    }

    /// Body velocity: `vy = -r' sin theta - r theta' cos theta`, `vz = r' cos theta - r theta' sin theta`.
    pub fn body_velocity(&self) -> Vector2 {
        let (s, c) = self.theta.sin_cos();
        Vector2::new(
            -self.r_dot * s - self.r * self.theta_dot * c,
            self.r_dot * c - self.r * self.theta_dot * s,
        )
    }

    /// Mechanical energy with stiffness `k`, relative to the foot:
    /// `m (r'^2 + r^2 theta'^2) / 2 + m g r cos theta + k (l0 - r)^2 / 2`.
    pub fn energy(&self, params: &Params, k: Real) -> Real {
        let m = params.mass();
        let l0 = params.leg_length();
        0.5 * m * (self.r_dot * self.r_dot + self.r * self.r * self.theta_dot * self.theta_dot)
            + m * params.gravity() * self.r * self.theta.cos()
            + 0.5 * k * (l0 - self.r) * (l0 - self.r)
    }
}

/// Why a stance failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StanceFailure {
    /// The leg compressed to its minimum length.
    BottomedOut,
    /// The body fell to the foot's height (`|theta|` reached `pi/2`).
    FellOver,
    /// The body or the leg met the terrain.
    Blocked,
    /// The touchdown velocity does not compress the leg (`r' >= 0` at touchdown).
    NoCompression,
    /// The leg lifted off with the body moving down (`vz <= 0`).
    NoLiftoff,
    /// The stance did not end within its time budget.
    Stalled,
}

impl std::fmt::Display for StanceFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            StanceFailure::BottomedOut => "the leg bottomed out",
            StanceFailure::FellOver => "the body fell over",
            StanceFailure::Blocked => "the body or the leg met the terrain during stance",
            StanceFailure::NoCompression => "the touchdown velocity does not compress the leg",
            StanceFailure::NoLiftoff => "the leg lifted off with the body moving down",
            StanceFailure::Stalled => "the stance did not end",
        })
    }
}

/// One integrated stance.
#[derive(Debug, Clone, PartialEq)]
pub struct Stance {
    /// Foot position `(y_f, h)`.
    pub foot: Vector2,
    /// State at touchdown.
    pub touchdown: Polar,
    /// State at maximum compression (when reached).
    pub max_compression: Option<Polar>,
    /// Time from touchdown to maximum compression, s.
    pub compression_time: Option<Real>,
    /// State at the end (liftoff, or where it failed).
    pub end: Polar,
    /// Duration from touchdown to the end, s.
    pub duration: Real,
    /// `None` on liftoff, otherwise why it failed.
    pub failure: Option<StanceFailure>,
    /// Body positions at every accepted step (only when asked for).
    pub arc: Vec<Vector2>,
}

impl Stance {
    /// Body position at the end of the stance.
    pub fn end_body(&self) -> Vector2 {
        self.foot + self.end.body_offset()
    }

    /// Body velocity at the end of the stance.
    pub fn end_velocity(&self) -> Vector2 {
        self.end.body_velocity()
    }

    /// Leg force at the end: `K_d (l0 - r) - d r'` (zero at a liftoff).
    pub fn end_force(&self, params: &Params, slip: &SlipParams, u: &SlipControl) -> Real {
        u.decompression * (params.leg_length() - self.end.r) - slip.damping * self.end.r_dot
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Compression,
    Decompression,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Event {
    MaxCompression,
    Liftoff,
    Fail(StanceFailure),
}

/// Largest stance time as a multiple of the slower half period.
const MAX_STANCE_PERIODS: Real = 50.0;
/// Steps per half period at the stiffer of the two stiffnesses.
const STEPS_PER_HALF_PERIOD: Real = 40.0;
/// Most integration steps of one stance (accepted and rejected); beyond it the stance ends as
/// stalled, whatever the stiffnesses a caller passes. The time budget alone allows up to
/// `MAX_STANCE_PERIODS x STEPS_PER_HALF_PERIOD x sqrt(K_stiff / K_soft)` accepted steps, 5,657
/// with the default limits; a real stance ends within a few half periods, so the cap binds only
/// on stances that last over about a tenth of the budget at the widest limits validation
/// accepts.
pub const MAX_STANCE_STEPS: usize = 200_000;

/// Integrates the stance from a touchdown with body velocity `velocity` and the foot at `foot`.
///
/// `free(foot, body)` says whether the leg segment from foot to body is in free space (the real
/// terrain); flat ground passes `|_, _| true`. `record` keeps the body arc for drawing.
pub fn integrate(
    params: &Params,
    slip: &SlipParams,
    u: &SlipControl,
    foot: Vector2,
    velocity: Vector2,
    free: &dyn Fn(Vector2, Vector2) -> bool,
    record: bool,
) -> Stance {
    let l0 = params.leg_length();
    let m = params.mass();
    let g = params.gravity();
    let d = slip.damping;
    let r_min = slip.min_leg_fraction * l0;
    let touchdown = Polar::at_touchdown(l0, u.touchdown_angle, velocity);
    let mut stance = Stance {
        foot,
        touchdown,
        max_compression: None,
        compression_time: None,
        end: touchdown,
        duration: 0.0,
        failure: None,
        arc: Vec::new(),
    };
    if record {
        stance.arc.push(foot + touchdown.body_offset());
    }
    if !(touchdown.r_dot < 0.0) {
        stance.failure = Some(StanceFailure::NoCompression);
        return stance;
    }
    let k_stiff = u.compression.max(u.decompression);
    let k_soft = u.compression.min(u.decompression);
    let tol = Tolerances {
        max_step: slip.half_period(params, k_stiff) / STEPS_PER_HALF_PERIOD,
        ..Tolerances::default()
    };
    let time_budget = MAX_STANCE_PERIODS * slip.half_period(params, k_soft);

    let mut mode = Mode::Compression;
    let mut t = 0.0;
    let mut y = touchdown.to_state();
    let mut h = tol.max_step * 0.25;
    let body = |s: &State| foot + Polar::from_state(s).body_offset();
    let mut steps = 0usize;
    loop {
        steps += 1;
        let k = match mode {
            Mode::Compression => u.compression,
            Mode::Decompression => u.decompression,
        };
        let f = move |_t: Real, s: &State| -> State {
            let (r, th, rd, thd) = (s[0], s[1], s[2], s[3]);
            [
                rd,
                thd,
                r * thd * thd - g * th.cos() + (k / m) * (l0 - r) - (d / m) * rd,
                (g / r) * th.sin() - 2.0 * rd * thd / r,
            ]
        };
        if t > time_budget || steps > MAX_STANCE_STEPS {
            stance.end = Polar::from_state(&y);
            stance.duration = t;
            stance.failure = Some(StanceFailure::Stalled);
            return stance;
        }
        let (y1, err) = dopri::step(&f, t, &y, h, &tol);
        if !(err <= 1.0) {
            h = dopri::next_step(h, if err.is_finite() { err } else { 1e10 }, &tol);
            if !(h > 1e-14) {
                stance.end = Polar::from_state(&y);
                stance.duration = t;
                stance.failure = Some(StanceFailure::Stalled);
                return stance;
            }
            continue;
        }
        // Guards of this mode, as `g(s) >= 0` when crossed, and the terrain.
        let force = move |s: &State| k * (l0 - s[0]) - d * s[2];
        let mut first: Option<(Real, State, Event)> = None;
        let mut consider = |tau: Real, s: State, e: Event| {
            if first.is_none_or(|(t0, _, _)| tau < t0) {
                first = Some((tau, s, e));
            }
        };
        match mode {
            Mode::Compression => {
                if y1[2] >= 0.0 {
                    let (tau, s) = dopri::locate(&f, t, &y, h, y1, &tol, |s| s[2]);
                    consider(tau, s, Event::MaxCompression);
                }
            }
            Mode::Decompression => {
                if force(&y1) <= 0.0 {
                    let (tau, s) = dopri::locate(&f, t, &y, h, y1, &tol, |s| -force(s));
                    consider(tau, s, Event::Liftoff);
                }
            }
        }
        if y1[0] <= r_min {
            let (tau, s) = dopri::locate(&f, t, &y, h, y1, &tol, |s| r_min - s[0]);
            consider(tau, s, Event::Fail(StanceFailure::BottomedOut));
        }
        if y1[1].cos() <= 0.0 {
            let (tau, s) = dopri::locate(&f, t, &y, h, y1, &tol, |s| -s[1].cos());
            consider(tau, s, Event::Fail(StanceFailure::FellOver));
        }
        if !free(foot, body(&y1)) {
            let (tau, s) = dopri::locate_bool(&f, t, &y, h, y1, &tol, |s| !free(foot, body(s)));
            consider(tau, s, Event::Fail(StanceFailure::Blocked));
        }
        match first {
            None => {
                t += h;
                y = y1;
                if record {
                    stance.arc.push(body(&y));
                }
                h = dopri::next_step(h, err, &tol);
            }
            Some((tau, s, event)) => {
                t += tau;
                y = s;
                if record {
                    stance.arc.push(body(&y));
                }
                match event {
                    Event::MaxCompression => {
                        stance.max_compression = Some(Polar::from_state(&y));
                        stance.compression_time = Some(t);
                        mode = Mode::Decompression;
                        h = tol.max_step * 0.25;
                    }
                    Event::Liftoff => {
                        stance.end = Polar::from_state(&y);
                        stance.duration = t;
                        if !(stance.end.body_velocity().y > 0.0) {
                            stance.failure = Some(StanceFailure::NoLiftoff);
                        }
                        return stance;
                    }
                    Event::Fail(why) => {
                        stance.end = Polar::from_state(&y);
                        stance.duration = t;
                        stance.failure = Some(why);
                        return stance;
                    }
                }
            }
        }
    }
}
