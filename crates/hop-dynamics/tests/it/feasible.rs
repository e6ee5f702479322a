//! model.md "Feasible goal set": the disc forms of the gain bounds.
//!
//! With `N = |v'|^2 - v.v'`, `D = |v|^2 - v.v'` (so `k = N / D`) and `c = (K-1)/(2K)`,
//! `r^2 = c^2 + 1/K`, one has `|v - c v'|^2 - r^2 |v'|^2 = (K D - N) / K`. Hence
//! "outside the disc" is `N <= K D` and "inside" is `N >= K D`. These equal `k <= K` and `k >= K`
//! only when `D > 0`. For `D < 0` (possible, see `deadbeat.rs`; then `N > 0` and `k < -1`) each
//! single statement of model.md is wrong, but the conjunction "outside the `k_hi` disc and inside
//! the `k_lo` disc" is false, which is the right answer for `0 < k_lo <= k_hi`: the conjunction
//! is exact for every `v`, `v'`.

use hop_dynamics::map::bounce_for;
use hop_dynamics::{Real, Vector2};
use proptest::prelude::*;

use crate::common::bounce;

fn centre_radius(k: Real) -> (Real, Real) {
    let c = (k - 1.0) / (2.0 * k);
    (c, (c * c + 1.0 / k).sqrt())
}

/// model.md: `k <= k_hi` iff `|v - c_hi v'| >= r_hi |v'|`.
fn outside_hi(v: Vector2, vp: Vector2, k_hi: Real) -> bool {
    let (c, r) = centre_radius(k_hi);
    (v - c * vp).length() >= r * vp.length()
}

/// model.md: `k >= k_lo` iff `|v - c_lo v'| <= r_lo |v'|`.
fn inside_lo(v: Vector2, vp: Vector2, k_lo: Real) -> bool {
    let (c, r) = centre_radius(k_lo);
    (v - c * vp).length() <= r * vp.length()
}

/// The gain that turns `v` into `v'`, found without model.md's formula: bisection of the normal
/// component ratio after fixing `n` parallel to `v' - v` — i.e. the `k` for which the independent
/// bounce maps `v` onto the line through `v'` along `n`. `None` when no `k > -1` works.
fn gain_by_bounce(v: Vector2, vp: Vector2) -> Option<Real> {
    let d = vp - v;
    let th = (-d.x).atan2(d.y);
    let n = Vector2::new(-th.sin(), th.cos());
    let vn = v.dot(n);
    if vn.is_nan() || vn >= 0.0 {
        return None;
    }
    // bounce(v, k, th).n = -k vn is increasing in k: bisect for vp.n.
    let target = vp.dot(n);
    let (mut lo, mut hi) = (-1.0, 1e12);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if bounce(v, mid, th).dot(n) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

fn velocities() -> impl Strategy<Value = (Vector2, Vector2)> {
    (-5.0..5.0f64, -10.0..-0.01f64, -5.0..5.0f64, 0.01..10.0f64)
        .prop_map(|(a, b, c, d)| (Vector2::new(a, b), Vector2::new(c, d)))
}

proptest! {
    /// Each disc statement alone, where `D > 0` (`k = N/D` finite, above -1), for `k_hi = 2`,
    /// `k_lo = 0.5` and random bounds; pairs within 1e-9 of the boundary are skipped. Where
    /// `D < 0` both statements give the wrong answer, always the same way.
    #[test]
    fn single_disc_forms_hold_when_denominator_positive(
        (v, vp) in velocities(),
        k_hi in prop_oneof![Just(2.0), 0.1..5.0f64],
        k_lo in prop_oneof![Just(0.5), 0.05..5.0f64],
    ) {
        let denom = v.length_squared() - v.dot(vp);
        if denom < -1e-9 {
            // D < 0: `k < -1`, yet the discs say `k > k_hi` and `k >= k_lo` (model.md is wrong
            // here for each statement alone; see the module comment).
            prop_assert!(!outside_hi(v, vp, k_hi) && inside_lo(v, vp, k_lo));
            prop_assert!(gain_by_bounce(v, vp).is_none());
            return Ok(());
        }
        prop_assume!(denom > 1e-6);
        let k = (vp.length_squared() - v.dot(vp)) / denom;
        // k itself is right: the independent bounce-based gain agrees.
        let kb = gain_by_bounce(v, vp).expect("D > 0 means v.n < 0");
        prop_assert!((kb - k).abs() <= 1e-6 * k.abs().max(1.0), "k {k} vs bounce {kb}");
        if let Some((kc, _)) = bounce_for(v, vp) {
            prop_assert!((kc - k).abs() <= 1e-9 * k.abs().max(1.0));
        }
        if (k - k_hi).abs() > 1e-9 * k_hi.max(1.0) {
            prop_assert_eq!(k <= k_hi, outside_hi(v, vp, k_hi), "k = {}, k_hi = {}", k, k_hi);
        }
        if (k - k_lo).abs() > 1e-9 * k_lo.max(1.0) {
            prop_assert_eq!(k >= k_lo, inside_lo(v, vp, k_lo), "k = {}, k_lo = {}", k, k_lo);
        }
    }

    /// The conjunction is exact for all `v`, `v'` and `0 < k_lo <= k_hi`: a gain in
    /// `[k_lo, k_hi]` exists iff `v` is outside the `k_hi` disc and inside the `k_lo` disc.
    #[test]
    fn disc_conjunction_is_exact(
        (v, vp) in velocities(),
        a in 0.05..5.0f64,
        b in 0.05..5.0f64,
    ) {
        let (k_lo, k_hi) = (a.min(b), a.max(b));
        let feasible = match gain_by_bounce(v, vp) {
            None => false,
            Some(k) => {
                prop_assume!((k - k_lo).abs() > 1e-6 && (k - k_hi).abs() > 1e-6);
                (k_lo..=k_hi).contains(&k)
            }
        };
        prop_assert_eq!(feasible, outside_hi(v, vp, k_hi) && inside_lo(v, vp, k_lo));
    }
}

#[test]
fn disc_centres_and_radii_of_model_md() {
    let (c, r) = centre_radius(2.0);
    assert!(
        (c - 0.25).abs() < 1e-15 && (r - 0.75).abs() < 1e-15,
        "k_hi = 2: {c}, {r}"
    );
    let (c, r) = centre_radius(0.5);
    assert!(
        (c + 0.5).abs() < 1e-15 && (r - 1.5).abs() < 1e-15,
        "k_lo = 0.5: {c}, {r}"
    );
    // k = 1 is the energy-conserving bounce: the disc is |v| = |v'|.
    let (c, r) = centre_radius(1.0);
    assert!(c == 0.0 && (r - 1.0).abs() < 1e-15);
}

/// Counterexample to model.md's single statements when `D < 0`: `v = (1.5, -0.99)`,
/// `v' = (3, 0.99)` (a 5 cm drop and a 5 cm goal apex). Here `k = N/D < -1`, so `k <= 2` and
/// `k < 0.5`, yet `v` lies inside the `k_hi = 2` disc (model.md would say `k > 2`) and inside the
/// `k_lo = 0.5` disc (model.md would say `k >= 0.5`).
#[test]
fn single_disc_forms_fail_when_denominator_negative() {
    let w = (2.0 * 9.81 * 0.05f64).sqrt();
    let (v, vp) = (Vector2::new(1.5, -w), Vector2::new(3.0, w));
    let denom = v.length_squared() - v.dot(vp);
    let k = (vp.length_squared() - v.dot(vp)) / denom;
    assert!(denom < 0.0 && k < -1.0, "D = {denom}, k = {k}");
    assert!(
        k <= 2.0 && !outside_hi(v, vp, 2.0),
        "k <= k_hi but the disc test says k > k_hi"
    );
    assert!(
        k < 0.5 && inside_lo(v, vp, 0.5),
        "k < k_lo but the disc test says k >= k_lo"
    );
    // No bounce with k > -1 maps v to v' at all, and the conjunction correctly rejects it.
    assert_eq!(gain_by_bounce(v, vp), None);
    assert!(!(outside_hi(v, vp, 2.0) && inside_lo(v, vp, 0.5)));
}
