//! The SVG figures: well formed, labelled, small; bad input is an error, not a panic.

use hop_dynamics::{Apex, Vector2};
use hop_report::{
    CrossSection, Error, RunFigure, SliceReach, Trajectory, coverage_figures,
    cross_sections_for_run, residual_figure, run_figure, scan_figure,
};

use crate::common::{
    GOAL, START, check_svg, crash_run, fixture, labelled_run, open_loop_run, other_terrain,
};

#[test]
fn run_figure_is_well_formed_and_labelled() {
    let f = fixture();
    let (open, reactive, crash) = (open_loop_run(), labelled_run(), crash_run());
    let policies = &f.generated.policies;
    let sections = cross_sections_for_run(&reactive, policies);
    assert_eq!(sections.len(), reactive.apexes.len() - 1);
    assert!(sections[0].previous_goal.is_none());
    assert!(sections[1].previous_goal.is_some());
    let crash_point = match crash.outcome {
        hop_sim::Outcome::Crashed { point, .. } => Some(point),
        _ => None,
    };
    let svg = run_figure(&RunFigure {
        title: "Tiny run & <test>".to_string(),
        model: &f.model,
        actual: &f.terrain,
        sensed: &f.terrain,
        learned: None,
        leg_length: f.params.leg_length(),
        trajectories: vec![
            Trajectory {
                label: "ideal",
                path: &open.path,
                crash: None,
                recoveries: &[],
            },
            Trajectory {
                label: "open_loop",
                path: &crash.path,
                crash: crash_point,
                recoveries: &[],
            },
            Trajectory {
                label: "reactive",
                path: &reactive.path,
                crash: None,
                recoveries: &[],
            },
        ],
        cross_sections: sections,
        start: START,
        goal: GOAL,
    })
    .expect("draws");
    let counts = check_svg(&svg);
    for label in [
        "reactive",
        "open_loop",
        "ideal",
        "actual ground",
        "domain D",
        "goal set G_f",
        "crash",
        "y (m)",
        "z (m)",
    ] {
        assert!(svg.contains(label), "legend label {label} missing");
    }
    assert!(
        svg.contains("Tiny run &amp; &lt;test&gt;"),
        "title not escaped"
    );
    assert!(
        !svg.contains("sensed ground"),
        "sensed drawn although equal to actual"
    );
    assert!(counts.get("rect").copied().unwrap_or(0) > 10, "{counts:?}");
    assert!(
        counts.get("polyline").copied().unwrap_or(0) >= 5,
        "{counts:?}"
    );
    assert!(counts.get("text").copied().unwrap_or(0) > 10, "{counts:?}");
    assert!(svg.contains("font-family=\"sans-serif\""));
    assert!(svg.len() < 2_000_000, "{} bytes", svg.len());
}

#[test]
fn run_figure_draws_the_sensed_ground_when_it_differs_and_stays_small() {
    let f = fixture();
    let actual = other_terrain();
    let reactive = labelled_run();
    // Thirty cross sections (the same few repeated) must stay well under 2 MB.
    let mut sections: Vec<CrossSection<'_>> = Vec::new();
    while sections.len() < 30 {
        sections.extend(cross_sections_for_run(&reactive, &f.generated.policies));
    }
    let svg = run_figure(&RunFigure {
        title: "sensed".to_string(),
        model: &f.model,
        actual: &actual,
        sensed: &f.terrain,
        learned: None,
        leg_length: 0.4,
        trajectories: vec![Trajectory {
            label: "reactive",
            path: &reactive.path,
            crash: None,
            recoveries: &[],
        }],
        cross_sections: sections,
        start: START,
        goal: GOAL,
    })
    .unwrap();
    check_svg(&svg);
    assert!(svg.contains("sensed ground"));
    assert!(svg.len() < 2_000_000, "{} bytes", svg.len());
}

#[test]
fn run_figure_draws_the_mapping_runs_final_map_where_it_is_still_wrong() {
    let f = fixture();
    let reactive = labelled_run();
    // The actual ground cut into cells (as a map on its section lattice): not drawn.
    let cut: Vec<hop_terrain::PieceSpec> = f
        .terrain
        .pieces()
        .iter()
        .flat_map(|p| {
            let mid = 0.5 * (p.start + p.end);
            [
                hop_terrain::PieceSpec {
                    end: mid,
                    ..(*p).into()
                },
                hop_terrain::PieceSpec {
                    start: mid,
                    ..(*p).into()
                },
            ]
        })
        .collect();
    let same = hop_terrain::Terrain::new(&cut).unwrap();
    let wrong = other_terrain();
    let draw = |learned: &hop_terrain::Terrain| {
        run_figure(&RunFigure {
            title: "mapping".to_string(),
            model: &f.model,
            actual: &f.terrain,
            sensed: &f.terrain,
            learned: Some(learned),
            leg_length: 0.4,
            trajectories: vec![Trajectory {
                label: "mapping",
                path: &reactive.path,
                crash: None,
                recoveries: &[],
            }],
            cross_sections: Vec::new(),
            start: START,
            goal: GOAL,
        })
        .unwrap()
    };
    let svg = draw(&wrong);
    check_svg(&svg);
    assert!(svg.contains("map at the end"));
    assert!(!draw(&same).contains("map at the end"));
}

#[test]
fn run_figure_rings_the_apexes_of_recovery_hops() {
    let f = fixture();
    let reactive = labelled_run();
    let draw = |recoveries: &[Vector2]| {
        run_figure(&RunFigure {
            title: "recovery".to_string(),
            model: &f.model,
            actual: &f.terrain,
            sensed: &f.terrain,
            learned: None,
            leg_length: 0.4,
            trajectories: vec![Trajectory {
                label: "reactive",
                path: &reactive.path,
                crash: None,
                recoveries,
            }],
            cross_sections: Vec::new(),
            start: START,
            goal: GOAL,
        })
        .unwrap()
    };
    let apexes = [Vector2::new(1.0, 1.0), Vector2::new(2.0, 1.1)];
    let svg = draw(&apexes);
    check_svg(&svg);
    assert!(svg.contains("recovery hop from this apex"));
    let plain = draw(&[]);
    assert!(!plain.contains("recovery hop"));
    // One ring per apex, plus the legend's.
    let circles = |s: &str| s.matches("<circle").count();
    assert_eq!(circles(&svg), circles(&plain) + apexes.len() + 1);
    // From a run: the apexes whose SLIP command is a recovery, none for the ball.
    assert!(hop_report::recovery_apexes(&reactive).is_empty());
    let record = |y: f64, recovery: bool| {
        let mut command = hop_sim::Command::slip(hop_slip::SlipControl::new(0.0, 4000.0, 4000.0));
        if let Some(slip) = command.slip.as_mut() {
            slip.recovery = recovery;
        }
        hop_sim::ApexRecord {
            state: Apex::new(y, 1.0, 0.5),
            measured: Apex::new(y, 1.0, 0.5),
            command: Some(command),
            applied: None,
            touchdown: None,
            liftoff: None,
            time: 0.0,
            touchdown_time: None,
            touchdown_velocity: None,
            liftoff_velocity: None,
            slip: None,
        }
    };
    let run = hop_sim::Run {
        apexes: vec![record(0.5, false), record(1.5, true), record(2.5, false)],
        outcome: hop_sim::Outcome::OutOfHops,
        path: Vec::new(),
    };
    assert_eq!(
        hop_report::recovery_apexes(&run),
        vec![Vector2::new(1.5, 1.0)]
    );
}

#[test]
fn run_figure_survives_odd_input() {
    let f = fixture();
    let weird = [
        Vector2::new(f64::NAN, 1.0),
        Vector2::new(0.0, 1.0),
        Vector2::new(1e6, 1e6),
        Vector2::new(0.5, f64::INFINITY),
        Vector2::new(0.6, 0.9),
    ];
    let p = &f.generated.policies[0];
    let svg = run_figure(&RunFigure {
        title: String::new(),
        model: &f.model,
        actual: &f.terrain,
        sensed: &f.terrain,
        learned: None,
        leg_length: 0.4,
        trajectories: vec![Trajectory {
            label: "anything",
            path: &weird,
            crash: Some(Vector2::new(f64::NAN, 0.0)),
            recoveries: &[],
        }],
        cross_sections: vec![CrossSection {
            speed: f64::NAN,
            domain: p,
            previous_goal: Some(p),
        }],
        start: Apex::new(f64::NAN, 0.0, 0.0),
        goal: Apex::new(1e9, -1e9, 0.0),
    })
    .unwrap();
    check_svg(&svg);
    let bad = run_figure(&RunFigure {
        title: String::new(),
        model: &f.model,
        actual: &f.terrain,
        sensed: &f.terrain,
        learned: None,
        leg_length: f64::NAN,
        trajectories: vec![],
        cross_sections: vec![],
        start: START,
        goal: GOAL,
    });
    assert!(matches!(bad, Err(Error::InvalidInput(_))));
}

#[test]
fn coverage_figures_are_well_formed_with_areas() {
    let f = fixture();
    let speeds = [1.0, -2.0, 0.0, 2.0];
    let c = coverage_figures(&f.model, &f.generated.policies, &f.terrain, &speeds).unwrap();
    assert_eq!(c.slices.len(), speeds.len());
    // The table and the small multiples go by increasing speed (they followed the order given).
    let mut sorted = speeds;
    sorted.sort_by(f64::total_cmp);
    for (s, speed) in c.slices.iter().zip(sorted) {
        assert_eq!(s.speed, speed);
        assert!(s.domain_area > 0.1, "{s:?}");
        assert!(s.goal_area >= 0.0 && s.goal_area <= s.domain_area, "{s:?}");
    }
    for (svg, labels) in [
        (&c.domain_slice, &["D_g", "1.00 m/s", "actual ground"][..]),
        (&c.domains, &["D_g", "-2.00 m/s", "2.00 m/s", "covered"][..]),
        (&c.goals, &["G_g", "D_g", "0.00 m/s"][..]),
    ] {
        let counts = check_svg(svg);
        for l in labels {
            assert!(svg.contains(l), "label {l} missing");
        }
        assert!(counts.get("rect").copied().unwrap_or(0) > 50, "{counts:?}");
        assert!(
            counts.get("polyline").copied().unwrap_or(0) > 2,
            "{counts:?}"
        );
        assert!(svg.len() < 3_000_000, "{} bytes", svg.len());
    }
    // Fig. 5 is the first speed given; its panels in Fig. 4 come in the order of the speeds.
    let first = c.slices.iter().find(|s| s.speed == speeds[0]).unwrap();
    assert!(
        c.domain_slice
            .contains(&format!("{:.2} m²", first.domain_area))
    );
    let at = |label: &str| c.domains.find(label).unwrap();
    assert!(at("-2.00 m/s") < at("0.00 m/s") && at("0.00 m/s") < at("1.00 m/s"));
}

#[test]
fn coverage_rejects_bad_speeds() {
    let f = fixture();
    let p = &f.generated.policies;
    assert!(matches!(
        coverage_figures(&f.model, p, &f.terrain, &[]),
        Err(Error::InvalidInput(_))
    ));
    assert!(matches!(
        coverage_figures(&f.model, p, &f.terrain, &[1.0, f64::NAN]),
        Err(Error::InvalidInput(_))
    ));
    assert!(matches!(
        coverage_figures(&f.model, p, &f.terrain, &[0.0; 33]),
        Err(Error::InvalidInput(_))
    ));
    // No policies at all: empty but valid figures.
    let c = coverage_figures(&f.model, &[], &f.terrain, &[0.0]).unwrap();
    assert_eq!(c.slices[0].domain_area, 0.0);
    check_svg(&c.goals);
}

#[test]
fn scan_figure_counts_the_pairs_reached_from_the_whole_slice() {
    let pair = |speed, slice, reached| SliceReach {
        speed,
        slice,
        reached,
    };
    let ball = [
        pair(0.2, 0.25, 0.01),
        pair(1.0, 0.25, 0.25),
        pair(2.0, 0.25, 0.0),
    ];
    // An empty slice, a non-finite speed and a non-finite length are left out, not drawn.
    let banded = [
        pair(0.5, 0.01, 0.0096),
        pair(0.6, 0.0, 0.0),
        pair(f64::NAN, 0.01, 0.01),
        pair(0.7, 0.01, f64::INFINITY),
    ];
    assert_eq!(ball[0].percent(), Some(4.0));
    assert_eq!(banded[1].percent(), None);
    assert_eq!(banded[3].percent(), None);
    let svg = scan_figure(
        "scan & <test>",
        &[("ball", &ball), ("banded", &banded)],
        95.0,
    )
    .unwrap();
    check_svg(&svg);
    assert!(svg.contains("scan &amp; &lt;test&gt;"));
    assert!(
        svg.contains("ball: 1 of 3 pairs reached from &gt;= 95% of the slice"),
        "{svg}"
    );
    assert!(svg.contains("banded: 1 of 1 pairs reached from &gt;= 95% of the slice"));
    assert!(svg.contains("target: 95%"));
    // One filled circle per drawn pair, one per legend entry.
    assert_eq!(svg.matches("<circle").count(), 4 + 2);
    // Nothing to draw is still a figure.
    check_svg(&scan_figure("empty", &[], 95.0).unwrap());
}

#[test]
fn residual_figure_draws_one_curve_per_setting() {
    let one = [1e-12, 1e-8, 0.1, f64::INFINITY];
    let svg = residual_figure("residuals", &[("ball", &one), ("none", &[])], 1e-6).unwrap();
    check_svg(&svg);
    assert!(svg.contains("ball (3 solves)"), "{svg}");
    assert!(!svg.contains("none ("), "an empty setting has no curve");
    assert!(svg.contains("solved: residual &lt;= 1e-6"));
}
