//! Event location against `Terrain::first_contact` and closed forms on hand-made terrains.

use hop_dynamics::map::bounce_for;
use hop_dynamics::{Apex, Control, Real, Vector2};
use hop_sim::{CrashCause, Outcome, Run};
use hop_terrain::{ContactKind, PieceSpec};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::*;

/// Runs one symmetric hop from `apex` with step `h` and checks that the descent ends where
/// `Terrain::first_contact` on the virtual terrain says, to 1e-9 m; returns the run.
#[track_caller]
fn descent_matches_first_contact(specs: &[PieceSpec], apex: Apex, h: Real) -> (Run, ContactKind) {
    let params = params();
    let actual = terrain(specs);
    let virtual_terrain = actual.raised(params.leg_length());
    let expected = virtual_terrain.first_contact(apex.y, apex.z, apex.yd, params.gravity());
    let run = replay(&params, &actual, apex, &[Control::SYMMETRIC], h);
    let what = format!(
        "apex {apex:?}, h {h}, expected {expected:?}, got {:?}",
        run.outcome
    );
    match expected.kind {
        ContactKind::Ground(_) => {
            let touchdown = run.apexes[0].touchdown.unwrap_or_else(|| panic!("{what}"));
            assert_vec_close(touchdown, expected.point, 1e-9, &what);
        }
        kind => {
            let Outcome::Crashed { point, cause } = run.outcome else {
                panic!("{what}")
            };
            let expected_cause = match kind {
                ContactKind::Wall(piece) => CrashCause::Wall { piece },
                ContactKind::Hole(piece) => CrashCause::Hole { piece },
                ContactKind::OffMap => CrashCause::OffMap,
                ContactKind::Inside => CrashCause::StartInside,
                ContactKind::Ground(_) => unreachable!(),
            };
            assert_eq!(cause, expected_cause, "{what}");
            assert_vec_close(point, expected.point, 1e-9, &what);
            assert_eq!(run.apexes[0].touchdown, None, "{what}");
        }
    }
    (run, expected.kind)
}

#[test]
fn step_up_wall_is_hit_at_the_right_point() {
    let specs = [ground(0.0, 2.0, 0.0), ground(2.0, 4.0, 0.5)];
    for h in [1e-3, 0.05] {
        let (run, kind) = descent_matches_first_contact(&specs, Apex::new(1.5, 1.0, 2.0), h);
        assert_eq!(kind, ContactKind::Wall(1));
        // Closed form: at y = 2, t = 0.25 s, z = 1 - g t^2 / 2.
        let Outcome::Crashed { point, .. } = run.outcome else {
            unreachable!()
        };
        assert_vec_close(
            point,
            Vector2::new(2.0, 1.0 - 0.5 * 9.81 * 0.0625),
            1e-9,
            "wall point",
        );
        // Moving left onto the same face from the high side is a fall, not a wall.
        let (_, kind) = descent_matches_first_contact(&specs, Apex::new(2.3, 1.2, -2.0), h);
        assert_eq!(kind, ContactKind::Ground(0));
    }
}

#[test]
fn hole_floor_and_far_wall() {
    let specs = [
        ground(0.0, 2.0, 0.0),
        hole(2.0, 3.0, -1.0),
        ground(3.0, 5.0, 0.0),
    ];
    let (_, kind) = descent_matches_first_contact(&specs, Apex::new(1.5, 1.0, 1.5), 1e-3);
    assert_eq!(kind, ContactKind::Hole(1));
    let (_, kind) = descent_matches_first_contact(&specs, Apex::new(1.9, 1.0, 3.0), 1e-3);
    assert_eq!(kind, ContactKind::Wall(2));
    let (_, kind) = descent_matches_first_contact(&specs, Apex::new(1.9, 1.0, 4.0), 1e-3);
    assert_eq!(kind, ContactKind::Ground(2));
    // A gap between given pieces is a hole too (index 1 in `pieces()`).
    let gap = [ground(0.0, 2.0, 0.0), ground(3.0, 5.0, 0.0)];
    let (_, kind) = descent_matches_first_contact(&gap, Apex::new(1.5, 1.0, 1.5), 1e-3);
    assert_eq!(kind, ContactKind::Hole(1));
}

#[test]
fn leaving_the_map_on_either_side() {
    let specs = [ground(0.0, 2.0, 0.0)];
    let (_, kind) = descent_matches_first_contact(&specs, Apex::new(1.5, 1.0, 3.0), 1e-3);
    assert_eq!(kind, ContactKind::OffMap);
    let (_, kind) = descent_matches_first_contact(&specs, Apex::new(0.5, 1.0, -3.0), 1e-2);
    assert_eq!(kind, ContactKind::OffMap);
    // Starting off the map above its floor also ends off the map.
    let (_, kind) = descent_matches_first_contact(&specs, Apex::new(-1.0, 1.0, 0.0), 1e-3);
    assert_eq!(kind, ContactKind::OffMap);
}

#[test]
fn starting_inside_the_terrain_is_a_crash() {
    let specs = [ground(0.0, 2.0, 0.0), ground(2.0, 4.0, 0.5)];
    let (run, kind) = descent_matches_first_contact(&specs, Apex::new(1.0, 0.3, 0.0), 1e-3);
    assert_eq!(kind, ContactKind::Inside);
    assert_eq!(run.apexes.len(), 1);
    // On a boundary the higher side counts (z_v = 0.9 there).
    let (_, kind) = descent_matches_first_contact(&specs, Apex::new(2.0, 0.8, 0.0), 1e-3);
    assert_eq!(kind, ContactKind::Inside);
}

/// Positions of the analytic descent at the ends of steps of `h`, until `y` passes `y_stop`.
fn step_ends(apex: Apex, h: Real, y_stop: Real) -> Vec<Vector2> {
    (1..)
        .map(|n| {
            let t = n as Real * h;
            Vector2::new(apex.y + apex.yd * t, apex.z - 0.5 * 9.81 * t * t)
        })
        .take_while(|p| p.x <= y_stop + apex.yd.abs() * h)
        .collect()
}

#[test]
fn a_thin_pillar_crossed_within_one_step_is_not_missed() {
    let specs = [
        ground(0.0, 2.0, 0.0),
        ground(2.0, 2.02, 0.5),
        ground(2.02, 6.0, 0.0),
    ];
    let apex = Apex::new(1.5, 1.0, 3.0);
    let h = 0.05;
    // A naive end-of-step check sees free space at every step end up to and past the pillar.
    let virtual_terrain = terrain(&specs).raised(0.4);
    for p in step_ends(apex, h, 2.02) {
        assert!(
            virtual_terrain.is_free(p.x, p.y),
            "step end {p} is not free"
        );
    }
    let (_, kind) = descent_matches_first_contact(&specs, apex, h);
    assert_eq!(kind, ContactKind::Wall(1));
}

#[test]
fn a_corner_touched_within_one_step_is_a_touchdown_on_the_high_side() {
    // The arc meets the top of the high piece (z_v = 0.9) at y = 1.99, then passes below its
    // corner at y = 2 and ends the step in free space over the low piece.
    let specs = [ground(0.0, 2.0, 0.5), ground(2.0, 6.0, 0.0)];
    let t_d = (2.0 * 0.1 / 9.81 as Real).sqrt();
    let apex = Apex::new(1.99 - 2.0 * t_d, 1.0, 2.0);
    let h = 0.1;
    let virtual_terrain = terrain(&specs).raised(0.4);
    for p in step_ends(apex, h, 2.0) {
        assert!(
            virtual_terrain.is_free(p.x, p.y),
            "step end {p} is not free"
        );
    }
    let (run, kind) = descent_matches_first_contact(&specs, apex, h);
    assert_eq!(kind, ContactKind::Ground(0));
    assert_vec_close(
        run.apexes[0].touchdown.unwrap(),
        Vector2::new(1.99, 0.9),
        1e-9,
        "corner",
    );
}

#[test]
fn a_corner_clipped_during_the_ascent_is_a_wall_hit() {
    // Liftoff at y = 1.9 on the low piece (z_v = 0.4) with v' = (2, 3); the step up at y = 2
    // has z_v = 0.7. At y = 2 (t = 0.05 s) the body is at z = 0.4 + 0.15 - g 0.05^2 / 2 < 0.7,
    // while at the end of a 0.2 s step it is back above 0.7 over the high piece.
    let params = params();
    let g = params.gravity();
    let actual = terrain(&[ground(0.0, 2.0, 0.0), ground(2.0, 6.0, 0.3)]);
    let start = Apex::new(1.5, 0.6, 0.0);
    let touchdown_velocity = Vector2::new(0.0, -(2.0 * g * 0.2).sqrt());
    let liftoff_velocity = Vector2::new(2.0, 3.0);
    let (k, theta) = bounce_for(touchdown_velocity, liftoff_velocity).unwrap();
    let control = Control::new(k, theta, 0.4);
    let h = 0.2;
    let z_end = 0.4 + 3.0 * h - 0.5 * g * h * h;
    assert!(
        z_end > 0.7 && 1.9 + 2.0 * h > 2.0,
        "the step ends in free space past the wall"
    );
    let run = replay(&params, &actual, start, &[control], h);
    let Outcome::Crashed { point, cause } = run.outcome else {
        panic!("{:?}", run.outcome)
    };
    assert_eq!(cause, CrashCause::Wall { piece: 1 });
    let t = 0.05;
    assert_vec_close(
        point,
        Vector2::new(2.0, 0.4 + 3.0 * t - 0.5 * g * t * t),
        1e-9,
        "ascent",
    );
    let record = &run.apexes[0];
    assert_vec_close(
        record.liftoff.unwrap(),
        Vector2::new(1.9, 0.4),
        1e-9,
        "liftoff",
    );
    assert_vec_close(
        record.liftoff_velocity.unwrap(),
        liftoff_velocity,
        1e-9,
        "v'",
    );
}

#[test]
fn stance_shift_into_a_wall_and_missing_liftoff() {
    let params = params();
    let actual = terrain(&[ground(0.0, 2.0, 0.0), ground(2.0, 4.0, 0.5)]);
    let start = Apex::new(1.0, 1.0, 0.0);
    let run = replay(
        &params,
        &actual,
        start,
        &[Control::new(1.0, 0.0, 1.5)],
        1e-3,
    );
    assert_eq!(
        run.outcome,
        Outcome::Crashed {
            point: Vector2::new(2.0, 0.4),
            cause: CrashCause::StanceShift
        }
    );
    assert!(run.apexes[0].touchdown.is_some() && run.apexes[0].liftoff.is_none());
    // A shift that stays on the low side is fine.
    let run = replay(
        &params,
        &actual,
        start,
        &[Control::new(1.0, 0.0, 0.5)],
        1e-3,
    );
    assert_eq!(run.outcome, Outcome::OutOfHops);
    assert_close(run.apexes[1].state.y, 1.5, 1e-9, "shifted apex");
    // k = -1 keeps the touchdown velocity: vz' < 0.
    let run = replay(
        &params,
        &actual,
        start,
        &[Control::new(-1.0, 0.0, 0.0)],
        1e-3,
    );
    assert_eq!(
        run.outcome,
        Outcome::Crashed {
            point: Vector2::new(1.0, 0.4),
            cause: CrashCause::NoLiftoff
        }
    );
}

#[test]
fn random_terrains_agree_with_first_contact() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let steps = [1e-3, 1e-2, 0.05, 0.2];
    let mut kinds = [0usize; 5];
    for case in 0..300 {
        let mut specs = Vec::new();
        let mut y = 0.0;
        for _ in 0..rng.random_range(2..7) {
            let length = rng.random_range(0.02..1.5);
            let height = rng.random_range(-0.4..0.6);
            let spec = if rng.random_bool(0.25) {
                hole(y, y + length, height - 0.5)
            } else {
                ground(y, y + length, height)
            };
            specs.push(spec);
            y += length
                + if rng.random_bool(0.2) {
                    rng.random_range(0.05..0.5)
                } else {
                    0.0
                };
        }
        if !specs
            .iter()
            .any(|s| s.surface == hop_terrain::Surface::Ground)
        {
            specs.push(ground(y, y + 1.0, 0.0));
            y += 1.0;
        }
        let apex = Apex::new(
            rng.random_range(-0.2..y + 0.2),
            rng.random_range(0.0..2.0),
            rng.random_range(-4.0..4.0),
        );
        let h = steps[case % steps.len()];
        let (_, kind) = descent_matches_first_contact(&specs, apex, h);
        let slot = match kind {
            ContactKind::Ground(_) => 0,
            ContactKind::Hole(_) => 1,
            ContactKind::Wall(_) => 2,
            ContactKind::OffMap => 3,
            ContactKind::Inside => 4,
        };
        kinds[slot] += 1;
    }
    assert!(
        kinds.iter().all(|&n| n > 5),
        "every kind of contact is exercised: {kinds:?}"
    );
}
