//! Every validation rule, its message snapshot-tested.

use hop_scenario::{ScenarioError, load};
use insta::assert_snapshot;

use crate::{load_with, problems, read};

// --- Numbers that are not numbers ---------------------------------------------------------------

#[test]
fn nan_and_inf_literals_anywhere() {
    assert_snapshot!(problems(&[
        ("model", "(mass: NaN, gravity: inf, leg_length: -inf)"),
        (
            "terrain",
            "[Ground(start: 0.0, end: inf, height: 0.0), Hole(start: NaN, end: 3.0, floor: -inf)]"
        ),
        ("start", "(y: NaN, z: 1.2, yd: inf)"),
        (
            "policies",
            "(section_length: NaN, stop_speed: inf, k: (NaN, 2.0), energy_levels: [(0.2, inf)])"
        ),
        ("goal_tolerance", "(yd: NaN)"),
        (
            "disturbances",
            "(wind: (constant: NaN, gust_period: (-inf, 1.0)), measurement_noise: (z: inf))"
        ),
        ("time_step", "NaN"),
    ]));
}

/// Finite but absurd magnitudes: each names its field and bound (they used to overflow a sum,
/// hang a run, print `inf` in the table or 300-digit axis labels).
#[test]
fn huge_finite_values_are_bounded() {
    assert_snapshot!(problems(&[
        (
            "terrain",
            "[Ground(start: -1e300, end: 2.0, height: 1e300), Hole(start: 2.0, end: 2.5, floor: -1e300), \
             Ground(start: 2.5, end: 1e308, height: 0.3)]"
        ),
        ("start", "(y: 0.5, z: 1.2, yd: 1e308)"),
        (
            "policies",
            "(forward_speed: (0.0, 1e308), k: (0.5, 100.0), energy_levels: [(0.2, 1e300)])"
        ),
        (
            "disturbances",
            "(wind: (constant: 1e308, gust_amplitude: 1e308), measurement_noise: (z: 1e300), \
             sensed_height_error: 1e308)"
        ),
        ("planner", "(step_cost: 1e308, height_weight: 1e308)"),
        ("time_step", "1e308"),
    ]));
}

// --- Model ---------------------------------------------------------------------------------------

#[test]
fn non_positive_model_parameters() {
    assert_snapshot!(problems(&[(
        "model",
        "(mass: 0.0, gravity: -9.81, leg_length: -0.4)"
    )]));
}

// --- Terrain -------------------------------------------------------------------------------------

#[test]
fn zero_and_negative_length_pieces() {
    assert_snapshot!(problems(&[(
        "terrain",
        "[Ground(start: 0.0, end: 1.0, height: 0.0), Ground(start: 1.0, end: 1.0, height: 0.0), \
         Hole(start: 1.2, end: 1.1), Ground(start: 1.2, end: 4.0, height: 0.0)]",
    )]));
}

#[test]
fn unsorted_pieces() {
    assert_snapshot!(problems(&[(
        "terrain",
        "[Ground(start: 2.0, end: 4.0, height: 0.0), Ground(start: 0.0, end: 2.0, height: 0.0)]",
    )]));
}

#[test]
fn overlapping_pieces() {
    assert_snapshot!(problems(&[(
        "terrain",
        "[Ground(start: 0.0, end: 2.0, height: 0.0), Hole(start: 1.5, end: 2.5, floor: -1.0), \
         Ground(start: 2.5, end: 4.0, height: 0.0)]",
    )]));
}

#[test]
fn empty_terrain() {
    assert_snapshot!(problems(&[("terrain", "[]")]));
}

#[test]
fn terrain_of_holes_only() {
    assert_snapshot!(problems(&[(
        "terrain",
        "[Hole(start: 0.0, end: 2.0, floor: -1.0), Hole(start: 2.0, end: 4.0)]"
    )]));
}

#[test]
fn sensed_terrain_problems_name_their_field() {
    assert_snapshot!(problems(&[(
        "sensed_terrain",
        "Some([Ground(start: 0.0, end: 2.0, height: 0.0), Ground(start: 1.0, end: 0.5, height: 0.0), \
         Ground(start: 2.0, end: 4.0, height: NaN)])",
    )]));
}

// --- Policies ------------------------------------------------------------------------------------

#[test]
fn every_range_inverted() {
    assert_snapshot!(problems(&[
        (
            "policies",
            "(forward_speed: (2.5, 0.0), apex_height: (3.0, 0.2), energy_levels: [(0.2, 0.7), (1.3, 0.5)], \
             k: (2.0, 0.5), theta: (1.0, -1.0), exit_shift: (0.5, 0.0), stop_shift: (0.25, -0.25))",
        ),
        ("disturbances", "(wind: (gust_period: (3.0, 0.5)))"),
    ]));
}

#[test]
fn non_positive_section_length() {
    assert_snapshot!(problems(&[("policies", "(section_length: 0.0)")]));
    assert_snapshot!(
        "section_length_negative",
        problems(&[("policies", "(section_length: -0.25)")])
    );
}

#[test]
fn negative_stop_speed() {
    assert_snapshot!(problems(&[("policies", "(stop_speed: -0.5)")]));
}

#[test]
fn zero_stop_speed_is_allowed() {
    load_with(&[("policies", "(stop_speed: 0.0)")]);
}

#[test]
fn empty_energy_levels() {
    assert_snapshot!(problems(&[("policies", "(energy_levels: [])")]));
}

#[test]
fn energy_level_below_the_minimum_apex_height() {
    assert_snapshot!(problems(&[(
        "policies",
        "(apex_height: (0.3, 3.0), energy_levels: [(0.1, 0.25), (0.2, 3.0)])"
    )]));
}

#[test]
fn negative_forward_speed_non_positive_apex_height_and_gain() {
    assert_snapshot!(problems(&[(
        "policies",
        "(forward_speed: (-1.0, 2.5), apex_height: (0.0, 3.0), k: (0.0, 2.0))"
    )]));
}

#[test]
fn theta_beyond_a_quarter_turn() {
    assert_snapshot!(problems(&[("policies", "(theta: (-1.6, 1.0))")]));
}

#[test]
fn shift_range_narrower_than_a_section() {
    assert_snapshot!(problems(&[(
        "policies",
        "(section_length: 0.3, exit_shift: (0.0, 0.25), stop_shift: (-0.1, 0.1))"
    )]));
}

#[test]
fn shift_range_exactly_a_section_is_allowed() {
    load_with(&[("policies", "(section_length: 0.5, exit_shift: (0.0, 0.5))")]);
}

// --- Start and goal ------------------------------------------------------------------------------

#[test]
fn start_inside_the_terrain() {
    assert_snapshot!(problems(&[("start", "(y: 0.2, z: 0.3, yd: 0.0)")]));
}

#[test]
fn start_on_the_virtual_surface_is_allowed() {
    load_with(&[("start", "(y: 0.2, z: 0.4, yd: 1.0)")]);
}

#[test]
fn start_inside_the_actual_and_the_sensed_terrain() {
    // Actual ground 0.0 at y = 0.2, sensed 0.5: z = 0.6 is above the first, below the second.
    let sensed = "Some([Ground(start: 0.0, end: 4.0, height: 0.5)])";
    let goal = "(y: 3.5, z: 1.5, yd: 0.0)";
    assert_snapshot!(
        "start_inside_the_sensed_terrain_only",
        problems(&[
            ("sensed_terrain", sensed),
            ("start", "(y: 0.2, z: 0.6, yd: 0.0)"),
            ("goal", goal)
        ])
    );
    assert_snapshot!(
        "start_inside_both_terrains",
        problems(&[
            ("sensed_terrain", sensed),
            ("start", "(y: 0.2, z: 0.3, yd: 0.0)"),
            ("goal", goal)
        ])
    );
}

#[test]
fn goal_below_the_virtual_ground() {
    // Ground 0.3 under the goal: virtual surface at 0.7.
    assert_snapshot!(problems(&[("goal", "(y: 3.5, z: 0.5, yd: 0.0)")]));
}

#[test]
fn goal_below_the_actual_and_the_sensed_virtual_ground() {
    let sensed = "Some([Ground(start: 0.0, end: 4.0, height: 0.6)])";
    assert_snapshot!(
        "goal_below_the_sensed_ground_only",
        problems(&[
            ("sensed_terrain", sensed),
            ("goal", "(y: 3.5, z: 0.9, yd: 0.0)")
        ])
    );
    assert_snapshot!(
        "goal_below_both_grounds",
        problems(&[
            ("sensed_terrain", sensed),
            ("goal", "(y: 3.5, z: 0.6, yd: 0.0)")
        ])
    );
}

#[test]
fn start_and_goal_off_the_map() {
    assert_snapshot!(problems(&[
        ("start", "(y: -0.5, z: 1.2, yd: 0.0)"),
        ("goal", "(y: 4.5, z: 1.0, yd: 0.0)")
    ]));
}

#[test]
fn goal_out_of_the_policies_reach() {
    // 0.02 m above the virtual surface (apex heights start at 0.05), 3.8 m above it (they end at
    // 3.5), and faster than 2.5 m/s.
    assert_snapshot!(
        "goal_too_low",
        problems(&[("goal", "(y: 3.5, z: 0.72, yd: 0.0)")])
    );
    assert_snapshot!(
        "goal_too_high",
        problems(&[("goal", "(y: 3.5, z: 4.5, yd: 0.0)")])
    );
    assert_snapshot!(
        "goal_too_fast",
        problems(&[("goal", "(y: 3.5, z: 1.0, yd: -3.0)")])
    );
}

#[test]
fn stopping_goal_over_a_hole() {
    assert_snapshot!(problems(&[("goal", "(y: 2.2, z: 1.0, yd: 0.2)")]));
    // Passing over the hole at speed is fine.
    load_with(&[("goal", "(y: 2.2, z: 1.0, yd: 1.0)")]);
}

// --- Simulation ----------------------------------------------------------------------------------

#[test]
fn non_positive_goal_tolerance() {
    assert_snapshot!(problems(&[("goal_tolerance", "(y: 0.0, z: -0.05)")]));
}

#[test]
fn negative_standard_deviations() {
    assert_snapshot!(problems(&[(
        "disturbances",
        "(measurement_noise: (y: -0.01, z: 0.0, yd: -0.02), actuation_error: (k: -0.1, theta: -0.01, dy: -0.001))",
    )]));
}

#[test]
fn gusts_without_components() {
    assert_snapshot!(problems(&[(
        "disturbances",
        "(wind: (gust_amplitude: 0.5, gust_components: 0))"
    )]));
    // No gusts: zero components are fine.
    load_with(&[(
        "disturbances",
        "(wind: (gust_amplitude: 0.0, gust_components: 0))",
    )]);
}

#[test]
fn bad_gusts() {
    assert_snapshot!(problems(&[(
        "disturbances",
        "(wind: (gust_amplitude: -1.0, gust_period: (0.0, 2.0), gust_components: 5000))",
    )]));
}

#[test]
fn zero_max_hops() {
    assert_snapshot!(problems(&[("max_hops", "0")]));
}

#[test]
fn non_positive_time_step() {
    assert_snapshot!(problems(&[("time_step", "0.0")]));
    assert_snapshot!("time_step_negative", problems(&[("time_step", "-0.001")]));
}

#[test]
fn empty_name() {
    assert_snapshot!(problems(&[("name", r#""  ""#)]));
}

// --- All problems of a file ----------------------------------------------------------------------

#[test]
fn every_problem_of_a_file_is_reported() {
    let (name, text) = read("scenarios/invalid/many_problems.ron");
    let err = load(&name, &text).unwrap_err();
    let ScenarioError::Invalid {
        source_name,
        problems,
    } = &err
    else {
        panic!("{err:?}")
    };
    assert_eq!(source_name, "scenarios/invalid/many_problems.ron");
    assert_eq!(problems.len(), err.to_string().lines().count());
    assert!(problems.len() >= 10, "{err}");
    assert!(
        err.to_string()
            .lines()
            .all(|l| l.starts_with("scenarios/invalid/many_problems.ron:"))
    );
    // Every problem of that file names a field written in it: each has its line and column.
    assert!(
        problems.iter().all(|p| p.location.is_some()),
        "{problems:#?}"
    );
    assert_eq!(problems[0].field, "terrain[1].start");
    assert_eq!(problems[0].value, "0.8");
    assert_snapshot!(err.to_string());
}

// --- Planner -------------------------------------------------------------------------------------

#[test]
fn planner_weights() {
    assert_snapshot!(problems(&[(
        "planner",
        "(step_cost: 0.0, safety_weight: -1.0, height_weight: NaN)"
    )]));
}

#[test]
fn planner_weights_default_individually() {
    let s = load_with(&[("planner", "(safety_weight: 2.0)")]);
    assert_eq!(s.planner.safety_weight, 2.0);
    assert_eq!(
        s.planner.step_cost,
        hop_planner::PlannerOptions::default().step_cost
    );
    assert_eq!(
        s.planner.height_weight,
        hop_planner::PlannerOptions::default().height_weight
    );
}

#[test]
fn absurd_hop_limit() {
    assert_snapshot!(problems(&[("max_hops", "1000000000")]));
}

// --- Plant ---------------------------------------------------------------------------------------

#[test]
fn bad_slip_parameters_name_their_field() {
    for (plant, field) in [
        ("Slip(stiffness: -5.0)", "plant.stiffness"),
        ("Slip(stiffness: 50000.0)", "plant.stiffness"),
        ("Slip(stiffness: 10.0)", "plant.stiffness"),
        ("Slip(damping: 200.0)", "plant.damping"),
        (
            "Slip(limits: (touchdown_angle: (0.1, 0.5)))",
            "plant.limits.touchdown_angle",
        ),
        (
            "Slip(limits: (stiffness: (3000.0, 1000.0)))",
            "plant.limits.stiffness",
        ),
        ("Slip(min_leg_fraction: 1.5)", "plant.min_leg_fraction"),
        // Hung `run` in the stance integration (a step for the stiff spring, a time budget for
        // the soft one).
        (
            "Slip(limits: (stiffness: (2000.0, 1e15)))",
            "plant.limits.stiffness",
        ),
        (
            "Slip(limits: (stiffness: (1e-300, 16000.0)))",
            "plant.limits.stiffness",
        ),
    ] {
        let text = problems(&[("plant", plant)]);
        assert!(
            text.lines().any(|l| l.contains(&format!(": {field} = "))),
            "{plant}: no problem names {field}:\n{text}"
        );
    }
}

#[test]
fn slip_plant_defaults_load() {
    let scenario = load_with(&[("plant", "Slip()")]);
    assert_eq!(
        scenario.plant,
        hop_sim::Plant::Slip(hop_slip::SlipParams::default())
    );
    assert!(!scenario.slip_policy_limits);
    assert!(scenario.slip_recovery);
    // The SLIP-derived limits are taken: on today's defaults their `theta` (+-0.060) leaves
    // every goal set of this course empty, and the dry run (which generates with them, as `run`
    // does) says so (`docs/slip.md`, "Policy limits for a SLIP").
    let derived = problems(&[("plant", "Slip(policy_limits: Derived)")]);
    assert!(
        derived.contains("plant.policy_limits: Derived"),
        "{derived}"
    );
    assert!(!load_with(&[("plant", "Slip(recovery: false)")]).slip_recovery);
    assert_eq!(load_with(&[]).plant, hop_sim::Plant::Ball);
}
