//! Subdivided icosahedron on the unit sphere, and the midpoint subdivision it is built with.

use cagelab_mesh::TriMesh;
use glam::DVec3;
use std::collections::HashMap;

/// Icosahedron subdivided `level` times (each triangle into 4), vertices projected on the unit
/// sphere. Returns V: #V×3 (10·4^level + 2 vertices), F: #F×3 (20·4^level faces), outward CCW.
///
/// ```
/// let m = cagelab_testkit::icosphere(1);
/// assert_eq!((m.num_vertices(), m.num_faces()), (42, 80));
/// ```
pub fn icosphere(level: u32) -> TriMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let v: Vec<DVec3> = [
        (-1., t, 0.), (1., t, 0.), (-1., -t, 0.), (1., -t, 0.),
        (0., -1., t), (0., 1., t), (0., -1., -t), (0., 1., -t),
        (t, 0., -1.), (t, 0., 1.), (-t, 0., -1.), (-t, 0., 1.),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let f: Vec<[u32; 3]> = vec![
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2],
        [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5],
        [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ];
    let mut m = TriMesh::new(v, f);
    for _ in 0..level {
        m = subdivide(&m);
        for p in &mut m.positions {
            *p = p.normalize();
        }
    }
    m
}

/// Midpoint (1→4) subdivision: the same surface with 4× the faces. V: #V×3, F: #F×3 in; the
/// new vertices are the edge midpoints (one per edge), appended after the old ones.
pub fn subdivide(m: &TriMesh) -> TriMesh {
    let mut v = m.positions.clone();
    let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
    let mut f = Vec::with_capacity(m.triangles.len() * 4);
    let mut e = |a: u32, b: u32, v: &mut Vec<DVec3>| -> u32 {
        *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
            v.push((v[a as usize] + v[b as usize]) * 0.5);
            (v.len() - 1) as u32
        })
    };
    for &[a, b, c] in &m.triangles {
        let (ab, bc, ca) = (e(a, b, &mut v), e(b, c, &mut v), e(c, a, &mut v));
        f.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
    }
    TriMesh::new(v, f)
}

#[cfg(test)]
mod tests {
    #[test]
    fn closed_outward_genus_zero() {
        let m = super::icosphere(2);
        let t = cagelab_mesh::topology::analyze(&m);
        assert!(t.closed && t.manifold && t.oriented && t.genus == Some(0), "{t:?}");
        // outward: the signed volume is positive and below the unit ball's
        let vol: f64 = (0..m.num_faces()).map(|f| { let [a, b, c] = m.tri(f); a.dot(b.cross(c)) / 6.0 }).sum();
        assert!(vol > 0.9 * 4.0 / 3.0 * std::f64::consts::PI && vol < 4.0 / 3.0 * std::f64::consts::PI, "volume {vol}");
    }
}
