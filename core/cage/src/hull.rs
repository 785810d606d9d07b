//! 3D convex hull by incremental insertion with exact orientation predicates (for the branch
//! joints: a hull of points on a sphere is their spherical Delaunay triangulation). Quadratic,
//! which is nothing for the ≤ a few hundred points of a joint. Coplanar faces are kept as
//! separate triangles (a point exactly on a face's plane does not see it), so co-spherical and
//! coplanar inputs give a valid closed hull, never a hole.

use crate::predicates::orient3d;
use glam::DVec3;
use std::collections::HashSet;

/// Convex hull of `pts` (#P×3).
///
/// Returns outward triangles (#T×3 indices into `pts`) and the points that are not hull
/// vertices (inside, or on the hull surface but not a corner). Errors when all points are
/// coplanar (no volume).
pub fn convex_hull(pts: &[DVec3]) -> Result<(Vec<[u32; 3]>, Vec<u32>), String> {
    let n = pts.len();
    let i0 = 0;
    let i1 = (1..n).find(|&i| pts[i] != pts[i0]).ok_or("all points coincide")?;
    let i2 = (1..n).find(|&i| !collinear(pts[i0], pts[i1], pts[i])).ok_or("all points are collinear")?;
    let i3 = (1..n).find(|&i| orient3d(pts[i0], pts[i1], pts[i2], pts[i]) != 0.0).ok_or("all points are coplanar")?;
    let (a, b, c, d) = (i0 as u32, i1 as u32, i2 as u32, i3 as u32);
    let mut faces: Vec<[u32; 3]> = vec![[a, b, c], [a, d, b], [b, d, c], [c, d, a]];
    if orient3d(pts[i0], pts[i1], pts[i2], pts[i3]) < 0.0 {
        for f in faces.iter_mut() {
            f.swap(1, 2);
        }
    }
    let mut off = Vec::new();
    for i in 0..n {
        if [i0, i1, i2, i3].contains(&i) {
            continue;
        }
        let p = pts[i];
        let visible: Vec<bool> = faces
            .iter()
            .map(|f| orient3d(pts[f[0] as usize], pts[f[1] as usize], pts[f[2] as usize], p) < 0.0)
            .collect();
        if !visible.iter().any(|&v| v) {
            off.push(i as u32);
            continue;
        }
        // horizon: directed edges of visible faces whose reverse is not on a visible face
        let vis_edges: HashSet<(u32, u32)> = faces
            .iter()
            .zip(&visible)
            .filter(|(_, &v)| v)
            .flat_map(|(f, _)| (0..3).map(move |e| (f[e], f[(e + 1) % 3])))
            .collect();
        let mut next = Vec::with_capacity(faces.len() + 2);
        let mut added = Vec::new();
        for (k, f) in faces.iter().enumerate() {
            if !visible[k] {
                next.push(*f);
                continue;
            }
            for e in 0..3 {
                let (u, v) = (f[e], f[(e + 1) % 3]);
                if !vis_edges.contains(&(v, u)) {
                    added.push([u, v, i as u32]);
                }
            }
        }
        next.extend(added);
        faces = next;
    }
    // Points added earlier can end up strictly inside after later insertions.
    let mut on = vec![false; n];
    for f in &faces {
        for &v in f {
            on[v as usize] = true;
        }
    }
    off = (0..n as u32).filter(|&i| !on[i as usize]).collect();
    Ok((faces, off))
}

fn collinear(a: DVec3, b: DVec3, c: DVec3) -> bool {
    use robust::{orient2d, Coord};
    let o = |x: [f64; 2], y: [f64; 2], z: [f64; 2]| {
        orient2d(Coord { x: x[0], y: x[1] }, Coord { x: y[0], y: y[1] }, Coord { x: z[0], y: z[1] })
    };
    o([a.x, a.y], [b.x, b.y], [c.x, c.y]) == 0.0
        && o([a.y, a.z], [b.y, b.z], [c.y, c.z]) == 0.0
        && o([a.z, a.x], [b.z, b.x], [c.z, c.x]) == 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_closed_outward(pts: &[DVec3], faces: &[[u32; 3]]) {
        let mut dir = std::collections::HashMap::new();
        for f in faces {
            for e in 0..3 {
                assert!(dir.insert((f[e], f[(e + 1) % 3]), ()).is_none(), "directed edge used twice");
            }
        }
        for &(u, v) in dir.keys() {
            assert!(dir.contains_key(&(v, u)), "boundary edge");
        }
        // every point is on or below every face (exactly)
        for f in faces {
            for p in pts {
                assert!(orient3d(pts[f[0] as usize], pts[f[1] as usize], pts[f[2] as usize], *p) >= 0.0);
            }
        }
    }

    #[test]
    fn cube_corners_are_coplanar_by_fours() {
        let pts: Vec<DVec3> =
            (0..8).map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64)).collect();
        let (f, off) = convex_hull(&pts).unwrap();
        assert!(off.is_empty());
        assert_eq!(f.len(), 12);
        check_closed_outward(&pts, &f);
    }

    #[test]
    fn points_on_a_sphere_with_an_inside_point() {
        let mut pts: Vec<DVec3> = (0..40)
            .map(|k| {
                let z = -1.0 + 2.0 * (k as f64 + 0.5) / 40.0;
                let a = k as f64 * 2.399963;
                let r = (1.0 - z * z).sqrt();
                DVec3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect();
        pts.push(DVec3::new(0.01, 0.0, 0.0));
        let (f, off) = convex_hull(&pts).unwrap();
        assert_eq!(off, vec![40]);
        assert_eq!(f.len(), 2 * 40 - 4);
        check_closed_outward(&pts, &f);
    }

    #[test]
    fn coplanar_input_is_an_error_not_a_panic() {
        let pts: Vec<DVec3> = (0..6).map(|k| DVec3::new(k as f64, (k * k) as f64, 0.0)).collect();
        assert!(convex_hull(&pts).is_err());
    }
}
