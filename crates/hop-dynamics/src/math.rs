//! Scalar and vector types used across the workspace.

/// The scalar type of every computation.
pub type Real = f64;
/// A planar vector, `(y, z)` for positions and `(vy, vz)` for velocities.
pub type Vector2 = glam::DVec2;
/// A 3-vector, used for apex states `(y, z, yd)`.
pub type Vector3 = glam::DVec3;
/// A 2x2 matrix (the velocity block of the stance map).
pub type Matrix2 = glam::DMat2;
/// A 3x3 matrix (the Jacobian of an apex map).
pub type Matrix3 = glam::DMat3;

/// Returns `true` when every argument is finite (neither NaN nor infinite).
#[inline]
pub fn all_finite(values: &[Real]) -> bool {
    values.iter().all(|v| v.is_finite())
}

/// A checksum of 64-bit words (FNV-1a): `h = (h ^ w) * 0x100000001b3` from `0xcbf29ce484222325`.
///
/// Fed with `f64::to_bits` of results, it compares two computations bit for bit in one number
/// (the policy and graph checksums of `hop-regions` and `hop-graph`).
pub fn bits_checksum(words: impl IntoIterator<Item = u64>) -> u64 {
    words.into_iter().fold(0xcbf2_9ce4_8422_2325, |h, w| {
        (h ^ w).wrapping_mul(0x0100_0000_01b3)
    })
}
