//! Errors for mesh reading and validation. Messages are written for the person who dropped the file.

use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum MeshError {
    /// The file (or the mesh in it) has nothing to draw.
    Empty(String),
    /// The content is not in the format named (or sniffed); the string says what was wrong and where.
    Parse { format: &'static str, message: String },
    /// A face refers to a vertex that does not exist.
    IndexOutOfRange { face: usize, index: u64, vertices: usize },
    /// A coordinate is NaN or infinite.
    NonFinite { vertex: usize },
    /// The content matches no supported format.
    UnknownFormat,
    /// Above the size we accept (bytes given, limit).
    TooLarge { bytes: u64, limit: u64 },
    /// Reading the file from disk failed (CLI only).
    Io(String),
}

impl MeshError {
    pub fn parse(format: &'static str, message: impl Into<String>) -> Self {
        MeshError::Parse { format, message: message.into() }
    }
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshError::Empty(what) => write!(f, "The mesh is empty: {what}."),
            MeshError::Parse { format, message } => write!(f, "Could not read the {format} file: {message}."),
            MeshError::IndexOutOfRange { face, index, vertices } => write!(
                f,
                "Face {} refers to vertex {} but the file has only {} vertices.",
                face + 1,
                index + 1,
                vertices
            ),
            MeshError::NonFinite { vertex } => {
                write!(f, "Vertex {} has a coordinate that is not a finite number (NaN or Inf).", vertex + 1)
            }
            MeshError::UnknownFormat => write!(
                f,
                "Unrecognised file: it is not OBJ, OFF, PLY, STL, glTF or GLB."
            ),
            MeshError::TooLarge { bytes, limit } => write!(
                f,
                "The file is too large ({:.0} MB; the limit is {:.0} MB).",
                *bytes as f64 / 1e6,
                *limit as f64 / 1e6
            ),
            MeshError::Io(m) => write!(f, "Could not read the file: {m}."),
        }
    }
}

impl std::error::Error for MeshError {}
