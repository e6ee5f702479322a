//! Validation is the one gate: what the libraries would reject later (policy generation, the
//! planner, the simulator's step limit) is rejected here first, with its field path and line;
//! the work a scenario asks for is bounded; names are safe; messages are short.

use std::f64::consts::FRAC_PI_2;

use hop_dynamics::{Interval, Params};
use hop_regions::{GenerationParams, Model, generate};
use hop_scenario::{LimitsDef, ScenarioError, load};

use crate::{load_with, problems, read, ron_with, root};

/// Every problem of an error, as `(field, message)`; panics on a syntax error.
fn invalid(name: &str, text: &str) -> Vec<hop_scenario::Problem> {
    match load(name, text) {
        Err(ScenarioError::Invalid { problems, .. }) => problems,
        other => panic!("expected validation problems, got {other:?}"),
    }
}

/// Every file of `scenarios/invalid/` is refused, each error with a line and column.
#[test]
fn every_invalid_file_is_refused_with_a_line() {
    let mut names: Vec<String> = std::fs::read_dir(root().join("scenarios/invalid"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".ron"))
        .collect();
    names.sort();
    assert!(names.len() >= 12, "{names:?}");
    let mut report = String::new();
    for n in &names {
        let (name, text) = read(&format!("scenarios/invalid/{n}"));
        match load(&name, &text) {
            Ok(_) => panic!("{name} was accepted"),
            Err(ScenarioError::Syntax { .. }) => {}
            Err(ScenarioError::Invalid { ref problems, .. }) => {
                for p in problems {
                    assert!(p.location.is_some(), "{name}: {p} has no line");
                }
            }
        }
        let e = load(&name, &text).unwrap_err();
        report.push_str(&format!("{e}\n"));
    }
    insta::assert_snapshot!(report);
}

#[test]
fn energy_level_below_zero_is_refused_as_generation_would() {
    let changes = [("policies", "(energy_levels: [(-0.1, 0.7)])")];
    let p = invalid("test.ron", &ron_with(&changes));
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].field, "policies.energy_levels[0]");
    assert_eq!(p[0].location, Some((7, 32)));
    // What `run` would have met: policy generation refuses it.
    let params = GenerationParams {
        energy_levels: vec![Interval::new(-0.1, 0.7)],
        ..GenerationParams::default()
    };
    assert!(params.validate().is_err());
}

#[test]
fn theta_written_to_13_decimals_is_taken_as_pi_over_2_with_a_note() {
    let text = ron_with(&[("policies", "(theta: (-1.5707963267949, 1.5707963267949))")]);
    let s = load("test.ron", &text).unwrap();
    assert_eq!(s.generation.theta, Interval::new(-FRAC_PI_2, FRAC_PI_2));
    assert_eq!(s.notes.len(), 2, "{:?}", s.notes);
    assert!(s.notes.iter().all(|n| n.field == "policies.theta"));
    assert_eq!(s.notes[0].location, Some((7, 23)));
    assert!(
        s.notes[1].message.contains("taken as pi/2"),
        "{}",
        s.notes[1]
    );
    // And policy generation, which `run` calls, accepts what validation produced.
    let model = Model::new(s.params, &s.sensed);
    assert!(generate(&model, &s.generation).is_ok());
    // Beyond the rounding slack it is an error.
    let p = problems(&[("policies", "(theta: (-1.0, 1.5707963368))")]);
    assert!(p.contains("policies.theta"), "{p}");
}

#[test]
fn a_too_large_terrain_is_refused_naming_the_estimate_and_the_limit() {
    let (name, text) = read("scenarios/invalid/too_many_policies.ron");
    let p = invalid(&name, &text);
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].field, "terrain");
    assert!(p[0].message.contains("about 1439784 policies"), "{}", p[0]);
    assert!(
        p[0].message
            .contains(&format!("limits.policies = {}", LimitsDef::POLICIES)),
        "{}",
        p[0]
    );
    // The limit is the user's to set: 504 policies pass by default (6 energy levels), not under a limit of 300.
    assert_eq!(
        load("test.ron", &ron_with(&[])).unwrap().work.policies,
        504.0
    );
    let p = problems(&[("limits", "(policies: 300)")]);
    assert!(p.contains("about 504 policies"), "{p}");
    // Not beyond what policy generation makes at all.
    let p = problems(&[("limits", "(policies: 2000000)")]);
    assert!(p.contains("limits.policies = 2000000"), "{p}");
}

#[test]
fn too_many_simulation_steps_are_refused_naming_the_estimate_and_the_limit() {
    let (name, text) = read("scenarios/invalid/too_many_steps.ron");
    let p = invalid(&name, &text);
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].field, "time_step");
    assert!(
        p[0].message.contains(&format!(
            "limits.simulation_steps = {}",
            LimitsDef::SIMULATION_STEPS
        )),
        "{}",
        p[0]
    );
    assert!(p[0].message.contains("7.0905e10"), "{}", p[0]);
    // Raised knowingly, it passes.
    let raised = text.replace(
        "max_hops: 10000,",
        "max_hops: 10000,\n    limits: (simulation_steps: 100000000000),",
    );
    assert!(load(&name, &raised).is_ok());
    // A flight longer than the simulator's step limit cannot be raised.
    let p = problems(&[("time_step", "1e-7")]);
    assert!(p.contains("steps per flight"), "{p}");
}

#[test]
fn goal_in_no_feasible_goal_set_is_refused_moving_or_stopping() {
    let (name, text) = read("scenarios/invalid/goal_in_no_goal_set.ron");
    let p = invalid(&name, &text);
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].field, "goal");
    assert!(p[0].message.starts_with("a moving goal"), "{}", p[0]);
    assert!(!p[0].message.contains("stop"), "{}", p[0]);
    let p = problems(&[("policies", "(k: (0.6, 1.8), energy_levels: [(0.2, 3.0)])")]);
    assert!(
        p.contains("goal = (y: 3.5, z: 1.0, yd: 0.0): a stopping goal"),
        "{p}"
    );
}

#[test]
fn names_with_control_characters_are_refused() {
    let (name, text) = read("scenarios/invalid/nul_in_name.ron");
    let p = invalid(&name, &text);
    assert_eq!(p[0].field, "name");
    let p = problems(&[("name", r#""bell\u{7}""#), ("description", r#""a\u{0}b""#)]);
    assert!(p.contains("name = ") && p.contains("description: "), "{p}");
    // A traversal name is no error: output paths do not come from the name.
    assert!(load("test.ron", &ron_with(&[("name", r#""../escaped""#)])).is_ok());
    // Line breaks in a description are fine.
    assert!(load("test.ron", &ron_with(&[("description", r#""two\nlines""#)])).is_ok());
}

#[test]
fn a_byte_order_mark_is_skipped() {
    let text = ron_with(&[]);
    let with_bom = format!("\u{feff}{text}");
    assert_eq!(
        load("bom.ron", &with_bom).unwrap(),
        load("bom.ron", &text).unwrap()
    );
    // Positions stay those of the text without the mark.
    let e = load(
        "bom.ron",
        &format!("\u{feff}{}", ron_with(&[("max_hops", "0")])),
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("bom.ron:7:15: max_hops"), "{e}");
}

#[test]
fn a_tuple_where_a_struct_belongs_says_so() {
    let (name, text) = read("scenarios/invalid/tuple_for_struct.ron");
    let e = load(&name, &text).unwrap_err().to_string();
    assert!(e.contains("named fields"), "{e}");
    assert!(!e.contains("r#"), "{e}");
}

#[test]
fn numbers_in_messages_have_few_digits() {
    let tiny = problems(&[("policies", "(energy_levels: [(-5e-324, 0.7)])")]);
    assert!(tiny.contains("(-5e-324, 0.7)"), "{tiny}");
    let huge = problems(&[(
        "terrain",
        "[Ground(start: 0.0, end: 18446744073709551615.0, height: 0.0)]",
    )]);
    assert!(huge.contains("terrain[0].end = 1.84467e19"), "{huge}");
    for text in [tiny, huge] {
        let longest_number = text
            .split(|c: char| !c.is_ascii_digit())
            .map(str::len)
            .max()
            .unwrap_or(0);
        assert!(longest_number <= 12, "{text}");
    }
}

#[test]
fn the_model_of_a_valid_scenario_is_unchanged() {
    // The new rules add no change to a valid scenario.
    let s = load("test.ron", &ron_with(&[])).unwrap();
    assert_eq!(s.params, Params::new(1.0, 9.81, 0.4).unwrap());
    assert!(s.notes.is_empty());
    assert!(s.work.steps > 0.0 && s.work.steps <= LimitsDef::SIMULATION_STEPS as f64);
}

/// A start that no policy's domain holds (faster than every energy level's speed range) is
/// accepted with a note on `start` ( `run` would end at once with `no_policy`, which a scenario
/// may mean); the base scenario's start gets none.
#[test]
fn a_start_in_no_domain_is_accepted_with_a_note() {
    let base = load_with(&[]);
    assert!(
        base.notes.iter().all(|n| n.field != "start"),
        "{:?}",
        base.notes
    );
    let s = load_with(&[("start", "(y: 0.2, z: 1.2, yd: 4.0)")]);
    let note = s
        .notes
        .iter()
        .find(|n| n.field == "start")
        .unwrap_or_else(|| panic!("{:?}", s.notes));
    assert!(note.message.contains("lies in no domain of the"), "{note}");
    assert!(note.location.is_some(), "{note}");
}

/// `check` plans with the limits `run` generates with: fig7-slip with the SLIP-derived limits has
/// its goal in no goal set (`docs/slip.md`), which `check` used to accept (its dry run used the
/// file's limits) and `run` then refused.
#[test]
fn the_dry_run_uses_the_slip_derived_limits() {
    let (name, text) = read("scenarios/fig7-slip.ron");
    let plant = "plant: Slip(stiffness: 4000.0, damping: 0.0),";
    assert!(text.contains(plant));
    assert!(load(&name, &text).is_ok());
    let derived = text.replace(
        plant,
        "plant: Slip(stiffness: 4000.0, damping: 0.0, policy_limits: Derived),",
    );
    let p = invalid(&name, &derived);
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].field, "goal");
    assert!(
        p[0].message.contains("plant.policy_limits: Derived"),
        "{}",
        p[0]
    );
}
