//! Validation of `Params::new` and `Interval::checked`.

use hop_dynamics::{Error, Interval, Params};

const BAD: [f64; 6] = [0.0, -0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

#[test]
fn params_reject_non_positive_and_non_finite() {
    for bad in BAD {
        for (field, (m, g, l)) in [
            ("mass", (bad, 9.81, 0.4)),
            ("gravity", (1.0, bad, 0.4)),
            ("leg_length", (1.0, 9.81, bad)),
        ] {
            match Params::new(m, g, l) {
                Err(Error::InvalidParameter { field: f, value }) => {
                    assert_eq!(f, field, "field for {bad}");
                    assert!(
                        value == bad || (value.is_nan() && bad.is_nan()),
                        "value {value}"
                    );
                }
                other => panic!("{field} = {bad} accepted: {other:?}"),
            }
        }
    }
    // The first offending field is named.
    assert!(matches!(
        Params::new(-1.0, 0.0, f64::NAN),
        Err(Error::InvalidParameter { field: "mass", .. })
    ));
}

#[test]
fn params_accept_positive_values() {
    let p = Params::new(2.5, 1.62, 0.7).expect("valid");
    assert_eq!((p.mass(), p.gravity(), p.leg_length()), (2.5, 1.62, 0.7));
    assert_eq!(p.virtual_height(0.3), 0.3 + 0.7);
    assert!(Params::new(f64::MIN_POSITIVE, 1e-300, 1e300).is_ok());
    let d = Params::default();
    assert_eq!((d.mass(), d.gravity(), d.leg_length()), (1.0, 9.81, 0.4));
    assert_eq!(Params::new(1.0, 9.81, 0.4), Ok(d));
}

#[test]
fn interval_checked_rejects_inverted_and_non_finite() {
    for (lo, hi) in [
        (1.0, 0.0),
        (1.0, 1.0 - f64::EPSILON),
        (f64::NAN, 1.0),
        (0.0, f64::NAN),
        (f64::NAN, f64::NAN),
        (f64::NEG_INFINITY, 0.0),
        (0.0, f64::INFINITY),
    ] {
        match Interval::checked("k", lo, hi) {
            Err(Error::InvalidInterval { field: "k", .. }) => {}
            other => panic!("[{lo}, {hi}] accepted: {other:?}"),
        }
    }
    assert_eq!(
        Interval::checked("k", 0.5, 2.0),
        Ok(Interval::new(0.5, 2.0))
    );
    assert_eq!(
        Interval::checked("k", -1.0, -1.0),
        Ok(Interval::new(-1.0, -1.0)),
        "degenerate"
    );
}

#[test]
fn interval_helpers() {
    let a = Interval::new(1.0, 3.0);
    assert!(a.contains(1.0) && a.contains(3.0) && !a.contains(3.0 + 1e-12));
    assert!(a.contains_with(3.1, 0.1 + 1e-12) && !a.contains_with(3.2, 0.1));
    assert_eq!((a.width(), a.mid(), a.lerp(0.25)), (2.0, 2.0, 1.5));
    assert_eq!(
        a.intersect(&Interval::new(2.0, 5.0)),
        Some(Interval::new(2.0, 3.0))
    );
    assert_eq!(
        a.intersect(&Interval::new(3.0, 5.0)),
        Some(Interval::new(3.0, 3.0))
    );
    assert_eq!(a.intersect(&Interval::new(3.5, 5.0)), None);
    assert!(a.overlaps(&Interval::new(3.0, 4.0)) && !a.overlaps(&Interval::new(-1.0, 0.5)));
    assert_eq!(a.hull(&Interval::new(-1.0, 0.0)), Interval::new(-1.0, 3.0));
    assert_eq!(a.normalised_depth(1.5), 0.25);
    assert_eq!(a.normalised_depth(0.0), -0.5);
    assert_eq!(Interval::new(2.0, 2.0).normalised_depth(2.0), 0.0);
}
