//! Axis-aligned boxes in apex-state space `(y, z, yd)`.

use hop_dynamics::{Apex, Interval, Real};

/// A closed box `[y] x [z] x [yd]` in apex-state space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Range of `y`, m.
    pub y: Interval,
    /// Range of `z`, m.
    pub z: Interval,
    /// Range of `yd`, m/s.
    pub yd: Interval,
}

impl Aabb {
    /// `x` lies in the box.
    #[inline]
    pub fn contains(&self, x: &Apex) -> bool {
        self.y.contains(x.y) && self.z.contains(x.z) && self.yd.contains(x.yd)
    }

    /// The intersection of two boxes, `None` when empty.
    #[inline]
    pub fn intersect(&self, other: &Aabb) -> Option<Aabb> {
        Some(Aabb {
            y: self.y.intersect(&other.y)?,
            z: self.z.intersect(&other.z)?,
            yd: self.yd.intersect(&other.yd)?,
        })
    }

    /// The point at fractions `t = (ty, tz, tyd)` of each range.
    #[inline]
    pub fn at(&self, t: [Real; 3]) -> Apex {
        Apex::new(self.y.lerp(t[0]), self.z.lerp(t[1]), self.yd.lerp(t[2]))
    }

    /// Volume `|y| |z| |yd|`.
    #[inline]
    pub fn volume(&self) -> Real {
        self.y.width() * self.z.width() * self.yd.width()
    }
}
