//! Syntax and type errors: the right line and column, and what was expected.

use hop_scenario::{ScenarioError, load};

use crate::{read, ron_with};

/// Loads a fixture of `scenarios/invalid/`, expects a syntax error, returns `(line, column, text)`.
fn syntax_error(fixture: &str) -> (usize, usize, String) {
    let (name, text) = read(&format!("scenarios/invalid/{fixture}"));
    syntax_error_of(&name, &text)
}

fn syntax_error_of(name: &str, text: &str) -> (usize, usize, String) {
    match load(name, text) {
        Err(e @ ScenarioError::Syntax { .. }) => {
            let ScenarioError::Syntax { line, column, .. } = e else {
                unreachable!()
            };
            (line, column, e.to_string())
        }
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

#[test]
fn missing_comma() {
    let (line, column, message) = syntax_error("missing_comma.ron");
    assert_eq!((line, column), (5, 5), "{message}");
    insta::assert_snapshot!(message);
}

#[test]
fn wrong_type() {
    let (line, column, message) = syntax_error("wrong_type.ron");
    assert_eq!((line, column), (6, 24), "{message}");
    insta::assert_snapshot!(message);
}

#[test]
fn unknown_field() {
    let (line, column, message) = syntax_error("unknown_field.ron");
    assert_eq!((line, column), (4, 39), "{message}");
    insta::assert_snapshot!(message);
}

#[test]
fn missing_field() {
    let (line, column, message) = syntax_error("missing_field.ron");
    // At the closing parenthesis of the goal.
    assert_eq!((line, column), (7, 26), "{message}");
    insta::assert_snapshot!(message);
}

#[test]
fn unknown_piece_kind() {
    let (line, column, message) = syntax_error("unknown_piece.ron");
    assert_eq!((line, column), (7, 9), "{message}");
    insta::assert_snapshot!(message);
}

#[test]
fn unknown_top_level_field() {
    let text = ron_with(&[("planer", "(depth: 3)")]);
    let (line, column, message) = syntax_error_of("inline.ron", &text);
    assert_eq!((line, column), (7, 5), "{message}");
    insta::assert_snapshot!(message);
}

#[test]
fn wrong_struct_name() {
    let text = ron_with(&[]).replacen("Scenario(", "Scenery(", 1);
    let (line, column, message) = syntax_error_of("inline.ron", &text);
    assert_eq!((line, column), (1, 1), "{message}");
    insta::assert_snapshot!(message);
}

#[test]
fn negative_count() {
    let text = ron_with(&[("max_hops", "-3")]);
    let (line, _, message) = syntax_error_of("inline.ron", &text);
    assert_eq!(line, 7, "{message}");
    insta::assert_snapshot!(message);
}

#[test]
fn range_with_three_bounds() {
    let text = ron_with(&[("policies", "(k: (0.5, 1.0, 2.0))")]);
    let (line, _, message) = syntax_error_of("inline.ron", &text);
    assert_eq!(line, 7, "{message}");
    insta::assert_snapshot!(message);
}

/// Garbage of every kind is an error, never a panic.
#[test]
fn never_panics_on_garbage() {
    let deep = "[".repeat(10_000);
    let cases = [
        "",
        "Scenario(",
        "Scenario()",
        "42",
        "\u{0}\u{1}\u{2}",
        "Scenario(name: \"unterminated",
        "/* unclosed comment",
        deep.as_str(),
        "Scenario(name: \"x\", terrain: [Ground(start: 0.0, end: 1e999, height: 0.0)])",
    ];
    for text in cases {
        assert!(load("garbage.ron", text).is_err(), "{text:?}");
    }
}

/// Type errors a user makes (found by a new-user audit) name the field and say what it takes;
/// they were ron's bare `expected comma`, `integer is out of bounds`, ``expected opening `(` ``.
#[test]
fn type_errors_name_the_field_and_what_it_takes() {
    for (field, value, expected) in [
        (
            "max_hops",
            "60.0",
            "max_hops: expected comma: this field takes a whole number (e.g. `60`, not `60.0`)",
        ),
        (
            "max_hops",
            "-1",
            "max_hops: integer is out of bounds: this field takes a whole number from 0 to",
        ),
        (
            "disturbances",
            "(seed: -1)",
            "disturbances.seed: integer is out of bounds",
        ),
        (
            "plant",
            "Slip",
            "plant: expected opening `(`: a variant with fields takes parentheses, `Name()` for all defaults (e.g. `Slip()`)",
        ),
        (
            "policies",
            "(k: [0.5, 2.0])",
            "policies.k: expected opening `(`: a range or a struct is written in parentheses",
        ),
    ] {
        let text = ron_with(&[(field, value)]);
        let (_, _, message) = syntax_error_of("test.ron", &text);
        assert!(message.contains(expected), "{field}: {value}: {message}");
    }
}
