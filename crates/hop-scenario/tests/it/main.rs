//! Integration tests of scenario loading: defaults, the example, every validation rule, syntax
//! error positions, and every scenario of the repository.

mod fuzz;
mod gate;
mod generated;
mod sensing;
mod syntax;
mod validation;

use std::path::{Path, PathBuf};

use hop_dynamics::{Apex, Interval, Params};
use hop_regions::GenerationParams;
use hop_scenario::{Scenario, ScenarioError, load};
use hop_sim::{Disturbances, SimConfig, Tolerance};
use hop_terrain::{Surface, Terrain};

/// The workspace root.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Reads a file of the repository; returns its name relative to the root and its text.
fn read(relative: &str) -> (String, String) {
    let text = std::fs::read_to_string(root().join(relative)).unwrap();
    (relative.to_owned(), text)
}

/// The fields of a small valid scenario, in file order.
const BASE: &[(&str, &str)] = &[
    ("name", r#""test""#),
    ("model", "(mass: 1.0, gravity: 9.81, leg_length: 0.4)"),
    (
        "terrain",
        "[Ground(start: 0.0, end: 2.0, height: 0.0), Hole(start: 2.0, end: 2.5), Ground(start: 2.5, end: 4.0, height: 0.3)]",
    ),
    ("start", "(y: 0.2, z: 1.2, yd: 0.0)"),
    ("goal", "(y: 3.5, z: 1.0, yd: 0.0)"),
];

/// The base scenario with some fields replaced or added (`""` as value removes a field).
fn ron_with(changes: &[(&str, &str)]) -> String {
    let mut fields: Vec<(&str, &str)> = BASE.to_vec();
    for &(key, value) in changes {
        match fields.iter_mut().find(|(k, _)| *k == key) {
            Some(field) => field.1 = value,
            None => fields.push((key, value)),
        }
    }
    let body: String = fields
        .iter()
        .filter(|(_, v)| !v.is_empty())
        .map(|(k, v)| format!("    {k}: {v},\n"))
        .collect();
    format!("Scenario(\n{body})\n")
}

/// Loads the base scenario with changes; panics on error.
fn load_with(changes: &[(&str, &str)]) -> Scenario {
    let text = ron_with(changes);
    load("test.ron", &text).unwrap_or_else(|e| panic!("{e}\n--- in ---\n{text}"))
}

/// Loads the base scenario with changes, expects validation problems, returns the message.
fn problems(changes: &[(&str, &str)]) -> String {
    let text = ron_with(changes);
    match load("test.ron", &text) {
        Err(e @ ScenarioError::Invalid { .. }) => e.to_string(),
        other => panic!("expected validation problems, got {other:?}\n--- in ---\n{text}"),
    }
}

#[test]
fn base_scenario_is_valid() {
    load_with(&[]);
}

#[test]
fn defaults_fill_every_optional_part() {
    let s = load_with(&[]);
    assert_eq!(s.name, "test");
    assert_eq!(s.description, "");
    assert_eq!(s.params, Params::new(1.0, 9.81, 0.4).unwrap());
    assert!(!s.sensed_given);
    assert_eq!(s.sensed, s.actual);
    assert_eq!(s.generation, GenerationParams::default());
    assert_eq!(s.start, Apex::new(0.2, 1.2, 0.0));
    assert_eq!(s.goal, Apex::new(3.5, 1.0, 0.0));
    assert_eq!(
        s.sim,
        SimConfig {
            goal: s.goal,
            ..SimConfig::default()
        }
    );
    assert_eq!(s.disturbances, Disturbances::default());
}

#[test]
fn fields_of_optional_sections_default_one_by_one() {
    let s = load_with(&[
        ("policies", "(k: (0.45, 1.8), energy_levels: [(0.2, 0.8)])"),
        ("goal_tolerance", "(y: 0.1)"),
        (
            "disturbances",
            "(wind: (constant: 0.5), actuation_error: (dy: 0.01))",
        ),
    ]);
    let default = GenerationParams::default();
    assert_eq!(
        s.generation,
        GenerationParams {
            k: Interval::new(0.45, 1.8),
            energy_levels: vec![Interval::new(0.2, 0.8)],
            ..default
        }
    );
    assert_eq!(
        s.sim.tolerance,
        Tolerance {
            y: 0.1,
            ..Tolerance::default()
        }
    );
    let mut expected = Disturbances::default();
    expected.wind.constant = 0.5;
    expected.actuation.dy = 0.01;
    assert_eq!(s.disturbances, expected);
    // Empty sections are all defaults.
    let empty = load_with(&[
        ("policies", "()"),
        ("disturbances", "(wind: ())"),
        ("goal_tolerance", "()"),
    ]);
    assert_eq!(empty, load_with(&[]));
}

#[test]
fn sensed_terrain_takes_some_none_or_a_bare_list() {
    let sensed = "[Ground(start: 0.0, end: 4.0, height: 0.1)]";
    let with_some = load_with(&[("sensed_terrain", &format!("Some({sensed})"))]);
    let bare = load_with(&[("sensed_terrain", sensed)]);
    assert!(with_some.sensed_given);
    assert_eq!(with_some, bare);
    assert_eq!(with_some.sensed.pieces().len(), 1);
    assert_eq!(with_some.sensed.height_at(1.0), 0.1);
    assert_eq!(with_some.actual, load_with(&[]).actual);
    let none = load_with(&[("sensed_terrain", "None")]);
    assert!(!none.sensed_given);
    assert_eq!(none, load_with(&[]));
}

#[test]
fn holes_with_floor_gaps_and_edge_gaps() {
    let s = load_with(&[(
        "terrain",
        "[Hole(start: -0.5, end: 0.0), Ground(start: 0.0, end: 2.0, height: 0.0), Hole(start: 2.0, end: 2.5, floor: -0.4), \
         Ground(start: 2.5, end: 3.0, height: 0.3), Hole(start: 3.0, end: 3.2), Ground(start: 3.2, end: 4.0, height: 0.2), \
         Hole(start: 4.0, end: 4.5)]",
    )]);
    let expected = [
        // An edge gap keeps the map's extent, its floor 1 m below its one neighbour.
        (-0.5, 0.0, -1.0, Surface::Hole),
        (0.0, 2.0, 0.0, Surface::Ground),
        (2.0, 2.5, -0.4, Surface::Hole),
        (2.5, 3.0, 0.3, Surface::Ground),
        // An interior gap: 1 m below the lower neighbour.
        (3.0, 3.2, 0.2 - 1.0, Surface::Hole),
        (3.2, 4.0, 0.2, Surface::Ground),
        (4.0, 4.5, 0.2 - 1.0, Surface::Hole),
    ];
    let got: Vec<_> = s
        .actual
        .pieces()
        .iter()
        .map(|p| (p.start, p.end, p.height, p.surface))
        .collect();
    assert_eq!(got, expected);
}

#[test]
fn example_loads_with_the_expected_library_values() {
    let (name, text) = read("scenarios/example.ron");
    let s = load(&name, &text).unwrap();
    assert_eq!(s.name, "example");
    assert!(s.description.starts_with("A 5 m course"));
    assert_eq!(s.params, Params::new(1.0, 9.81, 0.4).unwrap());
    let pieces = |t: &Terrain| {
        t.pieces()
            .iter()
            .map(|p| (p.start, p.end, p.height, p.surface))
            .collect::<Vec<_>>()
    };
    use Surface::{Ground, Hole};
    assert_eq!(
        pieces(&s.actual),
        [
            (0.0, 1.5, 0.0, Ground),
            (1.5, 2.25, 0.3, Ground),
            (2.25, 2.75, -0.5, Hole),
            (2.75, 3.5, 0.3, Ground),
            (3.5, 3.75, -0.2 - 1.0, Hole),
            (3.75, 5.0, -0.2, Ground),
        ]
    );
    assert!(s.sensed_given);
    assert_eq!(s.sensed.pieces()[2].height, 0.3 - 1.0);
    assert_eq!(s.sensed.pieces()[2].surface, Hole);
    // The example spells out the paper's envelope, narrower than the defaults.
    let paper = GenerationParams {
        apex_height: hop_dynamics::Interval::new(0.2, 3.0),
        energy_levels: [(0.2, 0.7), (0.5, 1.3), (1.0, 2.2), (1.8, 3.0)]
            .map(|(lo, hi)| hop_dynamics::Interval::new(lo, hi))
            .to_vec(),
        ..GenerationParams::default()
    };
    assert_eq!(s.generation, paper);
    assert_eq!(s.start, Apex::new(0.2, 1.2, 0.0));
    assert_eq!(s.goal, Apex::new(4.75, 0.5, 0.0));
    assert_eq!(
        s.sim,
        SimConfig {
            goal: s.goal,
            tolerance: Tolerance::default(),
            max_hops: 60,
            time_step: 0.001
        }
    );
    assert_eq!(
        s.disturbances,
        Disturbances {
            seed: 1,
            ..Disturbances::default()
        }
    );
    // The goal is 0.3 m above the virtual surface of the last piece.
    assert!(
        (s.goal.z - (s.actual.height_at(s.goal.y) + s.params.leg_length()) - 0.3).abs() < 1e-12
    );
    // 6 + 3 + 3 + 5 whole sections of 0.25 m on the ground pieces.
    assert_eq!(s.ground_sections(), 17);
}

#[test]
fn summary_line() {
    let (name, text) = read("scenarios/example.ron");
    insta::assert_snapshot!(load(&name, &text).unwrap().summary());
}

/// Every scenario of the repository loads; a readable summary of each.
#[test]
fn repository_scenarios_load() {
    insta::glob!("../../../../scenarios", "*.ron", |path| {
        let text = std::fs::read_to_string(path).unwrap();
        let name = format!("scenarios/{}", path.file_name().unwrap().to_string_lossy());
        let s = load(&name, &text).unwrap_or_else(|e| panic!("{e}"));
        let r = |x: f64| format!("{:.3}", x + 0.0);
        let apex = |a: Apex| format!("(y {}, z {}, yd {})", r(a.y), r(a.z), r(a.yd));
        let (lo, hi) = s.actual.extent();
        let (low, high) = s.actual.height_range();
        let summary = format!(
            "name: {}\nterrain: {} pieces over [{}, {}], heights [{}, {}]\nsensed given: {}\nground sections: {}\nstart: {}\ngoal: {}\nmax hops: {}, time step: {}\n",
            s.name,
            s.actual.pieces().len(),
            r(lo),
            r(hi),
            r(low),
            r(high),
            s.sensed_given,
            s.ground_sections(),
            apex(s.start),
            apex(s.goal),
            s.sim.max_hops,
            s.sim.time_step,
        );
        // A fixed suffix: the snapshot's name does not change when a second scenario is added.
        let mut settings = insta::Settings::clone_current();
        settings.set_snapshot_suffix(path.file_name().unwrap().to_string_lossy());
        settings.bind(|| insta::assert_snapshot!(summary));
    });
}
