//! How runs end: goal, hop limit, missing policy, invalid input; the deadbeat controller.

use hop_dynamics::{Apex, Control, Params, deadbeat};
use hop_sim::{
    Command, Controller, CrashCause, Disturbances, Error, FnController, Outcome, ReplayController,
    SimConfig, Tolerance, simulate,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::*;

/// Deadbeat control to a fixed goal over a flat virtual surface `z_v`.
#[derive(Debug)]
struct Deadbeat {
    params: Params,
    goal: Apex,
    z_v: f64,
}

impl Controller for Deadbeat {
    fn decide(&mut self, measured: &Apex) -> Option<Command> {
        let control = deadbeat(&self.params, measured, &self.goal, self.z_v)?;
        Some(Command::with_policy(control, 7))
    }
}

#[test]
fn deadbeat_reaches_its_goal_in_one_hop_exactly() {
    let params = params();
    let flat = terrain(&[ground(-20.0, 20.0, 0.1)]);
    let z_v = params.virtual_height(0.1);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for case in 0..100 {
        let start = Apex::new(
            rng.random_range(-2.0..2.0),
            z_v + rng.random_range(0.1..1.5),
            rng.random_range(-2.0..2.0),
        );
        let goal = Apex::new(
            start.y + rng.random_range(-1.5..1.5),
            z_v + rng.random_range(0.1..1.5),
            rng.random_range(-2.0..2.0),
        );
        if Tolerance::default().accepts(&start, &goal) {
            continue;
        }
        let mut controller = Deadbeat { params, goal, z_v };
        let config = SimConfig {
            goal,
            time_step: 1e-3,
            ..SimConfig::default()
        };
        let run = simulate(
            &params,
            &flat,
            start,
            &mut controller,
            &Disturbances::default(),
            &config,
        );
        assert_eq!(run.outcome, Outcome::ReachedGoal, "case {case}");
        assert_eq!(run.apexes.len(), 2, "case {case}");
        assert_apex_close(&run.apexes[1].state, &goal, 1e-9, &format!("case {case}"));
        assert_eq!(run.apexes[0].command.unwrap().policy, Some(7));
        assert_eq!(run.policies(), vec![Some(7)]);
        assert_eq!(
            run.apexes[1].command, None,
            "the final apex decides nothing"
        );
    }
}

#[test]
fn a_start_within_tolerance_is_already_at_the_goal() {
    let params = params();
    let flat = terrain(&[ground(-5.0, 5.0, 0.0)]);
    let goal = Apex::new(0.0, 1.0, 0.0);
    let config = SimConfig {
        goal,
        ..SimConfig::default()
    };
    let mut controller = ReplayController::new(vec![]);
    let start = Apex::new(0.04, 0.96, -0.03);
    let run = simulate(
        &params,
        &flat,
        start,
        &mut controller,
        &Disturbances::default(),
        &config,
    );
    assert_eq!(run.outcome, Outcome::ReachedGoal);
    assert_eq!(run.apexes.len(), 1);
    assert_eq!(run.hops(), 0);
    assert_eq!(controller.replayed(), 0, "no decision at the goal");
}

#[test]
fn no_policy_and_out_of_hops() {
    let params = params();
    let flat = terrain(&[ground(-5.0, 5.0, 0.0)]);
    let start = Apex::new(0.0, 1.0, 0.0);
    let mut never = FnController(|_: &Apex| None);
    let run = simulate(
        &params,
        &flat,
        start,
        &mut never,
        &Disturbances::default(),
        &config(10, 1e-3),
    );
    assert_eq!(run.outcome, Outcome::NoPolicy);
    assert_eq!(run.apexes.len(), 1);
    assert_eq!(run.apexes[0].command, None);

    // Replay runs out of controls after two hops: no policy at the third apex.
    let run = replay_with_limit(&params, &flat, start, 2, 10);
    assert_eq!(run.outcome, Outcome::NoPolicy);
    assert_eq!(run.apexes.len(), 3);
    // The hop limit comes first when it is smaller.
    let run = replay_with_limit(&params, &flat, start, 5, 3);
    assert_eq!(run.outcome, Outcome::OutOfHops);
    assert_eq!(run.apexes.len(), 4);
    assert_eq!(run.hops(), 3);
    for record in &run.apexes {
        assert_apex_close(&record.state, &start, 1e-9, "symmetric hops in place");
    }
    let run = replay_with_limit(&params, &flat, start, 5, 0);
    assert_eq!(run.outcome, Outcome::OutOfHops);
    assert_eq!(run.apexes.len(), 1);
}

fn replay_with_limit(
    params: &Params,
    flat: &hop_terrain::Terrain,
    start: Apex,
    controls: usize,
    max_hops: usize,
) -> hop_sim::Run {
    let mut controller = ReplayController::new(vec![Control::SYMMETRIC; controls]);
    simulate(
        params,
        flat,
        start,
        &mut controller,
        &Disturbances::default(),
        &config(max_hops, 1e-3),
    )
}

#[test]
fn invalid_inputs_end_the_run_without_panicking() {
    let params = params();
    let flat = terrain(&[ground(-5.0, 5.0, 0.0)]);
    let start = Apex::new(0.0, 1.0, 0.0);
    let none = Disturbances::default();
    let run_with = |start: Apex, control: Control, d: &Disturbances, c: &SimConfig| {
        let mut controller = ReplayController::new(vec![control]);
        simulate(&params, &flat, start, &mut controller, d, c)
    };
    let ok = config(1, 1e-3);
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let run = run_with(start, Control::SYMMETRIC, &none, &config(1, h));
        assert!(
            matches!(run.outcome, Outcome::Invalid(Error::InvalidTimeStep(_))),
            "h {h}"
        );
        assert!(run.apexes.is_empty());
    }
    let run = run_with(
        Apex::new(f64::NAN, 1.0, 0.0),
        Control::SYMMETRIC,
        &none,
        &ok,
    );
    assert!(matches!(
        run.outcome,
        Outcome::Invalid(Error::NonFiniteStart { .. })
    ));
    let run = run_with(start, Control::new(f64::NAN, 0.0, 0.0), &none, &ok);
    assert!(matches!(
        run.outcome,
        Outcome::Invalid(Error::NonFiniteControl { hop: 0, .. })
    ));
    // An absurd gain lifts off so fast that the flight would never end: refused, not looped.
    let run = run_with(start, Control::new(1e200, 0.0, 0.0), &none, &ok);
    assert!(
        matches!(run.outcome, Outcome::Invalid(Error::FlightTooLong { .. })),
        "{:?}",
        run.outcome
    );
    let run = run_with(start, Control::new(1e308, 0.3, 0.0), &none, &ok);
    assert!(
        matches!(run.outcome, Outcome::Invalid(_)),
        "{:?}",
        run.outcome
    );

    let mut bad = Disturbances::default();
    bad.measurement.z = -0.1;
    let run = run_with(start, Control::SYMMETRIC, &bad, &ok);
    assert!(matches!(
        run.outcome,
        Outcome::Invalid(Error::InvalidDisturbance { .. })
    ));
    let mut bad = Disturbances::default();
    bad.wind.gust_amplitude = 1.0;
    bad.wind.gust_period = (2.0, 1.0);
    let run = run_with(start, Control::SYMMETRIC, &bad, &ok);
    assert!(matches!(
        run.outcome,
        Outcome::Invalid(Error::InvalidGustPeriod { .. })
    ));
    let mut bad = Disturbances::default();
    bad.wind.gust_amplitude = 1.0;
    bad.wind.gust_components = usize::MAX;
    let run = run_with(start, Control::SYMMETRIC, &bad, &ok);
    assert!(matches!(
        run.outcome,
        Outcome::Invalid(Error::TooManyGustComponents { .. })
    ));
    // An amplitude no sinusoid carries used to be dropped silently (no gusts at all).
    let mut bad = Disturbances::default();
    bad.wind.gust_amplitude = 0.1;
    bad.wind.gust_components = 0;
    let run = run_with(start, Control::SYMMETRIC, &bad, &ok);
    assert!(matches!(
        run.outcome,
        Outcome::Invalid(Error::GustWithoutComponents { .. })
    ));
    let bad_tolerance = SimConfig {
        tolerance: Tolerance {
            y: f64::NAN,
            ..Tolerance::default()
        },
        ..config(1, 1e-3)
    };
    let run = run_with(start, Control::SYMMETRIC, &none, &bad_tolerance);
    assert!(matches!(
        run.outcome,
        Outcome::Invalid(Error::InvalidTolerance { .. })
    ));
}

#[test]
fn outcome_names_and_messages() {
    let crash = Outcome::Crashed {
        point: hop_dynamics::Vector2::new(2.0, 0.5),
        cause: CrashCause::Wall { piece: 3 },
    };
    assert_eq!(Outcome::ReachedGoal.name(), "reached_goal");
    assert_eq!(crash.name(), "crashed");
    assert_eq!(Outcome::NoPolicy.name(), "no_policy");
    assert_eq!(Outcome::OutOfHops.name(), "out_of_hops");
    assert_eq!(
        Outcome::Invalid(Error::InvalidTimeStep(0.0)).name(),
        "invalid"
    );
    assert_eq!(
        crash.to_string(),
        "crashed at (y 2.0000, z 0.5000): hit the wall face of piece 3"
    );
    for cause in [
        CrashCause::Wall { piece: 1 },
        CrashCause::Hole { piece: 2 },
        CrashCause::OffMap,
        CrashCause::StanceShift,
        CrashCause::NoLiftoff,
        CrashCause::StartInside,
    ] {
        assert!(!cause.to_string().is_empty());
    }
    assert_eq!(Outcome::NoPolicy.to_string(), "no policy applies");
}

#[test]
fn a_ball_falling_into_a_hole_meets_its_floor_with_the_foot() {
    // Straight down over a hole whose floor is at -1: the ball's body stops on the virtual floor
    // (-1 + l0); the foot, l0 below, touches the real floor, which is what a figure marks.
    let params = params();
    let l0 = params.leg_length();
    let pit = terrain(&[
        ground(-5.0, -0.5, 0.0),
        hole(-0.5, 0.5, -1.0),
        ground(0.5, 5.0, 0.0),
    ]);
    let mut controller = Deadbeat {
        params,
        goal: Apex::new(0.0, 1.5, 0.0),
        z_v: params.virtual_height(0.0),
    };
    let run = simulate(
        &params,
        &pit,
        Apex::new(0.1, 1.5, 0.0),
        &mut controller,
        &Disturbances::default(),
        &config(5, 1e-3),
    );
    let Outcome::Crashed { point, cause } = run.outcome else {
        panic!("{}", run.outcome);
    };
    assert_eq!(cause, CrashCause::Hole { piece: 1 });
    assert_close(point.y, -1.0 + l0, 1e-9, "body on the virtual floor");
    let contact = run
        .outcome
        .crash_contact(&hop_sim::Plant::Ball, l0)
        .expect("a crash has a contact");
    assert_close(contact.x, 0.1, 1e-12, "straight down");
    assert_close(contact.y, -1.0, 1e-9, "the foot on the real floor");
    assert_eq!(
        Outcome::NoPolicy.crash_contact(&hop_sim::Plant::Ball, l0),
        None
    );
}
