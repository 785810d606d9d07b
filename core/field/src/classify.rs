//! Inside/outside of grid nodes and exact skin crossings of grid edges, by scanlines.
//!
//! For each axis a, every grid line parallel to a is intersected with every triangle whose
//! projection covers it (2D edge functions with a symbolic perturbation of the line, computed
//! per undirected mesh edge in a canonical vertex order, so a line through a shared edge or
//! vertex is counted exactly once on a watertight mesh). A crossing carries the sign of the face
//! normal's a-component, so the signed count along a ray is the ray's winding number.
//! Each node gets 6 votes (±x, ±y, ±z rays); unanimous-ish votes (≥ 4 of 6) decide, a tie
//! (3/3, which happens on open meshes near holes) is settled by the generalized winding number.

use crate::grid::Grid;
use cagelab_mesh::minmax::{max, min};
use cagelab_mesh::{query::MeshQuery, TriMesh};

/// Crossings of every grid line parallel to one axis, in CSR layout by line.
pub struct Scan {
    pub axis: usize,
    /// Line id = jb + nb·jc, with (b, c) = the two other axes in cyclic order.
    pub start: Vec<u32>,
    /// (coordinate along the axis, sign of normal component), sorted by coordinate per line.
    pub hits: Vec<(f64, i8)>,
}

/// Sign of the edge function of (p, q) at x after perturbing x by (ε, ε²): never 0.
#[inline]
fn edge_sign(p: (f64, f64), q: (f64, f64), x: (f64, f64)) -> (f64, i8) {
    let e = (q.0 - p.0) * (x.1 - p.1) - (q.1 - p.1) * (x.0 - p.0);
    let s = if e > 0.0 {
        1
    } else if e < 0.0 {
        -1
    } else if q.1 != p.1 {
        if p.1 > q.1 {
            1
        } else {
            -1
        }
    } else if q.0 > p.0 {
        1
    } else {
        -1
    };
    (e, s)
}

/// Scan all lines parallel to `axis`. Degenerate faces (repeated index) are skipped.
pub fn scan(mesh: &TriMesh, grid: &Grid, axis: usize) -> Scan {
    let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
    let (nb, nc) = (grid.n[b], grid.n[c]);
    let h = grid.h;
    let nlines = nb * nc;
    let mut count = vec![0u32; nlines + 1];
    let mut tmp: Vec<(u32, f64, i8)> = Vec::new();
    for t in &mesh.triangles {
        let [i0, i1, i2] = *t;
        if i0 == i1 || i1 == i2 || i0 == i2 {
            continue;
        }
        let v = [i0, i1, i2].map(|i| mesh.positions[i as usize]);
        let pb = v.map(|p| (p[b] - grid.lo[b]) / h);
        let pc = v.map(|p| (p[c] - grid.lo[c]) / h);
        // minmax: f64::min / max call libm in wasm (see cagelab_mesh::minmax).
        let bmin = max(pb.iter().cloned().fold(f64::INFINITY, min).ceil(), 0.0);
        let bmax = min(pb.iter().cloned().fold(f64::NEG_INFINITY, max).floor(), (nb - 1) as f64);
        let cmin = max(pc.iter().cloned().fold(f64::INFINITY, min).ceil(), 0.0);
        let cmax = min(pc.iter().cloned().fold(f64::NEG_INFINITY, max).floor(), (nc - 1) as f64);
        if !(bmin <= bmax && cmin <= cmax) {
            continue;
        }
        let ids = [i0, i1, i2];
        // 2D points in grid units; edges k = (k, k+1), evaluated in canonical (lower id first) order.
        let p2 = [0, 1, 2].map(|k| (pb[k], pc[k]));
        for jc in cmin as usize..=cmax as usize {
            for jb in bmin as usize..=bmax as usize {
                let x = (jb as f64, jc as f64);
                let mut s = [0i8; 3];
                let mut w = [0f64; 3];
                for k in 0..3 {
                    let (u, v2) = (k, (k + 1) % 3);
                    let (e, sg) = if ids[u] < ids[v2] {
                        edge_sign(p2[u], p2[v2], x)
                    } else {
                        let (e, sg) = edge_sign(p2[v2], p2[u], x);
                        (-e, -sg)
                    };
                    s[k] = sg;
                    w[k] = e;
                }
                if s[0] != s[1] || s[1] != s[2] {
                    continue;
                }
                // Barycentric weight of vertex k is the edge function of the opposite edge.
                let (l0, l1, l2) = (w[1], w[2], w[0]);
                let sum = l0 + l1 + l2;
                let amin = v.iter().map(|p| p[axis]).fold(f64::INFINITY, f64::min);
                let amax = v.iter().map(|p| p[axis]).fold(f64::NEG_INFINITY, f64::max);
                let ta = if sum != 0.0 {
                    ((l0 * v[0][axis] + l1 * v[1][axis] + l2 * v[2][axis]) / sum).clamp(amin, amax)
                } else {
                    (amin + amax) * 0.5
                };
                let line = (jb + nb * jc) as u32;
                count[line as usize] += 1;
                tmp.push((line, ta, s[0]));
            }
        }
    }
    // CSR
    let mut start = vec![0u32; nlines + 1];
    for l in 0..nlines {
        start[l + 1] = start[l] + count[l];
    }
    let mut fill = start.clone();
    let mut hits = vec![(0.0, 0i8); tmp.len()];
    for (line, t, s) in tmp {
        let k = &mut fill[line as usize];
        hits[*k as usize] = (t, s);
        *k += 1;
    }
    for l in 0..nlines {
        hits[start[l] as usize..start[l + 1] as usize].sort_by(|x, y| x.0.total_cmp(&y.0));
    }
    Scan { axis, start, hits }
}

impl Scan {
    /// Node id of position `i` along line `line`.
    #[inline]
    pub fn node(&self, grid: &Grid, line: usize, i: usize) -> usize {
        let (b, c) = ((self.axis + 1) % 3, (self.axis + 2) % 3);
        let (jb, jc) = (line % grid.n[b], line / grid.n[b]);
        let mut ijk = [0usize; 3];
        ijk[self.axis] = i;
        ijk[b] = jb;
        ijk[c] = jc;
        grid.id(ijk[0], ijk[1], ijk[2])
    }
    pub fn lines(&self) -> usize {
        self.start.len() - 1
    }
    pub fn line_hits(&self, line: usize) -> &[(f64, i8)] {
        &self.hits[self.start[line] as usize..self.start[line + 1] as usize]
    }
}

/// Add this axis' two ray votes (nonzero winding along +a and −a) to `votes` (one u8 per node).
pub fn add_votes(scan: &Scan, grid: &Grid, votes: &mut [u8]) {
    let a = scan.axis;
    let n = grid.n[a];
    for line in 0..scan.lines() {
        let hits = scan.line_hits(line);
        if hits.is_empty() {
            continue;
        }
        let total: i32 = hits.iter().map(|h| h.1 as i32).sum();
        let mut before = 0i32; // signed sum of crossings with t < x_i
        let mut k = 0;
        for i in 0..n {
            let x = grid.lo[a] + i as f64 * grid.h;
            while k < hits.len() && hits[k].0 < x {
                before += hits[k].1 as i32;
                k += 1;
            }
            let mut on = 0i32; // crossings exactly at x are split evenly: ignore them
            let mut kk = k;
            while kk < hits.len() && hits[kk].0 == x {
                on += hits[kk].1 as i32;
                kk += 1;
            }
            let w_plus = total - before - on;
            let w_minus = -before;
            let id = scan.node(grid, line, i);
            votes[id] += (w_plus != 0) as u8 + (w_minus != 0) as u8;
        }
    }
}

/// Inside flag per node from the 6 votes; 3/3 ties go to the generalized winding number.
/// Returns the flags and the number of ties.
pub fn resolve_votes(votes: &[u8], grid: &Grid, query: &MeshQuery) -> (Vec<bool>, usize) {
    let mut ties = 0;
    let inside = votes
        .iter()
        .enumerate()
        .map(|(id, &v)| match v {
            0..=2 => false,
            4..=6 => true,
            _ => {
                ties += 1;
                query.winding_number(grid.pos(grid.ijk(id))).abs() > 0.5
            }
        })
        .collect();
    (inside, ties)
}

/// A grid edge leaving a domain node that meets a Dirichlet boundary before its other end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cut {
    /// node id · 6 + direction.
    pub key: u64,
    /// Distance to the boundary along the edge, in cells (0, 1].
    pub theta: f32,
    /// Boundary value: 1 = skin, 0 = skeleton tube.
    pub value: u8,
}

/// Node flags.
pub const INSIDE: u8 = 1;
pub const TUBE: u8 = 2;
/// The node ends a grid edge crossed by the skin.
pub const SKIN_NEAR: u8 = 4;

/// Skin cuts of the edges along this scan's axis, for edges with an inside end. Marks SKIN_NEAR.
pub fn skin_cuts(scan: &Scan, grid: &Grid, flags: &mut [u8], out: &mut Vec<Cut>) {
    let a = scan.axis;
    let n = grid.n[a];
    let h = grid.h;
    for line in 0..scan.lines() {
        let hits = scan.line_hits(line);
        if hits.is_empty() {
            continue;
        }
        let mut k = 0;
        for i in 0..n - 1 {
            let x0 = grid.lo[a] + i as f64 * h;
            let x1 = x0 + h;
            while k < hits.len() && hits[k].0 <= x0 {
                k += 1;
            }
            let mut kk = k;
            while kk < hits.len() && hits[kk].0 <= x1 {
                kk += 1;
            }
            if kk == k {
                continue;
            }
            let (tf, tl) = (hits[k].0, hits[kk - 1].0);
            let (n0, n1) = (scan.node(grid, line, i), scan.node(grid, line, i + 1));
            flags[n0] |= SKIN_NEAR;
            flags[n1] |= SKIN_NEAR;
            if flags[n0] & INSIDE != 0 {
                let th = ((tf - x0) / h).clamp(0.0, 1.0) as f32;
                out.push(Cut { key: n0 as u64 * 6 + 2 * a as u64 + 1, theta: th, value: 1 });
            }
            if flags[n1] & INSIDE != 0 {
                let th = ((x1 - tl) / h).clamp(0.0, 1.0) as f32;
                out.push(Cut { key: n1 as u64 * 6 + 2 * a as u64, theta: th, value: 1 });
            }
        }
    }
}

/// Classify every node of `grid` against the closed mesh: flags (INSIDE, SKIN_NEAR) and the grid edges
/// the skin cuts, unsorted. The scans and votes are dropped before returning (they are the big part).
pub fn classify_grid(mesh: &TriMesh, query: &MeshQuery, grid: &Grid) -> (Vec<u8>, Vec<Cut>) {
    let scans: Vec<Scan> = (0..3).map(|a| scan(mesh, grid, a)).collect();
    let mut votes = vec![0u8; grid.len()];
    for s in &scans {
        add_votes(s, grid, &mut votes);
    }
    let (inside, _ties) = resolve_votes(&votes, grid, query);
    drop(votes);
    let mut flags: Vec<u8> = inside.iter().map(|&b| if b { INSIDE } else { 0 }).collect();
    drop(inside);
    let mut cuts: Vec<Cut> = Vec::new();
    for s in &scans {
        skin_cuts(s, grid, &mut flags, &mut cuts);
    }
    (flags, cuts)
}

/// Cuts by node and direction (`key`), the one nearest the node first, then one per key.
pub fn sort_cuts(cuts: &mut Vec<Cut>) {
    cuts.sort_by(|a, b| a.key.cmp(&b.key).then(a.theta.total_cmp(&b.theta)));
    cuts.dedup_by_key(|c| c.key);
}
