//! The set of touchdown velocities of a policy's domain, and its extreme-value queries.
//!
//! Every state of a domain `D` falls onto the policy's virtual surface `z_v` with touchdown
//! velocity `v = (yd, -w)`, `w = sqrt(2 g (z - z_v))`. In the coordinates `(vy, w)` (`w` is the
//! *downward* speed) the constraints of `D` read
//! ```text
//! vy in [v1, v2]                        (apex speed range R_V)
//! w >= w_min = sqrt(2 g h_min)          (minimum apex height)
//! r_lo <= |(vy, w)| <= r_hi             (energy range R_E, r = sqrt(2 g H), energy conserved)
//! ```
//! a strip cut by a half plane and an annulus. Its boundary is a list of straight segments and
//! circular arcs, on which distances and linear functions reach their extremes in closed form.

use hop_dynamics::{Interval, Real, Vector2};

/// A boundary piece of the touchdown set, in `(vy, w)` coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Edge {
    /// Straight segment from `a` to `b`.
    Segment(Vector2, Vector2),
    /// Arc of the circle of radius `r` about the origin, counter-clockwise from the unit
    /// direction `from` to the unit direction `to`, both in the upper half plane (span <= pi).
    Arc { r: Real, from: Vector2, to: Vector2 },
}

impl Edge {
    fn arc_between(r: Real, vy_a: Real, vy_b: Real) -> Edge {
        // On the upper half circle the polar angle falls as vy grows: start from the larger vy.
        let dir = |vy: Real| {
            let c = (vy / r).clamp(-1.0, 1.0);
            Vector2::new(c, (1.0 - c * c).max(0.0).sqrt())
        };
        let (hi, lo) = if vy_a >= vy_b {
            (vy_a, vy_b)
        } else {
            (vy_b, vy_a)
        };
        Edge::Arc {
            r,
            from: dir(hi),
            to: dir(lo),
        }
    }

    fn endpoints(&self) -> [Vector2; 2] {
        match *self {
            Edge::Segment(a, b) => [a, b],
            Edge::Arc { r, from, to } => [from * r, to * r],
        }
    }

    /// The direction `d` (any length) points into the arc's angular range.
    #[inline]
    fn holds_direction(&self, d: Vector2) -> bool {
        match *self {
            Edge::Segment(..) => false,
            Edge::Arc { from, to, .. } => from.perp_dot(d) >= 0.0 && d.perp_dot(to) >= 0.0,
        }
    }

    fn min_distance(&self, p: Vector2) -> Real {
        match *self {
            Edge::Segment(a, b) => {
                let ab = b - a;
                let len2 = ab.length_squared();
                let t = if len2 > 0.0 {
                    ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (a + ab * t - p).length()
            }
            Edge::Arc { r, .. } => {
                let norm = p.length();
                if norm == 0.0 {
                    r
                } else if self.holds_direction(p) {
                    (norm - r).abs()
                } else {
                    let [a, b] = self.endpoints();
                    (a - p).length().min((b - p).length())
                }
            }
        }
    }

    fn max_distance(&self, p: Vector2) -> Real {
        let [a, b] = self.endpoints();
        let ends = (a - p).length().max((b - p).length());
        match *self {
            Edge::Segment(..) => ends,
            // The farthest point of the full circle is opposite to p.
            Edge::Arc { r, .. } if p != Vector2::ZERO && self.holds_direction(-p) => p.length() + r,
            Edge::Arc { .. } => ends,
        }
    }

    fn max_linear(&self, l: Vector2) -> Real {
        let [a, b] = self.endpoints();
        let ends = a.dot(l).max(b.dot(l));
        match *self {
            Edge::Segment(..) => ends,
            Edge::Arc { r, .. } if l != Vector2::ZERO && self.holds_direction(l) => r * l.length(),
            Edge::Arc { .. } => ends,
        }
    }
}

/// The touchdown velocities of a domain, in `(vy, w)` coordinates (`w = -vz > 0`).
#[derive(Debug, Clone, PartialEq)]
pub struct TouchdownSet {
    speed: Interval,
    w_min: Real,
    r_lo: Real,
    r_hi: Real,
    /// `speed` clipped to where the set is not empty; `None` when the set is empty.
    clipped: Option<Interval>,
    edges: Vec<Edge>,
}

impl TouchdownSet {
    /// The set `{vy in speed, w >= w_min, r_lo <= |(vy, w)| <= r_hi}`.
    pub fn new(speed: Interval, w_min: Real, r_lo: Real, r_hi: Real) -> Self {
        let mut set = Self {
            speed,
            w_min,
            r_lo,
            r_hi,
            clipped: None,
            edges: Vec::new(),
        };
        if !(r_hi >= w_min && r_hi >= r_lo && w_min >= 0.0 && r_lo >= 0.0) {
            return set;
        }
        // |vy| <= u1 keeps the outer circle above the line w = w_min.
        let u1 = (r_hi * r_hi - w_min * w_min).max(0.0).sqrt();
        let Some(clipped) = speed.intersect(&Interval::new(-u1, u1)) else {
            return set;
        };
        set.clipped = Some(clipped);
        let (a, b) = (clipped.lo, clipped.hi);
        let w_hi = |vy: Real| (r_hi * r_hi - vy * vy).max(0.0).sqrt();
        let w_lo = |vy: Real| w_min.max((r_lo * r_lo - vy * vy).max(0.0).sqrt());
        let mut edges = vec![Edge::arc_between(r_hi, a, b)];
        edges.push(Edge::Segment(
            Vector2::new(a, w_lo(a)),
            Vector2::new(a, w_hi(a)),
        ));
        edges.push(Edge::Segment(
            Vector2::new(b, w_lo(b)),
            Vector2::new(b, w_hi(b)),
        ));
        // Bottom: the inner arc where it lies above w_min, i.e. |vy| < u0, the line elsewhere.
        let u0 = (r_lo * r_lo - w_min * w_min).max(0.0).sqrt();
        if u0 > 0.0 {
            if let Some(inner) = clipped.intersect(&Interval::new(-u0, u0)) {
                edges.push(Edge::arc_between(r_lo, inner.lo, inner.hi));
            }
        }
        for side in [
            Interval::new(Real::NEG_INFINITY, -u0),
            Interval::new(u0, Real::INFINITY),
        ] {
            if let Some(line) = clipped.intersect(&side) {
                edges.push(Edge::Segment(
                    Vector2::new(line.lo, w_min),
                    Vector2::new(line.hi, w_min),
                ));
            }
        }
        set.edges = edges;
        set
    }

    /// `true` when no velocity satisfies the constraints.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.clipped.is_none()
    }

    /// The range of `vy` over the set (`None` when empty).
    #[inline]
    pub fn speed_range(&self) -> Option<Interval> {
        self.clipped
    }

    /// The range of `w` over the set (`None` when empty).
    pub fn downward_speed_range(&self) -> Option<Interval> {
        let c = self.clipped?;
        let max_vy2 = c.lo.abs().max(c.hi.abs()).powi(2);
        let min_vy2 = if c.contains(0.0) {
            0.0
        } else {
            c.lo.abs().min(c.hi.abs()).powi(2)
        };
        let lo = self
            .w_min
            .max((self.r_lo * self.r_lo - max_vy2).max(0.0).sqrt());
        let hi = (self.r_hi * self.r_hi - min_vy2).max(0.0).sqrt();
        Some(Interval::new(lo, hi))
    }

    /// The range of `|v|` over the set (`None` when empty).
    pub fn norm_range(&self) -> Option<Interval> {
        let c = self.clipped?;
        let vy_min = if c.contains(0.0) {
            0.0
        } else {
            c.lo.abs().min(c.hi.abs())
        };
        Some(Interval::new(
            self.r_lo.max(vy_min.hypot(self.w_min)),
            self.r_hi,
        ))
    }

    /// `(vy, w)` lies in the set.
    #[inline]
    pub fn contains(&self, v: Vector2) -> bool {
        let n2 = v.length_squared();
        self.speed.contains(v.x)
            && v.y >= self.w_min
            && self.r_lo * self.r_lo <= n2
            && n2 <= self.r_hi * self.r_hi
    }

    /// `min |v - p|` over the set (`+inf` when empty).
    pub fn min_distance(&self, p: Vector2) -> Real {
        if self.is_empty() {
            return Real::INFINITY;
        }
        if self.contains(p) {
            return 0.0;
        }
        self.edges
            .iter()
            .map(|e| e.min_distance(p))
            .fold(Real::INFINITY, Real::min)
    }

    /// `max |v - p|` over the set (`-inf` when empty).
    pub fn max_distance(&self, p: Vector2) -> Real {
        self.edges
            .iter()
            .map(|e| e.max_distance(p))
            .fold(Real::NEG_INFINITY, Real::max)
    }

    /// `max l . v` over the set (`-inf` when empty).
    pub fn max_linear(&self, l: Vector2) -> Real {
        self.edges
            .iter()
            .map(|e| e.max_linear(l))
            .fold(Real::NEG_INFINITY, Real::max)
    }

    /// `min l . v` over the set (`+inf` when empty).
    pub fn min_linear(&self, l: Vector2) -> Real {
        -self.max_linear(-l)
    }
}
