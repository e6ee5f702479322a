//! End-to-end tests over the repository's scenarios.

mod banded;
mod gate;
mod recovery;
mod robust;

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
    if let Some(m) = &runs.mapping {
        let end = m.run.final_apex().map(|a| a.state).unwrap_or_default();
        let changed: Vec<String> = m
            .log
            .iter()
            .filter(|h| h.map_changes > 0)
            .map(|h| format!("{}:{}", h.hop, h.repair.regenerated))
            .collect();
        out += &format!(
            "mapping: {} after {} hops, last apex ({:.2}, {:.2}, {:.2})\nmap changes at hops (hop:regenerated): {}\n",
            m.run.outcome.name(),
            m.run.hops(),
            end.y,
            end.z,
            end.yd,
            changed.join(" ")
        );
    }
    out
}

/// Mapping scenarios that do not reach the goal today, with the reason (docs/mapping.md).
const KNOWN_MAPPING_FAILURES: &[(&str, &str)] = &[(
    "fig7-horizon-slip",
    "the SLIP gait misses the ball's goal points by decimetres over unknown terrain, so where it \
     lands depends on every detail of the map: since a scan writes a hole whole, the apex at \
     y = 5.40 lies in no domain (from starts 0.05 ... 0.5: 7 of 10 reach the goal, 6 of 10 before)",
)];

#[test]
fn scenario_snapshots() {
    insta::glob!("../../../../scenarios", "*.ron", |path| {
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        // 96,000 policies: a command (`cargo xtask run scenarios/long-1km.ron`), not a test.
        if name == "long-1km" {
            return;
        }
        let (p, runs) = run_file(path);
        // Every mapping scenario of the repository is one the mapping executive must solve, but
        // for the known failures below, which must keep failing the same way until they are
        // fixed (then remove them from the list): a change of either kind shows here.
        if let Some(m) = &runs.mapping {
            // Over unknown terrain every hop of the repository's scenarios finds a hand-over
            // over observed terrain (the fallback onto a guess is never taken).
            if p.scenario.sensing.unknown_beyond {
                let blind: Vec<usize> = m
                    .log
                    .iter()
                    .filter(|h| h.unobserved)
                    .map(|h| h.hop)
                    .collect();
                assert!(
                    blind.is_empty(),
                    "{name}: hops over unobserved terrain: {blind:?}"
                );
            }
            match KNOWN_MAPPING_FAILURES.iter().find(|(n, _)| *n == name) {
                Some((_, why)) => assert_eq!(
                    m.run.outcome.name(),
                    "no_policy",
                    "{name} is listed as a known mapping failure ({why}); it changed"
                ),
                None => assert_eq!(
                    m.run.outcome,
                    Outcome::ReachedGoal,
                    "{name}: the mapping executive"
                ),
            }
        }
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
    let runs = prepared.study(1, 40).unwrap();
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

#[test]
fn slip_scenarios_reach_the_goal_and_disturbed_open_loops_crash() {
    let (_, runs) = scenario("fig7-slip");
    assert_eq!(
        runs.reactive.outcome,
        Outcome::ReachedGoal,
        "fig7-slip reactive"
    );
    assert!(
        runs.reactive
            .apexes
            .iter()
            .all(|a| a.command.is_none() || a.slip.is_some())
    );
    let (_, runs) = scenario("fig8-slip");
    assert_eq!(
        runs.reactive.outcome,
        Outcome::ReachedGoal,
        "fig8-slip reactive"
    );
    assert!(
        matches!(runs.open_loop.outcome, Outcome::Crashed { .. }),
        "fig8-slip open loop {}",
        runs.open_loop.outcome
    );
    // The unmapped dip under the first hop: the reactive SLIP recovers, the replay crashes.
    let (_, runs) = scenario("fig9-slip");
    assert_eq!(
        runs.reactive.outcome,
        Outcome::ReachedGoal,
        "fig9-slip reactive"
    );
    assert!(
        matches!(runs.open_loop.outcome, Outcome::Crashed { .. }),
        "fig9-slip open loop {}",
        runs.open_loop.outcome
    );
}

/// The fig9 variants from other starts at rest on the wrong stretch: the mapping executive
/// reaches the goal from every one. The scan used to look only ahead, so the corrected map kept
/// the prior's height behind the start (a rest longer than a section is not joined to the
/// correction) and a step stood right under the resting hopper: no domain held the start, and the
/// run ended at once from every start from 0.3 m on (16 of 72 starts 0.1 ... 0.9 reached the goal).
#[test]
fn mapping_reaches_the_goal_of_every_fig9_variant_from_starts_along_the_wrong_metre() {
    let variants = ["m40", "m30", "m20", "m10", "p10", "p20", "p30", "p40"];
    let starts = ["0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9", "0.35"];
    for (variant, y) in variants.iter().zip(starts) {
        let name = format!("fig9-off-{variant}");
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenarios")
            .join(format!("{name}.ron"));
        let text = std::fs::read_to_string(&path).unwrap();
        let at_rest = "start: (y: 0.2, z: 1.2, yd: 0.0)";
        assert!(text.contains(at_rest), "{name}");
        let text = text.replace(at_rest, &format!("start: (y: {y}, z: 1.2, yd: 0.0)"));
        let scenario = hop_scenario::load(&name, &text).unwrap();
        let mut p = prepare(scenario, &GraphOptions::default(), &|| {}).unwrap();
        let m = p.simulate().mapping.expect("a mapping scenario");
        assert_eq!(m.run.outcome, Outcome::ReachedGoal, "{name} from y = {y}");
    }
}

#[test]
fn the_mapping_executive_sees_the_missed_hole_and_wall_in_time() {
    let (_, runs) = scenario("hidden");
    assert!(
        matches!(runs.reactive.outcome, Outcome::Crashed { .. }),
        "{:?}",
        runs.reactive.outcome
    );
    let m = runs.mapping.expect("hidden.ron runs the mapping executive");
    assert_eq!(m.run.outcome, Outcome::ReachedGoal);
    let changes: usize = m.log.iter().map(|h| h.map_changes).sum();
    assert!(changes >= 2, "the hole and the wall change the map");
}

/// On hidden.ron, once the scan has shown the hole and the wall, the ball lands where the
/// mapping executive meant it to: every touchdown of its run lies on the section of the policy it
/// selected at that apex (the sections kept per decision, `MappingRun::sections`).
#[test]
fn every_mapping_touchdown_lands_on_the_selected_section() {
    let (_, runs) = scenario("hidden");
    let m = runs.mapping.expect("hidden.ron runs the mapping executive");
    assert_eq!(m.sections.len(), m.decisions.len());
    let mut landed = 0;
    for (hop, (record, span)) in m.run.apexes.iter().zip(&m.sections).enumerate() {
        assert_eq!(span.is_some(), m.decisions[hop].is_some(), "hop {hop}");
        if let (Some(td), Some(span)) = (record.touchdown, span) {
            assert!(
                span.lo - 1e-9 <= td.x && td.x <= span.hi + 1e-9,
                "hop {hop}: touchdown at {} off the section {span:?}",
                td.x
            );
            landed += 1;
        }
    }
    // Every hop of the run lands (8 of them since a replan keeps the executive's memory).
    assert!(
        landed >= 7 && landed + 1 >= m.decisions.len(),
        "{landed} touchdowns"
    );
}

/// The mapping executive, checked after every repair against a construction from scratch.
struct Checked {
    executive: hop_mapping::MappingExecutive,
    generation: hop_regions::GenerationParams,
    repairs: usize,
}

impl hop_sim::Controller for Checked {
    fn decide(&mut self, measured: &hop_dynamics::Apex) -> Option<hop_sim::Command> {
        let command = self.executive.decide(measured);
        let log = *self.executive.log().last().unwrap();
        if log.map_changes > 0 && !log.plan_failed {
            self.repairs += 1;
            let repaired = self.executive.network();
            let scratch = hop_mapping::Network::build(
                repaired.model.clone(),
                &self.generation,
                &GraphOptions::default(),
            )
            .unwrap();
            let hop = log.hop;
            assert_eq!(
                scratch.generated.sections, repaired.generated.sections,
                "hop {hop}"
            );
            assert_eq!(
                scratch.generated.policies, repaired.generated.policies,
                "hop {hop}"
            );
            assert_eq!(scratch.graph.edges(), repaired.graph.edges(), "hop {hop}");
        }
        command
    }

    fn observe(&mut self, observation: &hop_sim::Observation) {
        self.executive.observe(observation);
    }
}

/// The mapping run of `p` with every repair checked against a rebuild: the run and the number
/// of repairs checked.
fn run_checked(p: &Prepared) -> (hop_sim::Run, usize) {
    let s = &p.scenario;
    let mut checked = Checked {
        executive: p.mapping_executive().unwrap(),
        generation: s.generation.clone(),
        repairs: 0,
    };
    let run = p
        .world(&s.actual, &s.disturbances, &s.sensing.sensor)
        .run(s.start, &mut checked);
    (run, checked.repairs)
}

/// Every repair of a mapping run equals the network built from scratch on the map of that apex
/// (sections, policies bit for bit, edges with their witnesses), on the scenarios whose map
/// changes differ most: lower and higher ground, a missed hole and wall, unknown terrain.
#[test]
fn every_repair_of_a_mapping_run_equals_a_rebuild() {
    for name in ["fig9-off-m20", "fig9-off-p30", "hidden", "fig7-horizon"] {
        let (p, runs) = scenario(name);
        let (run, checked) = run_checked(&p);
        let m = runs.mapping.unwrap();
        assert_eq!(
            run.outcome, m.run.outcome,
            "{name}: same run as the pipeline's"
        );
        let repairs = m.log.iter().filter(|h| h.map_changes > 0).count();
        assert!(repairs > 0, "{name}: no repair to check");
        assert_eq!(checked, repairs, "{name}");
    }
}

/// The repair timing of `cargo xtask bench --repair` records the map changes the pipeline's
/// mapping run makes (the same run) and finds each repair equal to its rebuild, once per round.
#[test]
fn the_repair_timing_sees_the_runs_map_changes_and_equal_graphs() {
    let (p, runs) = scenario("fig9-off-m20");
    let (run, changes) = p.map_changes().unwrap();
    let m = runs.mapping.unwrap();
    assert_eq!(run.outcome, m.run.outcome);
    let logged = m.log.iter().filter(|h| h.map_changes > 0).count();
    assert_eq!(changes.len(), logged);
    let timing = hop_pipeline::time_repair(&p, &changes[0], 2).unwrap();
    assert!(timing.equal);
    assert_eq!((timing.repair.len(), timing.rebuild.len()), (2, 2));
    assert_eq!(timing.stats.regenerated, 186);
    assert!(timing.repair_median() <= *timing.repair.iter().max().unwrap());
}

/// A replan keeps the executive's memory of its last choice (that policy's priority under the new
/// plan): on fig9-off-m20's file with the map off by +0.2 m over [7.4, 8.5] instead (a step the
/// map misses), each apex's 1 m scan reached a few mm farther into the step, each a map change and
/// a replan that forgot the last choice, and the hopper hopped between y = 6.76 and 7.13 until it
/// ran out of hops.
#[test]
fn a_replan_keeps_the_executives_memory_of_its_last_choice() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig9-off-m20.ron");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace(
            "Ground(start: 0.0, end: 1.0, height: -0.2),     // actual: -0.2 m off the map\n        Ground(start: 1.0, end: 1.75, height: 0.0),",
            "Ground(start: 0.0, end: 1.75, height: 0.0),",
        )
        .replacen(
            "Ground(start: 7.0, end: 8.5, height: 0.0),     // 6 sections\n        Ground(start: 8.5",
            "Ground(start: 7.0, end: 7.4, height: 0.0),\n        Ground(start: 7.4, end: 8.5, height: 0.2),\n        Ground(start: 8.5",
            1,
        );
    let scenario = hop_scenario::load("step-missed.ron", &text).unwrap();
    let pieces = |t: &hop_terrain::Terrain| -> Vec<_> {
        t.pieces().iter().map(|p| (p.start, p.height)).collect()
    };
    let (actual, sensed) = (pieces(&scenario.actual), pieces(&scenario.sensed));
    assert!(
        actual.contains(&(7.4, 0.2)) && actual.contains(&(0.0, 0.0)),
        "{actual:?}"
    );
    assert!(!sensed.contains(&(7.4, 0.2)), "{sensed:?}");
    let mut p = prepare(scenario, &GraphOptions::default(), &|| {}).unwrap();
    let m = p.simulate().mapping.unwrap();
    assert_eq!(m.run.outcome, Outcome::ReachedGoal, "{:?}", m.run.outcome);
    assert!(m.run.hops() <= 15, "{} hops", m.run.hops());
}

/// Over unknown terrain the observed-only rule scouts at a frontier instead of stepping back:
/// on the generated terrain of seed 23 the hopper used to hop between y = 1.85 and 2.15 in
/// front of a hole whose far side its scan did not reach, until it ran out of hops.
#[test]
fn mapping_scouts_at_a_frontier_instead_of_looping() {
    let m = unknown_terrain_mapping(23);
    assert!(m.run.outcome.is_success(), "{:?}", m.run.outcome);
    assert!(
        m.log.iter().all(|h| !h.unobserved),
        "a hop over unobserved terrain"
    );
}

/// With the map tolerance at the noise (none here: 1 µm), small real steps are mapped: on the
/// generated terrains of seeds 7 and 12 a step of 3-5 cm that a 0.05 m tolerance left out of the
/// map stopped a stance shift at its foot (a crash).
#[test]
fn mapping_maps_the_small_steps_a_stance_shift_would_meet() {
    for seed in [7, 12] {
        let m = unknown_terrain_mapping(seed);
        assert!(
            m.run.outcome.is_success(),
            "seed {seed}: {:?}",
            m.run.outcome
        );
    }
}

/// The mapping run of `scenarios/unknown-terrain.ron` on the generated terrain of `seed`.
fn unknown_terrain_mapping(seed: u64) -> hop_pipeline::MappingRun {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/unknown-terrain.ron");
    let name = path.display().to_string();
    let mut def = hop_scenario::parse(&name, &std::fs::read_to_string(&path).unwrap()).unwrap();
    def.terrain_generator.as_mut().unwrap().seed = seed;
    let scenario = hop_scenario::Scenario::from_def(&name, &def).unwrap();
    let mut p = hop_pipeline::prepare(scenario, &GraphOptions::default(), &|| {}).unwrap();
    p.simulate().mapping.unwrap()
}

/// The same on random maps: the map-error study's sensed maps (every ground piece off by
/// `N(0, 0.1^2)`, a new map per seed), whose many small changes all over the map exercise every
/// rule of the repair (regeneration by reach, reground flat-ground ends, touched pairs).
#[test]
fn every_repair_on_random_map_errors_equals_a_rebuild() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/map-error.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    let scenario = hop_scenario::load(&path.display().to_string(), &text).unwrap();
    let mut repairs = 0;
    for seed in 1..=3 {
        let p =
            hop_pipeline::prepare_seeded(scenario.clone(), seed, &GraphOptions::default(), &|| {})
                .unwrap();
        repairs += run_checked(&p).1;
    }
    assert!(repairs >= 10, "only {repairs} repairs checked");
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

mod sweeps {
    use hop_pipeline::{FAILURE_KINDS, Knob, Sweep, SweepOptions, Vary, sweep};

    /// A short course: a step up and a hole, so that disturbances make some runs fail.
    const SMALL: &str = r#"Scenario(
        name: "small",
        model: (mass: 1.0, gravity: 9.81, leg_length: 0.4),
        terrain: [
            Ground(start: 0.0, end: 1.0, height: 0.0),
            Ground(start: 1.0, end: 2.0, height: 0.2),
            Hole(start: 2.0, end: 2.5, floor: -1.0),
            Ground(start: 2.5, end: 3.5, height: 0.0),
        ],
        policies: (section_length: 0.5),
        start: (y: 0.3, z: 1.1, yd: 0.0),
        goal: (y: 3.0, z: 0.7, yd: 0.0),
        disturbances: (seed: 5, wind: (constant: 0.05)),
        max_hops: 30,
    )"#;

    /// The short course, loaded (also for the robustness tests of the sweep).
    pub(crate) fn small() -> hop_scenario::Scenario {
        hop_scenario::load("small", SMALL).unwrap()
    }

    fn run(threads: usize, varies: &[Vary], trials: u64) -> Sweep {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let options = SweepOptions {
            trials,
            start_spread: Some([0.1, 0.1, 0.1]),
            ..SweepOptions::default()
        };
        pool.install(|| sweep(&small(), varies, &options, &|| {}).unwrap())
    }

    #[test]
    fn a_sweep_does_not_depend_on_the_thread_count() {
        let varies = [
            Vary::parse("disturbances.wind.constant=0:0.4:2").unwrap(),
            Vary::parse("disturbances.measurement_noise=0:0.03:2").unwrap(),
        ];
        let one = run(1, &varies, 12);
        let many = run(3, &varies, 12);
        assert_eq!(one, many);
        // The disturbances do something: not every trial of every point ends alike.
        let rates: Vec<f64> = one.points.iter().map(|p| p.reactive.rate()).collect();
        let open: Vec<f64> = one.points.iter().map(|p| p.open_loop.rate()).collect();
        assert!(
            rates.iter().chain(&open).any(|r| *r != rates[0]),
            "{rates:?} {open:?}"
        );
    }

    #[test]
    fn the_table_and_the_csv_have_the_columns() {
        let varies = [Vary::parse("disturbances.wind.constant=0:0.2:2").unwrap()];
        let s = run(2, &varies, 5);
        assert_eq!(s.points.len(), 2);
        let mut header = vec![
            "disturbances.wind.constant",
            "controller",
            "trials",
            "successes",
            "success_rate",
            "wilson_lo",
            "wilson_hi",
            "mean_hops",
        ];
        header.extend(FAILURE_KINDS);
        let csv = s.csv().unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], header.join(","));
        assert_eq!(lines.len(), 1 + 2 * 2);
        for (line, (value, controller)) in lines[1..].iter().zip([
            ("0", "reactive"),
            ("0", "open_loop"),
            ("0.2", "reactive"),
            ("0.2", "open_loop"),
        ]) {
            let cells: Vec<&str> = line.split(',').collect();
            assert_eq!(cells.len(), header.len());
            assert_eq!((cells[0], cells[1], cells[2]), (value, controller, "5"));
            let successes: u64 = cells[3].parse().unwrap();
            let failures: u64 = cells[8..].iter().map(|c| c.parse::<u64>().unwrap()).sum();
            assert_eq!(successes + failures, 5, "{line}");
            let (rate, lo, hi): (f64, f64, f64) = (
                cells[4].parse().unwrap(),
                cells[5].parse().unwrap(),
                cells[6].parse().unwrap(),
            );
            assert!(lo <= rate && rate <= hi, "{line}");
        }
        let table = s.table();
        assert_eq!(table.lines().count(), 5);
        assert!(table.lines().next().unwrap().contains("wilson_hi"));
    }

    #[test]
    fn wilson_intervals_match_known_values() {
        // 8 of 10 at z = 1.96: [0.4902, 0.9433] (Wilson 1927; Newcombe 1998, table I).
        let (lo, hi) = hop_pipeline::wilson(8, 10, 1.96);
        assert!(
            (lo - 0.4902).abs() < 5e-4 && (hi - 0.9433).abs() < 5e-4,
            "{lo} {hi}"
        );
        let (lo, hi) = hop_pipeline::wilson(0, 20, 1.96);
        assert!(lo == 0.0 && (hi - 0.1611).abs() < 5e-4, "{lo} {hi}");
    }

    #[test]
    fn bad_vary_arguments_are_refused_with_the_reason() {
        let e = Vary::parse("disturbances.wind.speed=0:1:3").unwrap_err();
        assert!(e.to_string().contains("disturbances.wind.constant"), "{e}");
        let e = Vary::parse("disturbances.wind.constant=0:1").unwrap_err();
        assert!(e.to_string().contains("FROM:TO:STEPS"), "{e}");
        let e = Vary::parse("disturbances.measurement_noise=-1:1:3").unwrap_err();
        assert!(e.to_string().contains(">= 0"), "{e}");
        assert_eq!(
            Vary::parse("disturbances.sensed_height_error=0:0.3:4")
                .unwrap()
                .values,
            vec![0.0, 0.1, 0.2, 0.3]
        );
        assert_eq!(
            Knob::parse("disturbances.actuation_error.dy").unwrap(),
            Knob::ActuationDy
        );
    }
}

/// A `Hole` whose floor lies above the ground around it is a hurdle with no foothold
/// (`docs/scenarios.md`): no section lies on it, every flight of the runs clears it, and the
/// runs still reach the goal over it.
#[test]
fn a_hole_raised_above_its_neighbours_is_a_hurdle_to_fly_over() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig7.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    let ground = "Ground(start: 3.0, end: 4.5, height: 0.1),";
    assert!(text.contains(ground));
    let hurdle = "Ground(start: 3.0, end: 3.5, height: 0.1), \
                  Hole(start: 3.5, end: 3.6, floor: 0.3), \
                  Ground(start: 3.6, end: 4.5, height: 0.1),";
    let text = text.replace(ground, hurdle);
    let scenario = hop_scenario::load("fig7-hurdle.ron", &text).unwrap();
    let mut p = prepare(scenario, &GraphOptions::default(), &|| {}).unwrap();
    assert!(
        p.generated
            .sections
            .iter()
            .all(|s| s.end <= 3.5 || s.start >= 3.6),
        "a section lies on the hurdle"
    );
    let runs = p.simulate();
    for run in [&runs.ideal, &runs.reactive, &runs.open_loop] {
        assert_eq!(run.outcome, Outcome::ReachedGoal);
        // Every point of the body's path above the hurdle clears its top raised by the leg.
        let over: Vec<_> = run
            .path
            .iter()
            .filter(|q| (3.5..=3.6).contains(&q.x))
            .collect();
        assert!(!over.is_empty(), "the path never passes the hurdle");
        assert!(over.iter().all(|q| q.y > 0.3 + 0.4), "{over:?}");
    }
}

/// `prepare` (what `cargo xtask run` calls) draws the file's `sensed_error` map from the
/// disturbance seed, as `prepare_seeded` does per study seed: it planned on the exact map, so
/// `cargo xtask run scenarios/map-error.ron` showed no map error at all.
#[test]
fn run_plans_on_the_sensed_error_map_of_the_disturbance_seed() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/map-error.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    let scenario = hop_scenario::load("map-error.ron", &text).unwrap();
    assert!(scenario.sensed_error > 0.0);
    let seed = scenario.disturbances.seed;
    let expected = hop_pipeline::sensed_with_error(&scenario, seed).unwrap();
    assert_ne!(expected, scenario.sensed);
    let p = prepare(scenario.clone(), &GraphOptions::default(), &|| {}).unwrap();
    assert_eq!(p.scenario.sensed, expected);
    let seeded =
        hop_pipeline::prepare_seeded(scenario, seed, &GraphOptions::default(), &|| {}).unwrap();
    assert_eq!(seeded.scenario.sensed, expected, "drawn once, not twice");
}
