//! The policy table and the generation summary.

use hop_report::{PolicyRow, policy_rows, policy_summary, policy_table};
use serde_json::Value;

use crate::common::fixture;

#[test]
fn policy_table_has_every_field() {
    let f = fixture();
    let policies = &f.generated.policies;
    let table = policy_table(policies);
    let rows = table.as_array().expect("an array");
    assert_eq!(rows.len(), policies.len());
    for (row, p) in rows.iter().zip(policies) {
        assert_eq!(row["id"], p.id());
        assert_eq!(row["name"], p.name());
        let s = &row["section"];
        assert_eq!(s["index"], p.section().index);
        assert_eq!(s["y_start"].as_f64(), Some(p.section().start));
        assert_eq!(s["y_end"].as_f64(), Some(p.section().end));
        assert_eq!(s["height"].as_f64(), Some(p.section().height));
        assert_eq!(row["kind"], p.kind().name());
        assert_eq!(row["level"], p.level());
        let pair = |v: &Value| [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()];
        assert_eq!(pair(&row["speed_in"]), [p.speed_in().lo, p.speed_in().hi]);
        assert_eq!(
            pair(&row["speed_out"]),
            [p.speed_out().lo, p.speed_out().hi]
        );
        assert_eq!(pair(&row["energy"]), [p.energy().lo, p.energy().hi]);
        assert_eq!(row["h_min"].as_f64(), Some(p.min_height()));
        let u = p.controls();
        assert_eq!(pair(&row["k"]), [u.k.lo, u.k.hi]);
        assert_eq!(pair(&row["theta"]), [u.theta.lo, u.theta.hi]);
        assert_eq!(pair(&row["dy"]), [u.dy.lo, u.dy.hi]);
        assert_eq!(row["goal_exact"], p.goal_is_exact());
        assert_eq!(row["domain_box"].is_null(), p.domain_box().is_none());
    }
    // The paper's ranges on one forward policy.
    let ff = rows.iter().find(|r| r["kind"] == "ff").unwrap();
    assert_eq!(ff["speed_in"], serde_json::json!([0.0, 2.5]));
    assert_eq!(ff["dy"], serde_json::json!([0.0, 0.5]));
    // Typed rows round-trip.
    let typed: Vec<PolicyRow> = serde_json::from_value(table).unwrap();
    assert_eq!(typed, policy_rows(policies));
}

#[test]
fn summary_counts_kinds_levels_sections_and_skips() {
    let f = fixture();
    let s = policy_summary(&f.generated);
    // 1.1 m: ceil(4.4) = 5 sections of 0.22 m; 1.0 m: 4 sections; six kinds times six levels.
    assert_eq!(f.generated.sections.len(), 9);
    assert!(s.contains("324 policies over 9 sections"), "{s}");
    for kind in ["ff 54", "bb 54", "fb 54", "bf 54", "fs 54", "bs 54"] {
        assert!(s.contains(kind), "missing {kind}: {s}");
    }
    for level in ["e0 54", "e1 54", "e2 54", "e3 54", "e4 54", "e5 54"] {
        assert!(s.contains(level), "missing {level}: {s}");
    }
    assert!(s.contains("s0-s4"), "{s}");
    assert!(s.contains("s5-s8"), "{s}");
    assert!(s.contains("skipped: none"), "{s}");
}
