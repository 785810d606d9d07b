//! Errors of cage generation; messages are meant for the user and name the node, branch or
//! branching node at fault.

use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum CageError {
    /// The skeleton is empty, has no branch, or does not match the bending nodes.
    Skeleton(String),
    /// A bending node is unusable (bad branch id, not a number, …).
    Bending(String),
    /// An option is out of range.
    Options(String),
    /// No usable section at a control node (`node` describes it, e.g. "leaf node 12").
    Section { node: String, reason: String },
    /// A branch joint could not be built (`joint` describes the branching node).
    Joint { joint: String, reason: String },
    /// The assembled cage is not a closed oriented 2-manifold of the skeleton's genus.
    Topology(String),
}

impl fmt::Display for CageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CageError::Skeleton(m) => write!(f, "Cannot build a cage from this skeleton: {m}."),
            CageError::Bending(m) => write!(f, "Bad bending node: {m}."),
            CageError::Options(m) => write!(f, "Bad cage setting: {m}."),
            CageError::Section { node, reason } => write!(f, "No cross section at {node}: {reason}."),
            CageError::Joint { joint, reason } => write!(f, "Cannot weld the tubes at {joint}: {reason}."),
            CageError::Topology(m) => write!(f, "The base complex is not a valid closed cage: {m}."),
        }
    }
}

impl std::error::Error for CageError {}
