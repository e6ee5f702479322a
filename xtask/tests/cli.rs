//! The command line, end to end: what a user types and what they get.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn xtask(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

fn text(out: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hop-xtask-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn check_accepts_the_repository_scenarios() {
    let files: Vec<String> = std::fs::read_dir(root().join("scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .map(|p| p.strip_prefix(root()).unwrap().display().to_string())
        .collect();
    assert!(files.len() >= 4, "{files:?}");
    let mut args = vec!["check"];
    args.extend(files.iter().map(String::as_str));
    let out = xtask(&args);
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(
        text(&out).matches("ok  ").count(),
        files.len(),
        "{}",
        text(&out)
    );
}

#[test]
fn check_fails_with_line_and_column_on_a_malformed_file_and_goes_on() {
    let out = xtask(&[
        "check",
        "scenarios/invalid/missing_comma.ron",
        "scenarios/missing.ron",
        "scenarios/fig7.ron",
    ]);
    let t = text(&out);
    assert!(!out.status.success(), "{t}");
    assert!(
        t.contains("scenarios/invalid/missing_comma.ron:5:5: after model: expected comma"),
        "{t}"
    );
    assert!(t.contains("scenarios/missing.ron: cannot read"), "{t}");
    assert!(
        t.contains("ok  scenarios/fig7.ron"),
        "the files after a bad one are still checked: {t}"
    );
    assert!(t.contains("2 of 3 scenario files failed"), "{t}");
}

#[test]
fn policies_reports_1440_on_the_40_section_scenario() {
    let dir = scratch("policies");
    let json = dir.join("policies.json");
    let out = xtask(&[
        "policies",
        "scenarios/fig7.ron",
        "--json",
        json.to_str().unwrap(),
    ]);
    let t = text(&out);
    assert!(out.status.success(), "{t}");
    assert!(t.contains("1440 policies over 40 sections"), "{t}");
    let table: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let rows = table.as_array().unwrap();
    assert_eq!(rows.len(), 1440);
    assert_eq!(rows[17 * 36 + 2]["name"], "s17.ff.e2");
    for field in [
        "id", "name", "section", "kind", "level", "speed_in", "energy", "h_min", "k", "theta", "dy",
    ] {
        assert!(rows[0].get(field).is_some(), "missing {field}");
    }
}

#[test]
fn run_prints_the_table_and_writes_figure_and_trace() {
    let dir = scratch("run");
    let (figure, trace) = (dir.join("fig9.svg"), dir.join("fig9.json"));
    let out = xtask(&[
        "run",
        "scenarios/fig9.ron",
        "--figure",
        figure.to_str().unwrap(),
        "--trace",
        trace.to_str().unwrap(),
    ]);
    let t = text(&out);
    assert!(out.status.success(), "{t}");
    assert!(t.contains("1440 policies on 40 sections"), "{t}");
    let row = |label: &str| {
        t.lines()
            .find(|l| l.starts_with(label))
            .unwrap_or_default()
            .to_string()
    };
    assert!(row("reactive ").contains("reached_goal"), "{t}");
    assert!(row("open_loop ").contains("crashed"), "{t}");
    let svg = std::fs::read_to_string(&figure).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("reactive") && svg.contains("open_loop"));
    let trace: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&trace).unwrap()).unwrap();
    let policies = trace["policies"].as_array().unwrap();
    assert_eq!(policies.len(), 1440);
    for field in [
        "id", "name", "kind", "y_start", "y_end", "height", "k", "theta", "dy", "priority", "goal",
    ] {
        assert!(policies[0].get(field).is_some(), "policy field {field}");
    }
    let runs = trace["runs"].as_array().unwrap();
    let controllers: Vec<&str> = runs
        .iter()
        .map(|r| r["controller"].as_str().unwrap())
        .collect();
    assert_eq!(controllers, ["ideal", "reactive", "open_loop"]);
    assert_eq!(runs[0]["outcome"], "reached_goal");
    assert_eq!(runs[1]["outcome"], "reached_goal");
    assert_eq!(runs[2]["outcome"], "crashed");
    let first = &runs[0]["apexes"][0];
    for field in ["state", "measured", "policy", "control", "touchdown"] {
        assert!(first.get(field).is_some(), "apex field {field}");
    }
    assert!(
        runs[2]["apexes"][0]["policy"].is_null(),
        "open loop has no policy"
    );
}

#[test]
fn run_on_a_bad_file_exits_cleanly_with_the_problem() {
    let out = xtask(&["run", "scenarios/invalid/many_problems.ron"]);
    let t = text(&out);
    assert!(!out.status.success());
    assert!(t.contains("policies.k = (2.0, 0.5)"), "{t}");
    assert!(!t.contains("panicked"), "{t}");
}

/// A small valid scenario (336 policies) named `name`, described `description` (RON string
/// literals, quotes included).
fn small_scenario(name: &str, description: &str, extra: &str) -> String {
    format!(
        r#"Scenario(
    name: {name},
    description: {description},
    model: (mass: 1.0, gravity: 9.81, leg_length: 0.4),
    terrain: [Ground(start: 0.0, end: 2.0, height: 0.0), Hole(start: 2.0, end: 2.5), Ground(start: 2.5, end: 4.0, height: 0.3)],
    start: (y: 0.2, z: 1.2, yd: 0.0),
    goal: (y: 3.5, z: 1.0, yd: 0.0),
    {extra}
)
"#
    )
}

fn xtask_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn the_default_figure_is_the_file_stem_inside_out_whatever_the_name() {
    let dir = scratch("stem");
    let work = dir.join("work");
    std::fs::create_dir_all(&work).unwrap();
    let file = work.join("my scenario.ron");
    std::fs::write(
        &file,
        small_scenario(
            r#""../escaped""#,
            r#""<tspan>&amp; \"quoted\" 'single' </text> ]]>""#,
            "",
        ),
    )
    .unwrap();
    let out = xtask_in(
        &work,
        &["run", file.to_str().unwrap(), "--threads", "100000"],
    );
    assert!(out.status.success(), "{}", text(&out));
    let figure = work.join("out/my_scenario.svg");
    assert!(figure.exists(), "{}", text(&out));
    assert!(!dir.join("escaped.svg").exists());
    assert!(!work.join("escaped.svg").exists());
    // --threads is capped, with a message.
    assert!(
        text(&out).contains("--threads 100000 is outside"),
        "{}",
        text(&out)
    );
    // The SVG is well-formed XML and the title reads back as written.
    let svg = std::fs::read_to_string(&figure).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{e}"));
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.descendants().filter_map(|t| t.text()).collect())
        .collect();
    assert!(
        texts
            .iter()
            .any(|t| t.contains("../escaped: <tspan>&amp; \"quoted\" 'single' </text> ]]>")),
        "{texts:?}"
    );
}

/// `sweep` named its files after the scenario's `name` (a name `../escaped/x` wrote outside
/// `--out`); it follows the FILE's stem as `run` does, and its figure is well-formed XML.
#[test]
fn sweep_files_are_named_after_the_file_stem_inside_out() {
    let dir = scratch("sweep-stem");
    let file = dir.join("my course.ron");
    std::fs::write(&file, small_scenario(r#""../escaped/x""#, r#""<b>&""#, "")).unwrap();
    let out_dir = dir.join("a/b");
    let out = xtask(&[
        "sweep",
        file.to_str().unwrap(),
        "--vary",
        "disturbances.wind.constant=0:0.1:2",
        "--trials",
        "2",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    for ext in ["csv", "svg"] {
        assert!(
            out_dir.join(format!("my_course-sweep.{ext}")).exists(),
            "{}",
            text(&out)
        );
    }
    assert!(!dir.join("a/escaped").exists() && !dir.join("escaped").exists());
    let svg = std::fs::read_to_string(out_dir.join("my_course-sweep.svg")).unwrap();
    roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn check_refuses_a_nul_in_the_name_and_notes_a_rounded_theta() {
    let dir = scratch("nul");
    let bad = dir.join("nul.ron");
    std::fs::write(&bad, small_scenario(r#""a\u{0}b""#, r#""""#, "")).unwrap();
    let rounded = dir.join("theta.ron");
    std::fs::write(
        &rounded,
        small_scenario(
            r#""theta""#,
            r#""""#,
            "policies: (theta: (-1.5707963267949, 1.5707963267949)),",
        ),
    )
    .unwrap();
    let out = xtask(&["check", bad.to_str().unwrap(), rounded.to_str().unwrap()]);
    assert!(!out.status.success());
    let t = text(&out);
    assert!(t.contains("nul.ron:2:11: name = "), "{t}");
    assert!(t.contains("must not contain control characters"), "{t}");
    assert!(t.contains("ok  "), "{t}");
    assert!(
        t.contains("theta.ron:8:23: policies.theta = (-1.5707963267949, 1.5707963267949)"),
        "{t}"
    );
    assert!(t.contains("taken as pi/2"), "{t}");
}

#[test]
fn study_refuses_more_steps_than_the_limit() {
    let dir = scratch("study-steps");
    let file = dir.join("s.ron");
    std::fs::write(&file, small_scenario(r#""s""#, r#""""#, "time_step: 1e-5,")).unwrap();
    let out = xtask(&["study", file.to_str().unwrap(), "--seeds", "1000"]);
    assert!(!out.status.success());
    let t = text(&out);
    assert!(
        t.contains("more than limits.simulation_steps = 100000000"),
        "{t}"
    );
}

/// `check` and `run` agree on every file of `scenarios/invalid/`: both refuse it, with the same
/// messages, before any work.
#[test]
fn check_and_run_refuse_every_invalid_file_alike() {
    let mut files: Vec<String> = std::fs::read_dir(root().join("scenarios/invalid"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .map(|p| p.strip_prefix(root()).unwrap().display().to_string())
        .collect();
    files.sort();
    assert!(files.len() >= 12, "{files:?}");
    for f in &files {
        let check = xtask(&["check", f]);
        let run = xtask(&["run", f, "--figure", "/dev/null"]);
        assert!(!check.status.success() && !run.status.success(), "{f}");
        let check_lines: Vec<String> = String::from_utf8_lossy(&check.stdout)
            .lines()
            .map(str::to_owned)
            .collect();
        let run_text = String::from_utf8_lossy(&run.stderr).into_owned();
        let run_lines: Vec<String> = run_text
            .trim_start_matches("error: ")
            .lines()
            .map(str::to_owned)
            .collect();
        assert_eq!(check_lines, run_lines, "{f}");
    }
}

/// Flags out of range and a sensed-map error too wide to draw: a clean exit with an error naming
/// the flag or the field, before any work (these used to panic, hang or print `NaN%`).
#[test]
fn bad_flags_and_undrawable_map_errors_exit_cleanly_naming_them() {
    let dir = scratch("bad-flags");
    let wide = dir.join("wide.ron");
    std::fs::write(
        &wide,
        small_scenario(
            r#""wide""#,
            r#""""#,
            "disturbances: (sensed_height_error: 1e308),",
        ),
    )
    .unwrap();
    let wide = wide.to_str().unwrap();
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let figure = dir.join("figure.svg");
    let figure = figure.to_str().unwrap();
    for (args, expected) in [
        (
            vec![
                "sweep",
                "scenarios/fig7.ron",
                "--trials",
                "2",
                "--start-spread",
                "1e308,0,0",
                "--out",
                out,
            ],
            "--start-spread",
        ),
        (
            vec![
                "sweep",
                "scenarios/fig7.ron",
                "--trials",
                "18446744073709551615",
                "--vary",
                "disturbances.wind.constant=0:1:2",
                "--out",
                out,
            ],
            "--trials must be from 1 to 1000000",
        ),
        (
            vec![
                "sweep",
                "scenarios/fig7.ron",
                "--vary",
                "disturbances.wind.constant=0:1:2",
                "--vary",
                "disturbances.wind.constant=0:1:3",
                "--out",
                out,
            ],
            "disturbances.wind.constant is varied twice",
        ),
        (
            vec![
                "slip-deadbeat",
                "scenarios/fig9-slip.ron",
                "--min-section",
                "NaN",
                "--figure",
                figure,
            ],
            "--min-section",
        ),
        (
            vec![
                "slip-deadbeat",
                "scenarios/fig9-slip.ron",
                "--samples",
                "0",
                "--figure",
                figure,
            ],
            "--samples",
        ),
        (
            vec![
                "study",
                "scenarios/fig7.ron",
                "--seeds",
                "0",
                "--figure",
                figure,
            ],
            "--seeds must be at least 1",
        ),
        (
            vec![
                "study",
                "scenarios/fig7.ron",
                "--first-seed",
                "18446744073709551614",
                "--seeds",
                "3",
                "--figure",
                figure,
            ],
            "--first-seed 18446744073709551614 with --seeds 3",
        ),
        (
            vec![
                "coverage",
                "scenarios/fig7.ron",
                "--speed",
                "NaN",
                "--out",
                out,
            ],
            "--speed",
        ),
        (
            vec!["run", wide, "--figure", figure],
            "disturbances.sensed_height_error",
        ),
        (
            vec!["study", wide, "--seeds", "3", "--figure", figure],
            "disturbances.sensed_height_error",
        ),
    ] {
        let o = xtask(&args);
        let t = text(&o);
        assert!(!o.status.success(), "{args:?}: {t}");
        assert_eq!(o.status.code(), Some(1), "{args:?}: {t}");
        assert!(!t.contains("panicked"), "{args:?}: {t}");
        assert!(t.contains(expected), "{args:?}: {t}");
    }
    assert!(
        !Path::new(figure).exists(),
        "no figure for a refused command"
    );
}

/// A start in no policy's domain: the table says so, and that the open loop had nothing to
/// replay (it used to read as a bare `out_of_hops`).
#[test]
fn run_from_a_start_in_no_domain_says_why_each_controller_stopped() {
    let dir = scratch("no-domain");
    let file = dir.join("low-start.ron");
    let scenario = small_scenario(r#""low-start""#, r#""""#, "").replace(
        "start: (y: 0.2, z: 1.2, yd: 0.0)",
        "start: (y: 0.5, z: 0.45, yd: 0.0)",
    );
    assert!(scenario.contains("z: 0.45"));
    std::fs::write(&file, scenario).unwrap();
    let figure = dir.join("low-start.svg");
    let out = xtask(&[
        "run",
        file.to_str().unwrap(),
        "--figure",
        figure.to_str().unwrap(),
    ]);
    let t = text(&out);
    assert!(out.status.success(), "{t}");
    let row = |label: &str| {
        t.lines()
            .find(|l| l.starts_with(label))
            .unwrap_or_default()
            .to_string()
    };
    assert!(
        row("reactive ").contains("no_policy")
            && row("reactive ").contains("no policy's domain holds the start apex"),
        "{t}"
    );
    assert!(
        row("open_loop ").contains("nothing to replay (the ideal run made no hop)"),
        "{t}"
    );
    assert!(t.contains("reactive policy sequence: (none)"), "{t}");
}

/// A trace with a mapping run keeps the documented key order (`docs/trace.md`): the mapping log
/// is added through a `serde_json::Value`, whose map sorted every object's keys alphabetically.
#[test]
fn a_mapping_trace_keeps_the_documented_key_order() {
    let dir = scratch("mapping-trace");
    let (figure, trace) = (dir.join("m20.svg"), dir.join("m20.json"));
    let out = xtask(&[
        "run",
        "scenarios/fig9-off-m20.ron",
        "--figure",
        figure.to_str().unwrap(),
        "--trace",
        trace.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let json = std::fs::read_to_string(&trace).unwrap();
    let at = |key: &str| {
        json.find(&format!("\"{key}\""))
            .unwrap_or_else(|| panic!("no {key}"))
    };
    assert!(at("version") < at("scenario") && at("scenario") < at("plant"));
    assert!(at("plant") < at("policies") && at("policies") < at("runs"));
    // A run's own fields too: `controller` before `outcome` before `apexes`.
    assert!(at("controller") < at("outcome") && at("outcome") < at("apexes"));
    let trace: serde_json::Value = serde_json::from_str(&json).unwrap();
    let runs = trace["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    assert_eq!(runs[3]["controller"], "mapping");
    assert!(runs[3]["mapping"].as_array().is_some_and(|m| !m.is_empty()));
}

/// `bench --repair` tabulates a mapping file's repairs with the file's and the paper's envelope,
/// each equal to its rebuild, and says whether the median meets the target; a round count of 0
/// is refused by name.
#[test]
fn bench_repair_tabulates_both_envelopes_against_the_target() {
    let out = xtask(&[
        "bench",
        "--repair",
        "--rounds",
        "1",
        "scenarios/fig9-off-m20.ron",
    ]);
    let t = text(&out);
    assert!(out.status.success(), "{t}");
    for want in [
        "| fig9-off-m20 | file | 1440 |",
        "| fig9-off-m20 | paper | 960 |",
        "file envelope: median repair over 1 map changes",
        "paper envelope: median repair over 1 map changes",
        "(target under 20.0 ms: ",
    ] {
        assert!(t.contains(want), "missing {want:?} in\n{t}");
    }
    assert!(!t.contains("| NO |"), "{t}");
    let out = xtask(&["bench", "--repair", "--rounds", "0"]);
    assert!(!out.status.success());
    assert!(text(&out).contains("--rounds"), "{}", text(&out));
}
