//! Fast generalized winding number (Barill et al. 2018, "Fast Winding Numbers for Soups and Clouds").
//!
//! Ω(q) = ∫ n·f(x − q) dA with f(y) = y/|y|³. Each BVH node stores the Taylor expansion of f
//! around the area-weighted centroid p̃ of its triangles, up to the Hessian (Barill's order 2):
//! Ω ≈ Σ_i N_i f_i + Σ_ij C_ij ∂_j f_i + ½ Σ_ijk D_ijk ∂_jk f_i at y = p̃ − q, with exact moments
//! N = ∫n dA (dipole), C_ij = ∫ n_i (x−p̃)_j dA, D_ijk = ∫ n_i (x−p̃)_j (x−p̃)_k dA.
//! The expansion is used when |y| > β·r (r = radius of the node's triangles around p̃); otherwise
//! children are visited and leaves are summed exactly. Cost is O(log F) per query instead of O(F).

use super::bvh::{Bvh, STACK};
use super::solid_angle;
use crate::DVec3;

const FOUR_PI: f64 = 4.0 * std::f64::consts::PI;

/// One node's expansion, reduced to polynomial coefficients in y (216 bytes).
#[derive(Clone, Copy, Debug)]
pub(crate) struct WnNode {
    /// Area-weighted centroid p̃ of the node's triangles.
    pub center: DVec3,
    /// Max distance from p̃ to any corner of the node's triangles.
    pub r: f64,
    /// N: Σ of vector areas ½(b−a)×(c−a).
    pub n: DVec3,
    /// tr(C).
    pub tr_c: f64,
    /// yᵀCy = Σ c2·[x², y², z², xy, xz, yz].
    pub c2: [f64; 6],
    /// 2u + t (see [`expansion`]).
    pub w2: DVec3,
    /// Σ_i y_i yᵀD_i y = Σ c3·[x³, y³, z³, x²y, x²z, y²x, y²z, z²x, z²y, xyz].
    pub c3: [f64; 10],
}

/// Precomputes the expansion of every node (#nodes entries, parallel to `bvh.nodes`).
pub(crate) fn build(bvh: &Bvh) -> Vec<WnNode> {
    // Per-triangle vector area and centroid.
    let tri_n: Vec<DVec3> = bvh.tris.iter().map(|[a, b, c]| 0.5 * (*b - *a).cross(*c - *a)).collect();
    let tri_c: Vec<DVec3> = bvh.tris.iter().map(|[a, b, c]| (*a + *b + *c) / 3.0).collect();
    let mut out = Vec::with_capacity(bvh.nodes.len());
    for (i, node) in bvh.nodes.iter().enumerate() {
        let (s, e) = bvh.ranges[i];
        let (s, e) = (s as usize, e as usize);
        let mut area = 0.0;
        let mut ac = DVec3::ZERO;
        let mut n = DVec3::ZERO;
        for k in s..e {
            let a = tri_n[k].length();
            area += a;
            ac += a * tri_c[k];
            n += tri_n[k];
        }
        let center = if area > 0.0 && (ac / area).is_finite() { ac / area } else { (node.lo + node.hi) * 0.5 };
        let mut c = [DVec3::ZERO; 3];
        let mut dm = [[0.0; 6]; 3];
        let mut r2: f64 = 0.0;
        for k in s..e {
            let d = tri_c[k] - center;
            let nt = tri_n[k];
            c[0] += nt.x * d;
            c[1] += nt.y * d;
            c[2] += nt.z * d;
            // (1/A)∫_T x xᵀ dA = (Σ v vᵀ + s sᵀ)/12 with v the corners relative to p̃, s = Σ v.
            let [v0, v1, v2] = bvh.tris[k].map(|v| v - center);
            let sv = v0 + v1 + v2;
            let mut m = [0.0; 6];
            for v in [v0, v1, v2, sv] {
                m[0] += v.x * v.x;
                m[1] += v.y * v.y;
                m[2] += v.z * v.z;
                m[3] += v.x * v.y;
                m[4] += v.x * v.z;
                m[5] += v.y * v.z;
            }
            for i in 0..3 {
                for j in 0..6 {
                    dm[i][j] += nt[i] * m[j] / 12.0;
                }
            }
            for v in [v0, v1, v2] {
                r2 = r2.max(v.length_squared());
            }
        }
        // Reduce C (rows c[i] = C_i·) and D_i ([xx, yy, zz, xy, xz, yz]) to coefficients.
        let d = &dm;
        let c2 = [c[0].x, c[1].y, c[2].z, c[0].y + c[1].x, c[0].z + c[2].x, c[1].z + c[2].y];
        let u = DVec3::new(d[0][0] + d[1][3] + d[2][4], d[0][3] + d[1][1] + d[2][5], d[0][4] + d[1][5] + d[2][2]);
        let t = DVec3::new(d[0][0] + d[0][1] + d[0][2], d[1][0] + d[1][1] + d[1][2], d[2][0] + d[2][1] + d[2][2]);
        let c3 = [
            d[0][0],
            d[1][1],
            d[2][2],
            2.0 * d[0][3] + d[1][0],
            2.0 * d[0][4] + d[2][0],
            d[0][1] + 2.0 * d[1][3],
            2.0 * d[1][5] + d[2][1],
            d[0][2] + 2.0 * d[2][4],
            d[1][2] + 2.0 * d[2][5],
            2.0 * (d[0][5] + d[1][4] + d[2][3]),
        ];
        out.push(WnNode { center, r: r2.sqrt(), n, tr_c: c[0].x + c[1].y + c[2].z, c2, w2: 2.0 * u + t, c3 });
    }
    out
}

/// Winding number at `q` with accuracy parameter `beta` (expansion used beyond β·r).
pub(crate) fn eval(bvh: &Bvh, wn: &[WnNode], q: DVec3, beta: f64) -> f64 {
    if bvh.nodes.is_empty() {
        return 0.0;
    }
    let beta2 = beta * beta;
    let mut omega = 0.0;
    let mut stack = [0u32; STACK];
    let mut sp = 0usize;
    let mut node = 0usize;
    loop {
        let w = &wn[node];
        let y = w.center - q;
        let d2 = y.length_squared();
        let n = &bvh.nodes[node];
        if d2 > beta2 * w.r * w.r {
            omega += expansion(w, y, d2);
        } else if n.is_leaf() {
            let s = n.start as usize;
            for k in s..s + n.count as usize {
                let [a, b, c] = bvh.tris[k];
                omega += solid_angle(q, a, b, c);
            }
        } else {
            stack[sp] = n.start;
            sp += 1;
            node += 1;
            continue;
        }
        if sp == 0 {
            break;
        }
        sp -= 1;
        node = stack[sp] as usize;
    }
    omega / FOUR_PI
}

/// Far-field solid angle of one node seen from q, y = p̃ − q, d2 = |y|² = ρ².
///
/// With f(y) = y/ρ³: ∂_j f_i = δ_ij/ρ³ − 3y_iy_j/ρ⁵ and
/// ∂_jk f_i = −3(δ_ij y_k + δ_ik y_j + δ_jk y_i)/ρ⁵ + 15 y_iy_jy_k/ρ⁷, so
/// Ω ≈ [N·y + tr C − 3yᵀCy/ρ² + ½(−3(2u + t)·y + 15 Σ_i y_i yᵀD_i y/ρ²)/ρ²]/ρ³
/// with u_k = Σ_i D_iik, t_i = tr D_i.
#[inline]
fn expansion(w: &WnNode, y: DVec3, d2: f64) -> f64 {
    let inv_d2 = 1.0 / d2;
    let inv_d3 = inv_d2 * inv_d2.sqrt();
    let (x, yy, z) = (y.x, y.y, y.z);
    let (xx, y2, zz) = (x * x, yy * yy, z * z);
    let c = &w.c2;
    let ycy = c[0] * xx + c[1] * y2 + c[2] * zz + c[3] * x * yy + c[4] * x * z + c[5] * yy * z;
    let o1 = w.n.dot(y) + w.tr_c - 3.0 * ycy * inv_d2;
    let k = &w.c3;
    let cubic = x * (k[0] * xx + k[3] * x * yy + k[4] * x * z + k[5] * y2 + k[7] * zz + k[9] * yy * z)
        + yy * (k[1] * y2 + k[6] * yy * z + k[8] * zz)
        + k[2] * zz * z;
    let o2 = 0.5 * (-3.0 * w.w2.dot(y) + 15.0 * cubic * inv_d2) * inv_d2;
    (o1 + o2) * inv_d3
}
