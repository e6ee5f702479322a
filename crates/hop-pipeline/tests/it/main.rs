//! End-to-end tests over the repository's scenarios.

use std::path::Path;

use hop_graph::GraphOptions;
use hop_pipeline::{Prepared, Runs, prepare, selected_names};
use hop_sim::Outcome;

fn run_file(path: &Path) -> (Prepared, Runs) {
    let text = std::fs::read_to_string(path).unwrap();
    let scenario = hop_scenario::load(&path.display().to_string(), &text).unwrap();
    let mut prepared = prepare(scenario, &GraphOptions::default(), &|| {}).unwrap();
    let runs = prepared.simulate();
    (prepared, runs)
}

fn scenario(name: &str) -> (Prepared, Runs) {
    run_file(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenarios")
            .join(format!("{name}.ron")),
    )
}

/// The regression summary of a scenario: selected policies of the reactive run, both outcomes.
fn summary(p: &Prepared, runs: &Runs) -> String {
    let mut out = String::new();
    for (label, run) in [("reactive", &runs.reactive), ("open_loop", &runs.open_loop)] {
        let end = run.final_apex().map(|a| a.state).unwrap_or_default();
        out += &format!(
            "{label}: {} after {} hops, last apex ({:.2}, {:.2}, {:.2})\n",
            run.outcome.name(),
            run.hops(),
            end.y,
            end.z,
            end.yd
        );
    }
    out += &format!(
        "reactive policies: {}\n",
        selected_names(&p.generated, &runs.reactive).join(" ")
    );
    out
}

#[test]
fn scenario_snapshots() {
    insta::glob!("../../../../scenarios", "*.ron", |path| {
        let (p, runs) = run_file(path);
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        insta::with_settings!({ snapshot_suffix => name, prepend_module_to_snapshot => false }, {
            insta::assert_snapshot!("policy_sequence", summary(&p, &runs));
        });
    });
}

#[test]
fn fig7_follows_the_plan_exactly() {
    let (p, runs) = scenario("fig7");
    assert_eq!(runs.reactive.outcome, Outcome::ReachedGoal);
    let apexes = &runs.reactive.apexes;
    let mut last_priority = f64::INFINITY;
    for pair in apexes.windows(2) {
        let command = pair[0]
            .command
            .expect("every apex but the last has a command");
        let id = command
            .policy
            .expect("the reactive controller names its policy");
        let instance = p
            .plan
            .instance(id)
            .expect("selected policies are instantiated");
        let error = pair[1].state.max_abs_diff(&instance.goal);
        assert!(
            error < 1e-6,
            "apex after {} misses its goal point by {error}",
            p.generated.policies[id].name()
        );
        assert!(
            instance.priority < last_priority,
            "priority did not fall at {}",
            p.generated.policies[id].name()
        );
        last_priority = instance.priority;
    }
    assert_eq!(last_priority, 0.0, "the last instance is a goal policy");
}

#[test]
fn disturbed_scenarios_crash_open_loop_but_not_reactive() {
    for name in ["fig8", "fig9"] {
        let (_, runs) = scenario(name);
        assert_eq!(runs.ideal.outcome, Outcome::ReachedGoal, "{name}: ideal");
        assert_eq!(
            runs.reactive.outcome,
            Outcome::ReachedGoal,
            "{name}: reactive"
        );
        assert!(
            matches!(runs.open_loop.outcome, Outcome::Crashed { .. }),
            "{name}: open loop {}",
            runs.open_loop.outcome
        );
    }
}

#[test]
fn the_fixture_terrain_is_the_fig7_scenario() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig7.ron");
    let scenario = hop_scenario::load("fig7.ron", &std::fs::read_to_string(path).unwrap()).unwrap();
    assert_eq!(scenario.actual, hop_fixtures::paper_terrain());
    assert_eq!(scenario.start, hop_fixtures::PAPER_START);
    assert_eq!(scenario.goal, hop_fixtures::PAPER_GOAL);
}

#[test]
fn robust_scenario_reactive_survives_every_seed_open_loop_none() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/robust.ron");
    let scenario =
        hop_scenario::load("robust.ron", &std::fs::read_to_string(path).unwrap()).unwrap();
    let prepared = prepare(scenario, &GraphOptions::default(), &|| {}).unwrap();
    let runs = prepared.study(1, 40);
    for r in &runs {
        assert_eq!(
            r.reactive.outcome,
            Outcome::ReachedGoal,
            "seed {}: reactive {}",
            r.seed,
            r.reactive.outcome
        );
        assert!(
            !r.open_loop.outcome.is_success(),
            "seed {}: open loop reached the goal",
            r.seed
        );
    }
    // The seeds really differ.
    assert_ne!(
        runs[0].reactive.apexes[1].state,
        runs[1].reactive.apexes[1].state
    );
}

/// The smallest clearance (m) between the terrain and the flights the plan makes along the ideal
/// run: from each selected policy to its instance's goal (ascent) and onto the prepared policy
/// (descent).
fn plan_clearance(p: &Prepared, run: &hop_sim::Run) -> f64 {
    let policies = &p.generated.policies;
    let mut least = f64::INFINITY;
    for id in run
        .apexes
        .iter()
        .filter_map(|a| a.command.and_then(|c| c.policy))
    {
        let instance = p.plan.instance(id).unwrap();
        let ascent = policies[id].ascent_clearance(&p.model, &instance.goal);
        let descent = instance.prepares.map_or(f64::INFINITY, |next| {
            policies[next].descent_clearance(&p.model, &instance.goal)
        });
        least = least.min(ascent).min(descent);
    }
    least
}

/// The plan's flights keep at least 5 cm from every corner and face (fig8's plan used to pass the
/// top corner of the step at y = 8.5 by millimetres, so a 0.05 N wind put the body into its face).
#[test]
fn planned_flights_keep_clear_of_corners() {
    let (p, runs) = scenario("fig8");
    let clearance = plan_clearance(&p, &runs.ideal);
    assert!(clearance >= 0.05, "planned clearance {clearance} m");
}
