//! Solid voxelisation by ray crossings along the three axes with a majority vote
//! (Nooruddin & Turk 2003). Along each axis, every grid row is a ray; the signed crossings
//! with the triangles give the winding number of each voxel centre on that row (exact for
//! closed oriented meshes). A voxel is inside when at least 2 of the 3 axes say so, which
//! tolerates small holes and occasional degenerate ray hits. Cost O(F + crossings + voxels),
//! independent of how fast point queries are.

use cagelab_mesh::TriMesh;
use glam::DVec3;

/// A regular grid of voxels with cell centres at `origin + (i + 0.5)·h`.
#[derive(Clone, Debug)]
pub struct Grid {
    pub dims: [usize; 3],
    pub origin: DVec3,
    pub h: f64,
}

impl Grid {
    /// A grid over the mesh bbox: `res` cells along the longest side, `pad` empty cells around.
    pub fn around(mesh: &TriMesh, res: usize, pad: usize) -> Grid {
        let (lo, hi) = mesh.bbox();
        let ext = hi - lo;
        let h = ext.max_element().max(1e-300) / res as f64;
        // An irrational sub-cell shift keeps ray rows off mesh vertices/edges of axis-aligned models.
        let jitter = DVec3::new(0.137_035_999, 0.271_828_182, 0.314_159_265) * h;
        let origin = lo - DVec3::splat(pad as f64 * h) - jitter;
        let dims = [0, 1, 2].map(|a| ((ext[a] / h).ceil() as usize) + 2 * pad + 1);
        Grid { dims, origin, h }
    }
    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }
    pub fn coords(&self, idx: usize) -> [usize; 3] {
        let i = idx % self.dims[0];
        let r = idx / self.dims[0];
        [i, r % self.dims[1], r / self.dims[1]]
    }
    pub fn center(&self, idx: usize) -> DVec3 {
        let [i, j, k] = self.coords(idx);
        self.origin + (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * self.h
    }
    /// Continuous grid coordinates of a point (cell centres at integers).
    pub fn to_grid(&self, p: DVec3) -> DVec3 {
        (p - self.origin) / self.h - 0.5
    }
}

/// Inside flags (#cells, 1 = inside) by 3-axis ray-crossing vote, and the gaps: pairs of
/// neighbouring cells along a grid row, both inside, whose row leaves the solid between their
/// centres — two parts closer together than a voxel, which touch in the voxel set. (An inner
/// surface of overlapping shells, where the winding number goes 1 → 2 → 1, is not a gap.)
pub fn voxelize_with_gaps(mesh: &TriMesh, g: &Grid) -> (Vec<u8>, Vec<[u32; 2]>) {
    voxelize_faces(mesh, None, g)
}

/// [`voxelize_with_gaps`] reading only the triangles `faces` (None: all): a small grid on a
/// large mesh (auto::refine) passes the ones that can cross its rows, those whose bounding box
/// overlaps the grid's in at least two of the three coordinates.
pub fn voxelize_faces(mesh: &TriMesh, faces: Option<&[u32]>, g: &Grid) -> (Vec<u8>, Vec<[u32; 2]>) {
    let mut votes = vec![0u8; g.len()];
    let mut gaps = Vec::new();
    for a in 0..3 {
        vote_axis(mesh, faces, g, a, &mut votes, &mut gaps);
    }
    let inside: Vec<u8> = votes.iter().map(|&v| (v >= 2) as u8).collect();
    gaps.retain(|p: &[u32; 2]| inside[p[0] as usize] != 0 && inside[p[1] as usize] != 0);
    (inside, gaps)
}

/// Votes of the rows along axis `a`; `gaps` gets the neighbouring cell pairs along those rows
/// that are inside at both centres and outside somewhere between them.
fn vote_axis(mesh: &TriMesh, faces: Option<&[u32]>, g: &Grid, a: usize, votes: &mut [u8], gaps: &mut Vec<[u32; 2]>) {
    // (a, b, c) cyclic so the 2D cross product in (b, c) is the normal's a-component.
    let (b, c) = ((a + 1) % 3, (a + 2) % 3);
    let (nb, nc, na) = (g.dims[b], g.dims[c], g.dims[a]);
    let o = g.origin;
    let h = g.h;
    let mut hits: Vec<(u32, f64, i8)> = Vec::new();
    let n = faces.map_or(mesh.num_faces(), |f| f.len());
    for i in 0..n {
        let t = mesh.tri(faces.map_or(i, |f| f[i] as usize));
        let p = t.map(|v| ((v[b] - o[b]) / h - 0.5, (v[c] - o[c]) / h - 0.5, v[a]));
        let area = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0);
        if area == 0.0 || !area.is_finite() {
            continue;
        }
        let sign: i8 = if area > 0.0 { 1 } else { -1 };
        let minb = p.iter().map(|q| q.0).fold(f64::INFINITY, f64::min).ceil().max(0.0) as usize;
        let maxb = p.iter().map(|q| q.0).fold(f64::NEG_INFINITY, f64::max).floor().min(nb as f64 - 1.0);
        let minc = p.iter().map(|q| q.1).fold(f64::INFINITY, f64::min).ceil().max(0.0) as usize;
        let maxc = p.iter().map(|q| q.1).fold(f64::NEG_INFINITY, f64::max).floor().min(nc as f64 - 1.0);
        if maxb < 0.0 || maxc < 0.0 {
            continue;
        }
        for kc in minc..=maxc as usize {
            for jb in minb..=maxb as usize {
                let (x, y) = (jb as f64, kc as f64);
                // barycentric weights via edge functions, normalised by the signed area
                let w0 = ((p[1].0 - x) * (p[2].1 - y) - (p[1].1 - y) * (p[2].0 - x)) / area;
                let w1 = ((p[2].0 - x) * (p[0].1 - y) - (p[2].1 - y) * (p[0].0 - x)) / area;
                let w2 = 1.0 - w0 - w1;
                if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                    continue;
                }
                let xa = w0 * p[0].2 + w1 * p[1].2 + w2 * p[2].2;
                hits.push(((jb + nb * kc) as u32, xa, sign));
            }
        }
    }
    hits.sort_unstable_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
    let stride = |i: usize, row: usize| -> usize {
        let (jb, kc) = (row % nb, row / nb);
        let mut ijk = [0usize; 3];
        ijk[a] = i;
        ijk[b] = jb;
        ijk[c] = kc;
        g.index(ijk[0], ijk[1], ijk[2])
    };
    let mut s = 0;
    while s < hits.len() {
        let row = hits[s].0;
        let mut e = s;
        while e < hits.len() && hits[e].0 == row {
            e += 1;
        }
        // walk the row: winding = −(sum of signs of crossings before the cell centre)
        let mut w: i32 = 0;
        let mut k = s;
        for i in 0..na {
            let x = o[a] + (i as f64 + 0.5) * h;
            let (w_prev, mut w_min) = (w, w);
            while k < e && hits[k].1 < x {
                w -= hits[k].2 as i32;
                w_min = w_min.min(w);
                k += 1;
            }
            if i > 0 && w_prev > 0 && w > 0 && w_min <= 0 {
                gaps.push([stride(i - 1, row as usize) as u32, stride(i, row as usize) as u32]);
            }
            if w > 0 {
                votes[stride(i, row as usize)] += 1;
            }
        }
        s = e;
    }
}
