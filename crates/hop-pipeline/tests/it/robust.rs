//! Bad input to the pipeline's calls is an error that names the argument or the scenario field,
//! never a panic, an overflow or a silent fallback (fuzz audit of the command line).

use hop_graph::GraphOptions;
use hop_pipeline::{
    Error, SweepOptions, Vary, perturbed_sensed, prepare, prepare_seeded, sensed_with_error, sweep,
};
use hop_terrain::Surface;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A short course (a step up and a hole) that plans in well under a second.
const SMALL: &str = r#"Scenario(
    name: "small",
    model: (mass: 1.0, gravity: 9.81, leg_length: 0.4),
    terrain: [
        Ground(start: 0.0, end: 1.0, height: 0.0),
        Ground(start: 1.0, end: 2.0, height: 0.2),
        Hole(start: 2.0, end: 2.5, floor: -1.0),
        Ground(start: 2.5, end: 3.5, height: 0.0),
    ],
    policies: (section_length: 0.5),
    start: (y: 0.3, z: 1.1, yd: 0.0),
    goal: (y: 3.0, z: 0.7, yd: 0.0),
    disturbances: (seed: 5, wind: (constant: 0.05)),
    max_hops: 30,
)"#;

fn small() -> hop_scenario::Scenario {
    hop_scenario::load("small", SMALL).unwrap()
}

fn sweep_error(
    scenario: &hop_scenario::Scenario,
    varies: &[Vary],
    options: &SweepOptions,
) -> String {
    match sweep(scenario, varies, options, &|| {}) {
        Ok(s) => panic!("the sweep ran: {s:?}"),
        Err(e) => e.to_string(),
    }
}

/// `disturbances.sensed_height_error: 1e308`: `[-e, e]` cannot be drawn from. `run`, `study` and
/// `sweep` used to panic on it; the error names the field.
#[test]
fn a_sensed_height_error_too_wide_to_draw_is_an_error_naming_the_field() {
    let mut scenario = small();
    scenario.sensed_height_error = 1e308;
    let e = perturbed_sensed(&scenario, 1).unwrap_err();
    let Error::SensedMap { field, .. } = &e else {
        panic!("{e:?}");
    };
    assert_eq!(*field, "disturbances.sensed_height_error");
    let text = e.to_string();
    assert!(
        text.starts_with("disturbances.sensed_height_error = 1e308: cannot draw"),
        "{text}"
    );
    // What `run` and `study` call.
    let e = prepare(scenario.clone(), &GraphOptions::default(), &|| {}).unwrap_err();
    assert!(matches!(e, Error::SensedMap { .. }), "{e:?}");
    // A sweep: every trial senses its own map.
    let options = SweepOptions {
        trials: 2,
        ..SweepOptions::default()
    };
    let e = sweep_error(&scenario, &[], &options);
    assert!(e.contains("disturbances.sensed_height_error"), "{e}");
    // ... also when the sweep varies it there.
    let varies = [Vary {
        knob: hop_pipeline::Knob::SensedHeightError,
        values: vec![0.0, 1e308],
    }];
    let e = sweep_error(&small(), &varies, &options);
    assert!(
        e.contains("disturbances.sensed_height_error = 1e308"),
        "{e}"
    );
    for bad in [f64::NAN, -0.1, f64::INFINITY] {
        scenario.sensed_height_error = bad;
        let e = perturbed_sensed(&scenario, 1).unwrap_err().to_string();
        assert!(e.contains("must be finite and >= 0"), "{bad}: {e}");
    }
}

/// A drawable height error still gives the same map as before (the same draws, in order).
#[test]
fn a_sensed_height_error_shifts_the_ground_by_the_same_draws() {
    let mut scenario = small();
    assert_eq!(perturbed_sensed(&scenario, 1).unwrap(), scenario.sensed);
    scenario.sensed_height_error = 0.05;
    let map = perturbed_sensed(&scenario, 9).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    rng.set_stream(2);
    for (p, q) in scenario.sensed.pieces().iter().zip(map.pieces()) {
        let expected = match p.surface {
            Surface::Ground => p.height + rng.random_range(-0.05..=0.05),
            Surface::Hole => p.height,
        };
        assert_eq!(q.height, expected);
    }
    assert_ne!(map, scenario.sensed);
}

/// `sensed_error: 1e308`: the perturbed map is not a terrain (heights overflow). It used to fall
/// back to the unperturbed map silently, so the study did not mean what its header said.
#[test]
fn a_sensed_error_whose_map_is_not_a_terrain_is_an_error() {
    let mut scenario = small();
    scenario.sensed_error = 1e308;
    // Most seeds draw an overflowing height on one of the three ground pieces.
    let failed: Vec<u64> = (1..=200)
        .filter(|&seed| sensed_with_error(&scenario, seed).is_err())
        .collect();
    assert!(!failed.is_empty());
    let e = sensed_with_error(&scenario, failed[0]).unwrap_err();
    let Error::SensedMap { field, .. } = &e else {
        panic!("{e:?}");
    };
    assert_eq!(*field, "sensed_error");
    let text = e.to_string();
    assert!(
        text.starts_with("sensed_error = 1e308: the sensed map with this error")
            && text.contains("is not a terrain")
            && text.contains("must be finite"),
        "{text}"
    );
    let e = prepare_seeded(
        scenario.clone(),
        failed[0],
        &GraphOptions::default(),
        &|| {},
    )
    .unwrap_err();
    assert!(matches!(e, Error::SensedMap { .. }), "{e:?}");
    for bad in [f64::NAN, -0.1, f64::INFINITY] {
        scenario.sensed_error = bad;
        let e = sensed_with_error(&scenario, 1).unwrap_err().to_string();
        assert!(e.starts_with("sensed_error = "), "{e}");
    }
    // A usual error gives a new map, and none gives the sensed one.
    scenario.sensed_error = 0.05;
    assert_ne!(sensed_with_error(&scenario, 1).unwrap(), scenario.sensed);
    scenario.sensed_error = 0.0;
    assert_eq!(sensed_with_error(&scenario, 1).unwrap(), scenario.sensed);
}
