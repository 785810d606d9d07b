//! Does the cage enclose the character? Points with generalized winding number < 0.5 with respect to
//! the cage's triangles are outside (robust to small cage defects). The UI warns, it does not refuse.

use crate::Cage;
use cagelab_mesh::query::MeshQuery;
use glam::DVec3;

/// Indices of the `points` (#P×3) outside the cage (winding number < 0.5), ascending.
pub fn outside_points(cage: &Cage, points: &[DVec3], progress: &mut dyn FnMut(f64)) -> Vec<u32> {
    let q = MeshQuery::new(&cage.trimesh());
    // A cage oriented inward has winding −1 inside; count |w|.
    let sign = if cage.signed_volume() < 0.0 { -1.0 } else { 1.0 };
    let step = (points.len() / 100).max(1);
    let mut out = Vec::new();
    for (i, &p) in points.iter().enumerate() {
        if sign * q.winding_number(p) < 0.5 {
            out.push(i as u32);
        }
        if (i + 1) % step == 0 {
            progress((i + 1) as f64 / points.len() as f64);
        }
    }
    progress(1.0);
    out
}

/// Number of `points` outside the cage.
pub fn count_outside(cage: &Cage, points: &[DVec3], progress: &mut dyn FnMut(f64)) -> usize {
    outside_points(cage, points, progress).len()
}
