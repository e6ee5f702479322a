//! Wind: constant force against the closed form, gusts against a finer step.

use hop_dynamics::stance::stance;
use hop_dynamics::{Apex, Control, Params, Real, Touchdown, Vector2};
use hop_sim::{Disturbances, Outcome, ReplayController, Wind, WindForce, simulate};

use crate::common::*;

fn windy(constant: Real, gust_amplitude: Real, seed: u64) -> Disturbances {
    Disturbances {
        wind: Wind {
            constant,
            gust_amplitude,
            ..Wind::default()
        },
        seed,
        ..Disturbances::default()
    }
}

#[test]
fn constant_wind_follows_the_closed_form() {
    // y(t) = y0 + vy t + F t^2 / (2 m); the vertical motion is unchanged.
    let params = Params::new(2.0, 9.81, 0.4).unwrap();
    let (m, g) = (params.mass(), params.gravity());
    let force = 0.3;
    let flat = terrain(&[ground(-50.0, 50.0, 0.0)]);
    let z_v = params.virtual_height(0.0);
    let controls = [
        Control::new(1.0, 0.1, 0.05),
        Control::new(1.1, -0.2, 0.0),
        Control::SYMMETRIC,
    ];
    let start = Apex::new(0.0, 1.2, 1.0);
    for h in [1e-3, 0.03] {
        let mut controller = ReplayController::new(controls.to_vec());
        let run = simulate(
            &params,
            &flat,
            start,
            &mut controller,
            &windy(force, 0.0, 1),
            &config(controls.len(), h),
        );
        assert_eq!(run.outcome, Outcome::OutOfHops);
        let mut apex = start;
        let mut time = 0.0;
        for (n, control) in controls.iter().enumerate() {
            let record = &run.apexes[n];
            assert_apex_close(&record.state, &apex, 1e-9, &format!("apex {n}, h {h}"));
            assert_close(record.time, time, 1e-9, "apex time");
            let t_d = (2.0 * (apex.z - z_v) / g).sqrt();
            let y_td = apex.y + apex.yd * t_d + force * t_d * t_d / (2.0 * m);
            let v_td = Vector2::new(apex.yd + force * t_d / m, -g * t_d);
            assert_vec_close(
                record.touchdown.unwrap(),
                Vector2::new(y_td, z_v),
                1e-9,
                "td",
            );
            assert_vec_close(
                record.touchdown_velocity.unwrap(),
                v_td,
                1e-9,
                "td velocity",
            );
            let lo = stance(
                &Touchdown {
                    y: y_td,
                    z: z_v,
                    velocity: v_td,
                },
                control,
            );
            let t_a = lo.velocity.y / g;
            apex = Apex::new(
                lo.y + lo.velocity.x * t_a + force * t_a * t_a / (2.0 * m),
                z_v + lo.velocity.y * lo.velocity.y / (2.0 * g),
                lo.velocity.x + force * t_a / m,
            );
            time += t_d + t_a;
        }
        assert_apex_close(&run.apexes[controls.len()].state, &apex, 1e-9, "final apex");
        // The first descent's path samples are on the same curve: t from z, then y(t).
        let td = run.apexes[0].touchdown.unwrap();
        let td_index = run.path.iter().position(|p| *p == td).unwrap();
        for p in &run.path[..td_index] {
            let t = (2.0 * (start.z - p.y) / g).sqrt();
            let y = start.y + start.yd * t + force * t * t / (2.0 * m);
            assert_close(p.x, y, 1e-9, "windy descent sample");
        }
    }
}

#[test]
fn wind_pushes_the_hopper_east() {
    let params = params();
    let flat = terrain(&[ground(-50.0, 50.0, 0.0)]);
    let start = Apex::new(0.0, 1.0, 0.0);
    let calm = replay(&params, &flat, start, &[Control::SYMMETRIC], 1e-3);
    let mut controller = ReplayController::new(vec![Control::SYMMETRIC]);
    let run = simulate(
        &params,
        &flat,
        start,
        &mut controller,
        &windy(0.05, 0.0, 0),
        &config(1, 1e-3),
    );
    assert!(run.apexes[1].state.y > calm.apexes[1].state.y + 1e-3);
    assert!(run.apexes[1].state.yd > 0.0);
}

#[test]
fn gusts_converge_with_the_time_step() {
    // RK4 error is O(h^4): steps of 2 ms and 0.5 ms agree far below a micrometre.
    let params = params();
    let flat = terrain(&[ground(-50.0, 50.0, 0.0)]);
    let start = Apex::new(0.0, 1.3, 0.8);
    let controls = vec![Control::new(1.0, 0.05, 0.0); 4];
    let gusty = Disturbances {
        wind: Wind {
            constant: 0.1,
            gust_amplitude: 2.0,
            gust_period: (0.3, 0.6),
            gust_components: 3,
        },
        seed: 42,
        ..Disturbances::default()
    };
    let run_at = |h: Real| {
        let mut controller = ReplayController::new(controls.clone());
        simulate(
            &params,
            &flat,
            start,
            &mut controller,
            &gusty,
            &config(controls.len(), h),
        )
    };
    let (coarse, fine) = (run_at(2e-3), run_at(5e-4));
    assert_eq!(coarse.outcome, Outcome::OutOfHops);
    assert_eq!(coarse.apexes.len(), fine.apexes.len());
    for (a, b) in coarse.apexes.iter().zip(&fine.apexes) {
        assert_apex_close(&a.state, &b.state, 1e-8, "gusty apex");
        assert_close(a.time, b.time, 1e-9, "gusty apex time");
    }
    // And the gusts do matter.
    let calm = replay(&params, &flat, start, &controls, 2e-3);
    let last = controls.len();
    assert!(
        coarse.apexes[last]
            .state
            .max_abs_diff(&calm.apexes[last].state)
            > 1e-3
    );
}

#[test]
fn gust_draws_follow_the_configuration() {
    let wind = Wind {
        constant: 0.2,
        gust_amplitude: 1.5,
        gust_period: (0.5, 3.0),
        gust_components: 5,
    };
    let force = WindForce::new(&wind, 9);
    let periods = force.gust_periods();
    assert_eq!(periods.len(), 5);
    assert!(
        periods.iter().all(|p| (0.5..=3.0).contains(p)),
        "{periods:?}"
    );
    assert!(
        force
            .gust_phases()
            .iter()
            .all(|p| (0.0..std::f64::consts::TAU).contains(p))
    );
    for n in 0..1000 {
        let f = force.force(n as Real * 0.013);
        assert!((f - 0.2).abs() <= 1.5 + 1e-12, "|gust| <= amplitude: {f}");
    }
    assert_eq!(force, WindForce::new(&wind, 9), "same seed, same gusts");
    assert_ne!(
        force.gust_periods(),
        WindForce::new(&wind, 10).gust_periods()
    );
    assert!(WindForce::new(&Wind::default(), 9).is_calm());
    assert_eq!(WindForce::constant(0.3).force(12.0), 0.3);
}
