//! Numerical flight over the virtual terrain: RK4 integration and exact event location.
//!
//! The body obeys `y'' = F(t) / m`, `z'' = -g` between bounces. A flight phase is integrated with
//! fixed RK4 steps of `h`; within each step the events are found on the step's own trajectory
//! (a partial RK4 step of size `tau` from the step start gives the state at `t0 + tau`):
//! - the body goes below the surface of the region it is over (checked at the end of the step and
//!   just before every boundary it crosses): a touchdown, a hole's floor, or the ground off the map;
//! - the body crosses a region boundary (a wall position) below the next region's surface: a wall
//!   face. This catches corners clipped within one step that an end-of-step check would miss.
//!
//! Both events are located by bisection on `tau` down to the resolution of `f64` (far below 1e-9 m).
//! A phase is either a descent (from an apex, `vz <= 0`, `z` decreasing) or an ascent (from a
//! liftoff to the apex, `vz > 0`, `z` increasing): `z` is monotonic within a phase, so checking a
//! region's surface at the end of the stretch spent over it is exact. The horizontal motion is
//! assumed monotonic within one step (a gust reversing `vy` inside a step is not resolved).

use hop_dynamics::{Real, Vector2};
use hop_terrain::{Contact, ContactKind, Surface, Terrain};

use crate::random::WindForce;
use crate::{Error, Result};

/// Largest number of RK4 steps of one flight phase (a guard against absurd inputs).
pub const MAX_FLIGHT_STEPS: usize = 10_000_000;

/// Largest number of bisection halvings when locating an event (`f64` resolution is reached first).
const MAX_BISECTIONS: usize = 200;

/// Interval between two samples of the drawn path, s.
pub const PATH_SAMPLE_INTERVAL: Real = 0.01;

/// The flight state `s = (y, z, vy, vz)`: position `(y, z)` and velocity `(vy, vz)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FlightState {
    /// `(y, z)`, m.
    pub position: Vector2,
    /// `(vy, vz)`, m/s.
    pub velocity: Vector2,
}

/// One region of the virtual terrain between two boundaries, off-map regions included.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Region {
    start: Real,
    end: Real,
    height: Real,
    /// Index into [`Terrain::pieces`] and its surface; `None` off the map.
    piece: Option<(usize, Surface)>,
}

/// The virtual terrain as a sorted list of regions `[off-map left, pieces..., off-map right]`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Surfaces {
    regions: Vec<Region>,
}

impl Surfaces {
    /// The regions of the virtual terrain `virtual_terrain` (already raised by `l0`).
    pub fn new(virtual_terrain: &Terrain) -> Self {
        let (first, last) = virtual_terrain.extent();
        let off = virtual_terrain.off_map_height();
        let mut regions = Vec::with_capacity(virtual_terrain.pieces().len() + 2);
        regions.push(Region {
            start: Real::NEG_INFINITY,
            end: first,
            height: off,
            piece: None,
        });
        for (index, p) in virtual_terrain.pieces().iter().enumerate() {
            regions.push(Region {
                start: p.start,
                end: p.end,
                height: p.height,
                piece: Some((index, p.surface)),
            });
        }
        regions.push(Region {
            start: last,
            end: Real::INFINITY,
            height: off,
            piece: None,
        });
        Self { regions }
    }

    /// Index of the region holding `y`; at a boundary the right one (as [`Terrain`] does).
    fn index_at(&self, y: Real) -> usize {
        let i = self.regions.partition_point(|r| r.end <= y);
        i.min(self.regions.len() - 1)
    }

    /// The region the body is over when it leaves `y` in the direction `dy` (sign only): at a
    /// boundary the one ahead; standing still on a boundary, the higher neighbour.
    fn index_leaving(&self, y: Real, dy: Real) -> usize {
        let i = self.index_at(y);
        if i > 0 && y == self.regions[i].start {
            let left_higher = self.regions[i - 1].height > self.regions[i].height;
            if dy < 0.0 || (dy == 0.0 && left_higher) {
                return i - 1;
            }
        }
        i
    }

    /// What touching the top (ground) or floor (hole) of region `i` is.
    fn surface_kind(&self, i: usize) -> ContactKind {
        match self.regions[i].piece {
            Some((j, Surface::Ground)) => ContactKind::Ground(j),
            Some((j, Surface::Hole)) => ContactKind::Hole(j),
            None => ContactKind::OffMap,
        }
    }

    /// What hitting the side face of region `i` is.
    fn wall_kind(&self, i: usize) -> ContactKind {
        match self.regions[i].piece {
            Some((j, _)) => ContactKind::Wall(j),
            None => ContactKind::OffMap,
        }
    }

    /// First point where the horizontal stretch from `from` to `to` at height `z` meets a region
    /// higher than `z`: `(boundary, z)`, or `(from, z)` when `from` itself is under the surface;
    /// `None` when the stretch is free.
    pub fn stretch_block(&self, from: Real, to: Real, z: Real) -> Option<Vector2> {
        let dir = to - from;
        let mut i = self.index_leaving(from, dir);
        if self.regions[i].height > z {
            return Some(Vector2::new(from, z));
        }
        loop {
            let r = self.regions[i];
            let (edge, next) = if dir > 0.0 && to >= r.end && i + 1 < self.regions.len() {
                (r.end, i + 1)
            } else if dir < 0.0 && to <= r.start && i > 0 {
                (r.start, i - 1)
            } else {
                return None;
            };
            if self.regions[next].height > z {
                return Some(Vector2::new(edge, z));
            }
            i = next;
        }
    }
}

/// How a flight phase ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum FlightEnd {
    /// The body met the terrain at absolute time `time` in state `state`.
    Contact {
        /// Absolute time of the contact, s.
        time: Real,
        /// State at the contact (position within `f64` resolution of `contact.point`).
        state: FlightState,
        /// Exact contact point and its kind.
        contact: Contact,
    },
    /// The phase reached its end time (the apex of an ascent) in free space.
    Reached {
        /// Absolute time, s.
        time: Real,
        /// State at that time.
        state: FlightState,
    },
}

/// Collects the drawn path: a sample every [`PATH_SAMPLE_INTERVAL`] plus every event point.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct PathRecorder {
    pub points: Vec<Vector2>,
    next_sample: Real,
}

impl PathRecorder {
    /// Records an event point (always kept).
    pub fn event(&mut self, point: Vector2) {
        self.points.push(point);
    }

    /// Records `point` at time `t` when a sample is due.
    fn sample(&mut self, t: Real, point: Vector2) {
        if t >= self.next_sample {
            self.points.push(point);
            self.next_sample =
                (t / PATH_SAMPLE_INTERVAL).floor() * PATH_SAMPLE_INTERVAL + PATH_SAMPLE_INTERVAL;
        }
    }
}

/// The flight integrator: gravity `g`, mass `m`, the wind force and the step `h`.
#[derive(Debug)]
pub(crate) struct Integrator<'a> {
    pub mass: Real,
    pub gravity: Real,
    pub wind: &'a WindForce,
    pub time_step: Real,
    pub surfaces: &'a Surfaces,
}

impl Integrator<'_> {
    /// Acceleration at absolute time `t`: `a(t) = (F(t) / m, -g)`.
    #[inline]
    fn acceleration(&self, t: Real) -> Vector2 {
        Vector2::new(self.wind.force(t) / self.mass, -self.gravity)
    }

    /// One classical RK4 step of size `h` from state `s` at time `t` for `s' = (v, a(t))`.
    ///
    /// `k1 = f(t, s)`, `k2 = f(t + h/2, s + h k1 / 2)`, `k3 = f(t + h/2, s + h k2 / 2)`,
    /// `k4 = f(t + h, s + h k3)`, `s(t + h) = s + h (k1 + 2 k2 + 2 k3 + k4) / 6`. The
    /// acceleration does not depend on the state, so it is exact for polynomial `F` of degree <= 1.
    pub fn rk4(&self, s: FlightState, t: Real, h: Real) -> FlightState {
        let a1 = self.acceleration(t);
        let a2 = self.acceleration(t + 0.5 * h);
        let a3 = a2;
        let a4 = self.acceleration(t + h);
        let v1 = s.velocity;
        let v2 = s.velocity + 0.5 * h * a1;
        let v3 = s.velocity + 0.5 * h * a2;
        let v4 = s.velocity + h * a3;
        FlightState {
            position: s.position + (h / 6.0) * (v1 + 2.0 * v2 + 2.0 * v3 + v4),
            velocity: s.velocity + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
        }
    }

    /// Smallest `tau` in `(lo, hi]` (to `f64` resolution) where `hit` holds on the step's
    /// trajectory `s(tau) = rk4(s0, t0, tau)`, given `hit(s(hi))` (= `at_hi`) and `!hit(s(lo))`.
    fn bisect(
        &self,
        s0: FlightState,
        t0: Real,
        mut lo: Real,
        mut hi: Real,
        mut at_hi: FlightState,
        hit: impl Fn(&FlightState) -> bool,
    ) -> (Real, FlightState) {
        for _ in 0..MAX_BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if !(mid > lo && mid < hi) {
                break;
            }
            let s_mid = self.rk4(s0, t0, mid);
            if hit(&s_mid) {
                hi = mid;
                at_hi = s_mid;
            } else {
                lo = mid;
            }
        }
        (hi, at_hi)
    }

    /// The first event of the step from `s0` at `t0` of size `h` ending in `s1`, as
    /// `(tau, state, contact)`; `None` when the whole step stays in free space.
    fn step_event(
        &self,
        s0: FlightState,
        t0: Real,
        h: Real,
        s1: FlightState,
    ) -> Option<(Real, FlightState, Contact)> {
        let regions = &self.surfaces.regions;
        let (y0, y1) = (s0.position.x, s1.position.x);
        let dir = y1 - y0;
        let mut i = self.surfaces.index_leaving(y0, dir);
        let mut segment_start = 0.0;
        loop {
            let r = regions[i];
            // The next boundary ahead and whether the step reaches it.
            let ahead = if dir > 0.0 && y1 >= r.end && i + 1 < regions.len() {
                Some((r.end, i + 1))
            } else if dir < 0.0 && y1 <= r.start && i > 0 {
                Some((r.start, i - 1))
            } else {
                None
            };
            let (segment_end, at_end) = match ahead {
                Some((edge, _)) => {
                    let reached = |s: &FlightState| {
                        if dir > 0.0 {
                            s.position.x >= edge
                        } else {
                            s.position.x <= edge
                        }
                    };
                    self.bisect(s0, t0, segment_start, h, s1, reached)
                }
                None => (h, s1),
            };
            // (a) Below this region's surface by the end of the stretch spent over it.
            if at_end.position.y < r.height {
                let height = r.height;
                let below = |s: &FlightState| s.position.y < height;
                let (tau, state) = self.bisect(s0, t0, segment_start, segment_end, at_end, below);
                let point = Vector2::new(state.position.x, height);
                return Some((
                    tau,
                    state,
                    Contact {
                        point,
                        kind: self.surfaces.surface_kind(i),
                    },
                ));
            }
            let (edge, next) = ahead?;
            // (b) Crossing into a region whose surface is above the body: its side face.
            if at_end.position.y < regions[next].height {
                let point = Vector2::new(edge, at_end.position.y);
                let contact = Contact {
                    point,
                    kind: self.surfaces.wall_kind(next),
                };
                return Some((segment_end, at_end, contact));
            }
            i = next;
            segment_start = segment_end;
        }
    }

    /// Integrates from `start` at absolute time `t0` until the first contact or, when `duration`
    /// is given, until `t0 + duration` (the last step shortened to land on it exactly).
    pub fn fly(
        &self,
        start: FlightState,
        t0: Real,
        duration: Option<Real>,
        path: &mut PathRecorder,
    ) -> Result<FlightEnd> {
        let h = self.time_step;
        if let Some(d) = duration {
            let steps = d / h;
            if steps.is_nan() || steps > MAX_FLIGHT_STEPS as Real {
                return Err(Error::FlightTooLong {
                    max_steps: MAX_FLIGHT_STEPS,
                });
            }
        }
        let mut s = start;
        for n in 0..MAX_FLIGHT_STEPS {
            let elapsed = n as Real * h;
            let t = t0 + elapsed;
            let (step, last) = match duration {
                Some(d) if d - elapsed <= h => ((d - elapsed).max(0.0), true),
                _ => (h, false),
            };
            let s_next = self.rk4(s, t, step);
            if let Some((tau, state, contact)) = self.step_event(s, t, step, s_next) {
                path.event(contact.point);
                return Ok(FlightEnd::Contact {
                    time: t + tau,
                    state,
                    contact,
                });
            }
            if last {
                let time = t0 + duration.unwrap_or(elapsed + step);
                return Ok(FlightEnd::Reached {
                    time,
                    state: s_next,
                });
            }
            path.sample(t + step, s_next.position);
            s = s_next;
        }
        Err(Error::FlightTooLong {
            max_steps: MAX_FLIGHT_STEPS,
        })
    }
}
