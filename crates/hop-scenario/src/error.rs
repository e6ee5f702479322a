//! The scenario crate's error type.

use std::fmt;

/// One problem found while validating a scenario: which field, its value, what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    /// Path of the field in the file, e.g. `terrain[3].end` or `policies.k`.
    pub field: String,
    /// The offending value as written back (e.g. `1.2`, `(2.0, 0.5)`); empty when there is no
    /// single value to show.
    pub value: String,
    /// What is wrong with it.
    pub message: String,
    /// Line and column (1-based) where the field is written, when the text was available and the
    /// field is written in it (a defaulted field has none; the nearest written section is used).
    pub location: Option<(usize, usize)>,
}

impl Problem {
    /// A problem with `field = value`.
    pub fn new(
        field: impl Into<String>,
        value: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Self {
            field: field.into(),
            value: value.into(),
            message: message.into(),
            location: None,
        }
    }
}

impl fmt::Display for Problem {
    /// `field = value: message`, or `field: message` without a value.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.value.is_empty() {
            write!(f, "{}: {}", self.field, self.message)
        } else {
            write!(f, "{} = {}: {}", self.field, self.value, self.message)
        }
    }
}

/// Why a scenario could not be loaded.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ScenarioError {
    /// The text is not RON, or does not fit the schema (wrong type, unknown or missing field).
    #[error("{source_name}:{line}:{column}: {message}")]
    Syntax {
        /// Name of the source (usually the file's path).
        source_name: String,
        /// Line of the error, 1-based.
        line: usize,
        /// Column of the error, 1-based.
        column: usize,
        /// What was expected or found.
        message: String,
    },
    /// The file parses but its values are invalid; every problem of the file is listed.
    #[error("{}", ProblemLines { source_name, problems })]
    Invalid {
        /// Name of the source (usually the file's path).
        source_name: String,
        /// Every problem found, in file order.
        problems: Vec<Problem>,
    },
}

impl ScenarioError {
    /// Name of the source the error is about.
    pub fn source_name(&self) -> &str {
        match self {
            ScenarioError::Syntax { source_name, .. }
            | ScenarioError::Invalid { source_name, .. } => source_name,
        }
    }

    /// The validation problems (empty for a syntax error).
    pub fn problems(&self) -> &[Problem] {
        match self {
            ScenarioError::Syntax { .. } => &[],
            ScenarioError::Invalid { problems, .. } => problems,
        }
    }
}

/// Displays `source: problem`, one per line.
struct ProblemLines<'a> {
    source_name: &'a str,
    problems: &'a [Problem],
}

impl fmt::Display for ProblemLines<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                f.write_str("\n")?;
            }
            match p.location {
                Some((line, column)) => write!(f, "{}:{line}:{column}: {p}", self.source_name)?,
                None => write!(f, "{}: {}", self.source_name, p)?,
            }
        }
        Ok(())
    }
}

/// The scenario crate's result type.
pub type Result<T, E = ScenarioError> = std::result::Result<T, E>;
