//! model.md "Domain D" (paper Section III-C, erratum 2), the liftoff interval of "Feasible goal
//! set G_f" and the `y` overlap condition of "Can prepare", checked against simulated flights.

use hop_dynamics::flight::fall_time;
use hop_dynamics::{Params, Real};
use proptest::prelude::*;

use crate::common::{assert_close, sim_fall, sim_rise};

/// The paper's `y_min` as printed: `y_g - l_g/2 - yd sqrt(2 (E - m yd^2/2 - m g z) / (m g))`.
fn paper_y_min(y_g: Real, l_g: Real, yd: Real, e: Real, m: Real, g: Real, z: Real) -> Real {
    y_g - 0.5 * l_g - yd * (2.0 * (e - 0.5 * m * yd * yd - m * g * z) / (m * g)).sqrt()
}

/// model.md's corrected fall time from the energy: `sqrt(2 (E/m - yd^2/2 - g z_v) / g^2)`.
fn corrected_fall_time(yd: Real, e: Real, m: Real, g: Real, z_v: Real) -> Real {
    (2.0 * (e / m - 0.5 * yd * yd - g * z_v) / (g * g)).sqrt()
}

proptest! {
    /// Erratum 2: the printed root is `sqrt(2 (z - z_v))` — seconds only if `g = 1` — i.e.
    /// `sqrt(g)` times the fall time; dividing by `m g^2` gives the fall time. With it, "lands on
    /// the segment" is exactly `y in [y_min, y_max]`, checked with a simulated fall.
    #[test]
    fn domain_bounds_use_the_fall_time(
        m in 0.5..80.0f64,
        g in prop_oneof![Just(9.81), 2.0..20.0f64],
        y in -5.0..15.0f64,
        z_v in -2.0..5.0f64,
        drop in 0.05..4.0f64,
        yd in -3.0..3.0f64,
        y_g in -5.0..15.0f64,
        l_g in 0.1..3.0f64,
    ) {
        let p = Params::new(m, g, 0.4).expect("valid");
        let z = z_v + drop;
        let e = m * g * z + 0.5 * m * yd * yd;
        let t_d = fall_time(&p, z, z_v).expect("above");
        assert_close(corrected_fall_time(yd, e, m, g, z_v), t_d, 1e-9, "corrected t_d");
        let printed_root = (paper_y_min(y_g, l_g, yd, e, m, g, z_v) - (y_g - 0.5 * l_g)) / -yd;
        if yd.abs() > 1e-3 {
            assert_close(printed_root, (2.0 * drop).sqrt(), 1e-9, "printed root = sqrt(2 (z - z_v))");
            assert_close(printed_root / t_d, g.sqrt(), 1e-9, "printed root / t_d = sqrt(g)");
        }

        let t = corrected_fall_time(yd, e, m, g, z_v);
        let (y_min, y_max) = (y_g - 0.5 * l_g - yd * t, y_g + 0.5 * l_g - yd * t);
        let (_, td) = sim_fall(y, z, yd, z_v, g);
        let on_segment = (y_g - 0.5 * l_g..=y_g + 0.5 * l_g).contains(&td.y);
        let margin = (td.y - (y_g - 0.5 * l_g)).abs().min((td.y - (y_g + 0.5 * l_g)).abs());
        if margin > 1e-9 {
            prop_assert_eq!(on_segment, (y_min..=y_max).contains(&y));
        }
        // Velocity space: energy is conserved in flight, |v|^2 = 2 E/m - 2 g z_v.
        assert_close(td.vy * td.vy + td.vz * td.vz, 2.0 * e / m - 2.0 * g * z_v, 1e-8, "|v|^2");
        assert_close(-td.vz, (2.0 * g * drop).sqrt(), 1e-9, "w");
    }

    /// The liftoff interval `[y_g + l_g/2 + dy_min, y_g - l_g/2 + dy_max]`: `y_lo` lies in it iff
    /// `dy = y_lo - y_td` is allowed for every `y_td` of the segment (sampled, ends included).
    #[test]
    fn liftoff_interval_allows_every_touchdown(
        y_g in -5.0..15.0f64,
        l_g in 0.1..3.0f64,
        a in -3.0..3.0f64,
        b in -3.0..3.0f64,
        y_lo in -10.0..20.0f64,
    ) {
        let (dy_min, dy_max) = (a.min(b), a.max(b));
        let lo = y_g + 0.5 * l_g + dy_min;
        let hi = y_g - 0.5 * l_g + dy_max;
        let all_allowed = (0..=100).all(|i| {
            let y_td = y_g - 0.5 * l_g + l_g * i as Real / 100.0;
            (dy_min..=dy_max).contains(&(y_lo - y_td))
        });
        let margin = (y_lo - lo).abs().min((y_lo - hi).abs());
        prop_assume!(margin > 1e-9);
        prop_assert_eq!(all_allowed, lo <= y_lo && y_lo <= hi);
        if dy_max - dy_min < l_g {
            prop_assert!(lo > hi, "non-empty only if dy_max - dy_min >= l_g");
        }
    }

    /// "Can prepare", the `y` part: some liftoff `y_lo in [a_i, b_i]` from surface `i` whose
    /// flight to apex `(., z, yd)` then falls onto segment `j` exists iff
    /// `yd (t_a,i(z) + t_d,j(z))` lies in `[y_gj - l_j/2 - b_i, y_gj + l_j/2 - a_i]`.
    #[test]
    fn prepare_overlap_in_y(
        g in prop_oneof![Just(9.81), 2.0..20.0f64],
        z_vi in -1.0..2.0f64,
        z_vj in -1.0..2.0f64,
        above in 0.05..3.0f64,
        yd in -3.0..3.0f64,
        a0 in -5.0..5.0f64,
        width in 0.0..2.0f64,
        y_gj in -5.0..10.0f64,
        l_j in 0.1..3.0f64,
    ) {
        let z = z_vi.max(z_vj) + above;
        let (a_i, b_i) = (a0, a0 + width);
        let t_a = (2.0 * (z - z_vi) / g).sqrt();
        let t_d = (2.0 * (z - z_vj) / g).sqrt();
        let x = yd * (t_a + t_d);
        let (lo, hi) = (y_gj - 0.5 * l_j - b_i, y_gj + 0.5 * l_j - a_i);
        // Simulated: the landing point is increasing in y_lo, so the landings from [a_i, b_i] are
        // the interval between the landings from its ends.
        let s = (2.0 * g * (z - z_vi)).sqrt();
        let land = |y_lo: Real| {
            let (_, apex) = sim_rise(y_lo, z_vi, yd, s, g);
            assert_close(apex.z, z, 1e-9, "apex height");
            sim_fall(apex.y, apex.z, yd, z_vj, g).1.y
        };
        let (la, lb) = (land(a_i), land(b_i));
        let (seg_lo, seg_hi) = (y_gj - 0.5 * l_j, y_gj + 0.5 * l_j);
        let margin = [la - seg_hi, seg_lo - lb, x - lo, x - hi].iter().map(|m| m.abs()).fold(Real::INFINITY, Real::min);
        prop_assume!(margin > 1e-8);
        prop_assert_eq!(la <= seg_hi && seg_lo <= lb, lo <= x && x <= hi);
    }
}
