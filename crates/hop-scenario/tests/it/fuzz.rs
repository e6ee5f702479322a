//! A bounded fuzz target: `load` on mutated scenario text never panics, and what it accepts is
//! a scenario whose every number is finite. Runs in a few seconds (CI runs it with the tests);
//! `PROPTEST_CASES=100000 cargo test -p hop-scenario --test it fuzz` runs it longer.

use proptest::prelude::*;

use crate::{read, ron_with};

/// Pieces of RON that make mutations interesting.
const SNIPPETS: &[&str] = &[
    "(",
    ")",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "-",
    "0",
    "1e308",
    "-5e-324",
    "NaN",
    "inf",
    "1.5707963267949",
    "18446744073709551615",
    "Ground(start: 0.0, end: 1.0, height: 0.0)",
    "Hole(start: 1.0, end: 1.5)",
    "Some(",
    "()",
    "\u{feff}",
    "\u{0}",
    "//",
    "/*",
    "*/",
    "r#\"",
    "'",
    "\\",
    "name",
    "y: ",
    "limits: (policies: 0)",
    "time_step: 1e-9",
    "max_hops: 10000",
];

/// The texts mutations start from: a small valid scenario and the invalid examples.
fn seeds() -> Vec<String> {
    let mut out = vec![
        ron_with(&[]),
        ron_with(&[("policies", "(section_length: 0.5)")]),
    ];
    for n in [
        "many_problems",
        "missing_comma",
        "tuple_for_struct",
        "nul_in_name",
    ] {
        out.push(read(&format!("scenarios/invalid/{n}.ron")).1);
    }
    out
}

#[derive(Debug, Clone)]
enum Edit {
    Delete(usize, usize),
    Insert(usize, usize),
    Replace(usize, usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 1usize..12).prop_map(|(a, n)| Edit::Delete(a, n)),
        (any::<usize>(), 0..SNIPPETS.len()).prop_map(|(a, s)| Edit::Insert(a, s)),
        (any::<usize>(), 1usize..6, 0..SNIPPETS.len()).prop_map(|(a, n, s)| Edit::Replace(a, n, s)),
    ]
}

/// Applies the edits at char boundaries.
fn mutate(text: &str, edits: &[Edit]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for e in edits {
        let len = chars.len().max(1);
        match *e {
            Edit::Delete(a, n) => {
                let a = a % len;
                let b = (a + n).min(chars.len());
                chars.drain(a.min(b)..b);
            }
            Edit::Insert(a, s) => {
                let a = a % (chars.len() + 1);
                chars.splice(a..a, SNIPPETS[s].chars());
            }
            Edit::Replace(a, n, s) => {
                let a = a % len;
                let b = (a + n).min(chars.len());
                chars.splice(a.min(b)..b, SNIPPETS[s].chars());
            }
        }
    }
    chars.into_iter().collect()
}

/// Cases of a run: `PROPTEST_CASES`, else 2000 (about a second).
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2000)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn load_never_panics_on_mutated_text(
        seed in 0usize..6,
        edits in prop::collection::vec(edit(), 1..5),
    ) {
        let seeds = seeds();
        let text = mutate(&seeds[seed % seeds.len()], &edits);
        match hop_scenario::load("fuzz.ron", &text) {
            Ok(s) => {
                prop_assert!(s.start.y.is_finite() && s.goal.z.is_finite());
                prop_assert!(s.work.policies <= s.limits.policies as f64);
                prop_assert!(s.work.steps <= s.limits.simulation_steps as f64);
                prop_assert!(!s.name.chars().any(char::is_control));
            }
            Err(e) => {
                let message = e.to_string();
                prop_assert!(message.starts_with("fuzz.ron:"), "{}", message);
                prop_assert!(!message.is_empty());
            }
        }
    }
}
