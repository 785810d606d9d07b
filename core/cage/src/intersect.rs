//! Exact intersection tests between closed triangles and segments, built only on Shewchuk's
//! adaptive orientation predicates (`robust` crate): no tolerance anywhere, touching counts as
//! intersecting. (Exact as long as no product of coordinate differences underflows, i.e. for
//! differences above ~1e-100 or exactly zero: always the case for meshes and cages.)
//!
//! Every test here answers for the *closed* point sets (boundary included). The rule used
//! throughout: two closed triangles meet iff an edge of one meets the other (closed) triangle —
//! the intersection is convex, and a point of it that is extreme along the planes' common line
//! (or, coplanar, in any direction) lies on the boundary of one of the two.

use crate::predicates::orient3d;
use glam::DVec3;
use robust::{orient2d, Coord};

/// Sign of the exact orientation of (a, b, c, d): +1, 0 or −1.
#[inline]
pub fn orient3(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> i8 {
    sign(orient3d(a, b, c, d))
}

#[inline]
fn sign(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

/// The two coordinate axes to keep when projecting the plane of (a, b, c) to 2D so that the
/// projected triangle is not degenerate (exactly), or None for a degenerate triangle.
/// Projection copies coordinates, so 2D predicates on it are as exact as the 3D ones.
fn projection_axes(a: DVec3, b: DVec3, c: DVec3) -> Option<(usize, usize)> {
    let n = (b - a).cross(c - a).abs();
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| n[j].total_cmp(&n[i]));
    for drop in order {
        let (u, v) = ((drop + 1) % 3, (drop + 2) % 3);
        if orient2(p2(a, u, v), p2(b, u, v), p2(c, u, v)) != 0 {
            return Some((u, v));
        }
    }
    None
}

/// Are a, b, c collinear (or coincident)? Exact.
pub fn is_degenerate(a: DVec3, b: DVec3, c: DVec3) -> bool {
    projection_axes(a, b, c).is_none()
}

#[inline]
fn p2(p: DVec3, u: usize, v: usize) -> Coord<f64> {
    Coord { x: p[u], y: p[v] }
}

#[inline]
fn orient2(a: Coord<f64>, b: Coord<f64>, c: Coord<f64>) -> i8 {
    sign(orient2d(a, b, c))
}

/// Is `p` on the closed segment [a, b], given that the three are collinear?
#[inline]
fn on_collinear_segment(p: Coord<f64>, a: Coord<f64>, b: Coord<f64>) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Do the closed 2D segments [p, q] and [a, b] share a point? Degenerate segments allowed.
fn segments_meet_2d(p: Coord<f64>, q: Coord<f64>, a: Coord<f64>, b: Coord<f64>) -> bool {
    let o1 = orient2(p, q, a);
    let o2 = orient2(p, q, b);
    let o3 = orient2(a, b, p);
    let o4 = orient2(a, b, q);
    if o1 * o2 < 0 && o3 * o4 < 0 {
        return true;
    }
    (o1 == 0 && on_collinear_segment(a, p, q))
        || (o2 == 0 && on_collinear_segment(b, p, q))
        || (o3 == 0 && on_collinear_segment(p, a, b))
        || (o4 == 0 && on_collinear_segment(q, a, b))
}

/// Is the 2D point `p` in the closed, non-degenerate triangle (a, b, c)?
fn point_in_triangle_2d(p: Coord<f64>, a: Coord<f64>, b: Coord<f64>, c: Coord<f64>) -> bool {
    let (s0, s1, s2) = (orient2(a, b, p), orient2(b, c, p), orient2(c, a, p));
    (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0)
}

/// Does the closed segment [p, q] meet the closed triangle (a, b, c)? Exact.
/// A degenerate triangle is tested as its longest edge (a segment or a point).
pub fn segment_meets_triangle(p: DVec3, q: DVec3, a: DVec3, b: DVec3, c: DVec3) -> bool {
    let op = orient3(a, b, c, p);
    let oq = orient3(a, b, c, q);
    if op * oq > 0 {
        return false;
    }
    let Some((u, v)) = projection_axes(a, b, c) else {
        return degenerate_triangle_meets_segment(a, b, c, p, q);
    };
    if op == 0 && oq == 0 {
        // Coplanar: an endpoint inside, or the segment crosses an edge.
        let (pp, qq, aa, bb, cc) = (p2(p, u, v), p2(q, u, v), p2(a, u, v), p2(b, u, v), p2(c, u, v));
        return point_in_triangle_2d(pp, aa, bb, cc)
            || point_in_triangle_2d(qq, aa, bb, cc)
            || segments_meet_2d(pp, qq, aa, bb)
            || segments_meet_2d(pp, qq, bb, cc)
            || segments_meet_2d(pp, qq, cc, aa);
    }
    // The segment reaches the plane in one point; it is in the triangle iff the line sees the
    // three edges with one orientation (zeros allowed: on an edge or a vertex).
    let s0 = orient3(p, q, a, b);
    let s1 = orient3(p, q, b, c);
    let s2 = orient3(p, q, c, a);
    (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0)
}

/// Collinear or coincident triangle (a, b, c) against the segment [p, q]: the triangle is the
/// segment between its two farthest corners.
fn degenerate_triangle_meets_segment(a: DVec3, b: DVec3, c: DVec3, p: DVec3, q: DVec3) -> bool {
    let (s, t) = longest_edge(a, b, c);
    segments_meet(s, t, p, q)
}

fn longest_edge(a: DVec3, b: DVec3, c: DVec3) -> (DVec3, DVec3) {
    let e = [(a, b), (b, c), (c, a)];
    *e.iter().max_by(|x, y| (x.1 - x.0).length_squared().total_cmp(&(y.1 - y.0).length_squared())).unwrap_or(&e[0])
}

/// Do the closed 3D segments [a, b] and [p, q] meet? Exact (degenerate segments allowed).
pub fn segments_meet(a: DVec3, b: DVec3, p: DVec3, q: DVec3) -> bool {
    // Not coplanar: no common point.
    if orient3(a, b, p, q) != 0 {
        return false;
    }
    // Coplanar (or collinear): a projection to a coordinate plane keeps every common point, and
    // at least one of the three is one-to-one on the common plane, so the segments meet iff
    // they meet in all three projections.
    (0..3).all(|drop| {
        let (u, v) = ((drop + 1) % 3, (drop + 2) % 3);
        segments_meet_2d(p2(a, u, v), p2(b, u, v), p2(p, u, v), p2(q, u, v))
    })
}

/// Do the closed triangles t and s meet anywhere? Exact.
pub fn triangles_meet(t: [DVec3; 3], s: [DVec3; 3]) -> bool {
    let [a, b, c] = t;
    let [d, e, f] = s;
    // Both strictly on one side of the other's plane: the common quick rejection.
    let o = [orient3(a, b, c, d), orient3(a, b, c, e), orient3(a, b, c, f)];
    if (o[0] > 0 && o[1] > 0 && o[2] > 0) || (o[0] < 0 && o[1] < 0 && o[2] < 0) {
        return false;
    }
    let o = [orient3(d, e, f, a), orient3(d, e, f, b), orient3(d, e, f, c)];
    if (o[0] > 0 && o[1] > 0 && o[2] > 0) || (o[0] < 0 && o[1] < 0 && o[2] < 0) {
        return false;
    }
    [(a, b), (b, c), (c, a)].iter().any(|&(p, q)| segment_meets_triangle(p, q, d, e, f))
        || [(d, e), (e, f), (f, d)].iter().any(|&(p, q)| segment_meets_triangle(p, q, a, b, c))
}

/// Two triangles of one mesh, given by vertex indices and positions: do they meet anywhere
/// other than the vertices and edge they share? Exact.
///
/// * no shared vertex: [`triangles_meet`];
/// * one shared vertex v, t = (v, a, b), s = (v, c, d): they meet elsewhere iff [a, b] meets s
///   or [c, d] meets t (the intersection is convex and contains v, so a second point means a
///   segment from v whose far end lies on an opposite edge);
/// * a shared edge (u, v) with opposite corners a, b: the planes meet along the line uv unless
///   coplanar, so they overlap only when coplanar with a and b on the same side of uv;
/// * three shared vertices (a duplicated face): they meet.
pub fn adjacent_triangles_meet(ti: [u32; 3], t: [DVec3; 3], si: [u32; 3], s: [DVec3; 3]) -> bool {
    let shared: Vec<(usize, usize)> =
        (0..3).flat_map(|i| (0..3).filter(move |&j| ti[i] == si[j]).map(move |j| (i, j))).collect();
    match shared.len() {
        0 => triangles_meet(t, s),
        1 => {
            let (i, j) = shared[0];
            let (a, b) = (t[(i + 1) % 3], t[(i + 2) % 3]);
            let (c, d) = (s[(j + 1) % 3], s[(j + 2) % 3]);
            segment_meets_triangle(a, b, s[0], s[1], s[2]) || segment_meets_triangle(c, d, t[0], t[1], t[2])
        }
        2 => {
            let (i0, _) = shared[0];
            let (i1, _) = shared[1];
            let k = 3 - i0 - i1; // t's corner not on the shared edge
            let l = 3 - shared[0].1 - shared[1].1; // s's
            let (u, v, a, b) = (t[i0], t[i1], t[k], s[l]);
            if orient3(u, v, a, b) != 0 {
                return false;
            }
            match projection_axes(u, v, a) {
                Some((x, y)) => {
                    let sa = orient2(p2(u, x, y), p2(v, x, y), p2(a, x, y));
                    let sb = orient2(p2(u, x, y), p2(v, x, y), p2(b, x, y));
                    sa * sb >= 0
                }
                None => true, // t is degenerate: it folds onto the shared edge
            }
        }
        _ => true,
    }
}
