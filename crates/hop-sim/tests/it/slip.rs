//! The SLIP plant in the simulator: the integrated flights agree with the SLIP's closed-form
//! apex map on flat ground, and stance failures on the real terrain end runs with named causes.

use hop_dynamics::Apex;
use hop_sim::{Command, CrashCause, Disturbances, FnController, Outcome, Plant, Sensing, World};
use hop_slip::{SlipControl, SlipParams, hop};

use crate::common::{config, ground, hole, params, terrain};

fn run_slip(
    specs: &[hop_terrain::PieceSpec],
    start: Apex,
    controls: Vec<SlipControl>,
) -> hop_sim::Run {
    let p = params();
    let t = terrain(specs);
    let n = controls.len();
    let mut i = 0;
    let mut controller = FnController(move |_: &Apex| {
        let u = *controls.get(i)?;
        i += 1;
        Some(Command::slip(u))
    });
    World {
        params: &p,
        plant: &Plant::Slip(SlipParams::default()),
        ground: &t,
        disturbances: &Disturbances::default(),
        config: &config(n, 1e-3),
        sensing: &Sensing::default(),
    }
    .run(start, &mut controller)
}

#[test]
fn flat_ground_hops_match_the_apex_map() {
    let p = params();
    let s = SlipParams::default();
    let start = Apex::new(0.5, 1.1, 1.2);
    let controls = vec![
        SlipControl::new(0.12, 4000.0, 4000.0),
        SlipControl::new(0.2, 3000.0, 4500.0),
        SlipControl::new(0.05, 5000.0, 4000.0),
    ];
    let run = run_slip(&[ground(-5.0, 20.0, 0.1)], start, controls.clone());
    assert_eq!(run.outcome, Outcome::OutOfHops, "{}", run.outcome);
    let mut apex = start;
    for (record, u) in run.apexes.iter().zip(&controls) {
        assert!(
            record.state.max_abs_diff(&apex) < 1e-9,
            "{:?} vs {apex:?}",
            record.state
        );
        let h = hop(&p, &s, &apex, u, 0.1, false).unwrap();
        let slip = record.slip.as_ref().unwrap();
        assert!(
            (slip.foot - h.touchdown.foot).length() < 1e-9,
            "foot {}",
            slip.foot
        );
        assert!((slip.stance_duration - h.stance.duration).abs() < 1e-9);
        // The foot lands l0 sin(phi) ahead of the body.
        let body = record.touchdown.unwrap();
        assert!((slip.foot.x - body.x - p.leg_length() * u.touchdown_angle.sin()).abs() < 1e-12);
        apex = h.apex;
    }
    assert!(run.apexes.last().unwrap().state.max_abs_diff(&apex) < 1e-9);
}

#[test]
fn stance_failures_are_named_crashes() {
    let start = Apex::new(0.5, 1.0, 1.5);
    // A wall 5 cm ahead of the foot, 0.3 m high: the leg, rotating forward, meets its corner.
    let u = SlipControl::new(0.0, 4000.0, 4000.0);
    let h = hop(&params(), &SlipParams::default(), &start, &u, 0.0, false).unwrap();
    let wall = h.touchdown.foot.x + 0.05;
    let run = run_slip(
        &[ground(-5.0, wall, 0.0), ground(wall, 10.0, 0.3)],
        start,
        vec![u],
    );
    assert!(
        matches!(run.outcome, Outcome::Crashed { cause: CrashCause::StanceBlocked, point } if point.x > wall - 0.05 && point.y < 0.4),
        "{}",
        run.outcome
    );
    // The foot over a hole: it falls in and hits the far face (or the floor), below the ground.
    let foot = h.touchdown.foot.x;
    let run = run_slip(
        &[
            ground(-5.0, foot - 0.1, 0.0),
            hole(foot - 0.1, foot + 0.1, -1.0),
            ground(foot + 0.1, 10.0, 0.0),
        ],
        start,
        vec![u],
    );
    assert!(
        matches!(run.outcome, Outcome::Crashed { cause: CrashCause::Hole { piece: 1 } | CrashCause::Wall { piece: 2 }, point } if point.y < 0.0 && (point.x - foot).abs() <= 0.1 + 1e-9),
        "{}",
        run.outcome
    );
    // A leg too soft for the drop bottoms out.
    let run = run_slip(
        &[ground(-5.0, 10.0, 0.0)],
        Apex::new(0.0, 3.0, 0.0),
        vec![SlipControl::new(0.0, 2000.0, 2000.0)],
    );
    assert!(matches!(
        run.outcome,
        Outcome::OutOfHops | Outcome::Crashed { .. }
    ));
    let soft = SlipParams {
        stiffness: 300.0,
        limits: hop_slip::SlipLimits {
            stiffness: hop_dynamics::Interval::new(100.0, 1000.0),
            ..Default::default()
        },
        ..SlipParams::default()
    };
    let mut c = FnController(|_: &Apex| Some(Command::slip(SlipControl::new(0.0, 300.0, 300.0))));
    let run = World {
        params: &params(),
        plant: &Plant::Slip(soft),
        ground: &terrain(&[ground(-5.0, 10.0, 0.0)]),
        disturbances: &Disturbances::default(),
        config: &config(1, 1e-3),
        sensing: &Sensing::default(),
    }
    .run(Apex::new(0.0, 3.0, 0.0), &mut c);
    assert!(
        matches!(
            run.outcome,
            Outcome::Crashed {
                cause: CrashCause::LegBottomedOut,
                ..
            }
        ),
        "{}",
        run.outcome
    );
    // A ball command without a SLIP control is invalid input, not a crash.
    let mut c = FnController(|_: &Apex| Some(Command::new(hop_dynamics::Control::SYMMETRIC)));
    let run = World {
        params: &params(),
        plant: &Plant::Slip(SlipParams::default()),
        ground: &terrain(&[ground(-5.0, 10.0, 0.0)]),
        disturbances: &Disturbances::default(),
        config: &config(1, 1e-3),
        sensing: &Sensing::default(),
    }
    .run(start, &mut c);
    assert!(matches!(
        run.outcome,
        Outcome::Invalid(hop_sim::Error::MissingSlipControl { hop: 0 })
    ));
}
