//! The validated scenario and the entry points.

use hop_dynamics::{Apex, Params, Real};
use hop_planner::PlannerOptions;
use hop_regions::GenerationParams;
use hop_sim::{Disturbances, SimConfig};
use hop_terrain::{Surface, Terrain};

use crate::format::rounded;
use crate::schema::ScenarioDef;
use crate::{Result, ScenarioError, validate};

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
    /// Bound of the random error of every ground piece's sensed height, m (applied by
    /// `hop_pipeline::perturbed_sensed`, a new map per seed).
    pub sensed_height_error: Real,
}

/// Parses and validates a scenario. `source_name` (usually the file's path) prefixes every
/// message; `text` is the file's content.
///
/// Syntax and type errors give `source:line:column: what was expected`; validation errors list
/// every problem of the file, one per line, as `source: field = value: what is wrong`.
pub fn load(source_name: &str, text: &str) -> Result<Scenario> {
    let def = parse(source_name, text)?;
    validate::validate(source_name, &def)
}

/// Parses the text into the raw schema, without validating the values.
pub fn parse(source_name: &str, text: &str) -> Result<ScenarioDef> {
    let options =
        ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    options.from_str(text).map_err(|e| {
        let (line, column) = skip_blanks(text, &e.span);
        ScenarioError::Syntax {
            source_name: source_name.to_owned(),
            line,
            column,
            message: lower_first(&e.code.to_string()),
        }
    })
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
