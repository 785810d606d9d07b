//! glTF skin joints → skeleton tree (to be written).
use crate::{Skeleton, SkeletonError};

/// Read the first skin of a glTF/GLB file (not supported yet).
pub fn read(_bytes: &[u8]) -> Result<Skeleton, SkeletonError> {
    Err(SkeletonError::Invalid("glTF skins are not supported yet".into()))
}
