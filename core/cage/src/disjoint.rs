//! Pairwise disjointness of the sections (each polygon fan-triangulated), with exact predicates:
//! two cross polygons that touch would make the cage intersect itself between them.

use crate::predicates::triangles_touch;
use glam::DVec3;

fn bbox(p: &[DVec3]) -> (DVec3, DVec3) {
    let lo = p.iter().fold(DVec3::splat(f64::INFINITY), |a, b| a.min(*b));
    let hi = p.iter().fold(DVec3::splat(f64::NEG_INFINITY), |a, b| a.max(*b));
    (lo, hi)
}

/// Pairs (i < j) of polygons (#S, each ≥ 3 points, fan-triangulated from its first point) that
/// share a point.
pub fn touching_pairs(polys: &[&[DVec3]]) -> Vec<(usize, usize)> {
    let fans: Vec<Vec<[DVec3; 3]>> =
        polys.iter().map(|p| (1..p.len() - 1).map(|k| [p[0], p[k], p[k + 1]]).collect()).collect();
    let boxes: Vec<(DVec3, DVec3)> = polys.iter().map(|p| bbox(p)).collect();
    let mut out = Vec::new();
    for i in 0..polys.len() {
        for j in i + 1..polys.len() {
            let (a, b) = (boxes[i], boxes[j]);
            if (0..3).any(|k| a.1[k] < b.0[k] || b.1[k] < a.0[k]) {
                continue;
            }
            if fans[i].iter().any(|t| fans[j].iter().any(|u| triangles_touch(*t, *u))) {
                out.push((i, j));
            }
        }
    }
    out
}
