//! Errors for skeleton files and checks; messages are meant for the user.

use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum SkeletonError {
    Empty,
    Parse { format: &'static str, line: usize, message: String },
    IndexOutOfRange { edge: usize, index: usize, nodes: usize },
    NonFinite { node: usize },
    Invalid(String),
}

impl fmt::Display for SkeletonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SkeletonError::Empty => write!(f, "The skeleton has no nodes."),
            SkeletonError::Parse { format, line, message } => {
                write!(f, "Could not read the {format} skeleton, line {line}: {message}.")
            }
            SkeletonError::IndexOutOfRange { edge, index, nodes } => write!(
                f,
                "Skeleton edge {} refers to node {} but there are only {} nodes.",
                edge + 1,
                index + 1,
                nodes
            ),
            SkeletonError::NonFinite { node } => write!(f, "Skeleton node {} has a NaN or infinite coordinate.", node + 1),
            SkeletonError::Invalid(m) => write!(f, "Invalid skeleton: {m}."),
        }
    }
}

impl std::error::Error for SkeletonError {}
