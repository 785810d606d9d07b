//! Fast generalized winding number (Barill et al. 2018, "Fast Winding Numbers for Soups and Clouds").
//!
//! Ω(q) = ∫ n·f(x − q) dA with f(y) = y/|y|³. Each BVH node stores the Taylor expansion of f
//! around the area-weighted centroid p̃ of its triangles, up to the Hessian (Barill's order 2):
//! Ω ≈ Σ_i N_i f_i + Σ_ij C_ij ∂_j f_i + ½ Σ_ijk D_ijk ∂_jk f_i at y = p̃ − q, with exact moments
//! N = ∫n dA (dipole), C_ij = ∫ n_i (x−p̃)_j dA, D_ijk = ∫ n_i (x−p̃)_j (x−p̃)_k dA.
//! The expansion is used when |y| > β·r (r = radius of the node's triangles around p̃); otherwise
//! children are visited and leaves are summed exactly. Cost is O(log F) per query instead of O(F).

use super::bvh::Bvh;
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

/// Full moments of one node about its own centre (build-time only).
#[derive(Clone, Copy)]
struct Moments {
    area: f64,
    /// Σ A_t c_t.
    ac: DVec3,
    center: DVec3,
    n: DVec3,
    /// Rows C_i· of C_ij = ∫ n_i (x−p̃)_j dA.
    c: [DVec3; 3],
    /// D_i as [xx, yy, zz, xy, xz, yz], D_ijk = ∫ n_i (x−p̃)_j (x−p̃)_k dA.
    d: [[f64; 6]; 3],
}

/// Precomputes the expansion of every node (#nodes entries, parallel to `bvh.nodes`).
/// Moments are summed bottom-up with the parallel-axis shifts below, so the cost is O(F)
/// plus one O(F log F) pass of corner distances for the radii.
pub(crate) fn build(bvh: &Bvh) -> Vec<WnNode> {
    let nn = bvh.nodes.len();
    let zero = Moments { area: 0.0, ac: DVec3::ZERO, center: DVec3::ZERO, n: DVec3::ZERO, c: [DVec3::ZERO; 3], d: [[0.0; 6]; 3] };
    let mut mom = vec![zero; nn];
    // Children have larger indices than their parent (depth-first order): go backwards.
    for i in (0..nn).rev() {
        let node = &bvh.nodes[i];
        let fallback = (node.lo + node.hi) * 0.5;
        let m = if node.is_leaf() {
            let (s, e) = (node.start as usize, (node.start + node.count) as usize);
            let tn: Vec<(DVec3, DVec3)> = bvh.tris[s..e]
                .iter()
                .map(|[a, b, c]| (0.5 * (*b - *a).cross(*c - *a), (*a + *b + *c) / 3.0))
                .collect();
            let mut m = zero;
            for &(nt, ct) in &tn {
                let a = nt.length();
                m.area += a;
                m.ac += a * ct;
                m.n += nt;
            }
            m.center = centre(m.area, m.ac, fallback);
            for (k, &(nt, ct)) in tn.iter().enumerate() {
                let dc = ct - m.center;
                for r in 0..3 {
                    m.c[r] += nt[r] * dc;
                }
                // (1/A)∫_T x xᵀ dA = (Σ v vᵀ + s sᵀ)/12 with v the corners relative to p̃, s = Σ v.
                let [v0, v1, v2] = bvh.tris[s + k].map(|v| v - m.center);
                let mut sm = [0.0; 6];
                for v in [v0, v1, v2, v0 + v1 + v2] {
                    sm[0] += v.x * v.x;
                    sm[1] += v.y * v.y;
                    sm[2] += v.z * v.z;
                    sm[3] += v.x * v.y;
                    sm[4] += v.x * v.z;
                    sm[5] += v.y * v.z;
                }
                for r in 0..3 {
                    for (dj, sj) in m.d[r].iter_mut().zip(sm) {
                        *dj += nt[r] * sj / 12.0;
                    }
                }
            }
            m
        } else {
            let (l, r) = (mom[i + 1], mom[node.start as usize]);
            let mut m = zero;
            m.area = l.area + r.area;
            m.ac = l.ac + r.ac;
            m.n = l.n + r.n;
            m.center = centre(m.area, m.ac, fallback);
            for ch in [l, r] {
                shift_add(&mut m, &ch);
            }
            m
        };
        mom[i] = m;
    }
    let mut out = Vec::with_capacity(nn);
    for (i, m) in mom.iter().enumerate() {
        let (s, e) = bvh.ranges[i];
        let mut r2: f64 = 0.0;
        for t in &bvh.tris[s as usize..e as usize] {
            for v in t {
                r2 = r2.max((*v - m.center).length_squared());
            }
        }
        out.push(reduce(m, r2.sqrt()));
    }
    out
}

fn centre(area: f64, ac: DVec3, fallback: DVec3) -> DVec3 {
    let c = ac / area;
    if area > 0.0 && c.is_finite() {
        c
    } else {
        fallback
    }
}

/// Adds a child's moments, moved from its centre to `m.center`: with δ = p̃_c − p̃,
/// C_ij += C_c,ij + N_c,i δ_j and D_ijk += D_c,ijk + C_c,ij δ_k + δ_j C_c,ik + N_c,i δ_j δ_k.
fn shift_add(m: &mut Moments, ch: &Moments) {
    let dl = ch.center - m.center;
    for i in 0..3 {
        let ci = ch.c[i];
        let ni = ch.n[i];
        m.c[i] += ci + ni * dl;
        let add = [
            2.0 * ci.x * dl.x + ni * dl.x * dl.x,
            2.0 * ci.y * dl.y + ni * dl.y * dl.y,
            2.0 * ci.z * dl.z + ni * dl.z * dl.z,
            ci.x * dl.y + dl.x * ci.y + ni * dl.x * dl.y,
            ci.x * dl.z + dl.x * ci.z + ni * dl.x * dl.z,
            ci.y * dl.z + dl.y * ci.z + ni * dl.y * dl.z,
        ];
        for ((dj, cj), aj) in m.d[i].iter_mut().zip(ch.d[i]).zip(add) {
            *dj += cj + aj;
        }
    }
}

/// Reduces C and D_i to the polynomial coefficients [`expansion`] uses.
fn reduce(m: &Moments, r: f64) -> WnNode {
    let (c, d) = (&m.c, &m.d);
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
    WnNode { center: m.center, r, n: m.n, tr_c: c[0].x + c[1].y + c[2].z, c2, w2: 2.0 * u + t, c3 }
}

/// Winding number at `q` with accuracy parameter `beta` (expansion used beyond β·r).
pub(crate) fn eval(bvh: &Bvh, wn: &[WnNode], q: DVec3, beta: f64) -> f64 {
    let beta2 = beta * beta;
    let mut omega = 0.0;
    bvh.walk(|node| {
        let w = &wn[node];
        let y = w.center - q;
        let d2 = y.length_squared();
        let n = &bvh.nodes[node];
        if d2 > beta2 * w.r * w.r {
            omega += expansion(w, y, d2);
            false
        } else if n.is_leaf() {
            let s = n.start as usize;
            for k in s..s + n.count as usize {
                let [a, b, c] = bvh.tris[k];
                omega += solid_angle(q, a, b, c);
            }
            false
        } else {
            true
        }
    });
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
