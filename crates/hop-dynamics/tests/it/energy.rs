//! Energy bookkeeping: ballistic flight conserves `g z + yd^2/2 + vz^2/2` (per unit mass).

use hop_dynamics::flight::{Liftoff, apex_after, position_after_apex, touchdown};
use hop_dynamics::{Apex, Vector2};
use proptest::prelude::*;

use crate::common::{assert_close, params_g, sim_fall};

proptest! {
    /// Along the arc (the crate's `position_after_apex`, velocity `(yd, -g t)`), at touchdown
    /// (the crate's touchdown velocity) and at the next apex after an upward liftoff.
    #[test]
    fn flight_conserves_energy(
        g in prop_oneof![Just(9.81), 2.0..20.0f64],
        y in -5.0..15.0f64,
        z_v in -2.0..5.0f64,
        drop in 0.0..4.0f64,
        yd in -3.0..3.0f64,
        t in -1.5..1.5f64,
        vy in -3.0..3.0f64,
        s in 0.01..9.0f64,
    ) {
        let p = params_g(g);
        let z = z_v + drop;
        let e = |z: f64, vy: f64, vz: f64| g * z + 0.5 * vy * vy + 0.5 * vz * vz;
        let e0 = e(z, yd, 0.0);
        let apex = Apex::new(y, z, yd);
        let q = position_after_apex(&p, &apex, t);
        assert_close(e(q.y, yd, -g * t), e0, 1e-10, "on the arc");
        let td = touchdown(&p, &apex, z_v).expect("above");
        assert_close(e(td.z, td.velocity.x, td.velocity.y), e0, 1e-10, "at touchdown");
        let (_, sim) = sim_fall(y, z, yd, z_v, g);
        assert_close(e(sim.z, sim.vy, sim.vz), e0, 1e-9, "simulated touchdown");
        let lo = Liftoff { y, z: z_v, velocity: Vector2::new(vy, s) };
        let next = apex_after(&p, &lo).expect("upward");
        assert_close(e(next.z, next.yd, 0.0), e(z_v, vy, s), 1e-10, "liftoff to apex");
    }
}
