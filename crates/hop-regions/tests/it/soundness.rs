//! Soundness of `D` and `G_f` by simulation: from every sampled state of `D`, one hop of the real
//! simulator (`hop-sim`, numerical flight and event detection on the actual terrain) with the
//! policy's deadbeat control to a goal sampled in `G_f` lands on the policy's section, uses a
//! control in `U` and reaches exactly that goal.

use std::time::Instant;

use crate::common::*;
use hop_dynamics::{Apex, Control};
use hop_regions::{Model, Policy};
use hop_sim::{Command, Disturbances, FnController, Outcome, SimConfig, Tolerance, simulate};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// States of `D` simulated per policy.
const STATES_PER_POLICY: usize = 10_000;
/// Goals of `G_f` drawn per policy (the states cycle through them).
const GOALS_PER_POLICY: usize = 256;
/// Tolerance of every check.
const TOL: f64 = 1e-9;
/// RK4 is exact for the parabolic flight: a large step only costs round-off.
const TIME_STEP: f64 = 2e-2;

/// Totals of one policy's simulations.
#[derive(Debug, Default, Clone)]
struct Tally {
    simulated: usize,
    violations: usize,
    /// The first few violations, for the failure message.
    examples: Vec<String>,
    /// The largest distance of a next apex from its goal.
    worst_goal_error: f64,
    /// The policy's name when no goal could be drawn from its `G_f`.
    skipped: Option<String>,
}

/// What a policy's check needs: the case it belongs to, its model and the policy.
struct Job<'a> {
    case: &'static str,
    terrain: &'a hop_terrain::Terrain,
    model: &'a Model,
    policy: &'a Policy,
    seed: u64,
}

/// Left ends of the sections next to the chosen ones of the wall cases, one section away from the
/// wall: their descents and ascents pass close to it.
fn near_wall_starts(case: &str) -> Vec<f64> {
    match case {
        "step_up_down" => vec![1.5, 3.25],
        "tall_wall" => vec![1.5, 2.75],
        _ => Vec::new(),
    }
}

/// Every stance shift of the policy runs into a wall: from the middle of the section to any
/// allowed liftoff point the stretch at `z_v` is blocked (or no liftoff point is allowed). Only
/// such policies may have an empty `G_f`.
fn stance_blocked(job: &Job<'_>) -> bool {
    let p = job.policy;
    let Some(liftoff) = p.liftoff_range() else {
        return true;
    };
    let mid = p.section().span().mid();
    (0..=16).all(|i| {
        !job.model
            .surface()
            .stretch_is_free(mid, liftoff.lerp(i as f64 / 16.0), p.surface_height())
    })
}

/// Simulates one hop from `x` to `goal` with the policy's deadbeat control; `Err` names the
/// violation.
fn one_hop(job: &Job<'_>, x: Apex, goal: Apex) -> Result<f64, String> {
    let (model, p) = (job.model, job.policy);
    let params = *model.params();
    let mut computed: Option<Control> = None;
    let mut controller = FnController(|measured: &Apex| {
        let u = p.control(model, measured, &goal)?;
        computed = Some(u);
        Some(Command::with_policy(u, p.id()))
    });
    let config = SimConfig {
        goal,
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
        job.terrain,
        x,
        &mut controller,
        &Disturbances::default(),
        &config,
    );
    let u = computed.ok_or("no deadbeat control")?;
    if !p.controls().contains_with(&u, TOL) {
        return Err(format!("control {u:?} outside U {:?}", p.controls()));
    }
    if let Outcome::Crashed { point, cause } = run.outcome {
        return Err(format!("crashed at {point:?}: {cause}"));
    }
    let first = run.apexes.first().ok_or("no apex record")?;
    let td = first
        .touchdown
        .ok_or_else(|| format!("no touchdown ({})", run.outcome))?;
    let section = p.section();
    let z_v = section.height + params.leg_length();
    if (td.y - z_v).abs() > TOL || !section.span().contains_with(td.x, TOL) {
        return Err(format!(
            "touchdown at {td:?}, not on [{}, {}] at z_v = {z_v}",
            section.start, section.end
        ));
    }
    if first.applied != Some(u) {
        return Err(format!(
            "applied {:?} differs from the deadbeat control {u:?}",
            first.applied
        ));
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
    Ok(error)
}

/// All simulations of one policy.
fn check_policy(job: &Job<'_>) -> Tally {
    let mut rng = ChaCha8Rng::seed_from_u64(job.seed);
    let p = job.policy;
    // Rejection sampling in the goal box; a policy whose first draw fails has an empty (or
    // vanishingly small) G_f and is reported, not simulated.
    let mut goals = Vec::with_capacity(GOALS_PER_POLICY);
    while goals.len() < GOALS_PER_POLICY {
        match p.sample_goal(job.model, &mut rng, 200_000) {
            Some(goal) => goals.push(goal),
            None => break,
        }
    }
    let mut tally = Tally::default();
    if goals.is_empty() {
        tally.skipped = Some(format!("{}:{}", job.case, p.name()));
        return tally;
    }
    for n in 0..STATES_PER_POLICY {
        let x = p
            .sample_domain(job.model, &mut rng, 1_000_000)
            .unwrap_or_else(|| panic!("{} {}: no state sampled in D", job.case, p.name()));
        let goal = goals[n % goals.len()];
        tally.simulated += 1;
        match one_hop(job, x, goal) {
            Ok(error) => tally.worst_goal_error = tally.worst_goal_error.max(error),
            Err(why) => {
                tally.violations += 1;
                if tally.examples.len() < 3 {
                    tally.examples.push(format!(
                        "{} {}: from {x:?} to {goal:?}: {why}",
                        job.case,
                        p.name()
                    ));
                }
            }
        }
    }
    tally
}

#[test]
fn one_hop_from_the_domain_reaches_every_feasible_goal() {
    let started = Instant::now();
    let cases = cases();
    let models: Vec<Model> = cases.iter().map(|c| model(&c.terrain)).collect();
    let generated: Vec<_> = models.iter().map(generated).collect();
    let mut jobs = Vec::new();
    for (c, case) in cases.iter().enumerate() {
        // The chosen sections, then the sections one further from the walls.
        let mut policies = chosen(case, &generated[c]);
        let extra = near_wall_starts(case.name);
        policies.extend(
            generated[c]
                .policies
                .iter()
                .filter(|p| extra.iter().any(|s| (p.section().start - s).abs() < 1e-9)),
        );
        for p in policies {
            // Every kind and energy level of the chosen sections is there.
            jobs.push(Job {
                case: case.name,
                terrain: &case.terrain,
                model: &models[c],
                policy: p,
                seed: 1000 + jobs.len() as u64,
            });
        }
    }
    for case in &cases {
        let count = jobs.iter().filter(|j| j.case == case.name).count();
        let sections = case.section_starts.len() + near_wall_starts(case.name).len();
        assert_eq!(
            count,
            6 * hop_regions::GenerationParams::default().energy_levels.len() * sections,
            "{}: policies of the chosen sections",
            case.name
        );
    }
    let tallies: Vec<(usize, Tally)> = on_two_workers(&jobs, check_policy);
    let simulated: usize = tallies.iter().map(|(_, t)| t.simulated).sum();
    let violations: usize = tallies.iter().map(|(_, t)| t.violations).sum();
    let worst = tallies
        .iter()
        .map(|(_, t)| t.worst_goal_error)
        .fold(0.0, f64::max);
    let skipped: Vec<&String> = tallies
        .iter()
        .filter_map(|(_, t)| t.skipped.as_ref())
        .collect();
    let examples: Vec<&String> = tallies
        .iter()
        .flat_map(|(_, t)| &t.examples)
        .take(10)
        .collect();
    println!(
        "soundness by simulation: {simulated} states simulated over {} policies ({STATES_PER_POLICY} each), \
         {violations} violations, worst next-apex error {worst:e}, {:.1} s; \
         {} policies without a sampled goal: {skipped:?}",
        jobs.len() - skipped.len(),
        started.elapsed().as_secs_f64(),
        skipped.len()
    );
    assert_eq!(simulated, (jobs.len() - skipped.len()) * STATES_PER_POLICY);
    assert_eq!(violations, 0, "violations, first ones: {examples:#?}");
    // Only policies whose every stance shift runs into a wall may come without goals.
    for (i, t) in &tallies {
        if let Some(name) = &t.skipped {
            assert!(
                stance_blocked(&jobs[*i]),
                "{name}: G_f is empty, but its stance shifts are free"
            );
        }
    }
    assert!(
        simulated >= 200 * STATES_PER_POLICY,
        "too few policies simulated: {simulated}"
    );
}
