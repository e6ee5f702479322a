//! `check` and `run` agree: what `hop_scenario::load` accepts, the pipeline prepares and
//! simulates to an outcome; and each cause of a pipeline error is printed once.

use hop_dynamics::Apex;
use hop_graph::GraphOptions;
use hop_pipeline::{Error, prepare};
use hop_sim::Outcome;
use proptest::prelude::*;

/// A random small terrain: 2 to 4 pieces of 0.75 to 1.5 m, ground first and last, holes
/// (without floor) between; heights within +-0.3 m.
fn terrain() -> impl Strategy<Value = Vec<(bool, f64, f64)>> {
    prop::collection::vec((any::<bool>(), 0.75f64..1.5, -0.3f64..0.3), 2..=4).prop_map(|mut v| {
        v[0].0 = true;
        let last = v.len() - 1;
        v[last].0 = true;
        v
    })
}

/// The scenario's RON text.
fn scenario_text(pieces: &[(bool, f64, f64)], start: (f64, f64), goal: (f64, f64, f64)) -> String {
    let mut at = 0.0;
    let mut terrain = String::new();
    let mut heights = Vec::new();
    for &(ground, length, height) in pieces {
        let end = at + length;
        if ground {
            terrain += &format!("Ground(start: {at:?}, end: {end:?}, height: {height:?}), ");
        } else {
            terrain += &format!("Hole(start: {at:?}, end: {end:?}), ");
        }
        heights.push((at, end, height));
        at = end;
    }
    let (first, last) = (heights[0], heights[heights.len() - 1]);
    let start_y = first.0 + start.0 * (first.1 - first.0);
    let start_z = first.2 + 0.4 + start.1;
    let goal_y = last.0 + goal.0 * (last.1 - last.0);
    let goal_z = last.2 + 0.4 + goal.1;
    format!(
        "Scenario(name: \"random\", model: (mass: 1.0, gravity: 9.81, leg_length: 0.4), \
         terrain: [{terrain}], policies: (section_length: 0.25), \
         start: (y: {start_y:?}, z: {start_z:?}, yd: 0.0), \
         goal: (y: {goal_y:?}, z: {goal_z:?}, yd: {:?}), max_hops: 30, time_step: 0.002)",
        goal.2
    )
}

/// Any scenario `check` accepts runs to an outcome: prepare succeeds and no run is
/// `Outcome::Invalid` (what a library refused). A proptest over random small terrains, starts
/// and goals (moving and stopping); at least a third of the cases must be accepted, so that the
/// property is not vacuous.
#[test]
fn what_check_accepts_runs_to_an_outcome() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    const CASES: u32 = 16;
    let accepted = AtomicUsize::new(0);
    let config = ProptestConfig {
        cases: CASES,
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    let mut runner = proptest::test_runner::TestRunner::new(config);
    let strategy = (
        terrain(),
        (0.1f64..0.9, 0.3f64..1.0),
        (
            0.05f64..0.95,
            0.25f64..1.2,
            prop_oneof![Just(0.0), -2.4f64..2.4],
        ),
    );
    let result = runner.run(&strategy, |(pieces, start, goal)| {
        let text = scenario_text(&pieces, start, goal);
        let Ok(scenario) = hop_scenario::load("random.ron", &text) else {
            return Ok(());
        };
        accepted.fetch_add(1, Ordering::Relaxed);
        let prepared = prepare(scenario, &GraphOptions::default(), &|| {});
        prop_assert!(prepared.is_ok(), "{:?}\n{}", prepared.err(), text);
        let mut prepared = prepared.unwrap();
        let runs = prepared.simulate();
        for run in [&runs.ideal, &runs.reactive, &runs.open_loop] {
            prop_assert!(
                !matches!(run.outcome, Outcome::Invalid(_)),
                "{}\n{}",
                run.outcome,
                text
            );
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let accepted = accepted.into_inner();
    println!("check accepted {accepted} of {CASES} random scenarios; every one ran to an outcome");
    assert!(
        accepted * 3 >= CASES as usize,
        "only {accepted} of {CASES} accepted"
    );
}

/// The text `anyhow`'s `{:#}` prints: the error, then each source.
fn chain(e: &dyn std::error::Error) -> String {
    let mut out = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        out += &format!(": {s}");
        source = s.source();
    }
    out
}

#[test]
fn each_cause_of_a_pipeline_error_is_printed_once() {
    let e = Error::from(hop_planner::Error::GoalNotFeasible {
        goal: Apex::new(1.0, 0.7, -5e-324),
    });
    let text = chain(&e);
    assert_eq!(text.matches("no feasible goal set").count(), 1, "{text}");
    assert!(
        text.starts_with("planning: no policy can reach the goal"),
        "{text}"
    );
    // Numbers in a few digits, not hundreds.
    assert!(text.contains("yd = -5e-324"), "{text}");
    let e = Error::from(hop_regions::Error::TooManyPolicies {
        estimate: 2e6,
        limit: 1_000_000,
    });
    assert_eq!(chain(&e).matches("more than the limit").count(), 1);
}
