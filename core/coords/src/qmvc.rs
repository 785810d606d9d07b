//! Mean Value Coordinates for cages of quads and triangles (Thiery, Memari, Boubekeur 2018, "QMVC").
//!
//! A quad q0 q1 q2 q3 is the bilinear patch P(u,v) = (1−u)(1−v) q0 + u(1−v) q1 + uv q2 + (1−u)v q3, not
//! two triangles. Its unnormalised mean value weights are w_k = ∫ B_k(ξ)/|ξ − η| dω over the patch seen
//! from η (B_k the bilinear hat functions). Since Σ_k B_k(ξ) (q_k − η) = ξ − η on the patch, they satisfy
//! exactly A w = m with A = [q_0−η … q_3−η] (3×4) and m = ∫ ω dω = ½ Σ_e θ_e n_e, the mean vector of the
//! spherical quadrilateral (closed form, as for triangles). So, per the paper:
//!
//! * w = w_p + λ n, where w_p is the minimum-norm solution of A w = m (from the four 3×3 minors,
//!   Σ_k D_k² x^(k) / Σ_k D_k², x^(k) the solution without column k) and n = ((−1)^k D_k) spans A's
//!   null space;
//! * only the scalar λ needs the integral; it is the null-space component n·I/|n|² of numerically
//!   integrated weights I. Here I is exact for a piecewise-linear approximation: the patch is split into
//!   flat triangles with corners on the patch (a polar fan around the patch point nearest to η), and on
//!   each the mean value integral of the linear interpolant of B_k is the closed-form triangle MVC; two
//!   fan sizes are Richardson-extrapolated. (The
//!   paper samples the patch and rescales I to w_p's norm; this rule keeps the 1/distance growth of the
//!   integral near the patch at a fan vertex, so the coordinates still interpolate the bilinear weights
//!   on the quad.)
//!
//! Triangles are plain MVC (w = A⁻¹ m). Since every face satisfies A_f w_f = m_f exactly and the mean
//! vectors of a closed surface sum to 0, Σ w_i (v_i − η) = 0: linear precision (and partition of unity
//! after normalisation) holds to rounding, whatever λ is. Special cases: η on a vertex → that vertex;
//! η on a quad patch (A's null vector is then α B(u,v)) → its bilinear weights; on a triangle → its
//! barycentric weights; in the plane of a face outside it → the face is skipped (no solid angle).
//!
//! Polygons with more than four vertices are fan-triangulated. Output: #P×#C row-major.

#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::lanes::{self, V};
use crate::layout::Out;
use crate::rows::{check_input, for_blocks, row_major};
use crate::{Cage, CoordsError};
use glam::DVec3;
use std::ops::Range;

// On a vertex, on a triangle, nearly coplanar with a triangle: the thresholds of MVC's triangles.
use crate::mvc::{NEAR_PLANE_DET, ON_FACE_DET, ON_VERTEX_REL};
/// |A's null vector − α B(u,v)| below this × |null vector|: η on the bilinear patch.
const ON_PATCH_REL: f64 = 1e-10;

/// QMVC of all `points` (P: #P×3) for a closed cage of quads and triangles. Returns #P×#C row-major.
pub fn qmvc(cage: &Cage, points: &[DVec3], progress: &mut dyn FnMut(f64)) -> Result<Vec<f64>, CoordsError> {
    qmvc_rows(cage, points, 0..points.len(), progress)
}

/// QMVC for the rows `rows` of `points` (worker-pool chunks). Returns #rows×#C row-major.
/// Errors: open / non-manifold cage, range out of bounds.
pub fn qmvc_rows(
    cage: &Cage,
    points: &[DVec3],
    rows: Range<usize>,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<f64>, CoordsError> {
    row_major(cage, points.len(), &rows, cage.num_vertices(), |out| qmvc_into(cage, points, rows.clone(), out, progress))
}

/// [`qmvc_rows`] into `out` (#rows×#C, either layout).
pub(crate) fn qmvc_into(cage: &Cage, points: &[DVec3], rows: Range<usize>, out: Out, progress: &mut dyn FnMut(f64)) -> Result<(), CoordsError> {
    check_input(cage, points.len(), &rows)?;
    let qc = QmvcCage::new(cage);
    let nc = cage.num_vertices();
    let mut s = Scratch { u: vec![DVec3::ZERO; nc], d: vec![0.0; nc], atan_k: lanes::AtanK::new() };
    for_blocks(rows, nc, 1, out, progress, |first, _, row| qc.point(points[first], row, &mut s));
    Ok(())
}

/// The cage split into outward triangles and outward quads.
pub struct QmvcCage {
    pos: Vec<DVec3>,
    tris: Vec<[u32; 3]>,
    quads: Vec<[u32; 4]>,
    diag: f64,
    fan: FanTopology,
}

struct Scratch {
    u: Vec<DVec3>,
    d: Vec<f64>,
    /// atan's constants, built once per call: V8 rebuilds a v128 constant on every use inside
    /// a loop (MVC's kernel 268 -> 222 ms in Chromium when hoisted the same way).
    atan_k: lanes::AtanK,
}

/// What one face contributes.
enum Contribution<const N: usize> {
    /// Unnormalised weights of the face's corners.
    Weights([f64; N]),
    /// η is on the face: the row is these weights of its corners and nothing else.
    OnFace([f64; N]),
    /// η is in the face's plane outside it: nothing.
    Skip,
}

impl QmvcCage {
    pub fn new(cage: &Cage) -> Self {
        let flip = cage.signed_volume() < 0.0;
        let mut tris = Vec::new();
        let mut quads = Vec::new();
        for poly in &cage.polygons {
            let mut p = poly.clone();
            if flip {
                p.reverse();
            }
            if p.len() == 4 {
                quads.push([p[0], p[1], p[2], p[3]]);
            } else {
                for k in 1..p.len() - 1 {
                    tris.push([p[0], p[k], p[k + 1]]);
                }
            }
        }
        QmvcCage { pos: cage.positions.clone(), tris, quads, diag: cage.bbox_diagonal(), fan: FanTopology::new() }
    }

    /// One row (#C, overwritten) for the point η.
    fn point(&self, eta: DVec3, row: &mut [f64], s: &mut Scratch) {
        row.fill(0.0);
        let mut best = (f64::INFINITY, 0);
        for (i, p) in self.pos.iter().enumerate() {
            let a = *p - eta;
            s.d[i] = a.length();
            s.u[i] = a / s.d[i];
            if s.d[i] < best.0 {
                best = (s.d[i], i);
            }
        }
        if best.0 < ON_VERTEX_REL * self.diag {
            row[best.1] = 1.0;
            return;
        }
        for t in &self.tris {
            let [i, j, k] = t.map(|i| i as usize);
            let c = tri_weights([s.u[i], s.u[j], s.u[k]], [s.d[i], s.d[j], s.d[k]], [self.pos[i], self.pos[j], self.pos[k]], eta);
            if add(row, &[i, j, k], c) {
                return;
            }
        }
        for q in &self.quads {
            let idx = q.map(|i| i as usize);
            let c = self.quad_weights(&idx, eta, s);
            if add(row, &idx, c) {
                return;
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

    /// The four unnormalised weights of a quad (corner indices `q`, outward order) for η.
    fn quad_weights(&self, q: &[usize; 4], eta: DVec3, s: &Scratch) -> Contribution<4> {
        let p = q.map(|i| self.pos[i]);
        let a = p.map(|x| x - eta);
        // Minors D_k (columns ≠ k, in order) and the null vector n_k = (−1)^k D_k.
        let others = |k: usize| -> [usize; 3] {
            let mut o = [0; 3];
            let mut m = 0;
            for j in 0..4 {
                if j != k {
                    o[m] = j;
                    m += 1;
                }
            }
            o
        };
        let det = |x: DVec3, y: DVec3, z: DVec3| x.dot(y.cross(z));
        let dk = [0, 1, 2, 3].map(|k| {
            let [i, j, l] = others(k);
            det(a[i], a[j], a[l])
        });
        let n = [dk[0], -dk[1], dk[2], -dk[3]];
        let n2: f64 = n.iter().map(|x| x * x).sum();
        let scale = q.iter().map(|&i| s.d[i]).fold(0.0, f64::max);
        if n2.sqrt() <= 1e-12 * scale * scale * scale {
            // A planar quad with η in its plane: on it (bilinear weights) or outside (no solid angle).
            return match inverse_bilinear(&p, eta) {
                Some((u, v)) => Contribution::OnFace(bilinear(u, v)),
                None => Contribution::Skip,
            };
        }
        // On the patch: the null vector is α B(u, v) with u = (B1 + B2), v = (B2 + B3).
        let alpha = n[0] + n[1] + n[2] + n[3];
        if alpha != 0.0 {
            let (u, v) = ((n[1] + n[2]) / alpha, (n[2] + n[3]) / alpha);
            if (0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v) {
                let b = bilinear(u, v);
                let dev: f64 = (0..4).map(|k| (alpha * b[k] - n[k]).powi(2)).sum();
                if dev.sqrt() <= ON_PATCH_REL * n2.sqrt() {
                    return Contribution::OnFace(b);
                }
            }
        }
        // Mean vector of the spherical quadrilateral.
        let u = q.map(|i| s.u[i]);
        let mut m = DVec3::ZERO;
        for k in [0, 2] {
            let c = [u[k].cross(u[k + 1]), u[k + 1].cross(u[(k + 2) % 4])];
            let sn = V::new(c[0].length(), c[1].length());
            let th = lanes::atan2_pos_k(sn, V::new(u[k].dot(u[k + 1]), u[k + 1].dot(u[(k + 2) % 4])), &s.atan_k).to_array();
            for (l, &snl) in sn.to_array().iter().enumerate() {
                if snl > 0.0 {
                    m += c[l] * (0.5 * th[l] / snl);
                }
            }
        }
        // Minimum-norm solution of A w = m.
        let mut wp = [0.0; 4];
        for (k, &d) in dk.iter().enumerate() {
            let [i, j, l] = others(k);
            wp[i] += d * det(m, a[j], a[l]);
            wp[j] += d * det(a[i], m, a[l]);
            wp[l] += d * det(a[i], a[j], m);
        }
        let total2: f64 = dk.iter().map(|x| x * x).sum();
        for w in wp.iter_mut() {
            *w /= total2;
        }
        let integ = patch_integral(&self.fan, &p, q, eta, s);
        let lambda = match integ {
            Some(i) => (0..4).map(|k| i[k] * n[k]).sum::<f64>() / n2,
            // η on one of the flat pieces (so within rounding of the patch): the null direction dominates.
            None => 0.0,
        };
        Contribution::Weights([0, 1, 2, 3].map(|k| wp[k] + lambda * n[k]))
    }
}

/// atan2(y ≥ 0, x) by the vectorised Cephes evaluation of the MVC kernel (≤ 2 ulp, several times
/// cheaper than libm's).
#[inline]
fn atan2_pos(y: f64, x: f64) -> f64 {
    lanes::atan2_pos(V::splat(y), V::splat(x)).to_array()[0]
}

/// Adds a face's contribution to the row; true when the row is final (η on the face).
fn add<const N: usize>(row: &mut [f64], idx: &[usize; N], c: Contribution<N>) -> bool {
    match c {
        Contribution::Weights(w) => {
            for k in 0..N {
                row[idx[k]] += w[k];
            }
            false
        }
        Contribution::OnFace(w) => {
            row.fill(0.0);
            for k in 0..N {
                row[idx[k]] += w[k];
            }
            true
        }
        Contribution::Skip => false,
    }
}

/// Bilinear hat functions B_k(u, v) of the corners q0 (0,0), q1 (1,0), q2 (1,1), q3 (0,1).
pub fn bilinear(u: f64, v: f64) -> [f64; 4] {
    [(1.0 - u) * (1.0 - v), u * (1.0 - v), u * v, (1.0 - u) * v]
}

/// P(u, v) on the bilinear patch of `q`.
pub fn bilinear_point(q: &[DVec3; 4], u: f64, v: f64) -> DVec3 {
    let b = bilinear(u, v);
    q[0] * b[0] + q[1] * b[1] + q[2] * b[2] + q[3] * b[3]
}

/// Gauss–Newton on |P(u, v) − x|² from the centre, `iters` steps, each step's (u, v) passed through
/// `keep` (clamping); None if the normal equations become singular or (u, v) diverge.
fn gauss_newton_uv(q: &[DVec3; 4], x: DVec3, iters: usize, keep: impl Fn(f64) -> f64) -> Option<(f64, f64)> {
    let (mut u, mut v) = (0.5, 0.5);
    for _ in 0..iters {
        let r = bilinear_point(q, u, v) - x;
        let pu = (q[1] - q[0]) * (1.0 - v) + (q[2] - q[3]) * v;
        let pv = (q[3] - q[0]) * (1.0 - u) + (q[2] - q[1]) * u;
        let (a, b, c) = (pu.dot(pu), pu.dot(pv), pv.dot(pv));
        let det = a * c - b * b;
        if !(det > 0.0) {
            return None;
        }
        let (gu, gv) = (pu.dot(r), pv.dot(r));
        u = keep(u - (c * gu - b * gv) / det);
        v = keep(v - (a * gv - b * gu) / det);
        if !(u.abs() <= 10.0 && v.abs() <= 10.0) {
            return None;
        }
    }
    Some((u, v))
}

/// (u, v) ∈ [0,1]² with P(u, v) = x for a point of a planar quad's plane; None when x is outside the quad.
fn inverse_bilinear(q: &[DVec3; 4], x: DVec3) -> Option<(f64, f64)> {
    let (u, v) = gauss_newton_uv(q, x, 30, |t| t)?;
    let size = (q[2] - q[0]).length().max((q[3] - q[1]).length());
    let tol = 1e-9;
    let inside = (-tol..=1.0 + tol).contains(&u) && (-tol..=1.0 + tol).contains(&v);
    let close = (bilinear_point(q, u, v) - x).length() <= 1e-9 * size;
    (inside && close).then(|| (u.clamp(0.0, 1.0), v.clamp(0.0, 1.0)))
}

/// The finer fan: points per quad edge (so 4·EDGE_STEPS spokes) and rings; the coarser one has half of
/// each. Richardson: I = (4 I_fine − I_coarse)/3 cancels the O(h²) error of the piecewise-linear rule.
const EDGE_STEPS: usize = 4;
const RINGS: usize = 2;
/// Vertices of the finer fan.
const FAN_VERTS: usize = 1 + RINGS * 4 * EDGE_STEPS;

/// (u, v) of the point of the patch nearest to η (projected Gauss–Newton, kept 1e-6 inside the square so
/// the fan below never degenerates; the centre if the iteration fails).
fn nearest_on_patch(q: &[DVec3; 4], eta: DVec3) -> (f64, f64) {
    gauss_newton_uv(q, eta, 8, |t| t.clamp(1e-6, 1.0 - 1e-6)).unwrap_or((0.5, 0.5))
}

/// I_k ≈ ∫ B_k/|ξ−η| dω over the patch, from flat triangles whose corners lie on the patch — polar fans
/// around the patch point nearest to η (so, as η nears the patch, the 1/distance growth of the
/// integral sits at a fan vertex with the right B there) through the corners and edge points; on each
/// triangle the integral of the linear interpolant of B_k is the closed-form triangle MVC. Two fans,
/// extrapolated (see [`EDGE_STEPS`]). None when η is on one of the flat triangles.
///
/// Far from the patch (distance to its centre over its radius ρ ≥ FAR_RATIO) the integrand is smooth and a
/// 4×4 Gauss rule on the patch is used instead; between NEAR_RATIO and FAR_RATIO the two are blended
/// (smoothstep in ρ) so λ stays smooth in η.
fn patch_integral(topo: &FanTopology, p: &[DVec3; 4], q: &[usize; 4], eta: DVec3, s: &Scratch) -> Option<[f64; 4]> {
    let centre = (p[0] + p[1] + p[2] + p[3]) * 0.25;
    let radius = p.iter().map(|x| (*x - centre).length()).fold(0.0, f64::max);
    let rho = (eta - centre).length() / radius;
    let t = ((rho - NEAR_RATIO) / (FAR_RATIO - NEAR_RATIO)).clamp(0.0, 1.0);
    let blend = t * t * (3.0 - 2.0 * t);
    let far = if blend > 0.0 { gauss_integral(p, eta) } else { [0.0; 4] };
    if blend >= 1.0 {
        return Some(far);
    }
    let (uc, vc) = nearest_on_patch(p, eta);
    let (fine, coarse) = fan_integrals(topo, p, q, eta, s, (uc, vc))?;
    Some([0, 1, 2, 3].map(|k| (1.0 - blend) * (4.0 * fine[k] - coarse[k]) / 3.0 + blend * far[k]))
}

/// Distance ratios (to the patch centre, over its radius) of the near rule and the far rule.
const NEAR_RATIO: f64 = 1.5;
const FAR_RATIO: f64 = 2.5;

/// ∫ B_k (P−η)·(P_u × P_v) / |P−η|⁴ du dv by the 4×4 Gauss–Legendre rule (for η far from the patch),
/// two v nodes per lane pair.
#[allow(clippy::excessive_precision)]
fn gauss_integral(p: &[DVec3; 4], eta: DVec3) -> [f64; 4] {
    const X: [f64; 4] = [0.0694318442029737, 0.3300094782075719, 0.6699905217924281, 0.9305681557970263];
    const W: [f64; 4] = [0.1739274225687269, 0.3260725774312731, 0.3260725774312731, 0.1739274225687269];
    let sp = |x: f64| V::splat(x);
    let one = sp(1.0);
    let (e10, e23) = (p[1] - p[0], p[2] - p[3]);
    let mut acc = [sp(0.0); 4];
    for (&u, &wu) in X.iter().zip(&W) {
        // P_v does not depend on v.
        let pv = (p[3] - p[0]) * (1.0 - u) + (p[2] - p[1]) * u;
        for k in [0, 2] {
            let v = V::new(X[k], X[k + 1]);
            let wv = V::new(W[k], W[k + 1]);
            let (uu, ou, ov) = (sp(u), sp(1.0 - u), one - v);
            let b = [ou * ov, uu * ov, uu * v, ou * v];
            let coord = |f: fn(DVec3) -> f64| {
                b[0] * sp(f(p[0])) + b[1] * sp(f(p[1])) + b[2] * sp(f(p[2])) + b[3] * sp(f(p[3])) - sp(f(eta))
            };
            let (dx, dy, dz) = (coord(|x| x.x), coord(|x| x.y), coord(|x| x.z));
            let (pux, puy, puz) = (sp(e10.x) * ov + sp(e23.x) * v, sp(e10.y) * ov + sp(e23.y) * v, sp(e10.z) * ov + sp(e23.z) * v);
            let (pvx, pvy, pvz) = (sp(pv.x), sp(pv.y), sp(pv.z));
            let (cx, cy, cz) = (puy * pvz - puz * pvy, puz * pvx - pux * pvz, pux * pvy - puy * pvx);
            let r2 = dx * dx + dy * dy + dz * dz;
            let dens = (dx * cx + dy * cy + dz * cz) / (r2 * r2) * sp(wu) * wv;
            for k in 0..4 {
                acc[k] = acc[k] + b[k] * dens;
            }
        }
    }
    acc.map(|a| {
        let [x, y] = a.to_array();
        x + y
    })
}

/// The flat triangles of the two fans over one vertex set (the coarse fan's vertices are every other
/// outer vertex of the fine one), with their unique edges, so each edge's angle and plane normal is
/// computed once for the (up to) two triangles that share it.
struct FanTopology {
    /// Edges (vertex a, vertex b).
    edges: Vec<[u8; 2]>,
    /// Fine fan triangles, then coarse ones (see `coarse_from`).
    tris: Vec<FanTri>,
    /// Index in `tris` of the first coarse triangle.
    coarse_from: usize,
}

/// A fan triangle: corners, and for k = 0..3 the edge opposite corner k with its sign (+1 when stored as
/// (corner k+1 → corner k+2)).
#[derive(Clone, Copy)]
struct FanTri {
    v: [u8; 3],
    e: [u8; 3],
    sign: [f64; 3],
}

/// Vertex of the fan (ring r ≥ 1, spoke j; ring 0 is the centre) in the fine numbering.
fn fan_vertex(r: usize, j: usize) -> usize {
    if r == 0 {
        0
    } else {
        1 + (r - 1) * 4 * EDGE_STEPS + j % (4 * EDGE_STEPS)
    }
}

impl FanTopology {
    fn new() -> Self {
        let spokes = 4 * EDGE_STEPS;
        let mut tri_list: Vec<[usize; 3]> = Vec::new();
        for j in 0..spokes {
            tri_list.push([0, fan_vertex(1, j), fan_vertex(1, j + 1)]);
            for r in 1..RINGS {
                let (a, b, c, d) = (fan_vertex(r, j), fan_vertex(r + 1, j), fan_vertex(r + 1, j + 1), fan_vertex(r, j + 1));
                tri_list.push([a, b, c]);
                tri_list.push([a, c, d]);
            }
        }
        let coarse_from = tri_list.len();
        // The coarse fan: half the spokes, one ring (the fine fan's outer ring, every other vertex).
        for j in (0..spokes).step_by(2) {
            tri_list.push([0, fan_vertex(RINGS, j), fan_vertex(RINGS, j + 2)]);
        }
        let mut edges: Vec<[u8; 2]> = Vec::new();
        let mut tris = Vec::with_capacity(tri_list.len());
        for t in &tri_list {
            let mut e = [0u8; 3];
            let mut sign = [1.0; 3];
            for k in 0..3 {
                let (a, b) = (t[(k + 1) % 3] as u8, t[(k + 2) % 3] as u8);
                let found = edges.iter().position(|&[x, y]| (x, y) == (a, b) || (x, y) == (b, a));
                let id = found.unwrap_or_else(|| {
                    edges.push([a, b]);
                    edges.len() - 1
                });
                e[k] = id as u8;
                sign[k] = if edges[id] == [a, b] { 1.0 } else { -1.0 };
            }
            tris.push(FanTri { v: t.map(|x| x as u8), e, sign });
        }
        assert_eq!(edges.len(), FAN_EDGES);
        FanTopology { edges, tris, coarse_from }
    }
}

/// Both fans' integrals (fine, coarse) around (uc, vc); None when η is on one of their triangles.
fn fan_integrals(
    topo: &FanTopology,
    p: &[DVec3; 4],
    q: &[usize; 4],
    eta: DVec3,
    s: &Scratch,
    (uc, vc): (f64, f64),
) -> Option<([f64; 4], [f64; 4])> {
    let spokes = 4 * EDGE_STEPS;
    let mut vb = [[0.0; 4]; FAN_VERTS];
    let mut vu = [DVec3::ZERO; FAN_VERTS];
    let mut vd = [0.0; FAN_VERTS];
    let mut vp = [DVec3::ZERO; FAN_VERTS];
    let mut put = |k: usize, u: f64, v: f64| {
        let x = bilinear_point(p, u, v);
        let a = x - eta;
        vp[k] = x;
        vd[k] = a.length();
        vu[k] = a / vd[k];
        vb[k] = bilinear(u, v);
    };
    put(0, uc, vc);
    const CORNER_UV: [(f64, f64); 4] = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
    for j in 0..spokes {
        let (e, t) = (j / EDGE_STEPS, (j % EDGE_STEPS) as f64 / EDGE_STEPS as f64);
        let (a, b) = (CORNER_UV[e], CORNER_UV[(e + 1) % 4]);
        let (bu, bv) = (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
        for r in 1..=RINGS {
            let f = r as f64 / RINGS as f64;
            put(fan_vertex(r, j), uc + (bu - uc) * f, vc + (bv - vc) * f);
        }
    }
    // Corners exactly at the cage's (same rounding as the rest of the cage).
    for k in 0..4 {
        let id = fan_vertex(RINGS, k * EDGE_STEPS);
        vp[id] = p[k];
        vu[id] = s.u[q[k]];
        vd[id] = s.d[q[k]];
    }
    // Per edge: unit normal of the plane (η, a, b), sin and angle.
    let mut en = [DVec3::ZERO; FAN_EDGES];
    let mut esn = [0.0; FAN_EDGES];
    let mut eth = [0.0; FAN_EDGES];
    // Two edges per lane pair (FAN_EDGES is even).
    for (e, pair) in topo.edges.chunks_exact(2).enumerate() {
        let lane = |f: fn(DVec3) -> f64, k: usize| V::new(f(vu[pair[0][k] as usize]), f(vu[pair[1][k] as usize]));
        let (ax, ay, az) = (lane(|v| v.x, 0), lane(|v| v.y, 0), lane(|v| v.z, 0));
        let (bx, by, bz) = (lane(|v| v.x, 1), lane(|v| v.y, 1), lane(|v| v.z, 1));
        let (cx, cy, cz) = (ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx);
        let sn = (cx * cx + cy * cy + cz * cz).sqrt();
        let th = lanes::atan2_pos_k(sn, ax * bx + ay * by + az * bz, &s.atan_k);
        let (nx, ny, nz) = ((cx / sn).to_array(), (cy / sn).to_array(), (cz / sn).to_array());
        let (sn, th) = (sn.to_array(), th.to_array());
        for l in 0..2 {
            en[2 * e + l] = DVec3::new(nx[l], ny[l], nz[l]);
            esn[2 * e + l] = sn[l];
            eth[2 * e + l] = th[l];
        }
    }
    let mut out = [[0.0; 4]; 2];
    for (ti, t) in topo.tris.iter().enumerate() {
        let [a, b, c] = t.v.map(|x| x as usize);
        let area2 = (vp[b] - vp[a]).cross(vp[c] - vp[a]).length_squared();
        let size2 = (vp[b] - vp[a]).length_squared().max((vp[c] - vp[a]).length_squared());
        if !(area2 > 1e-24 * size2 * size2) {
            continue; // Degenerate (the centre on an edge): no solid angle.
        }
        let [e0, e1, e2] = t.e.map(|x| x as usize);
        // det[u_a, u_b, u_c] = σ0 sinθ0 (u_a · n_0).
        let det = t.sign[0] * esn[e0] * vu[a].dot(en[e0]);
        let w = if det.abs() < NEAR_PLANE_DET {
            // Nearly coplanar: the careful path (on the triangle, or in its plane outside it).
            match tri_weights([vu[a], vu[b], vu[c]], [vd[a], vd[b], vd[c]], [vp[a], vp[b], vp[c]], eta) {
                Contribution::Weights(w) => w,
                Contribution::OnFace(_) => return None,
                Contribution::Skip => continue,
            }
        } else {
            let n = [en[e0] * t.sign[0], en[e1] * t.sign[1], en[e2] * t.sign[2]];
            let (d01, d12, d20) = (n[0].dot(n[1]), n[1].dot(n[2]), n[2].dot(n[0]));
            let (t0, t1, t2) = (eth[e0], eth[e1], eth[e2]);
            let k2 = 0.5 / det;
            let w = [
                esn[e0] * (t0 + t1 * d01 + t2 * d20) * k2 / vd[a],
                esn[e1] * (t1 + t2 * d12 + t0 * d01) * k2 / vd[b],
                esn[e2] * (t2 + t0 * d20 + t1 * d12) * k2 / vd[c],
            ];
            w.map(|x| if x.is_finite() { x } else { 0.0 })
        };
        let o = &mut out[usize::from(ti >= topo.coarse_from)];
        for k in 0..4 {
            o[k] += w[0] * vb[a][k] + w[1] * vb[b][k] + w[2] * vb[c][k];
        }
    }
    Some((out[0], out[1]))
}

/// Unique edges of the two fans: S (1 + R + 2 (R − 1)) for the fine one with S spokes and R rings, S
/// for the coarse one (80 + 16 for 4 steps and 2 rings).
const FAN_EDGES: usize = 3 * RINGS * 4 * EDGE_STEPS;
const _: () = assert!(FAN_EDGES.is_multiple_of(2), "the fan's edges go two per lane pair");

/// Unnormalised MVC weights of a triangle (unit directions `u`, distances `d` from η to its corners
/// `p`, outward order): w = A⁻¹ m in the mean-vector form w_k = sinθ_k (θ_k + θ_j n_j·n_k + θ_l n_l·n_k)
/// / (2 det[u] d_k), with the on-face / in-plane cases of `mvc`'s robust path.
fn tri_weights(u: [DVec3; 3], d: [f64; 3], p: [DVec3; 3], eta: DVec3) -> Contribution<3> {
    let mut n = [DVec3::ZERO; 3];
    let mut sn = [0.0; 3];
    let mut th = [0.0; 3];
    for k in 0..3 {
        let (j, l) = ((k + 1) % 3, (k + 2) % 3);
        let c = u[j].cross(u[l]);
        sn[k] = c.length();
        th[k] = atan2_pos(sn[k], u[j].dot(u[l]));
        n[k] = c / sn[k];
    }
    let det = u[0].dot(u[1].cross(u[2]));
    if det.abs() < NEAR_PLANE_DET {
        let nrm = (p[1] - p[0]).cross(p[2] - p[0]);
        let b = [
            (p[1] - eta).cross(p[2] - eta).dot(nrm),
            (p[2] - eta).cross(p[0] - eta).dot(nrm),
            (p[0] - eta).cross(p[1] - eta).dot(nrm),
        ];
        let area2 = nrm.length_squared();
        let inside = b.iter().all(|&bk| bk >= -1e-12 * area2);
        if inside && det.abs() < ON_FACE_DET {
            return Contribution::OnFace(b.map(|x| x / area2));
        }
        let max_sin_angle = det.abs() / (sn[0] * sn[1]).min(sn[1] * sn[2]).min(sn[2] * sn[0]);
        if !inside && !(max_sin_angle >= NEAR_PLANE_DET) {
            return Contribution::Skip;
        }
    }
    let k2 = 0.5 / det;
    let mut w = [0.0; 3];
    for k in 0..3 {
        let (j, l) = ((k + 1) % 3, (k + 2) % 3);
        let num = th[k] + th[j] * n[j].dot(n[k]) + th[l] * n[l].dot(n[k]);
        let x = sn[k] * num * k2 / d[k];
        w[k] = if x.is_finite() { x } else { 0.0 };
    }
    Contribution::Weights(w)
}
