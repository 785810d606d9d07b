//! Spatial queries on a triangle mesh: closest point / distance, ray and segment hits,
//! triangle/box overlap, generalized winding number (Jacobson et al. 2013) for robust
//! inside/outside on imperfect meshes, and signed distance.
//!
//! [`MeshQuery`] is built once per mesh (a BVH in a flat node array, plus a far-field
//! winding-number expansion per node, Barill et al. 2018) and answers many queries in O(log F).
//! [`naive`] holds the O(F) brute-force reference the accelerated versions are tested against.

// `!(x > 0.0)` style tests are deliberate: they are also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod bvh;
pub mod naive;
mod tri_box;
mod winding;

pub use bvh::pad_box;
pub use tri_box::tri_box_overlap;

use crate::{DVec3, TriMesh};

/// Closest point on the mesh to a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosestPoint {
    pub point: DVec3,
    pub distance: f64,
    pub face: u32,
}

impl ClosestPoint {
    /// What queries return when the mesh has no (valid) face: infinite distance, face u32::MAX.
    pub const NONE: ClosestPoint =
        ClosestPoint { point: DVec3::splat(f64::INFINITY), distance: f64::INFINITY, face: u32::MAX };
}

/// A ray's first hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    /// Parameter along the ray: hit = origin + t·dir.
    pub t: f64,
    pub face: u32,
    pub point: DVec3,
}

/// Default accuracy parameter β of the fast winding number (Barill et al. use 2): a node's
/// expansion is used for query points farther than β × its radius.
pub const DEFAULT_BETA: f64 = 2.0;

/// Acceleration structure over one mesh (BVH + winding-number expansions), immutable once built.
///
/// Faces with out-of-range indices or non-finite corners are ignored; an empty mesh is allowed
/// (distance = ∞, winding number = 0, no hits). Build: O(F log F); queries: O(log F) typically.
pub struct MeshQuery {
    mesh: TriMesh,
    bvh: bvh::Bvh,
    /// Winding-number expansions, built on the first winding query (distance-only users skip it).
    wn: std::sync::OnceLock<Vec<winding::WnNode>>,
    beta: f64,
}

impl MeshQuery {
    /// Builds the BVH (the winding-number data follows lazily on the first winding query).
    /// Never panics.
    pub fn new(mesh: &TriMesh) -> Self {
        let bvh = bvh::Bvh::build(mesh);
        MeshQuery { mesh: mesh.clone(), bvh, wn: std::sync::OnceLock::new(), beta: DEFAULT_BETA }
    }
    /// Same query with another winding-number accuracy β (larger = more exact, slower; β ≥ 1).
    pub fn with_beta(mut self, beta: f64) -> Self {
        self.beta = if beta.is_finite() { beta.max(1.0) } else { DEFAULT_BETA };
        self
    }
    pub fn mesh(&self) -> &TriMesh {
        &self.mesh
    }
    /// Number of BVH nodes (for statistics).
    pub fn num_nodes(&self) -> usize {
        self.bvh.nodes.len()
    }

    fn hit_to_cp(&self, h: Option<(usize, DVec3, f64)>) -> Option<ClosestPoint> {
        h.map(|(k, q, d2)| ClosestPoint { point: q, distance: d2.sqrt(), face: self.bvh.ids[k] })
    }

    /// Closest point on the surface to `p` ([`ClosestPoint::NONE`] on an empty mesh).
    pub fn closest_point(&self, p: DVec3) -> ClosestPoint {
        self.hit_to_cp(self.bvh.closest(p, f64::INFINITY, false)).unwrap_or(ClosestPoint::NONE)
    }
    /// Closest point when it is at distance ≤ `max_dist`, else None. Much faster than
    /// [`Self::closest_point`] when `max_dist` is small (prunes everything farther).
    pub fn closest_point_within(&self, p: DVec3, max_dist: f64) -> Option<ClosestPoint> {
        if !(max_dist >= 0.0) {
            return None;
        }
        // Squaring rounds: search a hair wider, then decide on the distance itself.
        let bound = max_dist * max_dist * (1.0 + 4.0 * f64::EPSILON);
        self.hit_to_cp(self.bvh.closest(p, bound, true)).filter(|c| c.distance <= max_dist)
    }
    /// Unsigned distance from `p` to the surface (the max inscribed ball radius for interior p).
    pub fn distance(&self, p: DVec3) -> f64 {
        self.closest_point(p).distance
    }
    /// Distance to the surface, negative inside (sign from the winding number, so it is robust on
    /// open or self-intersecting meshes). Exactly 0 on the surface.
    pub fn signed_distance(&self, p: DVec3) -> f64 {
        let d = self.distance(p);
        if d > 0.0 && self.is_inside(p) {
            -d
        } else {
            d
        }
    }
    /// Generalized winding number at `p`: ≈1 inside a closed outward-oriented mesh, ≈0 outside,
    /// ½ on a face. Hierarchical (Barill et al. 2018), O(log F). Error against the exact sum,
    /// measured on bunny/armadillo/homer away from the surface: β = 2 mean ≈ 1e-3, max ≈ 7e-3;
    /// β = 3 (see [`Self::with_beta`]) mean ≈ 2e-4, max ≈ 1e-3. Near the surface the near
    /// faces are summed exactly, so inside/outside (> ½) is right except within ~1e-6·diag.
    pub fn winding_number(&self, p: DVec3) -> f64 {
        let wn = self.wn.get_or_init(|| winding::build(&self.bvh));
        winding::eval(&self.bvh, wn, p, self.beta)
    }
    /// Winding numbers of many points. points: #P×3 → #P values.
    pub fn winding_numbers(&self, points: &[DVec3]) -> Vec<f64> {
        let wn = self.wn.get_or_init(|| winding::build(&self.bvh));
        points.iter().map(|&p| winding::eval(&self.bvh, wn, p, self.beta)).collect()
    }
    /// Unsigned distances of many points. points: #P×3 → #P values.
    pub fn distances(&self, points: &[DVec3]) -> Vec<f64> {
        points.iter().map(|&p| self.distance(p)).collect()
    }
    /// Builds the winding-number data now (otherwise done by the first winding query), e.g. to
    /// keep that cost out of an interactive step.
    pub fn prepare_winding(&self) {
        self.wn.get_or_init(|| winding::build(&self.bvh));
    }
    /// Exact O(F) solid-angle sum over the valid faces, for checks.
    pub fn winding_number_exact(&self, p: DVec3) -> f64 {
        let w: f64 = self.bvh.tris.iter().map(|[a, b, c]| solid_angle(p, *a, *b, *c)).sum();
        w / (4.0 * std::f64::consts::PI)
    }
    /// `winding_number(p) > 0.5`.
    pub fn is_inside(&self, p: DVec3) -> bool {
        self.winding_number(p) > 0.5
    }
    /// First hit of the ray origin + t·dir with t in (0, t_max]. `dir` need not be unit.
    pub fn ray_hit(&self, origin: DVec3, dir: DVec3, t_max: f64) -> Option<RayHit> {
        self.bvh
            .ray(origin, dir, t_max, false)
            .map(|(k, t)| RayHit { t, face: self.bvh.ids[k], point: origin + dir * t })
    }
    /// Does the segment a→b cross any triangle (hit with t in (0, 1])? Stops at the first hit.
    /// A segment lying in a triangle's plane does not count.
    pub fn segment_intersects(&self, a: DVec3, b: DVec3) -> bool {
        self.bvh.ray(a, b - a, 1.0, true).is_some()
    }
    /// Faces overlapping the closed box [lo, hi] (exact triangle/box test), in no particular order.
    pub fn triangles_intersecting_box(&self, lo: DVec3, hi: DVec3) -> Vec<u32> {
        let mut out = Vec::new();
        self.bvh.for_each_in_box(lo, hi, |k| {
            out.push(self.bvh.ids[k]);
            true
        });
        out
    }
    /// Faces that may touch triangle (a, b, c), in no particular order: a superset of the faces
    /// sharing a point with it (box tests with a relative hair of padding), for an exact test after.
    pub fn triangles_near_triangle(&self, a: DVec3, b: DVec3, c: DVec3) -> Vec<u32> {
        let mut out = Vec::new();
        self.bvh.for_each_near_triangle(a, b, c, |k| out.push(self.bvh.ids[k]));
        out
    }
    /// Does any face overlap the closed box [lo, hi]? Stops at the first one (voxelisation).
    pub fn box_intersects_surface(&self, lo: DVec3, hi: DVec3) -> bool {
        !self.bvh.for_each_in_box(lo, hi, |_| false)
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
    let sum = va + vb + vc;
    if !(va >= 0.0 && vb >= 0.0 && vc >= 0.0 && sum > 0.0) {
        // Only reached by (near-)degenerate triangles through rounding: the closest point is
        // then on one of the edges.
        return closest_on_edges(p, a, b, c);
    }
    let denom = 1.0 / sum;
    let v = vb * denom;
    let w = vc * denom;
    a + ab * v + ac * w
}

/// Closest point to `p` on segment [a, b] (a point when a = b).
fn closest_on_segment(p: DVec3, a: DVec3, b: DVec3) -> DVec3 {
    let ab = b - a;
    let l2 = ab.length_squared();
    if !(l2 > 0.0) {
        return a;
    }
    let t = ((p - a).dot(ab) / l2).clamp(0.0, 1.0);
    a + ab * t
}

fn closest_on_edges(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let mut best = a;
    let mut bd = f64::INFINITY;
    for (u, v) in [(a, b), (b, c), (c, a)] {
        let q = closest_on_segment(p, u, v);
        let d = (q - p).length_squared();
        if d < bd {
            bd = d;
            best = q;
        }
    }
    best
}

/// Signed solid angle of triangle (a, b, c) seen from p (Van Oosterom & Strackee 1983), in [-2π, 2π].
/// 0 when p lies in the triangle's plane up to rounding (|det| ≤ 1e-12·|a||b||c|, i.e. within
/// ~1e-12 of the edge lengths), also on the triangle itself where the solid angle jumps between
/// ±2π: 0 is the average, so a point on a face (edge) of a closed mesh gets winding number ½
/// (the dihedral fraction) instead of a rounding-dependent ±½ jump. 0 for degenerate triangles.
pub fn solid_angle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (a, b, c) = (a - p, b - p, c - p);
    let det = a.dot(b.cross(c));
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    if !(det.abs() > 1e-12 * (la * lb * lc)) {
        return 0.0;
    }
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
