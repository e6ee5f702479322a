//! Bad input to the pipeline's calls is an error that names the argument or the scenario field,
//! never a panic, an overflow or a silent fallback (fuzz audit of the command line).

use hop_dynamics::{Apex, Params};
use hop_graph::GraphOptions;
use hop_pipeline::{
    Error, Knob, MAX_BANDS, MAX_POINTS, MAX_TRIALS, Prepared, SweepOptions, Vary, check_sweep,
    perturbed_sensed, prepare, prepare_seeded, sensed_with_error, slip_banded_generations,
    study_seeds, sweep, trial_start,
};
use hop_regions::GenerationParams;
use hop_slip::SlipParams;
use hop_terrain::Surface;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::sweeps::small;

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

/// The message of `check_sweep`'s refusal of `varies` with the default options.
fn check_error(varies: &[Vary]) -> String {
    check_sweep(varies, &SweepOptions::default())
        .unwrap_err()
        .to_string()
}

/// `--start-spread 1e308,0,0`: `[-1e308, 1e308]` is wider than the largest float. The draw
/// used to unwrap rand's `NonFinite` error.
#[test]
fn a_start_spread_whose_range_overflows_is_an_error() {
    let start = Apex::new(0.3, 1.1, 0.0);
    let e = trial_start(start, Some([1e308, 0.0, 0.0]), 1).unwrap_err();
    let text = e.to_string();
    assert!(matches!(e, Error::Sweep(_)), "{e:?}");
    assert!(
        text.contains("--start-spread") && text.contains("not finite"),
        "{text}"
    );
    for bad in [
        [f64::NAN, 0.0, 0.0],
        [0.0, f64::INFINITY, 0.0],
        [0.0, 0.0, -0.1],
    ] {
        let e = trial_start(start, Some(bad), 1).unwrap_err().to_string();
        assert!(
            e.contains("--start-spread") && e.contains("finite and >= 0"),
            "{e}"
        );
    }
    // The sweep refuses it before any work.
    let options = SweepOptions {
        trials: 2,
        start_spread: Some([1e308, 0.0, 0.0]),
        ..SweepOptions::default()
    };
    let e = sweep_error(&small(), &[], &options);
    assert!(e.contains("--start-spread"), "{e}");
}

/// The draw is still `random_range`'s, bit for bit (sweeps keep their numbers).
#[test]
fn a_trial_start_is_the_same_draw_as_before() {
    let start = Apex::new(0.3, 1.1, 0.0);
    let spread = [0.1, 0.0, 8e307];
    for seed in [0, 1, 17, u64::MAX] {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(1);
        let y = start.y + rng.random_range(-0.1..=0.1);
        let yd = start.yd + rng.random_range(-8e307..=8e307);
        let drawn = trial_start(start, Some(spread), seed).unwrap();
        assert_eq!(drawn, Apex::new(y, start.z, yd), "seed {seed}");
    }
    assert_eq!(trial_start(start, None, 3).unwrap(), start);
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
    // ... also when the sweep varies it there: refused by the scenario's bound.
    let e = Vary::parse("disturbances.sensed_height_error=0:1e308:2")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(
            "disturbances.sensed_height_error must be at most 100.0 (as in a scenario), got 1e308"
        ),
        "{e}"
    );
    // And a wind beyond a scenario's bound (1000 N per kg), which printed `inf` positions.
    let varies = [Vary::parse("disturbances.wind.constant=0:1e308:2").unwrap()];
    let e = sweep_error(&small(), &varies, &options);
    assert!(
        e.contains("disturbances.wind.constant: must be at most 1000.0 N in magnitude"),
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

/// `--trials 18446744073709551615` used to overflow the capacity of the trials' results.
#[test]
fn trials_beyond_the_cap_are_refused_before_any_work() {
    let varies = [Vary::parse("disturbances.wind.constant=0:1:2").unwrap()];
    for trials in [u64::MAX, MAX_TRIALS + 1, 0] {
        let options = SweepOptions {
            trials,
            ..SweepOptions::default()
        };
        let e = sweep_error(&small(), &varies, &options);
        assert!(
            e.contains(&format!(
                "--trials must be from 1 to {MAX_TRIALS}, got {trials}"
            )),
            "{e}"
        );
    }
    let options = SweepOptions {
        trials: MAX_TRIALS,
        ..SweepOptions::default()
    };
    assert!(check_sweep(&varies, &options).is_ok());
}

#[test]
fn grids_beyond_the_cap_are_refused() {
    let varies = [
        Vary::parse("disturbances.wind.constant=0:1:1000").unwrap(),
        Vary::parse("disturbances.wind.gust_amplitude=0:1:1000").unwrap(),
        Vary::parse("disturbances.actuation_error.k=0:0.1:2").unwrap(),
    ];
    const { assert!(1000 * 1000 * 2 > MAX_POINTS) };
    let e = check_error(&varies);
    assert!(
        e.contains("1000 x 1000 x 2 grid points are more than"),
        "{e}"
    );
    assert!(check_sweep(&varies[..2], &SweepOptions::default()).is_ok());
    // Values that did not come through `Vary::parse` are checked too.
    let bad = [Vary {
        knob: Knob::NoiseY,
        values: vec![0.0, f64::NAN],
    }];
    let e = check_error(&bad);
    assert!(
        e.contains("disturbances.measurement_noise.y must be finite, got NaN"),
        "{e}"
    );
}

/// A gust amplitude varied on a scenario without gust sinusoids used to run with no gusts at all
/// (the simulator dropped an amplitude no component carried): every grid point's disturbances
/// are checked before any work, and the error names the point.
#[test]
fn a_grid_point_with_invalid_disturbances_is_refused_before_any_work() {
    let mut scenario = small();
    scenario.disturbances.wind.gust_components = 0;
    let varies = [Vary::parse("disturbances.wind.gust_amplitude=0:0.1:2").unwrap()];
    let e = sweep_error(&scenario, &varies, &SweepOptions::default());
    assert!(
        e.contains("--vary at disturbances.wind.gust_amplitude=0.1")
            && e.contains("needs at least one gust component"),
        "{e}"
    );
    // With a sinusoid the same grid runs.
    scenario.disturbances.wind.gust_components = 1;
    let options = SweepOptions {
        trials: 1,
        ..SweepOptions::default()
    };
    assert!(sweep(&scenario, &varies, &options, &|| {}).is_ok());
}

/// The second `--vary` of a quantity used to override the first silently.
#[test]
fn a_quantity_varied_twice_is_refused() {
    let twice = [
        Vary::parse("disturbances.wind.constant=0:1:2").unwrap(),
        Vary::parse("disturbances.wind.constant=0:2:3").unwrap(),
    ];
    let e = sweep_error(&small(), &twice, &SweepOptions::default());
    assert!(
        e.contains("--vary: disturbances.wind.constant is varied twice"),
        "{e}"
    );
    let overlapping = [
        Vary::parse("disturbances.measurement_noise.yd=0:0.1:2").unwrap(),
        Vary::parse("disturbances.measurement_noise=0:0.1:2").unwrap(),
    ];
    let e = check_error(&overlapping);
    assert!(
        e.contains(
            "disturbances.measurement_noise.yd and disturbances.measurement_noise set the same quantity"
        ),
        "{e}"
    );
    assert!(Knob::Noise.overlaps(Knob::NoiseZ) && Knob::NoiseZ.overlaps(Knob::Noise));
    assert!(!Knob::NoiseY.overlaps(Knob::NoiseZ));
    for (a, _) in Knob::ALL {
        for (b, _) in Knob::ALL {
            let related = a == b
                || matches!(
                    (a, b),
                    (Knob::Noise, Knob::NoiseY | Knob::NoiseZ | Knob::NoiseYd)
                        | (Knob::NoiseY | Knob::NoiseZ | Knob::NoiseYd, Knob::Noise)
                );
            assert_eq!(a.overlaps(b), related, "{a:?} {b:?}");
        }
    }
}

/// `0:1e308:2` is 0 and 1e308 (the rounding to 12 decimals made it inf, refused as "must be
/// >= 0" although a wind may be negative).
#[test]
fn vary_values_far_apart_are_the_values_asked_for() {
    let v = Vary::parse("disturbances.wind.constant=0:1e308:2").unwrap();
    assert_eq!(v.values, vec![0.0, 1e308]);
    let v = Vary::parse("disturbances.wind.constant=-1e308:1e308:5").unwrap();
    assert_eq!(v.values, vec![-1e308, -5e307, 0.0, 5e307, 1e308]);
    assert!(v.values.iter().all(|x| x.is_finite()));
    // Printed in exponent form, not as 309 digits; the usual values as before.
    assert_eq!(hop_pipeline::value_text(1e308), "1e308");
    assert_eq!(hop_pipeline::value_text(-5e307), "-5e307");
    assert_eq!(hop_pipeline::value_text(0.2), "0.2");
    assert_eq!(hop_pipeline::value_text(1234.5), "1234.5");
    // A wind may be negative; a noise may not, and the message says so.
    assert!(Vary::parse("disturbances.wind.constant=-1:0:3").is_ok());
    let e = Vary::parse("disturbances.measurement_noise=-1e308:1e308:3")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("disturbances.measurement_noise must be >= 0, got -1e308"),
        "{e}"
    );
    let e = Vary::parse("disturbances.wind.constant=0:1e309:2")
        .unwrap_err()
        .to_string();
    assert!(e.contains("`1e309` is not a finite number"), "{e}");
    // The usual grids are unchanged.
    assert_eq!(
        Vary::parse("disturbances.wind.constant=0:0.3:4")
            .unwrap()
            .values,
        vec![0.0, 0.1, 0.2, 0.3]
    );
}

/// `--min-section NaN` used to panic in `f64::clamp`; `--bands 100000000` ran for hours and
/// `--bands 0` was silently one band.
#[test]
fn banded_generations_refuse_arguments_out_of_range() {
    let params = Params::default();
    let slip = SlipParams::default();
    let ball = crate::banded::low_and_slow();
    let refused = |bands: usize, min_section: f64| match slip_banded_generations(
        &params,
        &slip,
        &ball,
        bands,
        min_section,
    ) {
        Ok(b) => panic!(
            "bands {bands}, min_section {min_section}: {} generations",
            b.len()
        ),
        Err(e) => {
            assert!(matches!(e, Error::Banded(_)), "{e:?}");
            e.to_string()
        }
    };
    for m in [f64::NAN, 0.0, -0.01, f64::INFINITY] {
        let e = refused(3, m);
        assert!(
            e.contains("min_section = ") && e.contains("finite and > 0"),
            "{e}"
        );
    }
    let e = refused(3, 2.0 * ball.section_length);
    assert!(e.contains("longer than the section length"), "{e}");
    for bands in [0, MAX_BANDS + 1, 100_000_000] {
        let e = refused(bands, 0.01);
        assert!(
            e.contains(&format!("bands = {bands}: must be from 1 to {MAX_BANDS}")),
            "{e}"
        );
    }
    // A NaN section length in the parameters: an error, not clamp's panic.
    let nan = GenerationParams {
        section_length: f64::NAN,
        ..ball.clone()
    };
    assert!(slip_banded_generations(&params, &slip, &nan, 1, 0.01).is_err());
    assert_eq!(
        slip_banded_generations(&params, &slip, &ball, 1, ball.section_length)
            .unwrap()
            .len(),
        1
    );
}

/// `--first-seed 18446744073709551614 --seeds 3` used to run one seed silently.
#[test]
fn a_study_past_the_last_seed_is_an_error() {
    assert_eq!(study_seeds(5, 3).unwrap(), 5..=7);
    assert_eq!(study_seeds(u64::MAX, 1).unwrap(), u64::MAX..=u64::MAX);
    assert_eq!(study_seeds(0, 0).unwrap().count(), 0);
    assert_eq!(study_seeds(1, u64::MAX).unwrap(), 1..=u64::MAX);
    for (first, count) in [(u64::MAX, 3), (u64::MAX - 1, 3), (2, u64::MAX)] {
        let e = study_seeds(first, count).unwrap_err();
        assert!(matches!(e, Error::Study(_)), "{e:?}");
        assert!(
            e.to_string()
                .contains(&format!("{count} seeds from first seed {first} go past")),
            "{e}"
        );
    }
    let prepared = Prepared::new(small()).unwrap();
    assert!(prepared.study(u64::MAX - 1, 3).is_err());
    let runs = prepared.study(u64::MAX - 1, 2).unwrap();
    let seeds: Vec<u64> = runs.iter().map(|r| r.seed).collect();
    assert_eq!(seeds, [u64::MAX - 1, u64::MAX]);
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
