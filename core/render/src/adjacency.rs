//! Vertex → face adjacency in CSR form, for recomputing normals on the GPU without float atomics
//! (each vertex sums its own faces).

/// For `nv` vertices and `triangles` (#F×3 flat): `offsets` (#V+1) and `faces` (3·#F) such that the
/// faces around vertex v are `faces[offsets[v]..offsets[v+1]]`, in increasing face order. Indices
/// ≥ nv are ignored.
pub fn vertex_faces(nv: usize, triangles: &[u32]) -> (Vec<u32>, Vec<u32>) {
    let mut offsets = vec![0u32; nv + 1];
    for &i in triangles {
        if (i as usize) < nv {
            offsets[i as usize + 1] += 1;
        }
    }
    for v in 0..nv {
        offsets[v + 1] += offsets[v];
    }
    let mut fill = offsets.clone();
    let mut faces = vec![0u32; offsets[nv] as usize];
    for (f, t) in triangles.chunks_exact(3).enumerate() {
        for &i in t {
            if (i as usize) < nv {
                faces[fill[i as usize] as usize] = f as u32;
                fill[i as usize] += 1;
            }
        }
    }
    (offsets, faces)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_corner_is_listed_once_under_its_vertex() {
        // Two triangles sharing the edge 1–2, plus an isolated vertex 4.
        let tris = [0, 1, 2, 2, 1, 3];
        let (off, faces) = vertex_faces(5, &tris);
        assert_eq!(off, vec![0, 1, 3, 5, 6, 6]);
        let around = |v: usize| faces[off[v] as usize..off[v + 1] as usize].to_vec();
        assert_eq!(around(0), vec![0]);
        assert_eq!(around(1), vec![0, 1]);
        assert_eq!(around(2), vec![0, 1]);
        assert_eq!(around(3), vec![1]);
        assert!(around(4).is_empty());
        // Each listed face really contains the vertex.
        for v in 0..5 {
            for f in around(v) {
                assert!(tris[3 * f as usize..3 * f as usize + 3].contains(&(v as u32)));
            }
        }
    }
}
