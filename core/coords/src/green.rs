//! Green Coordinates for closed triangle cages (Lipman, Levin, Cohen-Or 2008, Algorithm 1).
//!
//! For η inside the cage, with G(ξ,η) = −1/(4π|ξ−η|) and outward unit normals n_j:
//! φ_i(η) = ∫_{N(v_i)} Γ_i(ξ) ∂G/∂n(ξ,η) dξ (per cage vertex), ψ_j(η) = −∫_{t_j} G(ξ,η) dξ (per face),
//! and η = Σ φ_i v_i + Σ ψ_j n_j (Green's third identity applied to the linear functions).
//! The integrals are evaluated in closed form with the paper's GCTriInt (angles via atan2 for accuracy).
//!
//! Points outside the cage (Σφ ≈ 0 there) get the paper's exterior extension across the nearest face t_j:
//! φ_{j,k} += α_k, ψ_j += α_4 where η = Σ_k α_k v_{j,k} + α_4 n_j, Σ_k α_k = 1 — continuous across t_j and
//! still linear-reproducing, so the ~2 % of a character sticking out of its cage follows the face.
//!
//! Output: #P×(#C+#F) row-major, φ columns then ψ columns (triangles in `Cage::triangles` order).

use crate::mvc::check_rows;
use crate::{Cage, CoordsError};
use cagelab_mesh::query::closest_point_on_triangle;
use glam::DVec3;
use std::f64::consts::PI;
use std::ops::Range;

/// Green coordinates of all `points` (P: #P×3). Returns #P×(#C+#F): φ then ψ per row.
pub fn green(cage: &Cage, points: &[DVec3], progress: &mut dyn FnMut(f64)) -> Result<Vec<f64>, CoordsError> {
    green_rows(cage, points, 0..points.len(), progress)
}

/// Green coordinates for the rows `rows` of `points` only (worker-pool chunks).
/// Returns #rows×(#C+#F) row-major.
pub fn green_rows(
    cage: &Cage,
    points: &[DVec3],
    rows: Range<usize>,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<f64>, CoordsError> {
    check_rows(points.len(), &rows)?;
    cage.check_closed()?;
    let gc = GreenCage::new(cage);
    let cols = gc.columns();
    let nc = cage.num_vertices();
    let n = rows.len();
    let mut out = vec![0.0; n * cols];
    let mut scratch = GreenScratch::default();
    let step = (n / 100).max(1);
    for r in 0..n {
        let x = points[rows.start + r];
        let row = &mut out[r * cols..(r + 1) * cols];
        let (phi, psi) = row.split_at_mut(nc);
        gc.point(x, phi, psi, &mut scratch);
        if (r + 1) % step == 0 {
            progress((r + 1) as f64 / n as f64);
        }
    }
    progress(1.0);
    Ok(out)
}

/// Per-cage data for the fast path: outward triangles, unit normals, unique edges and, per face, its
/// edges (index, +1 if stored in the face's direction l → l+1, −1 if reversed).
pub struct GreenCage {
    pos: Vec<DVec3>,
    tris: Vec<[u32; 3]>,
    normals: Vec<DVec3>,
    edges: Vec<[u32; 2]>,
    face_edges: Vec<[(u32, f64); 3]>,
    diag: f64,
}

/// Reusable per-point buffers.
#[derive(Default)]
pub struct GreenScratch {
    v: Vec<DVec3>,
    ii: Vec<f64>,
    ne: Vec<DVec3>,
}

impl GreenCage {
    pub fn new(cage: &Cage) -> Self {
        let tris = cage.outward_triangles();
        let normals = face_normals(&cage.positions, &tris);
        let mut map = std::collections::HashMap::new();
        let mut edges = Vec::new();
        let face_edges = tris
            .iter()
            .map(|t| {
                let mut fe = [(0u32, 1.0); 3];
                for l in 0..3 {
                    let (a, b) = (t[l], t[(l + 1) % 3]);
                    let key = (a.min(b), a.max(b));
                    let id = *map.entry(key).or_insert_with(|| {
                        edges.push([key.0, key.1]);
                        (edges.len() - 1) as u32
                    });
                    fe[l] = (id, if a < b { 1.0 } else { -1.0 });
                }
                fe
            })
            .collect();
        GreenCage { pos: cage.positions.clone(), tris, normals, edges, face_edges, diag: cage.bbox_diagonal() }
    }

    /// Columns of a row: #C + #F.
    pub fn columns(&self) -> usize {
        self.pos.len() + self.tris.len()
    }

    /// φ (#C) and ψ (#F) of one point η (overwritten). Same values as [`green_point_reference`]; the
    /// edge integrals II (η, a, b) are computed once per edge, angles come from dot/cross products
    /// (no acos/sin/cos), and the two logarithms of each GCTriInt are merged into one.
    ///
    /// The closed forms lose accuracy very near the cage (Σφ off by up to 1e-2 within 1e-6·diag of a
    /// vertex, 0·log 0 on it). When a row is non-finite or |Σφ − 1| > 1e-8 and η is within 1e-2·diag of
    /// the nearest face j (closest point q), it is evaluated at η' = q + 1e-6 (centroid − q) − δ n_j just
    /// inside, with δ = 1e-4, 1e-3, 1e-2 ·diag until Σφ(η') is accurate, and moved back with face j's
    /// affine coordinates: φ += α(η) − α(η'), ψ_j += α_4(η) − α_4(η'). Σφ = 1 and the reproduction
    /// of η stay exact; the weights are those of a point ≤ 1e-2·diag away, corrected to first order.
    pub fn point(&self, eta: DVec3, phi: &mut [f64], psi: &mut [f64], s: &mut GreenScratch) {
        self.point_closed_form(eta, phi, psi, s);
        if self.accurate(phi, psi) {
            return;
        }
        let j = nearest_face(&self.pos, &self.tris, eta);
        let t = self.tris[j];
        let [a, b, c] = t.map(|i| self.pos[i as usize]);
        let q = closest_point_on_triangle(eta, a, b, c);
        if (q - eta).length() > 1e-2 * self.diag {
            return; // Far from the cage: nothing better to offer.
        }
        let centroid = (a + b + c) / 3.0;
        let mut inner = eta;
        for delta in [1e-4, 1e-3, 1e-2] {
            inner = q + (centroid - q) * 1e-6 - self.normals[j] * (delta * self.diag);
            self.point_closed_form(inner, phi, psi, s);
            if self.accurate(phi, psi) {
                break;
            }
        }
        let a_eta = affine_coords(&self.pos, t, self.normals[j], eta);
        let a_in = affine_coords(&self.pos, t, self.normals[j], inner);
        add_affine(t, j, a_eta, 1.0, phi, psi);
        add_affine(t, j, a_in, -1.0, phi, psi);
    }

    fn accurate(&self, phi: &[f64], psi: &[f64]) -> bool {
        let sum: f64 = phi.iter().sum();
        (sum - 1.0).abs() <= 1e-8 && phi.iter().chain(psi.iter()).all(|v| v.is_finite())
    }

    fn point_closed_form(&self, eta: DVec3, phi: &mut [f64], psi: &mut [f64], s: &mut GreenScratch) {
        phi.fill(0.0);
        psi.fill(0.0);
        s.v.clear();
        s.v.extend(self.pos.iter().map(|p| *p - eta));
        s.ii.clear();
        s.ne.clear();
        for &[a, b] in &self.edges {
            let (va, vb) = (s.v[a as usize], s.v[b as usize]);
            s.ii.push(tri_int_apex(vb, va));
            s.ne.push(vb.cross(va).normalize_or_zero());
        }
        for (j, t) in self.tris.iter().enumerate() {
            let n = self.normals[j];
            let v = t.map(|i| s.v[i as usize]);
            let h = v[0].dot(n);
            let p = h * n;
            let mut sum_i = 0.0;
            let mut w = DVec3::ZERO;
            let mut nn = [DVec3::ZERO; 3];
            for l in 0..3 {
                let (a, b) = (v[l], v[(l + 1) % 3]);
                let sl = (a - p).cross(b - p).dot(n).signum();
                sum_i += sl * tri_int_foot(p, a, b, h * h);
                let (e, sign) = self.face_edges[j][l];
                nn[l] = s.ne[e as usize] * sign;
                w += nn[l] * s.ii[e as usize];
            }
            let big_i = -sum_i.abs();
            psi[j] = -big_i;
            w += n * big_i;
            if w.length_squared() > 1e-300 {
                for l in 0..3 {
                    let nl = nn[(l + 1) % 3];
                    let den = nl.dot(v[l]);
                    if den != 0.0 {
                        phi[t[l] as usize] += nl.dot(w) / den;
                    }
                }
            }
        }
        exterior_extension(&self.pos, &self.tris, &self.normals, eta, phi, psi);
    }
}

/// atan for any sign, through the vectorisable Cephes atan of the MVC kernel.
#[inline]
fn fast_atan(x: f64) -> f64 {
    crate::mvc::atan2_pos(x.abs(), 1.0).copysign(x)
}

/// GCTriInt(p, v1, v2, 0) for p the foot of η = 0 on the face plane, c = |p|² = `c`.
fn tri_int_foot(p: DVec3, v1: DVec3, v2: DVec3, c: f64) -> f64 {
    let e = v2 - v1;
    let f = p - v1;
    let g = v1 - p;
    let hh = v2 - p;
    let gxh = g.cross(hh).length();
    let (le, lf, lg, lh) = (e.length(), f.length(), g.length(), hh.length());
    let scale = le.max(lf).max(lh);
    if gxh <= 1e-14 * scale * scale || scale == 0.0 {
        return 0.0;
    }
    let exf = e.cross(f).length();
    let (sa, ca) = (exf / (le * lf), e.dot(f) / (le * lf));
    let (sb, cb) = (gxh / (lg * lh), g.dot(hh) / (lg * lh));
    let beta = crate::mvc::atan2_pos(gxh, g.dot(hh));
    let lambda = (exf / le) * (exf / le);
    // θ1 = π − α, θ2 = π − α − β.
    let (s1, c1) = (sa, -ca);
    let (s2, c2) = (sa * cb + ca * sb, -(ca * cb - sa * sb));
    let sc = c.sqrt();
    let sl = lambda.sqrt();
    let term = |sn: f64, cs: f64| -> (f64, f64) {
        let t1 = 2.0 * sc * fast_atan(sc * cs / (lambda + sn * sn * c).sqrt());
        let inner = 1.0 - 2.0 * c * cs / (c * (1.0 + cs) + lambda + (lambda * lambda + lambda * c * sn * sn).sqrt());
        (t1, 2.0 * sl * sn * sn / ((1.0 - cs) * (1.0 - cs)) * inner)
    };
    let (a1, l1) = term(s1, c1);
    let (a2, l2) = term(s2, c2);
    let logs = if sl > 0.0 { sl * (l1 / l2).ln() } else { 0.0 };
    let diff = -0.5 * ((a1 - a2) + logs);
    -1.0 / (4.0 * PI) * (diff - sc * beta).abs()
}

/// GCTriInt(0, v1, v2, 0): η = 0 at the apex, c = 0, so only the logarithm is left:
/// −1/(4π) |√λ ln(S1(1−C2) / (S2(1−C1)))|.
fn tri_int_apex(v1: DVec3, v2: DVec3) -> f64 {
    let e = v2 - v1;
    let f = -v1;
    let (le, lf, lh) = (e.length(), f.length(), v2.length());
    let g_x_h = v1.cross(v2).length();
    let scale = le.max(lf).max(lh);
    if g_x_h <= 1e-14 * scale * scale || scale == 0.0 {
        return 0.0;
    }
    let exf = e.cross(f).length();
    let (sa, ca) = (exf / (le * lf), e.dot(f) / (le * lf));
    let (sb, cb) = (g_x_h / (lf * lh), v1.dot(v2) / (lf * lh));
    let sl = exf / le;
    let (s1, c1) = (sa, -ca);
    let (s2, c2) = (sa * cb + ca * sb, -(ca * cb - sa * sb));
    -1.0 / (4.0 * PI) * (sl * ((s1 * (1.0 - c2)) / (s2 * (1.0 - c1))).ln()).abs()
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
