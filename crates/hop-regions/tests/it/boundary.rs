//! Soundness where the exact tests are most likely wrong: on the boundaries of `D` and `G_f`.
//!
//! Uniform sampling in a box never reaches a face, edge or corner. Here the states are built on
//! them. `D` is the touchdown point `y_td in [a, b]` (the touchdown range: the section, shrunk by
//! `EDGE_MARGIN` where its flat ground ends) times the touchdown-velocity set `S` (a strip
//! cut by a half plane and an annulus, see `touchdown_set.rs`), mapped to the apex
//! `(y_td - vy w / g, z_v + w^2 / (2 g), vy)`; its corners are `{a, b}` times the vertices of `S`
//! (closed form: where the strip's sides meet the circles, where the inner circle meets the line
//! `w = w_min`), its edges `{a, b}` times the edges of `S` and `[a, b]` times the vertices, its faces
//! the rest. `G_f` is the liftoff point `y_lo` in its allowed range times the feasible liftoff
//! velocities `v' = (yd*, s)`; for each `yd*` on and next to the ends of the outgoing range and
//! between, the feasible `s` ends are found by bisection of the exact velocity test to 1e-13, and
//! `y_lo` is put on and next to the ends of its range. Every point is also moved by 1e-9 along
//! each coordinate, both ways. Whatever the exact tests accept is simulated (one hop of `hop-sim`
//! with the deadbeat control): it lands on the section, the control lies in `U`, it reaches the
//! goal. Every policy of the fig7 map is covered: its domain's boundary states always, its goals
//! whenever `G_f` is not empty (and an empty `G_f` must come from stance shifts into a wall).
//!
//! Found (and fixed in the policy definition): with the closed test `y_td` in the section, 9,119
//! boundary states whose touchdown lay within 1e-12 m of a section end at a step, a hole's edge
//! or the map's end crashed in the simulator, which a rounding error away hit the step's face or
//! missed the edge. `D` now keeps its touchdowns `EDGE_MARGIN` (1e-9 m) inside such ends; the
//! states are built on and next to that boundary, and no violation at all is tolerated.

use std::time::Instant;

use crate::common::on_two_workers;
use hop_dynamics::{Apex, Control, Interval, Vector2};
use hop_regions::{EDGE_MARGIN, Generated, GenerationParams, Kind, Model, Policy, generate};
use hop_sim::{Command, Disturbances, FnController, Outcome, SimConfig, Tolerance, simulate};
use hop_terrain::{Surface, Terrain};

/// Distance of the near-boundary points from the boundary.
const NEAR: f64 = 1e-9;
/// Tolerance of the checks (as in the interior soundness test).
const TOL: f64 = 1e-9;
/// RK4 is exact for the parabolic flight: a large step only costs round-off.
const TIME_STEP: f64 = 2e-2;
/// Closest approach to a step, hole edge or map end that the accepted states' touchdowns may
/// have (checked: `D` keeps `EDGE_MARGIN` off them; the slack is the touchdown formula's
/// round-off).
const EDGE_CLEARANCE: f64 = 0.5 * EDGE_MARGIN;

/// Where the height of the sensed terrain jumps (steps, hole edges) and the map's two ends.
fn edges(model: &Model) -> Vec<f64> {
    let pieces = model.ground().pieces();
    let mut out = Vec::new();
    for (i, p) in pieces.iter().enumerate() {
        match pieces.get(i + 1) {
            Some(q) if q.height == p.height && q.surface == p.surface => {}
            _ => out.push(p.end),
        }
        if i == 0 {
            out.push(p.start);
        }
    }
    out
}

/// Distance of the model touchdown point of `x` on the policy's surface from the nearest edge.
fn edge_distance(model: &Model, p: &Policy, x: &Apex) -> f64 {
    let h = (x.z - p.surface_height()).max(0.0);
    let y_td = x.y + x.yd * (2.0 * h / model.gravity()).sqrt();
    edges(model)
        .iter()
        .map(|e| (e - y_td).abs())
        .fold(f64::INFINITY, f64::min)
}

/// Where a point lies on its set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Place {
    Corner,
    Edge,
    Face,
}

/// A point of `S`, with its place there.
type SPoint = (Vector2, Place);

/// Boundary and a few interior points of the touchdown-velocity set of `p`, `(vy, w)`.
fn touchdown_points(p: &Policy, g: f64) -> Vec<SPoint> {
    let Some(speed) = p.touchdowns().speed_range() else {
        return Vec::new();
    };
    let w_min = (2.0 * g * p.min_height().max(0.0)).sqrt();
    let r_lo = (2.0 * g * p.energy().lo.max(0.0)).sqrt();
    let r_hi = (2.0 * g * p.energy().hi.max(0.0)).sqrt();
    let w_lo = |vy: f64| w_min.max((r_lo * r_lo - vy * vy).max(0.0).sqrt());
    let w_hi = |vy: f64| (r_hi * r_hi - vy * vy).max(0.0).sqrt();
    let (va, vb) = (speed.lo, speed.hi);
    let mut out = vec![
        (Vector2::new(va, w_lo(va)), Place::Corner),
        (Vector2::new(va, w_hi(va)), Place::Corner),
        (Vector2::new(vb, w_lo(vb)), Place::Corner),
        (Vector2::new(vb, w_hi(vb)), Place::Corner),
    ];
    // Where the inner circle meets the line w = w_min: a kink of the bottom edge.
    let u0 = (r_lo * r_lo - w_min * w_min).max(0.0).sqrt();
    for u in [-u0, u0] {
        if u0 > 0.0 && va < u && u < vb {
            out.push((Vector2::new(u, w_min), Place::Corner));
        }
    }
    for t in [0.15, 0.4, 0.6, 0.85] {
        let vy = speed.lerp(t);
        out.push((Vector2::new(vy, w_hi(vy)), Place::Edge));
        out.push((Vector2::new(vy, w_lo(vy)), Place::Edge));
        for vy in [va, vb] {
            let w = Interval::new(w_lo(vy), w_hi(vy)).lerp(t);
            out.push((Vector2::new(vy, w), Place::Edge));
        }
    }
    for (s, t) in [(0.5, 0.5), (0.2, 0.8), (0.8, 0.2)] {
        let vy = speed.lerp(s);
        out.push((
            Vector2::new(vy, Interval::new(w_lo(vy), w_hi(vy)).lerp(t)),
            Place::Face,
        ));
    }
    out
}

/// The point and its neighbours `NEAR` away along each coordinate, both ways.
fn with_neighbours(x: [f64; 3]) -> impl Iterator<Item = [f64; 3]> {
    let mut all = vec![x];
    for i in 0..3 {
        for sign in [-1.0, 1.0] {
            let mut y = x;
            y[i] += sign * NEAR;
            all.push(y);
        }
    }
    all.into_iter()
}

/// Candidate states on and near every corner, edge and face of `D` (before the exact test).
fn domain_candidates(p: &Policy, g: f64) -> Vec<Apex> {
    let z_v = p.surface_height();
    let span = p.section().touchdown_range();
    let mut out = Vec::new();
    for (v, place) in touchdown_points(p, g) {
        // Ends of the section make corners (of the corners of S), edges and faces; inner
        // touchdown points make edges (of the corners of S) and faces (of the edges of S).
        let mut touchdowns = vec![span.lo, span.hi];
        if place != Place::Face {
            touchdowns.extend([span.lerp(0.3), span.lerp(0.7)]);
        }
        for y_td in touchdowns {
            for [y_td, vy, w] in with_neighbours([y_td, v.x, v.y]) {
                out.push(Apex::new(y_td - vy * w / g, z_v + w * w / (2.0 * g), vy));
            }
        }
    }
    out
}

/// The feasible liftoff-speed ends `s` for the goal speed `yd` (on the feasible side, to 1e-13),
/// scanning the goal box's height range.
fn speed_ends(model: &Model, p: &Policy, yd: f64, s_range: Interval) -> Vec<f64> {
    let g = model.gravity();
    let z_v = p.surface_height();
    let feasible = |s: f64| p.goal_velocity_contains(model, yd, z_v + s * s / (2.0 * g));
    const N: usize = 96;
    let grid: Vec<f64> = (0..=N).map(|i| s_range.lerp(i as f64 / N as f64)).collect();
    let mut ends = Vec::new();
    for pair in grid.windows(2) {
        let (s0, s1) = (pair[0], pair[1]);
        let (f0, f1) = (feasible(s0), feasible(s1));
        if f0 == f1 {
            continue;
        }
        // Bisection keeping `inside` feasible.
        let (mut inside, mut outside) = if f0 { (s0, s1) } else { (s1, s0) };
        while (outside - inside).abs() > 1e-13 {
            let mid = 0.5 * (inside + outside);
            if feasible(mid) {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        ends.push(inside);
    }
    // A feasible grid end is a boundary point of the scan, not necessarily of the set: kept too.
    for s in [grid[0], grid[N]] {
        if feasible(s) {
            ends.push(s);
        }
    }
    ends
}

/// Candidate goals on and near the boundary of `G_f` (before the exact test).
fn goal_candidates(model: &Model, p: &Policy) -> Vec<Apex> {
    let (Some(b), Some(liftoff)) = (p.goal_box(), p.liftoff_range()) else {
        return Vec::new();
    };
    let g = model.gravity();
    let z_v = p.surface_height();
    let s_of = |z: f64| (2.0 * g * (z - z_v).max(0.0)).sqrt();
    // A little beyond the box, which holds G_f.
    let s_range = Interval::new(0.99 * s_of(b.z.lo), 1.01 * s_of(b.z.hi) + 1e-6);
    let out_speed = p.speed_out();
    let mut speeds = vec![
        out_speed.lo,
        out_speed.lo + NEAR,
        out_speed.hi - NEAR,
        out_speed.hi,
    ];
    speeds.extend([0.2, 0.4, 0.6, 0.8].map(|t| out_speed.lerp(t)));
    let lifts = [
        liftoff.lo,
        liftoff.lo + NEAR,
        liftoff.mid(),
        liftoff.hi - NEAR,
        liftoff.hi,
    ];
    let mut out = Vec::new();
    for yd in speeds {
        for s in speed_ends(model, p, yd, s_range) {
            for s in [s - NEAR, s, s + NEAR] {
                for y_lo in lifts {
                    out.push(Apex::new(y_lo + yd * s / g, z_v + s * s / (2.0 * g), yd));
                }
            }
        }
    }
    out
}

/// Every stance shift of the policy runs into a wall (as in the interior test): only such
/// policies may have an empty `G_f`.
fn stance_blocked(model: &Model, p: &Policy) -> bool {
    let Some(liftoff) = p.liftoff_range() else {
        return true;
    };
    let mid = p.section().span().mid();
    (0..=16).all(|i| {
        !model
            .surface()
            .stretch_is_free(mid, liftoff.lerp(i as f64 / 16.0), p.surface_height())
    })
}

/// One hop from `x`: with the deadbeat control to `goal`, or (no goal) with a neutral control,
/// checking the landing only. `Err` names the violation.
fn one_hop(
    terrain: &Terrain,
    model: &Model,
    p: &Policy,
    x: Apex,
    goal: Option<Apex>,
) -> Result<(), String> {
    let params = *model.params();
    let mut computed: Option<Control> = None;
    let mut controller = FnController(|measured: &Apex| {
        let u = match goal {
            Some(goal) => p.control(model, measured, &goal)?,
            None => Control::new(1.0, 0.0, 0.0),
        };
        computed = Some(u);
        Some(Command::with_policy(u, p.id()))
    });
    let config = SimConfig {
        // Without a goal, one far away: the run must not end before the hop.
        goal: goal.unwrap_or(Apex::new(x.y + 1e3, x.z, x.yd)),
        tolerance: Tolerance {
            y: TOL,
            z: TOL,
            yd: TOL,
        },
        max_hops: 1,
        time_step: TIME_STEP,
    };
    let run = simulate(
        &params,
        terrain,
        x,
        &mut controller,
        &Disturbances::default(),
        &config,
    );
    let first = run.apexes.first().ok_or("no apex record")?;
    let u = computed.ok_or("no deadbeat control")?;
    let section = p.section();
    let z_v = p.surface_height();
    if let Some(td) = first.touchdown {
        if (td.y - z_v).abs() > TOL || !section.span().contains_with(td.x, TOL) {
            return Err(format!("touchdown at {td:?}, not on {:?}", section.span()));
        }
    } else {
        return Err(format!("no touchdown ({})", run.outcome));
    }
    let Some(goal) = goal else { return Ok(()) };
    if !p.controls().contains_with(&u, TOL) {
        return Err(format!("control {u:?} outside U {:?}", p.controls()));
    }
    if let Outcome::Crashed { point, cause } = run.outcome {
        return Err(format!("crashed at {point:?}: {cause}"));
    }
    let next = run
        .apexes
        .get(1)
        .ok_or_else(|| format!("no next apex ({})", run.outcome))?;
    let error = next.state.max_abs_diff(&goal);
    if error > TOL || run.outcome != Outcome::ReachedGoal {
        return Err(format!(
            "next apex {:?} misses the goal by {error:e} ({})",
            next.state, run.outcome
        ));
    }
    Ok(())
}

/// Counts of one policy.
#[derive(Debug, Default, Clone)]
struct Tally {
    states: usize,
    goals: usize,
    simulated: usize,
    violations: usize,
    /// Accepted states with the touchdown within [`EDGE_CLEARANCE`] of an edge (must be none).
    at_edge: usize,
    /// Accepted states with the touchdown within `2 NEAR` of an edge (the new boundary is hit).
    near_edge: usize,
    corner_states: usize,
    examples: Vec<String>,
    /// `G_f` empty (no boundary goal accepted): only the landing is checked.
    no_goal: bool,
    /// `D` empty (no boundary state accepted).
    no_state: bool,
}

fn check_policy(terrain: &Terrain, model: &Model, p: &Policy) -> Tally {
    let g = model.gravity();
    let mut tally = Tally::default();
    let states: Vec<Apex> = domain_candidates(p, g)
        .into_iter()
        .filter(|x| p.domain_contains(model, x))
        .collect();
    let goals: Vec<Apex> = goal_candidates(model, p)
        .into_iter()
        .filter(|x| p.goal_contains(model, x))
        .collect();
    tally.states = states.len();
    for x in &states {
        let distance = edge_distance(model, p, x);
        if distance < EDGE_CLEARANCE {
            tally.at_edge += 1;
            if tally.examples.len() < 3 {
                tally.examples.push(format!(
                    "{}: state {x:?} touches down {distance:e} m from an edge",
                    p.name()
                ));
            }
        } else if distance <= 2.0 * NEAR {
            tally.near_edge += 1;
        }
    }
    tally.goals = goals.len();
    tally.no_goal = goals.is_empty();
    tally.no_state = states.is_empty();
    // Corner states: the unperturbed candidates at a section end and a vertex of S.
    tally.corner_states = touchdown_points(p, g)
        .iter()
        .filter(|(_, place)| *place == Place::Corner)
        .count()
        * 2;
    let record = |tally: &mut Tally, x: Apex, goal: Option<Apex>| {
        tally.simulated += 1;
        if let Err(why) = one_hop(terrain, model, p, x, goal) {
            tally.violations += 1;
            if tally.examples.len() < 3 {
                tally
                    .examples
                    .push(format!("{}: from {x:?} to {goal:?}: {why}", p.name()));
            }
        }
    };
    if goals.is_empty() {
        for &x in &states {
            record(&mut tally, x, None);
        }
        return tally;
    }
    // Every state to a goal, every goal from a state: the longer list cycles the shorter.
    for n in 0..states.len().max(goals.len()) {
        if let Some(&x) = states.get(n % states.len().max(1)) {
            record(&mut tally, x, Some(goals[n % goals.len()]));
        }
    }
    tally
}

#[test]
fn boundaries_of_every_fig7_policy_are_sound() {
    let started = Instant::now();
    let terrain = hop_fixtures::paper_terrain();
    let model = Model::new(hop_dynamics::Params::default(), &terrain);
    let generated: Generated = generate(&model, &GenerationParams::default()).unwrap();
    let policies = &generated.policies;
    // Every policy of the map: a policy per section, kind and energy level, the sections
    // `ceil(L / l_g)` per ground piece (holes get none; none skipped on fig7).
    let params = GenerationParams::default();
    let sections: usize = model
        .ground()
        .pieces()
        .iter()
        .filter(|piece| piece.surface == Surface::Ground)
        .map(|piece| params.section_count(piece.end - piece.start))
        .sum();
    let expected = sections * Kind::ALL.len() * params.energy_levels.len();
    assert!(generated.skipped.is_empty(), "{:?}", generated.skipped);
    assert_eq!(policies.len(), expected, "policies of fig7");
    let tallies: Vec<(usize, Tally)> =
        on_two_workers(policies, |p| check_policy(&terrain, &model, p));
    let sum = |f: fn(&Tally) -> usize| tallies.iter().map(|(_, t)| f(t)).sum::<usize>();
    let (states, goals, simulated, violations, at_edge, near_edge) = (
        sum(|t| t.states),
        sum(|t| t.goals),
        sum(|t| t.simulated),
        sum(|t| t.violations),
        sum(|t| t.at_edge),
        sum(|t| t.near_edge),
    );
    let without_goal: Vec<usize> = tallies
        .iter()
        .filter(|(_, t)| t.no_goal)
        .map(|(i, _)| *i)
        .collect();
    let without_state = tallies.iter().filter(|(_, t)| t.no_state).count();
    let examples: Vec<&String> = tallies
        .iter()
        .flat_map(|(_, t)| &t.examples)
        .take(10)
        .collect();
    println!(
        "boundary soundness on fig7: {} policies, {states} boundary states of D and {goals} \
         boundary goals of G_f accepted by the exact tests, {simulated} one-hop simulations, \
         {violations} violations; {near_edge} accepted states touch down within {:e} m of a \
         step, hole edge or map end (on and next to the margin {EDGE_MARGIN:e} m), {at_edge} \
         closer than {EDGE_CLEARANCE:e} m; {} policies with an empty G_f (landing checked only), \
         {without_state} with an empty D; {:.1} s",
        tallies.len(),
        2.0 * NEAR,
        without_goal.len(),
        started.elapsed().as_secs_f64()
    );
    assert_eq!(tallies.len(), policies.len(), "every policy covered");
    assert_eq!(violations, 0, "violations, first ones: {examples:#?}");
    assert_eq!(
        at_edge, 0,
        "touchdowns on an edge, first ones: {examples:#?}"
    );
    assert!(near_edge > 0, "the margin's boundary is sampled");
    assert_eq!(without_state, 0, "every domain has boundary states");
    for (i, t) in &tallies {
        assert!(
            t.corner_states >= 8,
            "{}: corners of D",
            policies[*i].name()
        );
        // Every state of the domain is simulated at least once.
        assert!(t.simulated >= t.states, "{}", policies[*i].name());
    }
    // An empty G_f only where every stance shift runs into a wall.
    for &i in &without_goal {
        assert!(
            stance_blocked(&model, &policies[i]),
            "{}: no boundary goal, but its stance shifts are free",
            policies[i].name()
        );
    }
    assert!(states >= 100 * policies.len(), "too few states: {states}");
}

/// Boundary points found by bisection per policy and set (`D`, `G_f`).
const BISECTED_PER_POLICY: usize = 20;

/// The last point that `holds` between `inside` (held) and `outside` (not held), by bisection
/// of the segment to the last bit: a point of the set's boundary, of whichever condition the
/// segment leaves it by.
fn onto_boundary(inside: Apex, outside: Apex, holds: &dyn Fn(&Apex) -> bool) -> Apex {
    let (mut held, mut not_held) = (inside, outside);
    for _ in 0..200 {
        let mid = Apex::new(
            0.5 * (held.y + not_held.y),
            0.5 * (held.z + not_held.z),
            0.5 * (held.yd + not_held.yd),
        );
        if mid == held || mid == not_held {
            break;
        }
        if holds(&mid) {
            held = mid;
        } else {
            not_held = mid;
        }
    }
    held
}

/// A point of `b` grown by 5 % of its width on each side, uniform.
fn around(b: &hop_regions::Aabb, rng: &mut impl rand::Rng) -> Apex {
    let mut pick = |i: Interval| {
        let w = i.width().max(1e-6);
        i.lo - 0.05 * w + rng.random::<f64>() * 1.1 * w
    };
    Apex::new(pick(b.y), pick(b.z), pick(b.yd))
}

/// Where the first test's closed-form states cannot go: the boundaries that the terrain makes.
/// From states and goals bisected onto the boundaries of `D` and `G_f` (between a sampled
/// interior point and a point of the box around the set outside it), one hop is simulated from a
/// boundary state to an interior goal, from an interior state to a boundary goal and between two
/// boundary points. Found: descents and ascents grazing the top corner of a higher piece, exact
/// free space, that the simulator's round-off passed below the corner (hitting the face, or
/// landing on the higher piece instead of the section): 2.6-4 % of such points on the paper's
/// maps before the free-space tests kept `CORNER_MARGIN` above the pieces they cross.
#[test]
fn bisected_boundaries_of_every_fig7_policy_are_sound() {
    use rand::SeedableRng;
    let started = Instant::now();
    let terrain = hop_fixtures::paper_terrain();
    let model = Model::new(hop_dynamics::Params::default(), &terrain);
    let generated: Generated = generate(&model, &GenerationParams::default()).unwrap();
    let policies = &generated.policies;
    let check = |p: &Policy| -> (usize, Vec<String>) {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0xB15E_C7ED ^ p.id() as u64);
        let (Some(domain_box), Some(goal_box)) = (p.domain_box(), p.goal_box()) else {
            return (0, Vec::new());
        };
        let in_domain = |x: &Apex| p.domain_contains(&model, x);
        let in_goal = |x: &Apex| p.goal_contains(&model, x);
        let outside = |b: &hop_regions::Aabb, holds: &dyn Fn(&Apex) -> bool, rng: &mut _| loop {
            let x = around(b, rng);
            if !holds(&x) {
                break x;
            }
        };
        let mut hops = 0;
        let mut violations = Vec::new();
        for _ in 0..BISECTED_PER_POLICY {
            let (Some(state), Some(goal)) = (
                p.sample_domain(&model, &mut rng, 1_000_000),
                p.sample_goal(&model, &mut rng, 200_000),
            ) else {
                break;
            };
            let edge_state = onto_boundary(
                state,
                outside(&domain_box, &in_domain, &mut rng),
                &in_domain,
            );
            let edge_goal = onto_boundary(goal, outside(&goal_box, &in_goal, &mut rng), &in_goal);
            for (x, g) in [
                (edge_state, goal),
                (state, edge_goal),
                (edge_state, edge_goal),
            ] {
                hops += 1;
                if let Err(why) = one_hop(&terrain, &model, p, x, Some(g)) {
                    violations.push(format!("{}: from {x:?} to {g:?}: {why}", p.name()));
                }
            }
        }
        (hops, violations)
    };
    let results: Vec<(usize, Vec<String>)> = on_two_workers(policies, |p| check(p))
        .into_iter()
        .map(|(_, r)| r)
        .collect();
    let hops: usize = results.iter().map(|(n, _)| n).sum();
    let violations: Vec<&String> = results.iter().flat_map(|(_, v)| v).collect();
    println!(
        "bisected boundaries on fig7: {} policies, {hops} one-hop simulations from and to \
         boundary points, {} violations; {:.1} s",
        policies.len(),
        violations.len(),
        started.elapsed().as_secs_f64()
    );
    assert!(hops >= 40 * policies.len(), "too few hops: {hops}");
    assert!(
        violations.is_empty(),
        "{} violations, first ones: {:#?}",
        violations.len(),
        &violations[..violations.len().min(8)]
    );
}
