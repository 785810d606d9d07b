//! Spatial queries on a triangle mesh: closest point / distance, ray hits, generalized
//! winding number (Jacobson et al. 2013) for robust inside/outside on imperfect meshes.
//!
//! [`MeshQuery`] is built once per mesh and answers many queries.

mod naive;

use crate::{DVec3, TriMesh};

/// Closest point on the mesh to a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosestPoint {
    pub point: DVec3,
    pub distance: f64,
    pub face: u32,
}

/// A ray's first hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    /// Parameter along the ray: hit = origin + t·dir.
    pub t: f64,
    pub face: u32,
    pub point: DVec3,
}

/// Acceleration structure over one mesh. Cheap to clone the mesh out of, immutable once built.
pub struct MeshQuery {
    mesh: TriMesh,
}

impl MeshQuery {
    pub fn new(mesh: &TriMesh) -> Self {
        MeshQuery { mesh: mesh.clone() }
    }
    pub fn mesh(&self) -> &TriMesh {
        &self.mesh
    }
    /// Closest point on the surface to `p`. Panics on a mesh with no faces.
    pub fn closest_point(&self, p: DVec3) -> ClosestPoint {
        naive::closest_point(&self.mesh, p)
    }
    /// Unsigned distance from `p` to the surface (the max inscribed ball radius for interior p).
    pub fn distance(&self, p: DVec3) -> f64 {
        self.closest_point(p).distance
    }
    /// Generalized winding number at `p`: ≈1 inside a closed outward-oriented mesh, ≈0 outside.
    pub fn winding_number(&self, p: DVec3) -> f64 {
        naive::winding_number(&self.mesh, p)
    }
    /// `winding_number(p) > 0.5`.
    pub fn is_inside(&self, p: DVec3) -> bool {
        self.winding_number(p) > 0.5
    }
    /// First hit of the ray origin + t·dir with t in (0, t_max]. `dir` need not be unit.
    pub fn ray_hit(&self, origin: DVec3, dir: DVec3, t_max: f64) -> Option<RayHit> {
        naive::ray_hit(&self.mesh, origin, dir, t_max)
    }
}

/// Closest point to `p` on triangle (a, b, c) (Ericson, Real-Time Collision Detection §5.1.5).
pub fn closest_point_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return a + ab * v;
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return a + ac * w;
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return b + (c - b) * w;
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    a + ab * v + ac * w
}

/// Signed solid angle of triangle (a, b, c) seen from p (Van Oosterom & Strackee 1983), in [-2π, 2π].
pub fn solid_angle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (a, b, c) = (a - p, b - p, c - p);
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let det = a.dot(b.cross(c));
    let div = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    2.0 * det.atan2(div)
}

/// Möller–Trumbore ray/triangle intersection; returns t when the hit has t > 0.
pub fn ray_triangle(origin: DVec3, dir: DVec3, a: DVec3, b: DVec3, c: DVec3) -> Option<f64> {
    let e1 = b - a;
    let e2 = c - a;
    let pv = dir.cross(e2);
    let det = e1.dot(pv);
    if det.abs() < 1e-300 {
        return None;
    }
    let inv = 1.0 / det;
    let tv = origin - a;
    let u = tv.dot(pv) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let qv = tv.cross(e1);
    let v = dir.dot(qv) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(qv) * inv;
    (t > 0.0).then_some(t)
}
