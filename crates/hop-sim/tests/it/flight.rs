//! Numerical flight without disturbances against the closed forms of `hop_dynamics`.

use hop_dynamics::flight::{fall_time, touchdown};
use hop_dynamics::stance::stance;
use hop_dynamics::{Apex, Control, Real, Vector2, return_map};
use hop_sim::Outcome;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::*;

/// Specific energy `e = g z + |v|^2 / 2`.
fn energy(g: Real, z: Real, velocity: Vector2) -> Real {
    g * z + 0.5 * velocity.length_squared()
}

#[test]
fn one_hop_matches_the_analytic_parabola_and_conserves_energy() {
    let params = params();
    let g = params.gravity();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let steps = [1e-3, 3.7e-3, 2e-2, 0.1];
    let mut checked = 0;
    for case in 0..400 {
        let ground_height = rng.random_range(-0.5..0.5);
        let flat = terrain(&[ground(-100.0, 100.0, ground_height)]);
        let z_v = params.virtual_height(ground_height);
        let apex = Apex::new(
            rng.random_range(-1.0..1.0),
            z_v + rng.random_range(0.02..2.0),
            rng.random_range(-3.0..3.0),
        );
        let control = Control::new(
            rng.random_range(0.5..2.0),
            rng.random_range(-0.5..0.5),
            rng.random_range(-0.3..0.3),
        );
        let h = steps[case % steps.len()];
        let run = replay(&params, &flat, apex, &[control], h);
        let Some(apex_next) = return_map(&params, &apex, &control, z_v) else {
            assert!(
                matches!(run.outcome, Outcome::Crashed { .. }),
                "case {case}: no analytic liftoff but {:?}",
                run.outcome
            );
            continue;
        };
        assert_eq!(run.outcome, Outcome::OutOfHops, "case {case}");
        assert_eq!(run.apexes.len(), 2, "case {case}");
        let first = &run.apexes[0];
        let td = touchdown(&params, &apex, z_v).unwrap();
        let t_d = fall_time(&params, apex.z, z_v).unwrap();
        assert_vec_close(
            first.touchdown.unwrap(),
            Vector2::new(td.y, z_v),
            1e-9,
            "touchdown",
        );
        assert_vec_close(
            first.touchdown_velocity.unwrap(),
            td.velocity,
            1e-9,
            "td velocity",
        );
        assert_close(first.touchdown_time.unwrap(), t_d, 1e-9, "touchdown time");
        let lo = stance(&td, &control);
        assert_vec_close(
            first.liftoff.unwrap(),
            Vector2::new(lo.y, z_v),
            1e-9,
            "liftoff",
        );
        assert_vec_close(
            first.liftoff_velocity.unwrap(),
            lo.velocity,
            1e-9,
            "lo velocity",
        );

        let second = &run.apexes[1];
        assert_apex_close(&second.state, &apex_next, 1e-9, "apex after one hop");
        let ascent_time = second.time - first.touchdown_time.unwrap();
        assert_close(ascent_time, lo.velocity.y / g, 1e-9, "apex time");
        assert_eq!(second.command, None);

        // Energy in flight: apex -> touchdown and liftoff -> apex.
        let e_apex = energy(g, apex.z, Vector2::new(apex.yd, 0.0));
        let e_td = energy(g, z_v, first.touchdown_velocity.unwrap());
        assert!(
            (e_apex - e_td).abs() <= 1e-9 * e_apex.abs().max(1.0),
            "case {case}: descent"
        );
        let e_lo = energy(g, z_v, first.liftoff_velocity.unwrap());
        let e_next = energy(g, second.state.z, Vector2::new(second.state.yd, 0.0));
        assert!(
            (e_lo - e_next).abs() <= 1e-9 * e_lo.abs().max(1.0),
            "case {case}: ascent"
        );
        checked += 1;
    }
    assert!(checked > 300, "only {checked} cases had a liftoff");
}

#[test]
fn several_hops_follow_the_return_map() {
    let params = params();
    let flat = terrain(&[ground(-50.0, 50.0, 0.2)]);
    let z_v = params.virtual_height(0.2);
    let controls = [
        Control::new(1.2, 0.1, 0.05),
        Control::new(0.9, -0.2, -0.1),
        Control::new(1.0, 0.0, 0.0),
        Control::new(1.1, 0.3, 0.2),
        Control::new(0.8, -0.1, 0.0),
    ];
    let start = Apex::new(0.0, 1.3, 0.5);
    let run = replay(&params, &flat, start, &controls, 1e-3);
    assert_eq!(run.outcome, Outcome::OutOfHops);
    assert_eq!(run.apexes.len(), controls.len() + 1);
    assert_eq!(run.hops(), controls.len());
    let mut expected = start;
    for (n, control) in controls.iter().enumerate() {
        assert_apex_close(&run.apexes[n].state, &expected, 1e-9, &format!("apex {n}"));
        assert_eq!(run.apexes[n].applied, Some(*control), "no actuation error");
        expected = return_map(&params, &expected, control, z_v).unwrap();
    }
    assert_apex_close(
        &run.apexes[controls.len()].state,
        &expected,
        1e-9,
        "final apex",
    );
    // Apex times add up: t_{n+1} = t_n + t_d + t_a.
    for pair in run.apexes.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let t_d = fall_time(&params, a.state.z, z_v).unwrap();
        let t_a = (2.0 * (b.state.z - z_v) / params.gravity()).sqrt();
        assert_close(b.time - a.time, t_d + t_a, 1e-9, "hop duration");
    }
}

#[test]
fn the_path_samples_lie_on_the_parabola_and_hold_the_events() {
    let params = params();
    let g = params.gravity();
    let flat = terrain(&[ground(-50.0, 50.0, 0.0)]);
    let start = Apex::new(0.0, 1.5, 1.2);
    let control = Control::new(1.0, 0.1, 0.1);
    let run = replay(&params, &flat, start, &[control], 1e-3);
    assert_eq!(run.outcome, Outcome::OutOfHops);
    let path = &run.path;
    assert_eq!(path[0], Vector2::new(start.y, start.z));
    let first = &run.apexes[0];
    let td_index = path
        .iter()
        .position(|p| *p == first.touchdown.unwrap())
        .unwrap();
    let lo_index = path
        .iter()
        .position(|p| *p == first.liftoff.unwrap())
        .unwrap();
    assert_eq!(
        lo_index,
        td_index + 1,
        "the stance shift is drawn as one segment"
    );
    let last = run.apexes[1].state;
    assert_eq!(*path.last().unwrap(), Vector2::new(last.y, last.z));
    // Descent samples: y = y0 + yd t with t = sqrt(2 (z0 - z) / g).
    assert!(
        td_index > 30,
        "a 0.5 s fall has ~50 samples at 10 ms, got {td_index}"
    );
    for p in &path[..td_index] {
        let t = (2.0 * (start.z - p.y) / g).sqrt();
        assert_close(
            p.x,
            start.y + start.yd * t,
            1e-9,
            "descent sample on the parabola",
        );
    }
    // Samples are at most 10 ms of flight apart.
    let max_speed = 8.0;
    for pair in path.windows(2) {
        assert!(
            (pair[1] - pair[0]).length() <= max_speed * 0.0101 + 0.1,
            "gap in the path"
        );
    }
}
