//! Integration tests of the executive: the indexed selection against a plain scan and the exact
//! domain tests, the decision against the policy's deadbeat control and the model, and an ideal
//! end-to-end run on the e2e terrain.

mod common;
mod slip;

use common::*;
use hop_dynamics::{Apex, return_map};
use hop_executive::{DomainIndex, Executive};
use hop_sim::{Disturbances, SimConfig, simulate};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Random states: `uniform` over a box covering the map (`y` over the map's extent +- 1 m, `z` from
/// the ground up 3.5 m, `yd` in `[-3, 3]`), then `in_domains` sampled from the domains of random
/// instantiated policies.
fn states(w: &World, uniform: usize, in_domains: usize, seed: u64) -> Vec<Apex> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (lo, hi) = w.terrain.extent();
    let mut out = Vec::with_capacity(uniform + in_domains);
    for _ in 0..uniform {
        let y = rng.random_range(lo - 1.0..hi + 1.0);
        let ground = w.terrain.height_at(y);
        out.push(Apex::new(
            y,
            ground + rng.random_range(0.0..3.5),
            rng.random_range(-3.0..3.0),
        ));
    }
    let order = w.plan.order();
    while out.len() < uniform + in_domains {
        let p = &w.policies[order[rng.random_range(0..order.len())]];
        if let Some(x) = p.sample_domain(&w.model, &mut rng, 100_000) {
            out.push(x);
        }
    }
    out
}

#[test]
fn indexed_selection_equals_the_scan_and_the_exact_tests() {
    let w = e2e();
    let exec = Executive::new(&w.model, &w.policies, &w.plan);
    let xs = states(w, 60_000, 60_000, 1);
    // Position of every policy in the order (usize::MAX: not instantiated).
    let mut rank = vec![usize::MAX; w.policies.len()];
    for (r, &id) in w.plan.order().iter().enumerate() {
        rank[id] = r;
    }
    let mut hits = 0;
    for x in &xs {
        let chosen = exec.select(x);
        assert_eq!(chosen, exec.select_by_scan(x), "at {x:?}");
        // Independently of boxes and index: the first instance of the order whose domain holds x.
        let first = w
            .plan
            .order()
            .iter()
            .copied()
            .find(|&id| w.policies[id].domain_contains(&w.model, x));
        assert_eq!(chosen, first, "at {x:?}");
        if let Some(id) = chosen {
            hits += 1;
            assert!(w.policies[id].domain_contains(&w.model, x));
            assert!(rank[id] != usize::MAX, "selected a policy outside the plan");
        }
    }
    println!("{} states, {hits} in some instantiated domain", xs.len());
    assert!(hits > xs.len() / 2, "too few states hit a domain: {hits}");
    assert!(
        hits < xs.len(),
        "every state hit: the uniform states are too easy"
    );
}

#[test]
fn index_bins_hold_their_candidates_in_priority_order() {
    let w = e2e();
    let index = DomainIndex::new(&w.policies, &w.plan, 0.25);
    assert!(!index.is_empty());
    let mut rank = vec![usize::MAX; w.policies.len()];
    for (r, &id) in w.plan.order().iter().enumerate() {
        rank[id] = r;
    }
    let (lo, hi) = w.terrain.extent();
    let steps = 20_000;
    for i in 0..=steps {
        let y = lo - 2.0 + (hi - lo + 4.0) * i as f64 / steps as f64;
        let c = index.candidates(y);
        assert!(
            c.windows(2).all(|p| rank[p[0]] < rank[p[1]]),
            "bin at {y} not in priority order"
        );
        // Every instance whose domain box spans y is a candidate there.
        for &id in w.plan.order() {
            if w.policies[id].domain_box().is_some_and(|b| b.y.contains(y)) {
                assert!(
                    c.contains(&id),
                    "{} missing from the bin at {y}",
                    w.policies[id].name()
                );
            }
        }
    }
    assert!(index.candidates(f64::NAN).is_empty());
}

#[test]
fn decisions_are_the_deadbeat_controls_to_the_instance_goals() {
    let w = e2e();
    let exec = Executive::new(&w.model, &w.policies, &w.plan);
    let params = w.model.params();
    let xs = states(w, 20_000, 40_000, 2);
    let mut decided = 0;
    let mut worst: f64 = 0.0;
    for x in &xs {
        let Some(d) = exec.decide_at(x) else {
            assert_eq!(
                exec.select(x),
                None,
                "a selected policy without a decision at {x:?}"
            );
            continue;
        };
        decided += 1;
        let p = &w.policies[d.policy];
        let inst = w.plan.instance(d.policy).unwrap();
        assert_eq!(Some(d.policy), exec.select(x));
        assert_eq!((d.goal, d.priority), (inst.goal, inst.priority));
        let u = p.control(&w.model, x, &inst.goal).unwrap();
        assert_eq!(
            d.control,
            u,
            "{}: decision control is not the policy's deadbeat control",
            p.name()
        );
        assert!(
            p.controls().contains_with(&u, 1e-9),
            "{}: control {u:?} outside U at {x:?}",
            p.name()
        );
        let next = return_map(params, x, &u, p.surface_height()).unwrap();
        let error = next.max_abs_diff(&inst.goal);
        worst = worst.max(error);
        assert!(
            error <= 1e-9,
            "{}: next apex {next:?} misses the goal {:?}",
            p.name(),
            inst.goal
        );
    }
    println!(
        "{decided} decisions of {} states, worst model error {worst:e}",
        xs.len()
    );
    assert!(decided > xs.len() / 2);
}

#[test]
fn ideal_run_reaches_the_goal_along_the_plan() {
    let w = e2e();
    let params = *w.model.params();
    let mut exec = Executive::new(&w.model, &w.policies, &w.plan);
    let config = SimConfig {
        goal: PAPER_GOAL,
        max_hops: 60,
        ..Default::default()
    };
    let run = simulate(
        &params,
        &w.terrain,
        PAPER_START,
        &mut exec,
        &Disturbances::default(),
        &config,
    );
    assert!(
        run.outcome.is_success(),
        "{} after {} hops",
        run.outcome,
        run.hops()
    );
    let decisions = exec.decisions();
    let commanded: Vec<_> = run.apexes.iter().filter_map(|r| r.command).collect();
    assert_eq!(decisions.len(), commanded.len());
    let mut names = Vec::new();
    let mut last_priority = f64::INFINITY;
    for (n, record) in run.apexes.iter().enumerate() {
        let Some(command) = record.command else {
            assert_eq!(
                n + 1,
                run.apexes.len(),
                "only the final apex has no command"
            );
            continue;
        };
        let d = decisions[n].expect("a decision at every commanded apex");
        assert_eq!(
            (Some(d.policy), d.control),
            (command.policy, command.control)
        );
        let p = &w.policies[d.policy];
        names.push(p.name().to_string());
        assert!(
            d.priority < last_priority,
            "priority {} after {last_priority}",
            d.priority
        );
        last_priority = d.priority;
        let td = record.touchdown.unwrap();
        assert!(
            p.section().span().contains_with(td.x, 1e-9),
            "{}: touched down at {td:?}",
            p.name()
        );
        let next = run.apexes[n + 1].state;
        let error = next.max_abs_diff(&d.goal);
        assert!(
            error <= 1e-6,
            "hop {n} under {}: apex {next:?} misses the goal point {:?} by {error:e}",
            p.name(),
            d.goal
        );
    }
    assert_eq!(last_priority, 0.0, "the last step is not a goal policy");
    let last = run.final_apex().unwrap().state;
    assert!(
        last.max_abs_diff(&PAPER_GOAL) <= 1e-6,
        "final apex {last:?}"
    );
    println!("ideal run: {} hops: {}", run.hops(), names.join(" "));
}
