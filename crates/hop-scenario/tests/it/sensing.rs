//! The `controller`, `sensing` and `sensed_error` fields: defaults, values, rules.

use crate::{load_with, problems};
use hop_scenario::ControllerKind;
use hop_terrain::Surface;

#[test]
fn without_the_fields_nothing_is_sensed() {
    let s = load_with(&[]);
    assert_eq!(s.controller, ControllerKind::Reactive);
    assert!(s.sensing.sensor.is_off());
    assert_eq!(s.sensed_error, 0.0);
}

#[test]
fn sensing_values_and_the_unknown_prior() {
    let s = load_with(&[
        ("controller", "Mapping"),
        (
            "sensing",
            "(horizon: Some(2.0), unknown_beyond: true, unknown_height: 0.1, tolerance: 0.02)",
        ),
        ("sensed_error", "0.1"),
    ]);
    assert_eq!(s.controller, ControllerKind::Mapping);
    assert!(s.sensing.sensor.touchdown, "touchdown defaults to true");
    assert_eq!(s.sensing.sensor.horizon, Some(2.0));
    assert_eq!((s.sensing.tolerance, s.sensing.unknown_height), (0.02, 0.1));
    assert_eq!(s.sensed_error, 0.1);
    // Nothing known: the sensed map is flat ground at unknown_height over the extent.
    let pieces = s.sensed.pieces();
    assert_eq!(pieces.len(), 1);
    assert_eq!(pieces[0].surface, Surface::Ground);
    assert_eq!(
        (pieces[0].start, pieces[0].end, pieces[0].height),
        (0.0, 4.0, 0.1)
    );
    assert_eq!(s.actual.pieces().len(), 3);
}

#[test]
fn the_map_tolerance_follows_the_height_noise_unless_given() {
    let s = load_with(&[("sensing", "(horizon: Some(2.0))")]);
    assert_eq!(
        s.sensing.tolerance, 1e-6,
        "no noise: what is sensed is taken"
    );
    let s = load_with(&[
        ("sensing", "(horizon: Some(2.0))"),
        ("disturbances", "(measurement_noise: (z: 0.01))"),
    ]);
    assert!((s.sensing.tolerance - 0.03).abs() < 1e-15, "three sd");
    let s = load_with(&[
        ("sensing", "(horizon: Some(2.0), tolerance: 0.05)"),
        ("disturbances", "(measurement_noise: (z: 0.01))"),
    ]);
    assert_eq!(s.sensing.tolerance, 0.05, "given: as given");
}

#[test]
fn bad_sensing_values_name_their_field() {
    let text = problems(&[
        (
            "sensing",
            "(horizon: Some(-1.0), unknown_height: inf, tolerance: -0.1)",
        ),
        ("sensed_error", "-0.5"),
    ]);
    for field in [
        "sensing.horizon",
        "sensing.unknown_height",
        "sensing.tolerance",
        "sensed_error",
    ] {
        assert!(text.contains(field), "{field} not named in:\n{text}");
    }
    let text = problems(&[("sensing", "(unknown_beyond: true)")]);
    assert!(text.contains("sensing.unknown_beyond"), "{text}");
}

#[test]
fn the_two_sensed_map_errors_are_not_set_together() {
    let text = problems(&[
        ("sensed_error", "0.1"),
        ("disturbances", "(sensed_height_error: 0.2)"),
    ]);
    assert!(
        text.contains("sensed_error") && text.contains("disturbances.sensed_height_error"),
        "{text}"
    );
    // Either alone is valid.
    load_with(&[("sensed_error", "0.1")]);
    load_with(&[("disturbances", "(sensed_height_error: 0.2)")]);
}
