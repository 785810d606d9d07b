//! Tubes (thesis §4.1.3): consecutive sections along a branch are joined pairwise and
//! independently, so no torsion accumulates along a limb.
//!
//! The thesis takes the side faces of the convex hull of the two cross polygons. We build that
//! band directly: vertex i of the first section is paired with vertex i + s of the second, with
//! the cyclic shift s that best aligns the two polygons about their centroids, and each quad
//! (A_i, A_i+1, B_i+1+s, B_i+s) is split along its convex diagonal (exact orientation test), as
//! the hull of those four points would. For two convex sections paired by a shift (the usual
//! case: both come from the same PCA rule on one limb) this is the hull's side; unlike the hull
//! it always exists and never swallows a vertex of a non-convex or very uneven pair.
//! A quad whose out-of-plane distance is at most `flatness` × its mean diagonal stays a quad.

use crate::predicates::orient3d;
use glam::DVec3;

/// Faces of the tube between two sections.
///
/// * `a`, `b`: global vertex ids (#n each) of the lower-t and the higher-t section, both
///   counter-clockwise about the branch direction; `pos`: all vertex positions.
/// * `flatness`: quad planarity tolerance (0 = always triangles).
///
/// Returns outward-oriented polygons (quads or triangles). Each uses the edges of `a` in its
/// order (a_i → a_i+1) and those of `b` reversed; a quad starts at an end of its convex
/// diagonal, so the cage's fan triangulation splits it the way the hull would.
pub fn tube(a: &[u32], b: &[u32], pos: &[DVec3], flatness: f64) -> Vec<Vec<u32>> {
    let n = a.len();
    let s = best_shift(a, b, pos);
    let mut out = Vec::with_capacity(2 * n);
    for i in 0..n {
        let q = [a[i], a[(i + 1) % n], b[(i + 1 + s) % n], b[(i + s) % n]];
        out.extend(split_quad(q, pos, flatness));
    }
    out
}

/// Cyclic shift s minimising Σ |(A_i − cA) − (B_{i+s} − cB)|².
pub fn best_shift(a: &[u32], b: &[u32], pos: &[DVec3]) -> usize {
    let n = a.len();
    let ca = a.iter().map(|&i| pos[i as usize]).sum::<DVec3>() / n as f64;
    let cb = b.iter().map(|&i| pos[i as usize]).sum::<DVec3>() / n as f64;
    (0..n)
        .min_by(|&s, &t| {
            let cost = |s: usize| -> f64 {
                (0..n).map(|i| ((pos[a[i] as usize] - ca) - (pos[b[(i + s) % n] as usize] - cb)).length_squared()).sum()
            };
            cost(s).total_cmp(&cost(t))
        })
        .unwrap_or(0)
}

/// An outward quad (q0, q1, q2, q3) as one quad (planar enough) or two triangles, split along
/// its convex diagonal; the quad is rotated to start at an end of that diagonal.
pub fn split_quad(q: [u32; 4], pos: &[DVec3], flatness: f64) -> Vec<Vec<u32>> {
    let p = q.map(|i| pos[i as usize]);
    // diagonal q0–q2 is convex when q3 lies below the plane (q0, q1, q2)
    let diag02 = orient3d(p[0], p[1], p[2], p[3]) >= 0.0;
    let r = if diag02 { q } else { [q[1], q[2], q[3], q[0]] };
    if flatness > 0.0 && out_of_plane(p) <= flatness * 0.5 * ((p[2] - p[0]).length() + (p[3] - p[1]).length()) {
        return vec![r.to_vec()];
    }
    vec![vec![r[0], r[1], r[2]], vec![r[0], r[2], r[3]]]
}

/// Non-planarity of a quad: the distance between the lines of its two diagonals (0 when planar).
fn out_of_plane(p: [DVec3; 4]) -> f64 {
    let n = (p[2] - p[0]).cross(p[3] - p[1]);
    let l = n.length();
    if l == 0.0 {
        return 0.0;
    }
    ((p[1] - p[0]).dot(n) / l).abs()
}
