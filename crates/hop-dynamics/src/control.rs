//! Control inputs `u = (k, theta, dy)` and the allowed control set `U`.

use crate::{Error, Real, Result};

/// A closed interval `[lo, hi]` of reals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower bound.
    pub lo: Real,
    /// Upper bound.
    pub hi: Real,
}

impl Interval {
    /// Builds `[lo, hi]` without checks (see [`Interval::checked`]).
    #[inline]
    pub const fn new(lo: Real, hi: Real) -> Self {
        Self { lo, hi }
    }

    /// Builds `[lo, hi]`, rejecting non-finite bounds and `lo > hi`; `field` names it in the error.
    pub fn checked(field: &'static str, lo: Real, hi: Real) -> Result<Self> {
        if lo.is_finite() && hi.is_finite() && lo <= hi {
            Ok(Self { lo, hi })
        } else {
            Err(Error::InvalidInterval { field, lo, hi })
        }
    }

    /// `lo <= x <= hi`.
    #[inline]
    pub fn contains(&self, x: Real) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// `lo - tol <= x <= hi + tol`.
    #[inline]
    pub fn contains_with(&self, x: Real, tol: Real) -> bool {
        self.lo - tol <= x && x <= self.hi + tol
    }

    /// `hi - lo`.
    #[inline]
    pub fn width(&self) -> Real {
        self.hi - self.lo
    }

    /// `(lo + hi) / 2`.
    #[inline]
    pub fn mid(&self) -> Real {
        0.5 * (self.lo + self.hi)
    }

    /// The intersection, `None` when empty.
    #[inline]
    pub fn intersect(&self, other: &Interval) -> Option<Interval> {
        let lo = self.lo.max(other.lo);
        let hi = self.hi.min(other.hi);
        (lo <= hi).then_some(Interval { lo, hi })
    }

    /// `true` when the two intervals share a point.
    #[inline]
    pub fn overlaps(&self, other: &Interval) -> bool {
        self.lo <= other.hi && other.lo <= self.hi
    }

    /// Linear interpolation `lo + t (hi - lo)`.
    #[inline]
    pub fn lerp(&self, t: Real) -> Real {
        self.lo + t * (self.hi - self.lo)
    }

    /// The mirror image `[-hi, -lo]`.
    #[inline]
    pub fn mirrored(&self) -> Interval {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
        }
    }

    /// Smallest interval holding both.
    #[inline]
    pub fn hull(&self, other: &Interval) -> Interval {
        Interval {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    /// Slack of `x` inside the interval, normalised by its width: `min(x - lo, hi - x) / width`
    /// (negative outside; `0` for a degenerate interval containing `x`).
    #[inline]
    pub fn normalised_depth(&self, x: Real) -> Real {
        let slack = (x - self.lo).min(self.hi - x);
        let w = self.width();
        if w > 0.0 { slack / w } else { slack }
    }
}

/// A control input of the simplified hopper: `u = (k, theta, dy)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Control {
    /// Liftoff velocity gain on the normal component (restitution), dimensionless.
    pub k: Real,
    /// Angle of the virtual bounce surface, rad.
    pub theta: Real,
    /// Horizontal shift of the body during stance, `y_lo = y_td + dy`, m.
    pub dy: Real,
}

impl Control {
    /// Builds a control from its three inputs.
    #[inline]
    pub const fn new(k: Real, theta: Real, dy: Real) -> Self {
        Self { k, theta, dy }
    }

    /// The symmetric hop in place: `k = 1, theta = 0, dy = 0`.
    pub const SYMMETRIC: Control = Control {
        k: 1.0,
        theta: 0.0,
        dy: 0.0,
    };

    /// `true` when all three inputs are finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.k.is_finite() && self.theta.is_finite() && self.dy.is_finite()
    }
}

/// The allowed control set `U = [k_lo, k_hi] x [theta_lo, theta_hi] x [dy_lo, dy_hi]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlBounds {
    /// Allowed gain range, `0 < k_lo <= k_hi`.
    pub k: Interval,
    /// Allowed surface angle range, inside `[-pi/2, pi/2]`.
    pub theta: Interval,
    /// Allowed stance shift range, m.
    pub dy: Interval,
}

impl ControlBounds {
    /// `u` lies in `U` (closed bounds).
    #[inline]
    pub fn contains(&self, u: &Control) -> bool {
        self.k.contains(u.k) && self.theta.contains(u.theta) && self.dy.contains(u.dy)
    }

    /// `u` lies in `U` grown by `tol` on every side (for round-off in tests).
    #[inline]
    pub fn contains_with(&self, u: &Control, tol: Real) -> bool {
        self.k.contains_with(u.k, tol)
            && self.theta.contains_with(u.theta, tol)
            && self.dy.contains_with(u.dy, tol)
    }
}
