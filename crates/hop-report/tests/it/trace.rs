//! The JSON trace: documented fields, nulls, round trip.

use hop_dynamics::{Apex, Control, Vector2};
use hop_report::{InstanceInfo, TRACE_VERSION, Trace, TraceInput, trace, trace_json};
use hop_sim::{ApexRecord, Command, Outcome, Run};
use serde_json::Value;

use crate::common::{crash_run, fixture, labelled_run, open_loop_run};

fn instances() -> Vec<Option<InstanceInfo>> {
    vec![
        Some(InstanceInfo {
            priority: 2.5,
            goal: Apex::new(0.4, 0.9, 0.5),
            prepares: Some(7),
        }),
        Some(InstanceInfo {
            priority: f64::NAN,
            goal: Apex::new(0.5, 1.0, 0.0),
            prepares: None,
        }),
        None,
    ]
}

fn f64_of(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn assert_vec(v: &Value, expected: &[f64]) {
    let a = v.as_array().unwrap_or_else(|| panic!("not an array: {v}"));
    assert_eq!(a.len(), expected.len());
    for (x, e) in a.iter().zip(expected) {
        assert_eq!(f64_of(x), *e);
    }
}

#[test]
fn trace_has_the_documented_fields_and_values() {
    let f = fixture();
    let (open, labelled, crash) = (open_loop_run(), labelled_run(), crash_run());
    let instances = instances();
    let runs = [
        ("open_loop", &open),
        ("reactive", &labelled),
        ("reactive", &crash),
    ];
    let json = trace_json(&TraceInput {
        scenario: "tiny",
        policies: &f.generated.policies,
        instances: &instances,
        runs: &runs,
    });
    let v: Value = serde_json::from_str(&json).expect("valid JSON");
    assert_eq!(v["version"], 1);
    assert_eq!(TRACE_VERSION, 1);
    assert_eq!(v["scenario"], "tiny");

    let policies = v["policies"].as_array().unwrap();
    assert_eq!(policies.len(), f.generated.policies.len());
    for (row, p) in policies.iter().zip(&f.generated.policies) {
        for key in [
            "id", "name", "kind", "level", "y_start", "y_end", "height", "speed_in", "energy",
            "h_min", "k", "theta", "dy", "priority", "goal", "prepares",
        ] {
            assert!(row.get(key).is_some(), "policy field {key} missing");
        }
        assert_eq!(row["id"], p.id());
        assert_eq!(row["name"], p.name());
        assert_eq!(row["kind"], p.kind().name());
        assert_eq!(row["level"], p.level());
        assert_eq!(f64_of(&row["y_start"]), p.section().start);
        assert_eq!(f64_of(&row["y_end"]), p.section().end);
        assert_eq!(f64_of(&row["height"]), p.section().height);
        assert_vec(&row["speed_in"], &[p.speed_in().lo, p.speed_in().hi]);
        assert_vec(&row["energy"], &[p.energy().lo, p.energy().hi]);
        assert_eq!(f64_of(&row["h_min"]), p.min_height());
        assert_vec(&row["k"], &[p.controls().k.lo, p.controls().k.hi]);
        assert_vec(&row["dy"], &[p.controls().dy.lo, p.controls().dy.hi]);
    }
    // Instances: a full one, one with a NaN priority, and nulls elsewhere.
    assert_eq!(f64_of(&policies[0]["priority"]), 2.5);
    assert_vec(&policies[0]["goal"], &[0.4, 0.9, 0.5]);
    assert_eq!(policies[0]["prepares"], 7);
    assert!(
        policies[1]["priority"].is_null(),
        "NaN must be written as null"
    );
    assert_vec(&policies[1]["goal"], &[0.5, 1.0, 0.0]);
    assert!(policies[1]["prepares"].is_null());
    for p in &policies[2..] {
        assert!(p["priority"].is_null() && p["goal"].is_null() && p["prepares"].is_null());
    }

    let trace_runs = v["runs"].as_array().unwrap();
    assert_eq!(trace_runs.len(), 3);
    for ((row, (name, run)), outcome) in
        trace_runs
            .iter()
            .zip(&runs)
            .zip(["no_policy", "out_of_hops", "crashed"])
    {
        assert_eq!(row["controller"], *name);
        assert_eq!(row["outcome"], outcome);
        assert_eq!(run.outcome.name(), outcome);
        let apexes = row["apexes"].as_array().unwrap();
        assert_eq!(apexes.len(), run.apexes.len());
        for (a, r) in apexes.iter().zip(&run.apexes) {
            for key in ["state", "measured", "policy", "control", "touchdown"] {
                assert!(a.get(key).is_some(), "apex field {key} missing");
            }
            assert_vec(&a["state"], &[r.state.y, r.state.z, r.state.yd]);
            assert_vec(&a["measured"], &[r.measured.y, r.measured.z, r.measured.yd]);
            match r.applied {
                Some(u) => assert_vec(&a["control"], &[u.k, u.theta, u.dy]),
                None => assert!(a["control"].is_null()),
            }
            match r.touchdown {
                Some(t) => assert_vec(&a["touchdown"], &[t.x, t.y]),
                None => assert!(a["touchdown"].is_null()),
            }
            match r.command.and_then(|c| c.policy) {
                Some(id) => assert_eq!(a["policy"], id),
                None => assert!(a["policy"].is_null()),
            }
        }
    }
    // Open loop: never a policy; the final apex has no control.
    let open_apexes = trace_runs[0]["apexes"].as_array().unwrap();
    assert!(open_apexes.iter().all(|a| a["policy"].is_null()));
    let last = open_apexes.last().unwrap();
    assert!(last["control"].is_null() && last["touchdown"].is_null());
    assert!(!open_apexes[0]["control"].is_null());
    // The labelled run names policies, except at its final apex.
    let labelled_apexes = trace_runs[1]["apexes"].as_array().unwrap();
    assert!(
        labelled_apexes[..labelled_apexes.len() - 1]
            .iter()
            .all(|a| a["policy"].is_u64())
    );
    assert!(labelled_apexes.last().unwrap()["policy"].is_null());
    // Crash: null for the others, an object for the crash.
    assert!(trace_runs[0]["crash"].is_null() && trace_runs[1]["crash"].is_null());
    let crash_row = &trace_runs[2]["crash"];
    let Outcome::Crashed { point, cause } = crash.outcome else {
        panic!("the crash fixture did not crash: {}", crash.outcome);
    };
    assert_vec(&crash_row["point"], &[point.x, point.y]);
    assert_eq!(crash_row["cause"], cause.to_string());
    assert_eq!(crash_row["kind"], "hole");
}

#[test]
fn trace_round_trips_through_serde() {
    let f = fixture();
    let (open, crash) = (open_loop_run(), crash_run());
    let instances = instances();
    let input = TraceInput {
        scenario: "tiny",
        policies: &f.generated.policies[..12],
        instances: &instances,
        runs: &[("open_loop", &open), ("reactive", &crash)],
    };
    let json = trace_json(&input);
    let parsed: Trace = serde_json::from_str(&json).expect("parses back into Trace");
    assert_eq!(parsed, trace(&input));
    // And again through the text.
    assert_eq!(serde_json::to_string_pretty(&parsed).unwrap(), json);
}

#[test]
fn non_finite_numbers_become_null() {
    let record = ApexRecord {
        state: Apex::new(0.0, 1.0, 0.0),
        measured: Apex::new(f64::NAN, f64::INFINITY, 0.0),
        command: Some(Command::with_policy(Control::new(f64::NAN, 0.0, 0.0), 3)),
        applied: Some(Control::new(1.0, f64::NEG_INFINITY, 0.0)),
        touchdown: Some(Vector2::new(0.0, 0.4)),
        liftoff: None,
        time: 0.0,
        touchdown_time: None,
        touchdown_velocity: None,
        liftoff_velocity: None,
        slip: None,
    };
    let run = Run {
        apexes: vec![record],
        outcome: Outcome::Crashed {
            point: Vector2::new(f64::NAN, 0.0),
            cause: hop_sim::CrashCause::OffMap,
        },
        path: vec![],
    };
    let json = trace_json(&TraceInput {
        scenario: "nan",
        policies: &[],
        instances: &[],
        runs: &[("reactive", &run)],
    });
    assert!(!json.contains(": NaN") && !json.contains(": inf"));
    let v: Value = serde_json::from_str(&json).unwrap();
    let a = &v["runs"][0]["apexes"][0];
    assert!(a["measured"][0].is_null() && a["measured"][1].is_null());
    assert_eq!(a["measured"][2], 0.0);
    assert!(a["control"][1].is_null());
    assert!(a["commanded"][0].is_null());
    assert_eq!(a["policy"], 3);
    assert!(v["runs"][0]["crash"]["point"][0].is_null());
    assert_eq!(v["runs"][0]["crash"]["kind"], "off_map");
    assert!(v["runs"][0]["crash"]["piece"].is_null());
    let parsed: Trace = serde_json::from_str(&json).unwrap();
    assert_eq!(parsed.runs[0].apexes[0].measured, [None, None, Some(0.0)]);
}
