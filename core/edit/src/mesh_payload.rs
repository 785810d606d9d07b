//! What the worker hands the viewer for drawing a mesh: f32 interleaved position+normal,
//! triangle indices and unique edges. Pure Rust so it is tested natively.

use cagelab_mesh::{topology, TriMesh};

/// Draw buffers for one mesh.
/// * `vertices`: #V×6 f32 (x y z nx ny nz)
/// * `triangles`: #F×3 u32
/// * `edges`: #E×2 u32
pub struct MeshPayload {
    pub vertices: Vec<f32>,
    pub triangles: Vec<u32>,
    pub edges: Vec<u32>,
}

impl MeshPayload {
    pub fn new(mesh: &TriMesh) -> Self {
        MeshPayload {
            vertices: interleave(mesh),
            triangles: mesh.triangles.iter().flatten().copied().collect(),
            edges: topology::unique_edges(mesh).into_iter().flatten().collect(),
        }
    }
}

/// #V×6 f32 position + area-weighted normal.
pub fn interleave(mesh: &TriMesh) -> Vec<f32> {
    let normals = mesh.vertex_normals();
    let mut v = Vec::with_capacity(mesh.num_vertices() * 6);
    for (p, n) in mesh.positions.iter().zip(&normals) {
        v.extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32, n.x as f32, n.y as f32, n.z as f32]);
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use cagelab_mesh::DVec3;

    #[test]
    fn payload_of_a_tetrahedron() {
        let m = TriMesh::new(
            vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
            vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        );
        let p = MeshPayload::new(&m);
        assert_eq!((p.vertices.len(), p.triangles.len(), p.edges.len()), (24, 12, 12));
        // Normal at vertex (1,1,1)/√3 direction for the corner opposite the origin? Check unit length.
        for v in p.vertices.chunks(6) {
            let l = (v[3] * v[3] + v[4] * v[4] + v[5] * v[5]).sqrt();
            assert!((l - 1.0).abs() < 1e-5);
        }
        // The origin's normal points away from the tetrahedron (outward = negative octant).
        assert!(p.vertices[3] < 0.0 && p.vertices[4] < 0.0 && p.vertices[5] < 0.0);
    }
}
