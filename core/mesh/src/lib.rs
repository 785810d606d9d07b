//! Triangle meshes for CageLab.
//!
//! * [`TriMesh`] — the plain data type every other crate uses (V: #V×3 positions, F: #F×3 indices).
//! * [`io`] — reading and writing OBJ, OFF, PLY, STL, glTF/GLB; format sniffing.
//! * [`topology`] — closed / manifold / oriented flags, components, genus.
//! * [`query`] — point-to-mesh distance, ray hits, generalized winding number.
//!
//! ```
//! use cagelab_mesh::{TriMesh, io};
//! let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
//! let m: TriMesh = io::read_bytes(obj, "tet.obj").unwrap();
//! assert_eq!((m.num_vertices(), m.num_faces()), (4, 4));
//! ```

pub mod error;
pub mod io;
pub mod minmax;
pub mod query;
pub mod topology;
pub mod union_find;

pub use error::MeshError;
pub use glam::DVec3;

/// An indexed triangle mesh.
///
/// * `positions`: #V×3 vertex positions (f64).
/// * `triangles`: #F×3 vertex indices, counter-clockwise seen from outside for oriented meshes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    pub fn new(positions: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> Self {
        Self { positions, triangles }
    }
    pub fn num_vertices(&self) -> usize {
        self.positions.len()
    }
    pub fn num_faces(&self) -> usize {
        self.triangles.len()
    }

    /// Corner positions of face `f`.
    pub fn tri(&self, f: usize) -> [DVec3; 3] {
        let [a, b, c] = self.triangles[f];
        [self.positions[a as usize], self.positions[b as usize], self.positions[c as usize]]
    }

    /// Axis-aligned bounding box (min, max). For an empty mesh both are zero.
    pub fn bbox(&self) -> (DVec3, DVec3) {
        if self.positions.is_empty() {
            return (DVec3::ZERO, DVec3::ZERO);
        }
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for p in &self.positions {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        (lo, hi)
    }

    /// Length of the bounding-box diagonal.
    pub fn bbox_diagonal(&self) -> f64 {
        let (lo, hi) = self.bbox();
        (hi - lo).length()
    }

    /// Checks what every consumer relies on: at least one face, finite coordinates,
    /// indices in range. Returns the first problem found.
    pub fn validate(&self) -> Result<(), MeshError> {
        if self.positions.is_empty() {
            return Err(MeshError::Empty("no vertices".into()));
        }
        if self.triangles.is_empty() {
            return Err(MeshError::Empty("no faces".into()));
        }
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::NonFinite { vertex: i });
        }
        let n = self.positions.len() as u64;
        for (f, t) in self.triangles.iter().enumerate() {
            for &i in t {
                if i as u64 >= n {
                    return Err(MeshError::IndexOutOfRange { face: f, index: i as u64, vertices: n as usize });
                }
            }
        }
        Ok(())
    }

    /// Signed volume (positive when faces are oriented outward on a closed mesh).
    pub fn signed_volume(&self) -> f64 {
        (0..self.num_faces())
            .map(|f| {
                let [a, b, c] = self.tri(f);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// Per-vertex area-weighted normals (#V×3, unit length, zero for isolated vertices).
    pub fn vertex_normals(&self) -> Vec<DVec3> {
        let mut n = vec![DVec3::ZERO; self.positions.len()];
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.positions[i as usize]);
            let fnrm = (b - a).cross(c - a);
            for &i in t {
                n[i as usize] += fnrm;
            }
        }
        n.iter().map(|v| v.normalize_or_zero()).collect()
    }
}
