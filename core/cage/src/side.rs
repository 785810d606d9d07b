//! Which side of a closed, self-intersection-free triangle mesh a point is on, from its closest
//! point and angle-weighted pseudo-normals (Bærentzen & Aanæs 2005): outside iff
//! (p − c)·N > 0, with N the normal of the face, edge or vertex the closest point c lies on.
//! O(log F) per point after the closest-point query (which the inflation needs anyway), where
//! the winding number near a coarse cage sums most faces exactly. For a closed 2-manifold that
//! does not intersect itself the answer is exact up to rounding; the inflation uses it only for
//! its own decisions — the final verdict is [`crate::validity::check`]'s.

use cagelab_mesh::query::ClosestPoint;
use cagelab_mesh::{DVec3, TriMesh};
use std::collections::HashMap;

/// Pseudo-normals of a mesh (V: #V×3, F: #F×3).
pub struct Sides {
    face: Vec<DVec3>,
    vertex: Vec<DVec3>,
    edge: HashMap<(u32, u32), DVec3>,
}

impl Sides {
    pub fn new(m: &TriMesh) -> Sides {
        let mut vertex = vec![DVec3::ZERO; m.positions.len()];
        let mut edge: HashMap<(u32, u32), DVec3> = HashMap::new();
        let face: Vec<DVec3> = m
            .triangles
            .iter()
            .map(|f| {
                let [a, b, c] = f.map(|i| m.positions[i as usize]);
                let n = (b - a).cross(c - a).normalize_or_zero();
                for k in 0..3 {
                    let (i, j, l) = (f[k], f[(k + 1) % 3], f[(k + 2) % 3]);
                    let (p, q, r) = (m.positions[i as usize], m.positions[j as usize], m.positions[l as usize]);
                    let angle = (q - p).angle_between(r - p);
                    if angle.is_finite() {
                        vertex[i as usize] += angle * n;
                    }
                    *edge.entry((i.min(j), i.max(j))).or_default() += n;
                }
                n
            })
            .collect();
        Sides { face, vertex, edge }
    }

    /// Whether `p` is outside, given its closest point `cp` on the mesh `m` these normals were
    /// built for. None when undecided (p on the surface, a degenerate face).
    pub fn outside(&self, m: &TriMesh, p: DVec3, cp: &ClosestPoint) -> Option<bool> {
        let f = m.triangles.get(cp.face as usize)?;
        let [a, b, c] = f.map(|i| m.positions[i as usize]);
        let w = barycentric(cp.point, a, b, c)?;
        let tol = 1e-6; // erring toward an edge or vertex is safe, toward the face is not (sharp edges)
        let small: Vec<usize> = (0..3).filter(|&k| w[k] < tol).collect();
        let n = match small.len() {
            0 => self.face[cp.face as usize],
            1 => {
                let (i, j) = (f[(small[0] + 1) % 3], f[(small[0] + 2) % 3]);
                *self.edge.get(&(i.min(j), i.max(j)))?
            }
            _ => {
                let k = (0..3).find(|k| !small.contains(k))?;
                self.vertex[f[k] as usize]
            }
        };
        let s = (p - cp.point).dot(n);
        (s != 0.0 && s.is_finite()).then_some(s > 0.0)
    }
}

/// Barycentric coordinates of q in triangle abc (None when degenerate).
fn barycentric(q: DVec3, a: DVec3, b: DVec3, c: DVec3) -> Option<[f64; 3]> {
    let (v0, v1, v2) = (b - a, c - a, q - a);
    let (d00, d01, d11, d20, d21) = (v0.dot(v0), v0.dot(v1), v1.dot(v1), v2.dot(v0), v2.dot(v1));
    let den = d00 * d11 - d01 * d01;
    if !(den > 0.0) {
        return None;
    }
    let v = (d11 * d20 - d01 * d21) / den;
    let w = (d00 * d21 - d01 * d20) / den;
    Some([1.0 - v - w, v, w])
}
