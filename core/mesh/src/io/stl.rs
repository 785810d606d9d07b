//! STL reader (to be written).
use crate::{MeshError, TriMesh};

pub fn read(_bytes: &[u8]) -> Result<TriMesh, MeshError> {
    Err(MeshError::parse("STL", "this format is not supported yet"))
}
