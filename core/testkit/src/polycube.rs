//! Closed surfaces of unions of grid cells ("polycubes") on a rectilinear grid.

use cagelab_mesh::TriMesh;
use glam::DVec3;
use std::collections::HashMap;

/// The boundary of the union of the cells `(i, j, k)` with `solid(i, j, k)` of the rectilinear
/// grid with vertex coordinates `xs` × `ys` × `zs` (strictly increasing; cell `(i, j, k)` spans
/// `[xs[i], xs[i+1]] × [ys[j], ys[j+1]] × [zs[k], zs[k+1]]`).
///
/// Returns V: #V×3 grid vertices on the boundary, F: #F×3 triangles, two per boundary cell face,
/// outward oriented. Cells meeting only along an edge or a corner give a non-manifold surface,
/// so keep solids face-connected where that matters. Uneven spacing makes thin slabs (a gap
/// narrower than a voxel) without a fine grid.
///
/// ```
/// let m = cagelab_testkit::polycube(&[0.0, 1.0], &[0.0, 1.0], &[0.0, 1.0], |_, _, _| true);
/// assert_eq!((m.num_vertices(), m.num_faces()), (8, 12));
/// ```
pub fn polycube(xs: &[f64], ys: &[f64], zs: &[f64], solid: impl Fn(usize, usize, usize) -> bool) -> TriMesh {
    let axes = [xs, ys, zs];
    let dims = axes.map(|a| a.len().saturating_sub(1));
    let inside = |c: [isize; 3]| -> bool { (0..3).all(|a| c[a] >= 0 && (c[a] as usize) < dims[a]) && solid(c[0] as usize, c[1] as usize, c[2] as usize) };
    let mut ids: HashMap<[usize; 3], u32> = HashMap::new();
    let mut verts: Vec<DVec3> = Vec::new();
    let mut faces: Vec<[u32; 3]> = Vec::new();
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                let cell = [i as isize, j as isize, k as isize];
                if !inside(cell) {
                    continue;
                }
                for axis in 0..3 {
                    for side in [0usize, 1] {
                        let mut n = cell;
                        n[axis] += if side == 1 { 1 } else { -1 };
                        if inside(n) {
                            continue;
                        }
                        // corners (0,0) (1,0) (1,1) (0,1) in the (u, v) axes of the face are
                        // counter-clockwise seen from +axis (u × v = axis)
                        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                        let mut corner = |du: usize, dv: usize| -> u32 {
                            let mut g = [i, j, k];
                            g[axis] += side;
                            g[u] += du;
                            g[v] += dv;
                            *ids.entry(g).or_insert_with(|| {
                                verts.push(DVec3::new(xs[g[0]], ys[g[1]], zs[g[2]]));
                                verts.len() as u32 - 1
                            })
                        };
                        let q = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)];
                        if side == 1 {
                            faces.push([q[0], q[1], q[2]]);
                            faces.push([q[0], q[2], q[3]]);
                        } else {
                            faces.push([q[0], q[2], q[1]]);
                            faces.push([q[0], q[3], q[2]]);
                        }
                    }
                }
            }
        }
    }
    TriMesh::new(verts, faces)
}

/// `n + 1` evenly spaced coordinates from `a` to `b`.
pub fn even(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|k| a + (b - a) * k as f64 / n as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn l_shape_is_closed_outward_with_the_right_volume() {
        let c = even(0.0, 2.0, 2);
        let m = polycube(&c, &c, &[0.0, 1.0], |i, j, _| !(i == 1 && j == 1));
        let t = cagelab_mesh::topology::analyze(&m);
        assert!(t.closed && t.manifold && t.oriented && t.genus == Some(0), "{t:?}");
        // divergence theorem: volume = Σ (a · (b × c)) / 6 over outward triangles
        let vol: f64 = (0..m.num_faces()).map(|f| { let [a, b, c] = m.tri(f); a.dot(b.cross(c)) / 6.0 }).sum();
        assert!((vol - 3.0).abs() < 1e-12, "volume {vol}");
    }
}
