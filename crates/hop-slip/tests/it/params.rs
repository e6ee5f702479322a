//! Parameter validation names the field.

use hop_dynamics::Real;
use hop_slip::SlipParams;

use crate::common::{params, slip};

#[test]
fn bad_parameters_name_their_field() {
    let p = params();
    let field = |s: SlipParams| match s.validate(&p) {
        Err(e) => e.field(),
        Ok(()) => "ok",
    };
    assert_eq!(field(slip()), "ok");
    assert_eq!(
        field(SlipParams {
            stiffness: -1.0,
            ..slip()
        }),
        "stiffness"
    );
    // A nominal stiffness outside the (default) limits is the nominal's fault, not the limits'
    // (it was reported on `limits.stiffness`, a field the file did not write).
    assert_eq!(
        field(SlipParams {
            stiffness: 1e5,
            ..slip()
        }),
        "stiffness"
    );
    assert!(matches!(
        slip_with_stiffness(&p, 1e3),
        Err(hop_slip::Error::StiffnessOutsideLimits { value: 1e3, .. })
    ));
    // Below m g / l0 (24.5 N/m here) the leg cannot hold the body: named before the limits.
    assert_eq!(
        field(SlipParams {
            stiffness: 10.0,
            ..slip()
        }),
        "stiffness"
    );
    assert_eq!(
        field(SlipParams {
            damping: Real::NAN,
            ..slip()
        }),
        "damping"
    );
    // Damping ratio 0.5: restitution 0.16, far beyond what a stiffness ratio of 8 makes up.
    assert_eq!(
        field(SlipParams {
            damping: 63.0,
            ..slip()
        }),
        "damping"
    );
    let mut no_neutral = slip();
    no_neutral.limits.touchdown_angle = hop_dynamics::Interval::new(0.1, 0.5);
    assert_eq!(field(no_neutral), "limits.touchdown_angle");
}

fn slip_with_stiffness(p: &hop_dynamics::Params, stiffness: Real) -> hop_slip::Result<()> {
    SlipParams {
        stiffness,
        ..slip()
    }
    .validate(p)
}
