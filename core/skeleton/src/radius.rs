//! Radius function r(p) (thesis §4.2): the radius of the largest ball centred at p inside the
//! character, i.e. the distance from p to the skin.

use crate::Skeleton;
use cagelab_mesh::query::MeshQuery;

/// r at every node (#N): distance from each node to the mesh surface.
pub fn radii(s: &Skeleton, q: &MeshQuery) -> Vec<f64> {
    s.nodes.iter().map(|&p| q.distance(p)).collect()
}

/// The skeleton with `radii` filled from the mesh (replacing any present).
pub fn with_radii(s: &Skeleton, q: &MeshQuery) -> Skeleton {
    Skeleton { radii: Some(radii(s, q)), ..s.clone() }
}
