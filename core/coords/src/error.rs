//! Errors of cage loading, coordinate computation and weight files, worded for the person using the app.

use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum CoordsError {
    /// The cage file could not be read (format problem; the string says what and where).
    CageFile(String),
    /// The cage cannot be used for coordinates that need a closed, manifold, oriented surface.
    CageTopology(String),
    /// Two things that must have the same size do not (what, expected, found).
    CountMismatch { what: String, expected: usize, found: usize },
    /// A weight file is malformed.
    WeightsFile(String),
    /// Anything else the input gets wrong.
    Invalid(String),
}

impl fmt::Display for CoordsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CoordsError::CageFile(m) => write!(f, "Could not read the cage: {m}."),
            CoordsError::CageTopology(m) => write!(f, "This cage cannot be used for coordinates: {m}."),
            CoordsError::CountMismatch { what, expected, found } => {
                write!(f, "{what}: expected {expected}, found {found}.")
            }
            CoordsError::WeightsFile(m) => write!(f, "Could not read the weight file: {m}."),
            CoordsError::Invalid(m) => write!(f, "{m}."),
        }
    }
}

impl std::error::Error for CoordsError {}

impl From<cagelab_mesh::MeshError> for CoordsError {
    fn from(e: cagelab_mesh::MeshError) -> Self {
        CoordsError::CageFile(e.to_string().trim_end_matches('.').to_string())
    }
}
