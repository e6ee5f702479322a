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
        t.contains("scenarios/invalid/missing_comma.ron:5:5: expected comma"),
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
