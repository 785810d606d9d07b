//! GLTF reader (to be written).
use crate::{MeshError, TriMesh};

pub fn read(_bytes: &[u8]) -> Result<TriMesh, MeshError> {
    Err(MeshError::parse("GLTF", "this format is not supported yet"))
}
