//! Errors of the animator, worded for the person using the app.

use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum AnimError {
    /// An animation text file is malformed: 1-based line, what is wrong.
    Text { line: usize, message: String },
    /// Anything else the input gets wrong (counts, times, empty animation).
    Invalid(String),
}

impl AnimError {
    pub fn invalid(m: impl Into<String>) -> Self {
        AnimError::Invalid(m.into())
    }
}

impl fmt::Display for AnimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AnimError::Text { line, message } => write!(f, "Could not read the animation: line {line}: {message}."),
            AnimError::Invalid(m) => {
                let m = m.trim_end_matches('.');
                let mut c = m.chars();
                match c.next() {
                    Some(first) => write!(f, "{}{}.", first.to_uppercase(), c.as_str()),
                    None => write!(f, "Invalid animation."),
                }
            }
        }
    }
}

impl std::error::Error for AnimError {}

impl From<cagelab_coords::CoordsError> for AnimError {
    fn from(e: cagelab_coords::CoordsError) -> Self {
        AnimError::Invalid(e.to_string())
    }
}

impl From<cagelab_mesh::MeshError> for AnimError {
    fn from(e: cagelab_mesh::MeshError) -> Self {
        AnimError::Invalid(e.to_string())
    }
}
