//! Topology facts of a triangle mesh: boundary, manifoldness, orientation, components, genus.
//!
//! Definitions (the same as in `shared/data/SOURCES.md`):
//! * closed — no boundary edge (an edge with one face) and no edge with more than two faces;
//! * edge-manifold — every edge has at most two faces; vertex-manifold — every vertex's faces form one fan;
//! * oriented — no directed edge is used twice (neighbouring faces agree on orientation);
//! * genus — (2·components − χ)/2 with χ = V − E + F, meaningful for closed manifold meshes.

use crate::union_find::UnionFind;
use crate::TriMesh;

/// Summary of a mesh's topology.
#[derive(Clone, Debug, PartialEq)]
pub struct Topology {
    pub vertices: usize,
    pub faces: usize,
    pub edges: usize,
    /// Edges with exactly one incident face.
    pub boundary_edges: usize,
    /// Edges with three or more incident faces.
    pub nonmanifold_edges: usize,
    /// Vertices whose incident faces form more than one fan.
    pub nonmanifold_vertices: usize,
    /// Directed edges used by more than one face.
    pub misoriented_edges: usize,
    /// Faces with a repeated vertex index or zero area.
    pub degenerate_faces: usize,
    /// Vertices referenced by no face.
    pub unreferenced_vertices: usize,
    /// Connected components (of faces, through shared vertices).
    pub components: usize,
    pub closed: bool,
    pub manifold: bool,
    pub oriented: bool,
    /// Genus, when the mesh is closed and manifold.
    pub genus: Option<i64>,
}

impl Topology {
    /// Human-readable warnings for things later steps care about (empty when all is well).
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if self.boundary_edges > 0 {
            w.push(format!("open mesh: {} boundary edges", self.boundary_edges));
        }
        if self.nonmanifold_edges > 0 || self.nonmanifold_vertices > 0 {
            w.push(format!(
                "non-manifold: {} edges, {} vertices",
                self.nonmanifold_edges, self.nonmanifold_vertices
            ));
        }
        if self.misoriented_edges > 0 {
            w.push(format!("inconsistent orientation at {} edges", self.misoriented_edges));
        }
        if self.degenerate_faces > 0 {
            w.push(format!("{} degenerate faces", self.degenerate_faces));
        }
        w
    }
}

/// Compute the [`Topology`] of `mesh` in O(F) expected time.
pub fn analyze(mesh: &TriMesh) -> Topology {
    let nv = mesh.num_vertices();
    let nf = mesh.num_faces();
    // Directed half-edges as sortable keys: (min << 32 | max) << 1 | (direction a > b).
    // Sorting beats hashing here by a wide margin on large meshes.
    let mut keys: Vec<u64> = Vec::with_capacity(nf * 3);
    let mut degenerate = 0;
    let mut referenced = vec![false; nv];
    let mut dsu = UnionFind::new(nv);
    for (f, t) in mesh.triangles.iter().enumerate() {
        let [a, b, c] = *t;
        if a == b || b == c || a == c {
            degenerate += 1;
        } else {
            let [p, q, r] = mesh.tri(f);
            if (q - p).cross(r - p).length_squared() == 0.0 {
                degenerate += 1;
            }
        }
        for &v in t {
            referenced[v as usize] = true;
        }
        dsu.union(a as usize, b as usize);
        dsu.union(b as usize, c as usize);
        for (u, v) in [(a, b), (b, c), (c, a)] {
            if u != v {
                keys.push(((u.min(v) as u64) << 33) | ((u.max(v) as u64) << 1) | (u > v) as u64);
            }
        }
    }
    keys.sort_unstable();
    let mut boundary = 0;
    let mut nonmanifold = 0;
    let mut misoriented = 0;
    let mut n_edges = 0;
    let mut i = 0;
    while i < keys.len() {
        let edge = keys[i] >> 1;
        let mut j = i;
        let (mut fw, mut bw) = (0u32, 0u32);
        while j < keys.len() && keys[j] >> 1 == edge {
            if keys[j] & 1 == 0 {
                fw += 1;
            } else {
                bw += 1;
            }
            j += 1;
        }
        n_edges += 1;
        match j - i {
            1 => boundary += 1,
            2 => {}
            _ => nonmanifold += 1,
        }
        if fw > 1 || bw > 1 {
            misoriented += 1;
        }
        i = j;
    }
    let nonmanifold_vertices = count_nonmanifold_vertices(mesh);
    let unreferenced = referenced.iter().filter(|r| !**r).count();
    let mut roots = std::collections::HashSet::new();
    for (v, &r) in referenced.iter().enumerate() {
        if r {
            roots.insert(dsu.find(v));
        }
    }
    let components = roots.len();
    let closed = boundary == 0 && nonmanifold == 0 && nf > 0;
    let manifold = nonmanifold == 0 && nonmanifold_vertices == 0;
    let oriented = misoriented == 0;
    let genus = if closed && manifold {
        let chi = (nv - unreferenced) as i64 - n_edges as i64 + nf as i64;
        Some((2 * components as i64 - chi) / 2)
    } else {
        None
    };
    Topology {
        vertices: nv,
        faces: nf,
        edges: n_edges,
        boundary_edges: boundary,
        nonmanifold_edges: nonmanifold,
        nonmanifold_vertices,
        misoriented_edges: misoriented,
        degenerate_faces: degenerate,
        unreferenced_vertices: unreferenced,
        components,
        closed,
        manifold,
        oriented,
        genus,
    }
}

/// Unique undirected edges of the mesh (#E×2, each as (min, max), sorted), e.g. for wireframes.
pub fn unique_edges(mesh: &TriMesh) -> Vec<[u32; 2]> {
    let mut e: Vec<[u32; 2]> = Vec::with_capacity(mesh.num_faces() * 3);
    for t in &mesh.triangles {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            if a != b {
                e.push([a.min(b), a.max(b)]);
            }
        }
    }
    e.sort_unstable();
    e.dedup();
    e
}

/// A vertex is non-manifold when its incident faces, linked through shared edges at the vertex,
/// form more than one fan.
fn count_nonmanifold_vertices(mesh: &TriMesh) -> usize {
    let nv = mesh.num_vertices();
    // CSR of vertex -> incident faces.
    // A face is listed once per distinct corner ([v, v, a] is one face at v, not two).
    let corners = |t: &[u32; 3]| {
        let [a, b, c] = *t;
        [Some(a), (b != a).then_some(b), (c != a && c != b).then_some(c)].into_iter().flatten()
    };
    let mut start = vec![0usize; nv + 1];
    for t in &mesh.triangles {
        for v in corners(t) {
            start[v as usize + 1] += 1;
        }
    }
    for i in 0..nv {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut inc = vec![0u32; start[nv]];
    for (f, t) in mesh.triangles.iter().enumerate() {
        for v in corners(t) {
            inc[fill[v as usize]] = f as u32;
            fill[v as usize] += 1;
        }
    }
    // Faces around v are in one fan when linked through shared edges at v, i.e. through another
    // shared vertex. Each face is linked to the last earlier face of the fan seen at each of its
    // other vertices (`seen[a]` = (v, local face index)), so the work is O(fan size), not its square.
    let mut seen = vec![(u32::MAX, 0u32); nv];
    let mut bad = 0;
    let mut local = UnionFind::new(0);
    for v in 0..nv {
        let faces = &inc[start[v]..start[v + 1]];
        if faces.len() <= 1 {
            continue;
        }
        local.reset(faces.len());
        let mut fans = faces.len();
        for (i, &f) in faces.iter().enumerate() {
            for &a in &mesh.triangles[f as usize] {
                if a as usize == v {
                    continue;
                }
                let s = &mut seen[a as usize];
                if s.0 == v as u32 {
                    fans -= local.union(i, s.1 as usize) as usize;
                } else {
                    *s = (v as u32, i as u32);
                }
            }
        }
        if fans > 1 {
            bad += 1;
        }
    }
    bad
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DVec3;

    fn tet() -> TriMesh {
        TriMesh::new(
            vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
            vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        )
    }

    #[test]
    fn tetrahedron_is_closed_genus_zero() {
        let t = analyze(&tet());
        assert!(t.closed && t.manifold && t.oriented);
        assert_eq!((t.edges, t.components, t.genus), (6, 1, Some(0)));
        assert_eq!(unique_edges(&tet()).len(), 6);
    }

    #[test]
    fn removing_a_face_opens_the_mesh() {
        let mut m = tet();
        m.triangles.pop();
        let t = analyze(&m);
        assert!(!t.closed);
        assert_eq!(t.boundary_edges, 3);
        assert_eq!(t.genus, None);
    }

    #[test]
    fn flipped_face_is_misoriented() {
        let mut m = tet();
        m.triangles[3] = [1, 3, 2];
        assert!(!analyze(&m).oriented);
    }

    #[test]
    fn two_tets_sharing_a_vertex_are_nonmanifold_at_it() {
        let mut m = tet();
        let off = DVec3::new(-1.0, -1.0, -1.0);
        m.positions.extend([off, DVec3::new(-1.0, 0.0, -1.0), DVec3::new(0.0, -1.0, -1.0)]);
        // second tet uses vertex 0 plus 4,5,6
        m.triangles.extend([[0, 5, 4], [0, 4, 6], [0, 6, 5], [4, 5, 6]]);
        let t = analyze(&m);
        assert_eq!(t.nonmanifold_vertices, 1);
        assert_eq!(t.components, 1);
        assert!(!t.manifold);
    }
}
