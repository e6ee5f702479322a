//! Seeded reproducibility and independence of the random streams.

use hop_dynamics::{Apex, Control, Params, deadbeat};
use hop_sim::{
    ActuationError, Command, Disturbances, FnController, MeasurementNoise, ReplayController, Run,
    SimConfig, Tolerance, Wind, simulate,
};

use crate::common::*;

fn noisy(seed: u64) -> Disturbances {
    Disturbances {
        wind: Wind {
            constant: 0.05,
            gust_amplitude: 0.5,
            ..Wind::default()
        },
        measurement: MeasurementNoise {
            y: 0.01,
            z: 0.01,
            yd: 0.02,
        },
        actuation: ActuationError {
            k: 0.02,
            theta: 0.01,
            dy: 0.005,
        },
        seed,
    }
}

/// A closed-loop run: deadbeat towards apexes that walk east on flat ground.
fn closed_loop(disturbances: &Disturbances) -> Run {
    let params = params();
    let flat = terrain(&[ground(-10.0, 30.0, 0.0)]);
    let z_v = params.virtual_height(0.0);
    let goal = Apex::new(5.0, 1.0, 1.0);
    let mut controller = FnController(move |measured: &Apex| {
        let next = Apex::new((measured.y + 1.0).min(goal.y), 1.0, 1.0);
        deadbeat(&Params::default(), measured, &next, z_v).map(Command::new)
    });
    let config = SimConfig {
        goal,
        tolerance: Tolerance {
            y: 0.1,
            z: 0.1,
            yd: 0.1,
        },
        max_hops: 12,
        time_step: 1e-3,
    };
    simulate(
        &params,
        &flat,
        Apex::new(0.0, 1.0, 1.0),
        &mut controller,
        disturbances,
        &config,
    )
}

/// An open-loop run of symmetric-ish hops (the controller ignores the measurement).
fn open_loop(disturbances: &Disturbances) -> Run {
    let params = params();
    let flat = terrain(&[ground(-10.0, 30.0, 0.0)]);
    let mut controller = ReplayController::new(vec![Control::new(1.0, 0.05, 0.0); 5]);
    simulate(
        &params,
        &flat,
        Apex::new(0.0, 1.0, 0.5),
        &mut controller,
        disturbances,
        &config(5, 1e-3),
    )
}

#[test]
fn same_seed_gives_the_identical_run() {
    let a = closed_loop(&noisy(5));
    let b = closed_loop(&noisy(5));
    assert_eq!(a, b);
    assert!(a.apexes.len() > 2, "the run does hop: {:?}", a.outcome);
}

#[test]
fn different_seeds_give_different_noise() {
    let a = closed_loop(&noisy(5));
    let b = closed_loop(&noisy(6));
    assert_eq!(a.apexes[0].state, b.apexes[0].state, "same start");
    assert_ne!(a.apexes[0].measured, b.apexes[0].measured);
    assert_ne!(a.apexes[0].applied, b.apexes[0].applied);
    assert_ne!(a.apexes[1].state, b.apexes[1].state);
}

#[test]
fn measurement_noise_does_not_change_the_wind_or_the_actuation_draws() {
    let mut quiet = noisy(8);
    quiet.measurement = MeasurementNoise::default();
    let loud = noisy(8);
    let (a, b) = (open_loop(&quiet), open_loop(&loud));
    // Open loop: the measurement does not feed back, so the physics is bit-for-bit the same.
    assert_eq!(a.path, b.path);
    assert_eq!(a.outcome, b.outcome);
    assert_eq!(a.apexes.len(), b.apexes.len());
    for (ra, rb) in a.apexes.iter().zip(&b.apexes) {
        assert_eq!(ra.state, rb.state);
        assert_eq!(ra.applied, rb.applied);
        assert_eq!(ra.touchdown, rb.touchdown);
        assert_eq!(ra.state, ra.measured, "no measurement noise");
        assert_ne!(rb.state, rb.measured, "measurement noise");
    }
}

#[test]
fn actuation_error_does_not_change_the_measurement_draws() {
    let mut exact = noisy(8);
    exact.actuation = ActuationError::default();
    let sloppy = noisy(8);
    let (a, b) = (open_loop(&exact), open_loop(&sloppy));
    let noise = |r: &hop_sim::ApexRecord| {
        (
            r.measured.y - r.state.y,
            r.measured.z - r.state.z,
            r.measured.yd - r.state.yd,
        )
    };
    for (ra, rb) in a.apexes.iter().zip(&b.apexes) {
        let (na, nb) = (noise(ra), noise(rb));
        assert_close(na.0, nb.0, 1e-12, "y noise");
        assert_close(na.1, nb.1, 1e-12, "z noise");
        assert_close(na.2, nb.2, 1e-12, "yd noise");
    }
    assert_ne!(
        a.apexes[1].state, b.apexes[1].state,
        "the actuation error acts"
    );
    assert_eq!(a.apexes[0].applied, Some(Control::new(1.0, 0.05, 0.0)));
}
