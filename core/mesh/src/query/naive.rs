//! Brute-force O(F) versions of the queries: the reference the accelerated ones are tested against.
//! They assume a valid mesh (indices in range; see `TriMesh::validate`) and panic otherwise.

use super::{closest_point_on_triangle, ray_triangle, solid_angle, ClosestPoint, RayHit};
use crate::{DVec3, TriMesh};

/// Closest point over all faces (distance ∞, point NaN, face u32::MAX when there is none).
pub fn closest_point(mesh: &TriMesh, p: DVec3) -> ClosestPoint {
    let mut best = ClosestPoint { point: DVec3::splat(f64::NAN), distance: f64::INFINITY, face: u32::MAX };
    for f in 0..mesh.num_faces() {
        let [a, b, c] = mesh.tri(f);
        let q = closest_point_on_triangle(p, a, b, c);
        let d = (q - p).length();
        if d < best.distance {
            best = ClosestPoint { point: q, distance: d, face: f as u32 };
        }
    }
    best
}

/// Exact generalized winding number: Σ solid angles / 4π.
pub fn winding_number(mesh: &TriMesh, p: DVec3) -> f64 {
    let mut w = 0.0;
    for f in 0..mesh.num_faces() {
        let [a, b, c] = mesh.tri(f);
        w += solid_angle(p, a, b, c);
    }
    w / (4.0 * std::f64::consts::PI)
}

/// Nearest ray hit with t in (0, t_max] over all faces.
pub fn ray_hit(mesh: &TriMesh, origin: DVec3, dir: DVec3, t_max: f64) -> Option<RayHit> {
    let mut best: Option<RayHit> = None;
    for f in 0..mesh.num_faces() {
        let [a, b, c] = mesh.tri(f);
        if let Some(t) = ray_triangle(origin, dir, a, b, c) {
            if t <= t_max && best.is_none_or(|h| t < h.t) {
                best = Some(RayHit { t, face: f as u32, point: origin + dir * t });
            }
        }
    }
    best
}
