//! Exact orientation predicates (Shewchuk's adaptive arithmetic via the `robust` crate): the
//! sign is exact for the given doubles, so hulls and diagonal choices never contradict each other.

use glam::DVec3;
use robust::{orient3d as o3, Coord3D};

fn c(p: DVec3) -> Coord3D<f64> {
    Coord3D { x: p.x, y: p.y, z: p.z }
}

/// Positive when `d` lies below the plane of `a, b, c` (the side opposite to (b − a) × (c − a)),
/// negative above, 0 exactly on it.
pub fn orient3d(a: DVec3, b: DVec3, c_: DVec3, d: DVec3) -> f64 {
    o3(c(a), c(b), c(c_), c(d))
}

/// Does segment pq touch triangle abc (a common point, exactly)? A segment lying in the
/// triangle's plane counts as not touching (coplanar contact is left to the caller; distinct
/// cutting sections are never coplanar).
pub fn segment_touches_triangle(p: DVec3, q: DVec3, a: DVec3, b: DVec3, c_: DVec3) -> bool {
    let (sp, sq) = (orient3d(a, b, c_, p), orient3d(a, b, c_, q));
    if (sp > 0.0 && sq > 0.0) || (sp < 0.0 && sq < 0.0) || (sp == 0.0 && sq == 0.0) {
        return false;
    }
    let (s1, s2, s3) = (orient3d(p, q, a, b), orient3d(p, q, b, c_), orient3d(p, q, c_, a));
    (s1 >= 0.0 && s2 >= 0.0 && s3 >= 0.0) || (s1 <= 0.0 && s2 <= 0.0 && s3 <= 0.0)
}

/// Do two non-coplanar triangles share a point? (Two such triangles touch iff an edge of one
/// touches the other.)
pub fn triangles_touch(t: [DVec3; 3], u: [DVec3; 3]) -> bool {
    (0..3).any(|k| segment_touches_triangle(t[k], t[(k + 1) % 3], u[0], u[1], u[2]))
        || (0..3).any(|k| segment_touches_triangle(u[k], u[(k + 1) % 3], t[0], t[1], t[2]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3 as V;

    #[test]
    fn hand_made_triangle_pairs() {
        let t = [V::new(0.0, 0.0, 0.0), V::new(2.0, 0.0, 0.0), V::new(0.0, 2.0, 0.0)];
        // crossing through the interior
        assert!(triangles_touch(t, [V::new(0.5, 0.5, -1.0), V::new(0.5, 0.5, 1.0), V::new(3.0, 3.0, 0.5)]));
        // touching at a vertex exactly on the plane, inside t
        assert!(triangles_touch(t, [V::new(0.5, 0.5, 0.0), V::new(0.5, 1.0, 1.0), V::new(1.0, 0.5, 1.0)]));
        // touching t's edge with an edge (x = 1 on y = 0)
        assert!(triangles_touch(t, [V::new(1.0, 0.0, -1.0), V::new(1.0, 0.0, 1.0), V::new(1.0, -1.0, 0.0)]));
        // above the plane: apart
        assert!(!triangles_touch(t, [V::new(0.5, 0.5, 1e-300), V::new(0.5, 1.0, 1.0), V::new(1.0, 0.5, 1.0)]));
        // crossing the plane outside t (beyond the hypotenuse)
        assert!(!triangles_touch(t, [V::new(1.5, 1.5, -1.0), V::new(1.5, 1.5, 1.0), V::new(3.0, 3.0, 0.0)]));
        // a hair outside the hypotenuse x + y = 2 at (1 + ε, 1, 0) with ε = 2⁻⁵⁰: exact predicates see it
        let e = (2.0f64).powi(-50);
        assert!(!triangles_touch(t, [V::new(1.0 + e, 1.0, -1.0), V::new(1.0 + e, 1.0, 1.0), V::new(3.0, 3.0, 0.0)]));
        assert!(triangles_touch(t, [V::new(1.0, 1.0, -1.0), V::new(1.0, 1.0, 1.0), V::new(3.0, 3.0, 0.0)]));
    }
}
