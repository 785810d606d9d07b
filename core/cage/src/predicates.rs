//! Exact orientation predicates (Shewchuk's adaptive arithmetic via the `robust` crate): the
//! sign is exact for the given doubles, so hulls and diagonal choices never contradict each other.

use glam::DVec3;
use robust::{orient3d as o3, Coord3D};

fn c(p: DVec3) -> Coord3D<f64> {
    Coord3D { x: p.x, y: p.y, z: p.z }
}

/// > 0 when `d` lies below the plane of `a, b, c` (the side opposite to (b − a) × (c − a)),
/// < 0 above, 0 exactly on it.
pub fn orient3d(a: DVec3, b: DVec3, c_: DVec3, d: DVec3) -> f64 {
    o3(c(a), c(b), c(c_), c(d))
}
