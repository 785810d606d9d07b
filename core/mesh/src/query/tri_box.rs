//! Triangle / axis-aligned box overlap by the separating axis theorem (Akenine-Möller 2001).
//! Closed sets: a triangle touching the box boundary counts as overlapping. Needed for voxelising
//! a surface (which cells does the surface cross).

use crate::minmax::{max, min};
use crate::DVec3;

/// True when triangle (a, b, c) and the box with centre `c0` and half-extents `h` (all ≥ 0)
/// intersect. Degenerate triangles are handled (tested as segments / points).
pub fn tri_box_overlap(c0: DVec3, h: DVec3, a: DVec3, b: DVec3, c: DVec3) -> bool {
    let v0 = a - c0;
    let v1 = b - c0;
    let v2 = c - c0;
    // 3 box face normals: triangle AABB against the box.
    for k in 0..3 {
        let mn = min(min(v0[k], v1[k]), v2[k]);
        let mx = max(max(v0[k], v1[k]), v2[k]);
        if mn > h[k] || mx < -h[k] {
            return false;
        }
    }
    // 9 cross axes: edge_i × unit_k.
    let edges = [v1 - v0, v2 - v1, v0 - v2];
    for e in edges {
        for k in 0..3 {
            // axis = e × unit_k
            let axis = match k {
                0 => DVec3::new(0.0, e.z, -e.y),
                1 => DVec3::new(-e.z, 0.0, e.x),
                _ => DVec3::new(e.y, -e.x, 0.0),
            };
            let p0 = axis.dot(v0);
            let p1 = axis.dot(v1);
            let p2 = axis.dot(v2);
            let r = h.x * axis.x.abs() + h.y * axis.y.abs() + h.z * axis.z.abs();
            let mn = min(min(p0, p1), p2);
            let mx = max(max(p0, p1), p2);
            // Relative slack: rounding must never separate a touching pair.
            let eps = 1e-12 * (r + max(mx.abs(), mn.abs()));
            if mn > r + eps || mx < -r - eps {
                return false;
            }
        }
    }
    // Triangle normal. Projecting all three corners (not just one) keeps this a valid
    // separating-axis test even when n is rounding noise of a (near-)degenerate triangle.
    let n = edges[0].cross(edges[1]);
    let (p0, p1, p2) = (n.dot(v0), n.dot(v1), n.dot(v2));
    let r = h.x * n.x.abs() + h.y * n.y.abs() + h.z * n.z.abs();
    let mn = min(min(p0, p1), p2);
    let mx = max(max(p0, p1), p2);
    let eps = 1e-12 * (r + max(mx.abs(), mn.abs()));
    !(mn > r + eps || mx < -r - eps)
}
