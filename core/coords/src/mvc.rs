//! Mean Value Coordinates for closed triangle cages (Ju, Schaefer, Warren 2005).
//!
//! For a point x, λ_i(x) ∝ ∫_{S²} Γ_i(hit(ω)) / |hit(ω) − x| dω (the hat function of cage vertex i at
//! the ray's hit point, over the distance), normalised to sum to 1.
//!
//! * [`mvc_reference`] — the paper's robust pseudo-code, scalar f64, one point at a time
//!   (arcsin arc lengths, half-angle cosines, `sqrt(1−c²)` sines). Kept as the benchmark baseline.
//! * [`mvc`] / [`mvc_rows`] — the production version: per-edge quantities shared by the two faces of
//!   each edge, a branch-free Cephes atan, points processed in blocks of [`BLOCK`] lanes so the inner loops
//!   autovectorise (f64x2 simd128 in wasm, AVX natively). The face weights use the equivalent
//!   "mean vector" form w_k = sinθ_k (θ_k + θ_j n_j·n_k + θ_l n_l·n_k) / (2 det[u] d_k), whose only
//!   ill-conditioned factor (det) is common to the face's three weights, so points within 1e-8 of the
//!   cage keep linear precision. Points on/near the cage (a vertex closer than 1e-12·diag, a face
//!   with |det| < 1e-9) are redone by a scalar robust path: on a vertex → that vertex; on a face
//!   (|det| < 1e-13 and inside it) → the face's barycentric weights; in a face's plane outside it → the
//!   face is skipped (its contribution vanishes there).
//!
//! Output: W, #P×#C row-major, each row sums to 1 (partition of unity) and Σ_i W_pi v_i = x_p.

#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::lanes::{self, Lanes, V4};
use crate::layout::Out;
use crate::rows::{check_input, for_blocks, row_major};
use crate::{Cage, CoordsError};
use glam::DVec3;
use std::f64::consts::PI;
use std::ops::Range;

/// The kernel's lanes: four points per block as two f64x2 (more independent work per loop
/// iteration; beast bind, one thread, Chromium 156: 2 lanes 222-236 ms, 4 lanes 222-224, 8 lanes 232-236).
type L = V4;
/// Points per block in the vectorised kernel.
pub const BLOCK: usize = L::N;

/// A vertex closer than this × bbox diagonal to the point gets weight 1.
pub(crate) const ON_VERTEX_REL: f64 = 1e-12;
/// |det[u0,u1,u2]| below this (and the point inside the face): the point is on the face.
pub(crate) const ON_FACE_DET: f64 = 1e-13;
/// |det| below this: the face is (nearly) coplanar with the point; use the careful scalar path.
pub(crate) const NEAR_PLANE_DET: f64 = 1e-9;

/// MVC of `points` (P: #P×3) for a closed cage, all rows. Returns W: #P×#C row-major.
pub fn mvc(cage: &Cage, points: &[DVec3], progress: &mut dyn FnMut(f64)) -> Result<Vec<f64>, CoordsError> {
    mvc_rows(cage, points, 0..points.len(), progress)
}

/// MVC for the rows `rows` of `points` only (so a worker pool can split the work).
/// Returns #rows×#C row-major (row r is point `rows.start + r`). Errors: open / non-manifold cage,
/// range out of bounds.
pub fn mvc_rows(
    cage: &Cage,
    points: &[DVec3],
    rows: Range<usize>,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<f64>, CoordsError> {
    row_major(cage, points.len(), &rows, cage.num_vertices(), |out| mvc_into(cage, points, rows.clone(), out, progress))
}

/// [`mvc_rows`] into `out` (#rows×#C, either layout).
pub(crate) fn mvc_into(cage: &Cage, points: &[DVec3], rows: Range<usize>, out: Out, progress: &mut dyn FnMut(f64)) -> Result<(), CoordsError> {
    check_input(cage, points.len(), &rows)?;
    let pre = Precomputed::new(cage);
    let nc = cage.num_vertices();
    let mut scratch = Scratch::new(&pre);
    for_blocks(rows, nc, BLOCK, out, progress, |first, len, rows_out| {
        let mut xs = [points[first]; BLOCK];
        xs[..len].copy_from_slice(&points[first..first + len]);
        block_kernel(&pre, &xs, len, rows_out, &mut scratch);
    });
    Ok(())
}

/// Per-cage data shared by all points: unique edges and, per face, its edges with orientation signs.
struct Precomputed {
    pos: Vec<DVec3>,
    diag: f64,
    tris: Vec<[u32; 3]>,
    /// Unique edges (a < b).
    edges: Vec<[u32; 2]>,
    /// Per face: corners and, for k = 0..3, the edge opposite corner k with its sign (+1 if stored as
    /// (j → l) with j = corner k+1, l = corner k+2, −1 if reversed).
    faces: Vec<Face>,
}

/// A face for the kernel: corners, the edge opposite each corner, the sign of edge 0 and the sign
/// products of edge pairs.
struct Face {
    v: [u32; 3],
    e: [u32; 3],
    s0: f64,
    s01: f64,
    s12: f64,
    s20: f64,
}

impl Precomputed {
    fn new(cage: &Cage) -> Self {
        let tris = cage.outward_triangles();
        let mut map = std::collections::HashMap::new();
        let mut edges = Vec::new();
        let mut face_edges = Vec::with_capacity(tris.len());
        for t in &tris {
            let mut fe = [(0u32, 1.0); 3];
            for k in 0..3 {
                let (j, l) = (t[(k + 1) % 3], t[(k + 2) % 3]);
                let key = (j.min(l), j.max(l));
                let id = *map.entry(key).or_insert_with(|| {
                    edges.push([key.0, key.1]);
                    (edges.len() - 1) as u32
                });
                fe[k] = (id, if j < l { 1.0 } else { -1.0 });
            }
            face_edges.push(fe);
        }
        let faces = tris
            .iter()
            .zip(&face_edges)
            .map(|(t, fe)| Face {
                v: *t,
                e: [fe[0].0, fe[1].0, fe[2].0],
                s0: fe[0].1,
                s01: fe[0].1 * fe[1].1,
                s12: fe[1].1 * fe[2].1,
                s20: fe[2].1 * fe[0].1,
            })
            .collect();
        Precomputed { pos: cage.positions.clone(), diag: cage.bbox_diagonal(), tris, edges, faces }
    }
}

struct Scratch {
    // Per vertex: unit direction and 1/d (one point per lane).
    ux: Vec<L>,
    uy: Vec<L>,
    uz: Vec<L>,
    inv_d: Vec<L>,
    // Per edge: unit normal of the plane (x, a, b), sin θ and θ.
    nx: Vec<L>,
    ny: Vec<L>,
    nz: Vec<L>,
    sn: Vec<L>,
    th: Vec<L>,
    // Per vertex: accumulated weights.
    w: Vec<L>,
}

impl Scratch {
    fn new(pre: &Precomputed) -> Self {
        let nv = pre.pos.len();
        let ne = pre.edges.len();
        let z = L::splat(0.0);
        Scratch {
            ux: vec![z; nv],
            uy: vec![z; nv],
            uz: vec![z; nv],
            inv_d: vec![z; nv],
            nx: vec![z; ne],
            ny: vec![z; ne],
            nz: vec![z; ne],
            sn: vec![z; ne],
            th: vec![z; ne],
            w: vec![z; nv],
        }
    }
}

/// Computes `len` (≤ BLOCK) rows for the points `xs[..len]` into `out` (len×#C), one point per lane.
fn block_kernel(pre: &Precomputed, xs: &[DVec3; BLOCK], len: usize, out: &mut [f64], s: &mut Scratch) {
    let nv = pre.pos.len();
    let one = L::splat(1.0);
    let half = L::splat(0.5);
    // The smallest vertex distance and |det| per lane, tested once at the end (a NaN from a point
    // on an edge line reaches the weight sum, which is tested too).
    let mut min_d = L::splat(f64::INFINITY);
    let mut min_det = L::splat(f64::INFINITY);
    let px = L::load(&xs.map(|x| x.x));
    let py = L::load(&xs.map(|x| x.y));
    let pz = L::load(&xs.map(|x| x.z));
    for i in 0..nv {
        let v = pre.pos[i];
        let ax = L::splat(v.x) - px;
        let ay = L::splat(v.y) - py;
        let az = L::splat(v.z) - pz;
        let d = (ax * ax + ay * ay + az * az).sqrt();
        min_d = min_d.min(d);
        let inv = one / d;
        s.ux[i] = ax * inv;
        s.uy[i] = ay * inv;
        s.uz[i] = az * inv;
        s.inv_d[i] = inv;
    }
    let atan_k = lanes::AtanK::new();
    for (e, &[a, c]) in pre.edges.iter().enumerate() {
        let (a, c) = (a as usize, c as usize);
        let (ax, ay, az) = (s.ux[a], s.uy[a], s.uz[a]);
        let (cx, cy, cz) = (s.ux[c], s.uy[c], s.uz[c]);
        let qx = ay * cz - az * cy;
        let qy = az * cx - ax * cz;
        let qz = ax * cy - ay * cx;
        let l = (qx * qx + qy * qy + qz * qz).sqrt();
        let dot = ax * cx + ay * cy + az * cz;
        let inv = one / l;
        s.nx[e] = qx * inv;
        s.ny[e] = qy * inv;
        s.nz[e] = qz * inv;
        s.sn[e] = l;
        s.th[e] = lanes::atan2_pos_k(l, dot, &atan_k);
    }
    for w in s.w.iter_mut() {
        *w = L::splat(0.0);
    }
    for f in &pre.faces {
        let (e0, e1, e2) = (f.e[0] as usize, f.e[1] as usize, f.e[2] as usize);
        let (v0, v1, v2) = (f.v[0] as usize, f.v[1] as usize, f.v[2] as usize);
        let (n0x, n0y, n0z) = (s.nx[e0], s.ny[e0], s.nz[e0]);
        let (n1x, n1y, n1z) = (s.nx[e1], s.ny[e1], s.nz[e1]);
        let (n2x, n2y, n2z) = (s.nx[e2], s.ny[e2], s.nz[e2]);
        // Dots of the oriented normals: σ_a σ_b (n_a · n_b), with the sign products precomputed.
        let d01 = (n0x * n1x + n0y * n1y + n0z * n1z) * L::splat(f.s01);
        let d12 = (n1x * n2x + n1y * n2y + n1z * n2z) * L::splat(f.s12);
        let d20 = (n2x * n0x + n2y * n0y + n2z * n0z) * L::splat(f.s20);
        let (t0, t1, t2) = (s.th[e0], s.th[e1], s.th[e2]);
        // det[u0,u1,u2] = σ0 sinθ0 (u0 · n0).
        let det = s.sn[e0] * (s.ux[v0] * n0x + s.uy[v0] * n0y + s.uz[v0] * n0z) * L::splat(f.s0);
        min_det = min_det.min(det.abs());
        let k = half / det;
        let w0 = s.sn[e0] * (t0 + t1 * d01 + t2 * d20) * k * s.inv_d[v0];
        let w1 = s.sn[e1] * (t1 + t2 * d12 + t0 * d01) * k * s.inv_d[v1];
        let w2 = s.sn[e2] * (t2 + t0 * d20 + t1 * d12) * k * s.inv_d[v2];
        s.w[v0] = s.w[v0] + w0;
        s.w[v1] = s.w[v1] + w1;
        s.w[v2] = s.w[v2] + w2;
    }
    let mut sum = L::splat(0.0);
    for w in &s.w {
        sum = sum + *w;
    }
    for b in 0..len {
        let row = &mut out[b * nv..(b + 1) * nv];
        let sum = sum.lane(b);
        if !(min_d.lane(b) >= ON_VERTEX_REL * pre.diag && min_det.lane(b) >= NEAR_PLANE_DET) || !(sum.is_finite() && sum != 0.0) {
            robust_point(pre, xs[b], row);
            continue;
        }
        let inv = 1.0 / sum;
        for (i, r) in row.iter_mut().enumerate() {
            *r = s.w[i].lane(b) * inv;
        }
    }
}

/// One point, scalar, with every special case (on vertex, on face, coplanar face). Writes a row of #C.
fn robust_point(pre: &Precomputed, x: DVec3, row: &mut [f64]) {
    row.fill(0.0);
    let nv = pre.pos.len();
    let mut u = vec![DVec3::ZERO; nv];
    let mut d = vec![0.0; nv];
    // Nearest vertex first, so a point on two nearly coincident vertices picks the nearer.
    let mut best = (f64::INFINITY, 0);
    for i in 0..nv {
        let a = pre.pos[i] - x;
        d[i] = a.length();
        if d[i] < best.0 {
            best = (d[i], i);
        }
        u[i] = a / d[i];
    }
    if best.0 < ON_VERTEX_REL * pre.diag {
        row[best.1] = 1.0;
        return;
    }
    for t in &pre.tris {
        let idx = [t[0] as usize, t[1] as usize, t[2] as usize];
        let mut n = [DVec3::ZERO; 3];
        let mut sn = [0.0; 3];
        let mut th = [0.0; 3];
        for k in 0..3 {
            let (j, l) = (idx[(k + 1) % 3], idx[(k + 2) % 3]);
            let c = u[j].cross(u[l]);
            sn[k] = c.length();
            th[k] = sn[k].atan2(u[j].dot(u[l]));
            n[k] = c / sn[k];
        }
        let det = u[idx[0]].dot(u[idx[1]].cross(u[idx[2]]));
        if det.abs() < NEAR_PLANE_DET {
            // Signed barycentric weights of x's projection on the face's plane.
            let [p0, p1, p2] = idx.map(|i| pre.pos[i]);
            let nrm = (p1 - p0).cross(p2 - p0);
            let b = [
                (p1 - x).cross(p2 - x).dot(nrm),
                (p2 - x).cross(p0 - x).dot(nrm),
                (p0 - x).cross(p1 - x).dot(nrm),
            ];
            let area2 = nrm.length_squared();
            let inside = b.iter().all(|&bk| bk >= -1e-12 * area2);
            if inside && det.abs() < ON_FACE_DET {
                row.fill(0.0);
                for k in 0..3 {
                    row[idx[k]] += b[k] / area2;
                }
                return;
            }
            // x in (or very near) the face's plane, outside it, and not near one of its edges (where the
            // spherical triangle becomes a lune and the face keeps a large weight): no contribution.
            let max_sin_angle = det.abs() / (sn[0] * sn[1]).min(sn[1] * sn[2]).min(sn[2] * sn[0]);
            if !inside && !(max_sin_angle >= NEAR_PLANE_DET) {
                continue;
            }
        }
        let k2 = 0.5 / det;
        for k in 0..3 {
            let (j, l) = ((k + 1) % 3, (k + 2) % 3);
            let num = th[k] + th[j] * n[j].dot(n[k]) + th[l] * n[l].dot(n[k]);
            let w = sn[k] * num * k2 / d[idx[k]];
            if w.is_finite() {
                row[idx[k]] += w;
            }
        }
    }
    let sum: f64 = row.iter().sum();
    if sum.is_finite() && sum != 0.0 {
        for r in row.iter_mut() {
            *r /= sum;
        }
    } else {
        // Cannot happen for a closed cage and a point off it; keep a valid row anyway.
        row.fill(0.0);
        row[best.1] = 1.0;
    }
}

/// Baseline: the paper's pseudo-code (Ju et al. 2005, Fig. 6), scalar f64, one point at a time.
/// Same output as [`mvc`] (#P×#C row-major). Slow; kept to measure the optimised version against.
pub fn mvc_reference(cage: &Cage, points: &[DVec3], progress: &mut dyn FnMut(f64)) -> Result<Vec<f64>, CoordsError> {
    cage.check_closed()?;
    let tris = cage.outward_triangles();
    let pos = &cage.positions;
    let nc = pos.len();
    let eps = 1e-12 * cage.bbox_diagonal();
    let mut out = vec![0.0; points.len() * nc];
    let step = (points.len() / 100).max(1);
    let mut u = vec![DVec3::ZERO; nc];
    let mut d = vec![0.0; nc];
    for (pi, &x) in points.iter().enumerate() {
        let row = &mut out[pi * nc..(pi + 1) * nc];
        reference_point(pos, &tris, x, eps, &mut u, &mut d, row);
        if (pi + 1) % step == 0 {
            progress((pi + 1) as f64 / points.len() as f64);
        }
    }
    progress(1.0);
    Ok(out)
}

fn reference_point(
    pos: &[DVec3],
    tris: &[[u32; 3]],
    x: DVec3,
    eps: f64,
    u: &mut [DVec3],
    d: &mut [f64],
    row: &mut [f64],
) {
    for j in 0..pos.len() {
        d[j] = (pos[j] - x).length();
        if d[j] < eps {
            row[j] = 1.0;
            return;
        }
        u[j] = (pos[j] - x) / d[j];
    }
    let mut total_w = 0.0;
    for t in tris {
        let id = [t[0] as usize, t[1] as usize, t[2] as usize];
        let mut theta = [0.0; 3];
        for i in 0..3 {
            let l = (u[id[(i + 1) % 3]] - u[id[(i + 2) % 3]]).length();
            theta[i] = 2.0 * (l / 2.0).min(1.0).asin();
        }
        let h = (theta[0] + theta[1] + theta[2]) / 2.0;
        if PI - h < 1e-12 {
            // x lies on t: 2D barycentric coordinates.
            row.fill(0.0);
            let mut sw = 0.0;
            for i in 0..3 {
                let w = theta[i].sin() * d[id[(i + 2) % 3]] * d[id[(i + 1) % 3]];
                row[id[i]] = w;
                sw += w;
            }
            for i in 0..3 {
                row[id[i]] /= sw;
            }
            return;
        }
        let sign = u[id[0]].dot(u[id[1]].cross(u[id[2]])).signum();
        let mut c = [0.0; 3];
        let mut s = [0.0; 3];
        let mut skip = false;
        for i in 0..3 {
            let (ip, im) = ((i + 1) % 3, (i + 2) % 3);
            c[i] = 2.0 * h.sin() * (h - theta[i]).sin() / (theta[ip].sin() * theta[im].sin()) - 1.0;
            s[i] = sign * (1.0 - c[i] * c[i]).max(0.0).sqrt();
            if s[i].abs() <= 1e-12 {
                skip = true; // x lies outside t on the same plane: ignore t.
            }
        }
        if skip {
            continue;
        }
        for i in 0..3 {
            let (ip, im) = ((i + 1) % 3, (i + 2) % 3);
            let w = (theta[i] - c[ip] * theta[im] - c[im] * theta[ip]) / (d[id[i]] * theta[ip].sin() * s[im]);
            row[id[i]] += w;
            total_w += w;
        }
    }
    for r in row.iter_mut() {
        *r /= total_w;
    }
}
