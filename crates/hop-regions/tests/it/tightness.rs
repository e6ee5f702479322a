//! Exactness of `D` and `G_f`: sampled members are truly feasible (checked against the extreme
//! states of the domain), and points just outside (by 1e-3) are truly infeasible.

use crate::common::*;
use hop_dynamics::{Apex, Vector2};
use hop_regions::{Model, Policy};
use rand::{Rng, SeedableRng};

const MARGIN: f64 = 1e-3;

/// States of `D` that reach its extremes: for a fine grid of apex speeds (with the ends of the
/// range and the speeds where the circles meet `w_min`), the lowest and highest downward
/// touchdown speed and a few between, each landing at both ends and the middle of the section.
/// Built from the definition of `D` only.
fn extreme_states(model: &Model, p: &Policy, columns: usize) -> Vec<Apex> {
    let g = model.gravity();
    let r = |h: f64| (2.0 * g * h).sqrt();
    let (w_min, r_lo, r_hi) = (r(p.min_height()), r(p.energy().lo), r(p.energy().hi));
    let speeds = p.speed_in();
    let mut vys: Vec<f64> = (0..=columns)
        .map(|i| speeds.lerp(i as f64 / columns as f64))
        .collect();
    // Corners: the outer circle meets w_min (u1), the inner circle meets w_min (u0).
    let u1 = (r_hi * r_hi - w_min * w_min).max(0.0).sqrt();
    let u0 = (r_lo * r_lo - w_min * w_min).max(0.0).sqrt();
    for c in [u1, -u1, u0, -u0, 0.0] {
        if speeds.contains(c) {
            vys.push(c);
        }
    }
    // The touchdown points of D: the section, kept `EDGE_MARGIN` off the ends of its flat ground.
    let span = p.section().touchdown_range();
    let mut out = Vec::new();
    for vy in vys {
        // Inset by 1e-10 so that round-off does not push boundary states out of D (the speed
        // first, then the `w` range at that speed, so that the corners stay on the circles).
        let vy = speeds.lo
            + (speeds.hi - speeds.lo)
                * ((vy - speeds.lo) / speeds.width()).clamp(1e-10, 1.0 - 1e-10);
        let lo = w_min.max((r_lo * r_lo - vy * vy).max(0.0).sqrt());
        let hi = (r_hi * r_hi - vy * vy).max(0.0).sqrt();
        if lo > hi {
            continue;
        }
        let (lo, hi) = (lo + 1e-10 * (hi - lo), hi - 1e-10 * (hi - lo));
        for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let w = lo + (hi - lo) * t;
            for y_td in [span.lerp(1e-10), span.mid(), span.lerp(1.0 - 1e-10)] {
                let x = Apex::new(
                    y_td - vy * w / g,
                    p.surface_height() + w * w / (2.0 * g),
                    vy,
                );
                // Round-off may put a boundary state a hair outside; keep only members.
                if p.domain_contains(model, &x) {
                    out.push(x);
                }
            }
        }
    }
    out
}

/// Independent ground truth of `goal in G_f`, over the given states of `D`: the deadbeat control
/// from each is in `U` (to `tol`), the liftoff points up, and the stance shift and the ascent
/// (densely sampled) stay in free space.
fn truly_feasible_goal(model: &Model, p: &Policy, states: &[Apex], goal: &Apex, tol: f64) -> bool {
    let g = model.gravity();
    if !p.speed_out().contains(goal.yd) || goal.z <= p.surface_height() {
        return false;
    }
    let s = (2.0 * g * (goal.z - p.surface_height())).sqrt();
    let liftoff_y = goal.y - goal.yd * s / g;
    let surface = model.surface();
    // Stance shift from every touchdown point of the section to the liftoff point: the section's
    // inside (a touchdown exactly at the foot of a wall is not in D) and out to the liftoff point.
    let span = p.section().span();
    let (lo, hi) = (span.lo.min(liftoff_y), span.hi.max(liftoff_y));
    let mut points: Vec<f64> = (1..200)
        .map(|i| lo + (hi - lo) * i as f64 / 200.0)
        .collect();
    points.push(liftoff_y);
    for y in points {
        if !surface.is_free(y, p.surface_height()) {
            return false;
        }
    }
    // Ascent: from liftoff to apex, densely, and exactly where it crosses a piece boundary
    // (where it may just graze a corner).
    let t_apex = s / g;
    let mut times: Vec<f64> = (0..=2000).map(|i| t_apex * i as f64 / 2000.0).collect();
    if goal.yd != 0.0 {
        for piece in surface.pieces() {
            for edge in [piece.start, piece.end] {
                let t = (edge - liftoff_y) / goal.yd;
                if (0.0..=t_apex).contains(&t) {
                    times.push(t);
                }
            }
        }
    }
    for t in times {
        let pos = Vector2::new(
            liftoff_y + goal.yd * t,
            p.surface_height() + s * t - 0.5 * g * t * t,
        );
        if !surface.is_free(pos.x, pos.y) {
            return false;
        }
    }
    states.iter().all(|x| match p.control(model, x, goal) {
        Some(u) => p.controls().contains_with(&u, tol),
        None => false,
    })
}

/// Moves from `inside` along `dir` to the boundary of `member`, then `MARGIN` beyond.
fn just_outside(inside: Apex, dir: [f64; 3], member: &dyn Fn(&Apex) -> bool) -> Option<Apex> {
    let at = |t: f64| {
        Apex::new(
            inside.y + dir[0] * t,
            inside.z + dir[1] * t,
            inside.yd + dir[2] * t,
        )
    };
    let mut hi = 1e-3;
    while member(&at(hi)) {
        hi *= 2.0;
        if hi > 20.0 {
            return None;
        }
    }
    let mut lo = 0.0;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if member(&at(mid)) { lo = mid } else { hi = mid }
    }
    let out = at(hi + MARGIN);
    (!member(&out)).then_some(out)
}

fn random_direction<R: Rng>(rng: &mut R) -> [f64; 3] {
    loop {
        let d: [f64; 3] = [
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        ];
        let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if n > 0.1 && n <= 1.0 {
            return [d[0] / n, d[1] / n, d[2] / n];
        }
    }
}

#[test]
fn domain_is_exact() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let (mut outside, mut infeasible, mut members) = (0usize, 0usize, 0usize);
    for case in cases() {
        let m = model(&case.terrain);
        let gen_ = generated(&m);
        for p in chosen(&case, &gen_) {
            for _ in 0..300 {
                let Some(x) = p.sample_domain(&m, &mut rng, 100_000) else {
                    continue;
                };
                members += 1;
                assert!(
                    truly_in_domain(&m, p, &x),
                    "{} {}: sampled {x:?} is not truly in D",
                    case.name,
                    p.name()
                );
                let dir = random_direction(&mut rng);
                if let Some(out) = just_outside(x, dir, &|s| p.domain_contains(&m, s)) {
                    outside += 1;
                    if !truly_in_domain(&m, p, &out) {
                        infeasible += 1;
                    } else {
                        panic!(
                            "{} {}: {out:?} just outside D is feasible",
                            case.name,
                            p.name()
                        );
                    }
                }
            }
        }
    }
    println!(
        "domain tightness: {infeasible}/{outside} states 1e-3 outside D are truly infeasible ({members} members checked)"
    );
    assert!(members > 10_000 && outside > 10_000);
}

#[test]
fn goal_set_is_sound_at_the_extremes_and_tight() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let (mut outside, mut infeasible, mut outside_exact, mut infeasible_exact, mut members) =
        (0, 0, 0, 0, 0);
    let mut exact_policies = 0;
    let mut inexact = Vec::new();
    for case in cases() {
        let m = model(&case.terrain);
        let gen_ = generated(&m);
        for p in chosen(&case, &gen_) {
            let states = extreme_states(&m, p, 400);
            assert!(!states.is_empty(), "{} has an empty domain", p.name());
            if p.goal_is_exact() {
                exact_policies += 1;
            } else {
                inexact.push(format!("{}:{}", case.name, p.name()));
            }
            for _ in 0..40 {
                let Some(goal) = p.sample_goal(&m, &mut rng, 100_000) else {
                    continue;
                };
                members += 1;
                assert!(
                    truly_feasible_goal(&m, p, &states, &goal, 1e-9),
                    "{} {}: sampled goal {goal:?} is not reachable from every extreme state",
                    case.name,
                    p.name()
                );
                let dir = random_direction(&mut rng);
                if let Some(out) = just_outside(goal, dir, &|s| p.goal_contains(&m, s)) {
                    outside += 1;
                    let feasible = truly_feasible_goal(&m, p, &states, &out, 0.0);
                    infeasible += usize::from(!feasible);
                    if p.goal_is_exact() {
                        outside_exact += 1;
                        infeasible_exact += usize::from(!feasible);
                        assert!(
                            !feasible,
                            "{} {}: goal {out:?} just outside G_f is feasible",
                            case.name,
                            p.name()
                        );
                    }
                }
            }
        }
    }
    println!(
        "goal tightness: {infeasible}/{outside} goals 1e-3 outside G_f truly infeasible; \
         {infeasible_exact}/{outside_exact} for the {exact_policies} exact policies; {members} members checked; \
         conservative (inexact) policies: {inexact:?}"
    );
    assert!(members > 2000 && outside_exact > 1000);
}
