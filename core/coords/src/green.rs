//! Green Coordinates for closed triangle cages (Lipman, Levin, Cohen-Or 2008).
//!
//! For η inside the cage, with G(ξ,η) = −1/(4π|ξ−η|) and outward unit normals n_j:
//! φ_i(η) = ∫_{N(v_i)} Γ_i(ξ) ∂G/∂n(ξ,η) dξ (per cage vertex), ψ_j(η) = −∫_{t_j} G(ξ,η) dξ (per face),
//! and η = Σ φ_i v_i + Σ ψ_j n_j (Green's third identity applied to the linear functions).
//!
//! * [`green_reference`] / [`green_point_reference`] — the paper's Algorithm 1 (six GCTriInt per face),
//!   scalar, one point at a time. Kept as the benchmark baseline and the test reference.
//! * [`green`] / [`green_rows`] — the production version, two points per [`V`] (SSE2 natively, simd128
//!   in wasm). Per face t with a_k = v_k − η, r_k = |a_k|, height h = n·a_0, in-plane outward edge
//!   normals m_l and edge distances d_l = m_l·a_l, the same integrals in closed form (Urago's
//!   potentials of a triangle):
//!   - solid angle Ω = 2 atan2(2A h, r0 r1 r2 + (a0·a1) r2 + (a1·a2) r0 + (a2·a0) r1) (Van Oosterom–Strackee),
//!   - per edge L_e = ∫_e 1/r = ln((r_a + r_b + ℓ)/(r_a + r_b − ℓ)), shared by the edge's two faces,
//!   - 4π ψ_t = ∫_t 1/r = Σ_l d_l L_l − h Ω,
//!   - 4π φ_k += h ∫_t b_k/r³ = b_k(η) Ω − h Σ_l (∇b_k·m_l) L_l (∫ρ/r³ = −∮ m/r over the face),
//!
//!   so a point costs one sqrt per vertex, one log per edge and one atan2 per face, with no
//!   allocation (per-edge and per-vertex lanes live in a reused [`GreenScratch`]).
//!
//! Points outside the cage (Σφ ≈ 0 there) get the paper's exterior extension across the nearest face t_j:
//! φ_{j,k} += α_k, ψ_j += α_4 where η = Σ_k α_k v_{j,k} + α_4 n_j, Σ_k α_k = 1 — continuous across t_j and
//! still linear-reproducing, so the ~2 % of a character sticking out of its cage follows the face.
//!
//! Output: #P×(#C+#F) row-major, φ columns then ψ columns (triangles in `Cage::triangles` order).

use crate::lanes::{self, V};
use crate::layout::Out;
use crate::rows::{check_input, for_blocks, row_major};
use crate::{Cage, CoordsError};
use cagelab_mesh::query::closest_point_on_triangle;
use glam::DVec3;
use std::f64::consts::PI;
use std::ops::Range;

/// An edge with r_a + r_b − ℓ below this × ℓ (the point within ~1e-5 ℓ of it, or on a vertex) makes
/// the logarithm ill-conditioned: such points take the near-cage path.
const NEAR_EDGE_REL: f64 = 1e-10;

/// Green coordinates of all `points` (P: #P×3). Returns #P×(#C+#F): φ then ψ per row.
pub fn green(cage: &Cage, points: &[DVec3], progress: &mut dyn FnMut(f64)) -> Result<Vec<f64>, CoordsError> {
    green_rows(cage, points, 0..points.len(), progress)
}

/// Green coordinates for the rows `rows` of `points` only (worker-pool chunks).
/// Returns #rows×(#C+#F) row-major. Errors: open / non-manifold cage, range out of bounds.
pub fn green_rows(
    cage: &Cage,
    points: &[DVec3],
    rows: Range<usize>,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<f64>, CoordsError> {
    row_major(cage, points.len(), &rows, cage.num_vertices() + cage.num_triangles(), |out| green_into(cage, points, rows.clone(), out, progress))
}

/// [`green_rows`] into `out` (#rows×(#C+#F), either layout).
pub(crate) fn green_into(cage: &Cage, points: &[DVec3], rows: Range<usize>, out: Out, progress: &mut dyn FnMut(f64)) -> Result<(), CoordsError> {
    check_input(cage, points.len(), &rows)?;
    let gc = GreenCage::new(cage);
    let cols = gc.columns();
    let mut s = GreenScratch::new(&gc);
    for_blocks(rows, cols, 2, out, progress, |first, len, rows_out| {
        gc.block([points[first], points[first + len - 1]], len, rows_out, &mut s);
    });
    Ok(())
}

/// Per-cage data shared by all points: outward triangles, unit normals, unique edges and the
/// per-face constants of the closed form.
pub struct GreenCage {
    pos: Vec<DVec3>,
    tris: Vec<[u32; 3]>,
    normals: Vec<DVec3>,
    /// Unique edges (a < b) and their lengths.
    edges: Vec<[u32; 2]>,
    edge_len: Vec<f64>,
    pub(crate) faces: Vec<Face>,
    diag: f64,
}

/// One face for the kernel. Edge l runs from corner l to corner l+1; corner k faces edge k+1.
pub(crate) struct Face {
    pub(crate) v: [u32; 3],
    /// Unique-edge index of edge l.
    e: [u32; 3],
    pub(crate) n: DVec3,
    /// Twice the area.
    pub(crate) two_a: f64,
    /// In-plane outward unit normal of edge l.
    pub(crate) m: [DVec3; 3],
    /// b_k(η) = d_{k+1} · lb_k (distance to the opposite edge over the height).
    pub(crate) lb: [f64; 3],
    /// Cosines between edge normals: m0·m1, m1·m2, m2·m0 (∇b_k = −lb_k m_{k+1}, so ∇b_k·m_l = −lb_k m_{k+1}·m_l).
    pub(crate) c: [f64; 3],
}

/// Reusable per-point lanes (two points at a time): per vertex a_k and r_k, per edge a_a·a_b and
/// L_e/4π, per vertex the φ sums, per face ψ.
pub struct GreenScratch {
    ax: Vec<V>,
    ay: Vec<V>,
    az: Vec<V>,
    r: Vec<V>,
    dot: Vec<V>,
    lg: Vec<V>,
    w: Vec<V>,
    psi: Vec<V>,
}

impl GreenScratch {
    pub fn new(gc: &GreenCage) -> Self {
        let z = V::splat(0.0);
        let (nv, ne, nf) = (gc.pos.len(), gc.edges.len(), gc.faces.len());
        GreenScratch {
            ax: vec![z; nv],
            ay: vec![z; nv],
            az: vec![z; nv],
            r: vec![z; nv],
            dot: vec![z; ne],
            lg: vec![z; ne],
            w: vec![z; nv],
            psi: vec![z; nf],
        }
    }
}

impl GreenCage {
    pub fn new(cage: &Cage) -> Self {
        let pos = cage.positions.clone();
        let tris = cage.outward_triangles();
        let normals = face_normals(&pos, &tris);
        let mut map = std::collections::HashMap::new();
        let mut edges = Vec::new();
        let mut faces = Vec::with_capacity(tris.len());
        for (t, &n) in tris.iter().zip(&normals) {
            let p = t.map(|i| pos[i as usize]);
            let mut e = [0u32; 3];
            let mut m = [DVec3::ZERO; 3];
            let mut len = [0.0; 3];
            for l in 0..3 {
                let (a, b) = (t[l], t[(l + 1) % 3]);
                let key = (a.min(b), a.max(b));
                e[l] = *map.entry(key).or_insert_with(|| {
                    edges.push([key.0, key.1]);
                    (edges.len() - 1) as u32
                });
                let d = p[(l + 1) % 3] - p[l];
                len[l] = d.length();
                m[l] = d.cross(n) / len[l];
            }
            let two_a = (p[1] - p[0]).cross(p[2] - p[0]).length();
            let lb = [0, 1, 2].map(|k| len[(k + 1) % 3] / two_a);
            // ∇b_k = −m_{k+1} ℓ_{k+1} / 2A.
            let c = [m[0].dot(m[1]), m[1].dot(m[2]), m[2].dot(m[0])];
            faces.push(Face { v: *t, e, n, two_a, m, lb, c });
        }
        let edge_len = edges.iter().map(|&[a, b]| (pos[a as usize] - pos[b as usize]).length()).collect();
        GreenCage { diag: cage.bbox_diagonal(), pos, tris, normals, edges, edge_len, faces }
    }

    /// Columns of a row: #C + #F.
    pub fn columns(&self) -> usize {
        self.pos.len() + self.tris.len()
    }

    /// The row (#C φ then #F ψ, overwritten) of one point η.
    pub fn point(&self, eta: DVec3, row: &mut [f64], s: &mut GreenScratch) {
        self.block([eta, eta], 1, row, s);
    }

    /// Rows of the points xs[..len] (len ≤ 2) into `out` (len × columns): both through the two-lane
    /// kernel, then the exterior extension; a point the kernel flags (within ~1e-5 of an edge or
    /// on a vertex) or whose Σφ is off by more than 1e-8 takes [`GreenCage::near_cage`].
    fn block(&self, xs: [DVec3; 2], len: usize, out: &mut [f64], s: &mut GreenScratch) {
        let cols = self.columns();
        let flags = self.kernel(xs, s);
        let mut redo = [false; 2];
        for (b, &flagged) in flags.iter().enumerate().take(len) {
            let row = &mut out[b * cols..(b + 1) * cols];
            // Σφ (and, through the total, finiteness: a finite sum has no inf or NaN term).
            let sums = self.write_lane(s, b, row);
            if flagged || !(sums.0 + sums.1).is_finite() {
                redo[b] = true;
                continue;
            }
            let mut sum_phi = sums.0;
            if sum_phi < 0.5 {
                let (phi, psi) = row.split_at_mut(self.pos.len());
                exterior_extension(&self.pos, &self.tris, &self.normals, xs[b], phi, psi);
                sum_phi = phi.iter().sum();
            }
            redo[b] = (sum_phi - 1.0).abs() > 1e-8;
        }
        // After both lanes are written: the near-cage path reuses the scratch.
        for b in (0..len).filter(|&b| redo[b]) {
            self.near_cage(xs[b], &mut out[b * cols..(b + 1) * cols], s);
        }
    }

    /// The closed forms lose accuracy very near the cage (the edge logarithms, 0·log 0 on a vertex).
    /// η within 1e-2·diag of its nearest face j (closest point q) is evaluated at η' = q +
    /// 1e-6 (centroid − q) − δ n_j just inside, with δ = 1e-4, 1e-3, 1e-2 ·diag until η' is accurate, and
    /// moved back with face j's affine coordinates: φ += α(η) − α(η'), ψ_j += α_4(η) − α_4(η'). Σφ = 1
    /// and the reproduction of η stay exact; the weights are those of a point ≤ 1e-2·diag away,
    /// corrected to first order.
    fn near_cage(&self, eta: DVec3, row: &mut [f64], s: &mut GreenScratch) {
        let nc = self.pos.len();
        let j = nearest_face(&self.pos, &self.tris, eta);
        let t = self.tris[j];
        let [a, b, c] = t.map(|i| self.pos[i as usize]);
        let q = closest_point_on_triangle(eta, a, b, c);
        let centroid = (a + b + c) / 3.0;
        let mut inner = eta;
        for delta in [1e-4, 1e-3, 1e-2] {
            inner = q + (centroid - q) * 1e-6 - self.normals[j] * (delta * self.diag);
            let flagged = self.kernel([inner, inner], s)[0];
            self.write_lane(s, 0, row);
            let (phi, psi) = row.split_at_mut(nc);
            exterior_extension(&self.pos, &self.tris, &self.normals, inner, phi, psi);
            if !flagged && accurate(phi, psi) {
                break;
            }
        }
        let (phi, psi) = row.split_at_mut(nc);
        let a_eta = affine_coords(&self.pos, t, self.normals[j], eta);
        let a_in = affine_coords(&self.pos, t, self.normals[j], inner);
        add_affine(t, j, a_eta, 1.0, phi, psi);
        add_affine(t, j, a_in, -1.0, phi, psi);
    }

    /// Lane `b` of the kernel's result into a row (#C φ, #F ψ). Returns (Σφ, Σψ).
    fn write_lane(&self, s: &GreenScratch, b: usize, row: &mut [f64]) -> (f64, f64) {
        let (phi, psi) = row.split_at_mut(self.pos.len());
        let (mut sp, mut sq) = (0.0, 0.0);
        for (o, w) in phi.iter_mut().zip(&s.w) {
            *o = w.to_array()[b];
            sp += *o;
        }
        for (o, p) in psi.iter_mut().zip(&s.psi) {
            *o = p.to_array()[b];
            sq += *o;
        }
        (sp, sq)
    }

    /// φ (into `s.w`) and ψ (into `s.psi`) of two points, one per lane, by the closed forms of the
    /// module doc (no exterior extension). Returns, per lane, whether the point is so near an edge
    /// or vertex that the result is not to be trusted.
    fn kernel(&self, xs: [DVec3; 2], s: &mut GreenScratch) -> [bool; 2] {
        let one = V::splat(1.0);
        let zero = V::splat(0.0);
        let px = V::new(xs[0].x, xs[1].x);
        let py = V::new(xs[0].y, xs[1].y);
        let pz = V::new(xs[0].z, xs[1].z);
        for (i, v) in self.pos.iter().enumerate() {
            let (ax, ay, az) = (V::splat(v.x) - px, V::splat(v.y) - py, V::splat(v.z) - pz);
            s.ax[i] = ax;
            s.ay[i] = ay;
            s.az[i] = az;
            s.r[i] = (ax * ax + ay * ay + az * az).sqrt();
        }
        let mut special = zero;
        let inv_4pi = V::splat(1.0 / (4.0 * PI));
        for (e, (&[a, b], &l)) in self.edges.iter().zip(&self.edge_len).enumerate() {
            let (a, b) = (a as usize, b as usize);
            s.dot[e] = s.ax[a] * s.ax[b] + s.ay[a] * s.ay[b] + s.az[a] * s.az[b];
            let sum = s.r[a] + s.r[b];
            let lv = V::splat(l);
            let den = sum - lv;
            special = V::select(den.ge(V::splat(NEAR_EDGE_REL * l)), special, one);
            s.lg[e] = lanes::ln((sum + lv) / den) * inv_4pi;
        }
        for w in s.w.iter_mut() {
            *w = zero;
        }
        let inv_2pi = V::splat(1.0 / (2.0 * PI));
        let atan_k = lanes::AtanK::new();
        for (f, face) in self.faces.iter().enumerate() {
            let [v0, v1, v2] = face.v.map(|i| i as usize);
            let [e0, e1, e2] = face.e.map(|i| i as usize);
            let h = s.ax[v0] * V::splat(face.n.x) + s.ay[v0] * V::splat(face.n.y) + s.az[v0] * V::splat(face.n.z);
            let (r0, r1, r2) = (s.r[v0], s.r[v1], s.r[v2]);
            let den = r0 * r1 * r2 + s.dot[e0] * r2 + s.dot[e1] * r0 + s.dot[e2] * r1;
            let det = V::splat(face.two_a) * h;
            let half = lanes::atan2_pos_k(det.abs(), den, &atan_k);
            // Ω/4π.
            let om = V::select(det.lt(zero), lanes::neg(half), half) * inv_2pi;
            let (l0, l1, l2) = (s.lg[e0], s.lg[e1], s.lg[e2]);
            let d = |l: usize, v: usize| {
                let m = face.m[l];
                s.ax[v] * V::splat(m.x) + s.ay[v] * V::splat(m.y) + s.az[v] * V::splat(m.z)
            };
            let (d0, d1, d2) = (d(0, v0), d(1, v1), d(2, v2));
            s.psi[f] = d0 * l0 + d1 * l1 + d2 * l2 - h * om;
            // φ_k += lb_k (d_{k+1} Ω + h Σ_l (m_{k+1}·m_l) L_l).
            let [c01, c12, c20] = face.c.map(V::splat);
            let s0 = l0 + c01 * l1 + c20 * l2;
            let s1 = l1 + c12 * l2 + c01 * l0;
            let s2 = l2 + c20 * l0 + c12 * l1;
            s.w[v0] = s.w[v0] + V::splat(face.lb[0]) * (d1 * om + h * s1);
            s.w[v1] = s.w[v1] + V::splat(face.lb[1]) * (d2 * om + h * s2);
            s.w[v2] = s.w[v2] + V::splat(face.lb[2]) * (d0 * om + h * s0);
        }
        let sp = special.to_array();
        [sp[0] != 0.0, sp[1] != 0.0]
    }
}

/// Σφ = 1 to 1e-8 and every weight finite.
fn accurate(phi: &[f64], psi: &[f64]) -> bool {
    let sum: f64 = phi.iter().sum();
    (sum - 1.0).abs() <= 1e-8 && phi.iter().chain(psi.iter()).all(|v| v.is_finite())
}

/// Baseline: the paper's Algorithm 1 ([`green_point_reference`]) for every point, with the exterior
/// extension. Returns #P×(#C+#F) like [`green`]. Slow; kept to measure the fast version against.
pub fn green_reference(cage: &Cage, points: &[DVec3], progress: &mut dyn FnMut(f64)) -> Result<Vec<f64>, CoordsError> {
    cage.check_closed()?;
    let tris = cage.outward_triangles();
    let normals = face_normals(&cage.positions, &tris);
    let (nc, cols) = (cage.num_vertices(), cage.num_vertices() + tris.len());
    let mut out = vec![0.0; points.len() * cols];
    let step = (points.len() / 100).max(1);
    for (r, &x) in points.iter().enumerate() {
        let (phi, psi) = out[r * cols..(r + 1) * cols].split_at_mut(nc);
        green_point_reference(&cage.positions, &tris, &normals, x, phi, psi);
        if (r + 1) % step == 0 {
            progress((r + 1) as f64 / points.len() as f64);
        }
    }
    progress(1.0);
    Ok(out)
}

/// Unit outward normals of the triangles (#F×3).
pub fn face_normals(pos: &[DVec3], tris: &[[u32; 3]]) -> Vec<DVec3> {
    tris.iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| pos[i as usize]);
            (b - a).cross(c - a).normalize_or_zero()
        })
        .collect()
}

/// φ (#C) and ψ (#F) of one point η, straight from the paper's Algorithm 1 (6 GCTriInt per face);
/// `phi` and `psi` are overwritten. Kept as the reference for [`GreenCage::point`].
pub fn green_point_reference(pos: &[DVec3], tris: &[[u32; 3]], normals: &[DVec3], eta: DVec3, phi: &mut [f64], psi: &mut [f64]) {
    phi.fill(0.0);
    psi.fill(0.0);
    for (j, t) in tris.iter().enumerate() {
        let n = normals[j];
        let v = t.map(|i| pos[i as usize] - eta);
        let p = v[0].dot(n) * n;
        let mut s = [0.0; 3];
        let mut i1 = [0.0; 3];
        let mut i2 = [0.0; 3];
        let mut nn = [DVec3::ZERO; 3];
        for l in 0..3 {
            let (a, b) = (v[l], v[(l + 1) % 3]);
            s[l] = (a - p).cross(b - p).dot(n).signum();
            i1[l] = gc_tri_int(p, a, b, DVec3::ZERO);
            i2[l] = gc_tri_int(DVec3::ZERO, b, a, DVec3::ZERO);
            nn[l] = b.cross(a).normalize_or_zero();
        }
        let big_i = -(s[0] * i1[0] + s[1] * i1[1] + s[2] * i1[2]).abs();
        psi[j] = -big_i;
        let w = n * big_i + nn[0] * i2[0] + nn[1] * i2[1] + nn[2] * i2[2];
        if w.length() > 1e-300 {
            for l in 0..3 {
                let nl = nn[(l + 1) % 3];
                let den = nl.dot(v[l]);
                if den != 0.0 {
                    phi[t[l] as usize] += nl.dot(w) / den;
                }
            }
        }
    }
    exterior_extension(pos, tris, normals, eta, phi, psi);
}

/// Outside the cage Σφ = 0 (the solid angle vanishes): add the affine coordinates of η w.r.t. the
/// nearest face and its normal (continuous across that face, keeps linear reproduction).
fn exterior_extension(pos: &[DVec3], tris: &[[u32; 3]], normals: &[DVec3], eta: DVec3, phi: &mut [f64], psi: &mut [f64]) {
    let sum: f64 = phi.iter().sum();
    if sum < 0.5 {
        let j = nearest_face(pos, tris, eta);
        let a = affine_coords(pos, tris[j], normals[j], eta);
        add_affine(tris[j], j, a, 1.0, phi, psi);
    }
}

/// The triangle closest to `x`.
fn nearest_face(pos: &[DVec3], tris: &[[u32; 3]], x: DVec3) -> usize {
    let mut best = (f64::INFINITY, 0);
    for (j, t) in tris.iter().enumerate() {
        let [a, b, c] = t.map(|i| pos[i as usize]);
        let d = (closest_point_on_triangle(x, a, b, c) - x).length_squared();
        if d < best.0 {
            best = (d, j);
        }
    }
    best.1
}

/// Affine coordinates of x w.r.t. a face and its unit normal: x = Σ_k α_k v_k + α_3 n, Σ_{k<3} α_k = 1.
fn affine_coords(pos: &[DVec3], t: [u32; 3], n: DVec3, x: DVec3) -> [f64; 4] {
    let [a, b, c] = t.map(|i| pos[i as usize]);
    let (e1, e2) = (b - a, c - a);
    let q = x - a;
    let a4 = q.dot(n);
    let nrm = e1.cross(e2);
    let area2 = nrm.length_squared();
    let qp = q - a4 * n;
    let wc = e1.cross(qp).dot(nrm) / area2;
    let wb = qp.cross(e2).dot(nrm) / area2;
    [1.0 - wb - wc, wb, wc, a4]
}

fn add_affine(t: [u32; 3], j: usize, a: [f64; 4], sign: f64, phi: &mut [f64], psi: &mut [f64]) {
    for k in 0..3 {
        phi[t[k] as usize] += sign * a[k];
    }
    psi[j] += sign * a[3];
}

fn angle(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

/// The paper's GCTriInt: the integral of 1/|ξ−η| (up to −1/(4π)) over the triangle (p, v1, v2)
/// when η projects onto p's plane at p (used with η = 0 and p its projection, or p = η = 0).
pub fn gc_tri_int(p: DVec3, v1: DVec3, v2: DVec3, eta: DVec3) -> f64 {
    let e = v2 - v1;
    let f = p - v1;
    let g = v1 - p;
    let h = v2 - p;
    // Degenerate sub-triangle (p on a corner or on the line v1v2): no area, no contribution.
    let scale = e.length_squared().max(f.length_squared()).max(h.length_squared());
    if g.cross(h).length_squared() <= 1e-28 * scale * scale || scale == 0.0 {
        return 0.0;
    }
    let alpha = angle(e, f);
    let beta = angle(g, h);
    let lambda = f.length_squared() * alpha.sin().powi(2);
    let c = (p - eta).length_squared();
    let sc = c.sqrt();
    let sl = lambda.sqrt();
    let mut vals = [0.0; 2];
    for (k, theta) in [PI - alpha, PI - alpha - beta].into_iter().enumerate() {
        let (sn, cs) = theta.sin_cos();
        let term1 = 2.0 * sc * (sc * cs / (lambda + sn * sn * c).sqrt()).atan();
        let term2 = if sl > 0.0 {
            let inner = 1.0 - 2.0 * c * cs / (c * (1.0 + cs) + lambda + (lambda * lambda + lambda * c * sn * sn).sqrt());
            sl * (2.0 * sl * sn * sn / ((1.0 - cs) * (1.0 - cs)) * inner).ln()
        } else {
            0.0
        };
        vals[k] = -0.5 * sn.signum() * (term1 + term2);
    }
    -1.0 / (4.0 * PI) * (vals[0] - vals[1] - sc * beta).abs()
}
