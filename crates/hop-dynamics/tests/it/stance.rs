//! The stance map (the paper's eq. 3 and its erratum 1).

use hop_dynamics::flight::Touchdown;
use hop_dynamics::stance::{stance, stance_matrix, surface_normal};
use hop_dynamics::{Control, Real, Vector2};
use proptest::prelude::*;

use crate::common::{assert_close, bounce};

/// The 4x4 matrix `A` of eq. (3) exactly as printed in the paper (row major), acting on
/// `X = (y, z, vy, vz)`; with `identity_position_block` the corrected version of model.md.
fn paper_a(k: Real, th: Real, identity_position_block: bool) -> [[Real; 4]; 4] {
    let p = if identity_position_block { 1.0 } else { 0.0 };
    let (s2, c2, sin2) = (th.sin().powi(2), th.cos().powi(2), (2.0 * th).sin());
    [
        [p, 0.0, 0.0, 0.0],
        [0.0, p, 0.0, 0.0],
        [0.0, 0.0, 1.0 - (1.0 + k) * s2, 0.5 * (1.0 + k) * sin2],
        [0.0, 0.0, 0.5 * (1.0 + k) * sin2, 1.0 - (1.0 + k) * c2],
    ]
}

/// `X_lo = A X_td + B` with `B = (dy, 0, 0, 0)`.
fn paper_stance(a: &[[Real; 4]; 4], x: [Real; 4], dy: Real) -> [Real; 4] {
    let b = [dy, 0.0, 0.0, 0.0];
    let mut out = [0.0; 4];
    for (i, row) in a.iter().enumerate() {
        out[i] = row.iter().zip(x).map(|(aij, xj)| aij * xj).sum::<Real>() + b[i];
    }
    out
}

fn td(y: Real, z: Real, v: Vector2) -> Touchdown {
    Touchdown { y, z, velocity: v }
}

proptest! {
    /// The velocity block printed in the paper equals `v - (1+k)(v.n)n` with
    /// `n = (-sin th, cos th)`, and equals the tangential/normal decomposition of `common`.
    #[test]
    fn printed_velocity_block_is_the_bounce(
        k in 0.0..4.0f64,
        th in -1.57..1.57f64,
        vy in -5.0..5.0f64,
        vz in -10.0..10.0f64,
    ) {
        let v = Vector2::new(vy, vz);
        let m = stance_matrix(k, th);
        // Entry by entry against the printed formulas (glam is column major: col(j).row(i)).
        let a = paper_a(k, th, false);
        assert_close(m.x_axis.x, a[2][2], 1e-15, "A33");
        assert_close(m.y_axis.x, a[2][3], 1e-15, "A34");
        assert_close(m.x_axis.y, a[3][2], 1e-15, "A43");
        assert_close(m.y_axis.y, a[3][3], 1e-15, "A44");

        let n = Vector2::new(-th.sin(), th.cos());
        let reflected = v - (1.0 + k) * v.dot(n) * n;
        let by_matrix = m * v;
        let by_stance = stance(&td(0.0, 0.0, v), &Control::new(k, th, 0.0)).velocity;
        let by_decomposition = bounce(v, k, th);
        for (name, got) in [("matrix", by_matrix), ("stance", by_stance), ("decomposition", by_decomposition)] {
            assert_close(got.x, reflected.x, 1e-12, name);
            assert_close(got.y, reflected.y, 1e-12, name);
        }
        // The paper's own 4x4 (velocity rows) applied to the full touchdown state.
        let x = paper_stance(&a, [1.0, 2.0, vy, vz], 0.0);
        assert_close(x[2], reflected.x, 1e-12, "paper row 3");
        assert_close(x[3], reflected.y, 1e-12, "paper row 4");
    }

    /// The tangential component `v.t` is kept and the normal component `v.n` becomes `-k v.n`.
    #[test]
    fn tangential_kept_normal_scaled_by_minus_k(
        k in 0.0..4.0f64,
        th in -1.57..1.57f64,
        vy in -5.0..5.0f64,
        vz in -10.0..0.0f64,
    ) {
        let v = Vector2::new(vy, vz);
        let n = surface_normal(th);
        assert_close(n.length(), 1.0, 1e-15, "|n|");
        assert_close(n.x, -th.sin(), 0.0, "n_y");
        assert_close(n.y, th.cos(), 0.0, "n_z");
        let t = Vector2::new(n.y, -n.x);
        let vp = stance(&td(0.0, 0.0, v), &Control::new(k, th, 0.0)).velocity;
        assert_close(vp.dot(t), v.dot(t), 1e-12, "tangential component");
        assert_close(vp.dot(n), -k * v.dot(n), 1e-12, "normal component");
    }

    /// Erratum 1: with the printed (zero) position block the liftoff position would be `dy`
    /// whatever the touchdown position, and the liftoff height zero. The crate uses the identity
    /// block: `y_lo = y_td + dy`, `z_lo = z_td`.
    #[test]
    fn position_block_is_the_identity(
        y_td in -5.0..15.0f64,
        z_td in -2.0..5.0f64,
        dy in -1.0..1.0f64,
        k in 0.3..3.0f64,
        th in -1.4..1.4f64,
        vy in -3.0..3.0f64,
        vz in -9.0..-0.1f64,
    ) {
        let u = Control::new(k, th, dy);
        let lo = stance(&td(y_td, z_td, Vector2::new(vy, vz)), &u);
        assert_close(lo.y, y_td + dy, 1e-12, "y_lo = y_td + dy");
        prop_assert_eq!(lo.z, z_td);

        let x_td = [y_td, z_td, vy, vz];
        let printed = paper_stance(&paper_a(k, th, false), x_td, dy);
        prop_assert_eq!(printed[0], dy);
        prop_assert_eq!(printed[1], 0.0);
        // The printed matrix forgets the touchdown position; the corrected one agrees with stance.
        let shifted = paper_stance(&paper_a(k, th, false), [y_td + 1.0, z_td + 1.0, vy, vz], dy);
        prop_assert_eq!((shifted[0], shifted[1]), (printed[0], printed[1]));
        let corrected = paper_stance(&paper_a(k, th, true), x_td, dy);
        assert_close(corrected[0], lo.y, 1e-12, "corrected y_lo");
        assert_close(corrected[1], lo.z, 1e-12, "corrected z_lo");
        assert_close(corrected[2], lo.velocity.x, 1e-12, "corrected vy'");
        assert_close(corrected[3], lo.velocity.y, 1e-12, "corrected vz'");
    }

    /// `theta` and `theta + pi` give the same map (the normal only flips sign), so the inverse can
    /// only be unique modulo `pi`: this is why the deadbeat angle is taken in `(-pi/2, pi/2)`.
    #[test]
    fn angle_is_defined_modulo_pi(
        k in 0.0..4.0f64,
        th in -1.57..1.57f64,
        vy in -5.0..5.0f64,
        vz in -10.0..0.0f64,
    ) {
        let v = Vector2::new(vy, vz);
        let a = stance(&td(0.0, 0.0, v), &Control::new(k, th, 0.0)).velocity;
        let b = stance(&td(0.0, 0.0, v), &Control::new(k, th + std::f64::consts::PI, 0.0)).velocity;
        assert_close(a.x, b.x, 1e-12, "vy'");
        assert_close(a.y, b.y, 1e-12, "vz'");
    }

    /// Energy: with `k = 1` the bounce is a reflection and keeps the speed for any angle; in
    /// general `|v'|^2 = (v.t)^2 + k^2 (v.n)^2`.
    #[test]
    fn unit_gain_keeps_speed(
        k in 0.0..4.0f64,
        th in -1.57..1.57f64,
        vy in -5.0..5.0f64,
        vz in -10.0..0.0f64,
    ) {
        let v = Vector2::new(vy, vz);
        let unit = stance(&td(0.0, 0.0, v), &Control::new(1.0, th, 0.0)).velocity;
        assert_close(unit.length(), v.length(), 1e-12, "|v'| = |v| for k = 1");
        let t = Vector2::new(th.cos(), th.sin());
        let n = Vector2::new(-th.sin(), th.cos());
        let vp = stance(&td(0.0, 0.0, v), &Control::new(k, th, 0.0)).velocity;
        let expected = v.dot(t).powi(2) + k * k * v.dot(n).powi(2);
        assert_close(vp.length_squared(), expected, 1e-10, "|v'|^2");
    }
}

#[test]
fn symmetric_hop_reverses_vertical_speed() {
    let v = Vector2::new(1.3, -4.2);
    let lo = stance(&td(2.0, 0.4, v), &Control::SYMMETRIC);
    assert_eq!(lo.y, 2.0);
    assert_close(lo.velocity.x, 1.3, 1e-15, "vy' = vy");
    assert_close(lo.velocity.y, 4.2, 1e-15, "vz' = -vz");
    // The matrix is symmetric and, for k = 1, a reflection (determinant -1).
    let m = stance_matrix(1.0, 0.7);
    assert_close(m.x_axis.y, m.y_axis.x, 0.0, "symmetric");
    assert_close(m.determinant(), -1.0, 1e-15, "det");
    // det A = -k in general (eigenvalues 1 along t and -k along n).
    assert_close(
        stance_matrix(2.5, -0.3).determinant(),
        -2.5,
        1e-14,
        "det = -k",
    );
}
