//! The validated scenario and the entry points.

use hop_dynamics::{Apex, Params, Real};
use hop_planner::PlannerOptions;
use hop_regions::GenerationParams;
use hop_sim::{Disturbances, Plant, Sensing, SimConfig};
use hop_terrain::{Surface, Terrain};

use crate::format::rounded;
use crate::rules::{Limits, WorkEstimate};
use crate::schema::{PieceDef, ScenarioDef};
use crate::{Problem, Result, ScenarioError, validate};

/// A validated scenario, made of library types.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Short name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Physical parameters of the hopper.
    pub params: Params,
    /// The actual terrain (real ground heights, not raised by the leg length).
    pub actual: Terrain,
    /// The terrain the planner sees (real ground heights); equal to `actual` unless given.
    pub sensed: Terrain,
    /// `true` when the file gave `sensed_terrain`.
    pub sensed_given: bool,
    /// Policy-generation parameters.
    pub generation: GenerationParams,
    /// The initial apex state.
    pub start: Apex,
    /// The goal apex state (also in `sim.goal`).
    pub goal: Apex,
    /// Goal, tolerance and limits of a simulation.
    pub sim: SimConfig,
    /// Disturbances of a simulation.
    pub disturbances: Disturbances,
    /// Weights of the planner's cost function.
    pub planner: PlannerOptions,
    /// The limits the scenario was validated against (its `limits` section).
    pub limits: Limits,
    /// The work the scenario asks for, as validation estimated it.
    pub work: WorkEstimate,
    /// What validation accepted with a change (e.g. a `theta` bound rounded to pi/2), to show.
    pub notes: Vec<Problem>,
    /// The simulated plant (ball or SLIP).
    pub plant: Plant,
    /// For a SLIP plant: derive the policies' control limits from what the SLIP reaches
    /// (`hop_pipeline::slip_generation`) instead of using `generation`'s (default `false`).
    pub slip_policy_limits: bool,
    /// For a SLIP plant: the gait controller makes recovery hops (`hop_executive::SlipGait::
    /// with_recovery`; default `true`, ignored for the ball).
    pub slip_recovery: bool,
    /// The controller of the closed-loop run.
    pub controller: ControllerKind,
    /// What is sensed and how the map follows (`sensor` all off without a `sensing` section).
    pub sensing: SensingConfig,
    /// Standard deviation of the random per-piece error of the sensed heights, m (0: none).
    pub sensed_error: Real,
    /// Bound of the random error of every ground piece's sensed height, m (applied by
    /// `hop_pipeline::perturbed_sensed`, a new map per seed).
    pub sensed_height_error: Real,
}

/// Which executive runs the closed loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ControllerKind {
    /// The reactive executive over the fixed sensed map.
    #[default]
    Reactive,
    /// The mapping executive (hop-mapping).
    Mapping,
}

/// The `sensing` section as library values.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensingConfig {
    /// What the simulator reports.
    pub sensor: Sensing,
    /// Nothing is known beyond the horizon at the start (the sensed map is `unknown_height`).
    pub unknown_beyond: bool,
    /// Height assumed for unknown ground, m.
    pub unknown_height: Real,
    /// Map-update tolerance, m.
    pub tolerance: Real,
}

/// Parses and validates a scenario. `source_name` (usually the file's path) prefixes every
/// message; `text` is the file's content (a leading UTF-8 byte-order mark is skipped).
///
/// Syntax and type errors give `source:line:column: what was expected`; validation errors list
/// every problem of the file, one per line, as `source:line:column: field = value: what is
/// wrong` (the line and column of the field where it is written; without them for a field left
/// to its default). Notes on what was accepted with a change are in [`Scenario::notes`], located
/// the same way.
pub fn load(source_name: &str, text: &str) -> Result<Scenario> {
    let def = parse(source_name, text)?;
    let text = strip_bom(text);
    match Scenario::from_def(source_name, &def) {
        Ok(mut scenario) => {
            locate_all(text, &mut scenario.notes);
            Ok(scenario)
        }
        Err(ScenarioError::Invalid {
            source_name,
            mut problems,
        }) => {
            locate_all(text, &mut problems);
            Err(ScenarioError::Invalid {
                source_name,
                problems,
            })
        }
        Err(e) => Err(e),
    }
}

/// Sets the location of every problem from its field path and puts them in the file's order
/// (those of defaulted fields, with no location, last; problems at one place keep their order).
fn locate_all(text: &str, problems: &mut [Problem]) {
    for p in problems.iter_mut() {
        p.location = crate::locate::locate(text, &p.field);
    }
    problems.sort_by_key(|p| (p.location.is_none(), p.location));
}

/// The text without a leading UTF-8 byte-order mark (editors on Windows write one).
fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// The scenario with its `terrain_generator` (if any) expanded into `terrain` pieces, appended
/// after the given ones; a bad generator parameter is a problem `terrain_generator.FIELD`.
pub fn expand_generator(source_name: &str, def: &ScenarioDef) -> Result<ScenarioDef> {
    let Some(generator) = def.terrain_generator else {
        return Ok(def.clone());
    };
    let g = generator.generator();
    let invalid = |field: &str, value: String, message: &str| ScenarioError::Invalid {
        source_name: source_name.to_owned(),
        problems: vec![Problem::new(
            format!("terrain_generator.{field}"),
            value,
            message,
        )],
    };
    if let Some((field, message)) = g.check() {
        let value = match field {
            "length" => g.length,
            "section" => g.section,
            "steps" => g.steps,
            "holes" => g.holes,
            _ => g.walls,
        };
        return Err(invalid(field, rounded(value, 6), message));
    }
    let start = def.terrain.last().map_or(0.0, |p| p.span().1);
    let Some(pieces) = g.pieces(start) else {
        return Err(invalid("seed", g.seed.to_string(), "the generator failed"));
    };
    let mut out = def.clone();
    out.terrain.extend(pieces.iter().map(|p| match p.surface {
        Surface::Ground => PieceDef::Ground {
            start: p.start,
            end: p.end,
            height: p.height,
        },
        Surface::Hole => PieceDef::Hole {
            start: p.start,
            end: p.end,
            floor: Some(p.height),
        },
    }));
    Ok(out)
}

/// Parses the text into the raw schema, without validating the values.
pub fn parse(source_name: &str, text: &str) -> Result<ScenarioDef> {
    // The BOM is one char: columns of the first line stay right when counted without it.
    let text = strip_bom(text);
    let options =
        ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    options.from_str(text).map_err(|e| {
        let (line, column) = skip_blanks(text, &e.span);
        ScenarioError::Syntax {
            source_name: source_name.to_owned(),
            line,
            column,
            message: syntax_message(text, &e),
        }
    })
}

/// ron's message, made clearer where it misleads: a tuple `(0.2, 1.2, 0.0)` where a struct with
/// named fields belongs reads as `found invalid std identifier "0.2"`.
fn syntax_message(text: &str, e: &ron::error::SpannedError) -> String {
    let message = lower_first(&e.code.to_string());
    let (line, column) = skip_blanks(text, &e.span);
    let at: String = text
        .split('\n')
        .nth(line.saturating_sub(1))
        .map(|l| l.chars().skip(column.saturating_sub(1)).collect())
        .unwrap_or_default();
    let looks_like_value = at
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_digit() || matches!(c, '-' | '+' | '.' | '(' | '['));
    if message.contains("identifier") && looks_like_value {
        return "expected a field name, found a value: a struct here has named fields, e.g. `(y: 0.2, z: 1.2, yd: 0.0)`, not a tuple `(0.2, 1.2, 0.0)`"
            .to_owned();
    }
    // The text of the line before the error, blanks trimmed: what was just read.
    let before: String = text
        .split('\n')
        .nth(line.saturating_sub(1))
        .map(|l| l.chars().take(column.saturating_sub(1)).collect())
        .unwrap_or_default();
    let before = before.trim_end();
    let word: String = {
        let rev: String = before
            .chars()
            .rev()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        rev.chars().rev().collect()
    };
    let hint = if message.starts_with("expected comma")
        && at.starts_with('.')
        && before.ends_with(|c: char| c.is_ascii_digit())
    {
        ": this field takes a whole number (e.g. `60`, not `60.0`)"
    } else if message.contains("integer is out of bounds") {
        ": this field takes a whole number from 0 to 18446744073709551615"
    } else if message.contains("expected opening `(`") && at.starts_with('[') {
        ": a range or a struct is written in parentheses, e.g. `(0.5, 2.0)`, not brackets"
    } else if message.contains("expected opening `(`")
        && word.starts_with(|c: char| c.is_ascii_uppercase())
    {
        ": a variant with fields takes parentheses, `Name()` for all defaults (e.g. `Slip()`)"
    } else {
        ""
    };
    // At a group's end (a field missing) the group is meant, not its last field; at the next
    // field's name (a comma missing) the field before it.
    let missing = message.contains("missing field");
    let next_name = {
        let name_len = at
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .count();
        name_len > 0 && at.chars().skip(name_len).find(|c| !c.is_whitespace()) == Some(':')
    };
    match crate::locate::field_at(text, line, column, missing) {
        Some(field) if message.starts_with("expected comma") && next_name => {
            format!("after {field}: {message}{hint}")
        }
        Some(field) => format!("{field}: {message}{hint}"),
        None => format!("{message}{hint}"),
    }
}

/// The start of the error's span, moved past the blanks ron's span may begin with (the span of a
/// wrong value starts before the blank that precedes it), but not beyond the span's end.
fn skip_blanks(text: &str, span: &ron::error::Span) -> (usize, usize) {
    let (start, end) = (&span.start, &span.end);
    let (line, mut col) = (start.line, start.col);
    let Some(rest) = text.split('\n').nth(line.saturating_sub(1)) else {
        return (line, col);
    };
    for c in rest.chars().skip(col.saturating_sub(1)) {
        if !(c == ' ' || c == '\t') || (line, col) >= (end.line, end.col) {
            break;
        }
        col += 1;
    }
    (line, col)
}

/// `Expected float` -> `expected float` (but `RON ...` stays).
fn lower_first(s: &str) -> String {
    let mut chars = s.chars();
    match (chars.next(), chars.next()) {
        (Some(a), Some(b)) if a.is_ascii_uppercase() && b.is_ascii_lowercase() => {
            let mut out = String::with_capacity(s.len());
            out.push(a.to_ascii_lowercase());
            out.push_str(&s[1..]);
            out
        }
        _ => s.to_owned(),
    }
}

impl Scenario {
    /// Validates an already parsed scenario (see [`parse`]).
    pub fn from_def(source_name: &str, def: &ScenarioDef) -> Result<Scenario> {
        if def.terrain_generator.is_some() {
            return validate::validate(source_name, &expand_generator(source_name, def)?);
        }
        validate::validate(source_name, def)
    }

    /// Number of whole foothold sections of `generation.section_length` that fit on the ground
    /// pieces of the sensed terrain (what the planner discretises).
    pub fn ground_sections(&self) -> usize {
        self.sensed
            .pieces()
            .iter()
            .filter(|p| p.surface == Surface::Ground)
            .map(|p| self.generation.section_count(p.length()))
            .sum()
    }

    /// One line for humans: pieces, sections, start and goal, e.g.
    /// `5 terrain pieces, 14 ground sections of 0.25 m, start (0.2, 1.2, 0.0), goal (4.8, 1.0, 0.0)`.
    pub fn summary(&self) -> String {
        let mut s = format!("{} terrain pieces", self.actual.pieces().len());
        if self.sensed_given {
            s.push_str(&format!(", {} sensed pieces", self.sensed.pieces().len()));
        }
        s.push_str(&format!(
            ", {} ground sections of {} m, start {}, goal {}",
            self.ground_sections(),
            rounded(self.generation.section_length, 3),
            apex(&self.start),
            apex(&self.goal),
        ));
        if (Disturbances {
            seed: 0,
            ..self.disturbances.clone()
        }) != Disturbances::default()
        {
            s.push_str(&format!(", disturbed (seed {})", self.disturbances.seed));
        }
        s
    }
}

fn apex(a: &Apex) -> String {
    let r = |x: Real| rounded(x, 3);
    format!("({}, {}, {})", r(a.y), r(a.z), r(a.yd))
}
