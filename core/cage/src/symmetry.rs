//! Symmetry (thesis §4.1.4): a reflection plane Π of the mesh, then the sections are made
//! symmetric about it.
//!
//! # Plane detection
//! The thesis uses [PLPZ12]; we use the classic extrinsic shortcut: the three planes through the
//! area-weighted centroid orthogonal to the principal axes of the surface, each refined by a few
//! ICP steps (reflect samples, take their closest surface points q, re-fit n ∝ Σ ±(p − q) and
//! the offset from the midpoints (p + q)/2; the search on a third of the samples, see [`detect`]).
//! Its error is the mean distance of the reflected samples to the surface divided by the bbox
//! diagonal; the best plane is used when its error is
//! under a threshold (a setting).
//!
//! # Symmetrising sections (exactly as §4.1.4)
//! Each section Q_i is reflected and matched to the closest section Q_j, testing every vertex
//! pairing (the n cyclic shifts, both directions: reflection reverses the turning sense); pairs
//! are taken greedily by cost, each section once, and only when the mean vertex distance is under
//! the sections' size (mean vertex distance to their centroid): a bending node on one arm only has
//! no partner. For i ≠ j the average of Q_j and Q_i^Π replaces Q_j and its reflection replaces Q_i.
//! A self-matched section (i = j) is
//! crossed by Π: the pairing is a reversal k ↔ c − k; its fixed vertices are put on Π and the
//! other pairs are averaged — the thesis's two cases (two vertices on Π; two edges not crossing
//! Π) for n = 4, and the same rule for any n.

use crate::section::Section;
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::TriMesh;
use glam::DVec3;

/// The plane n·x = d (n unit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    pub normal: DVec3,
    pub offset: f64,
}

impl Plane {
    pub fn reflect(&self, p: DVec3) -> DVec3 {
        p - 2.0 * (self.normal.dot(p) - self.offset) * self.normal
    }
    pub fn project(&self, p: DVec3) -> DVec3 {
        p - (self.normal.dot(p) - self.offset) * self.normal
    }
    pub fn signed_distance(&self, p: DVec3) -> f64 {
        self.normal.dot(p) - self.offset
    }
}

/// The best reflection plane found and its error (mean distance of the reflected surface
/// samples to the surface / bbox diagonal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Detected {
    pub plane: Plane,
    pub error: f64,
}

/// Best reflection plane of `mesh` (V: #V×3, F: #F×3; `q` its query) by the module's method.
/// `samples` surface vertices (evenly strided) are used (e.g. 400; the search uses a third of
/// them). None for an empty mesh.
pub fn detect(mesh: &TriMesh, q: &MeshQuery, samples: usize) -> Option<Detected> {
    let nv = mesh.num_vertices();
    if nv == 0 || mesh.num_faces() == 0 {
        return None;
    }
    let stride = nv.div_ceil(samples.max(8)).max(1);
    let pts: Vec<DVec3> = mesh.positions.iter().step_by(stride).copied().collect();
    // area-weighted centroid and covariance of the face centroids
    let (mut area, mut c) = (0.0, DVec3::ZERO);
    for f in 0..mesh.num_faces() {
        let [a, b, cc] = mesh.tri(f);
        let w = 0.5 * (b - a).cross(cc - a).length();
        area += w;
        c += w * (a + b + cc) / 3.0;
    }
    if !(area > 0.0) {
        return None;
    }
    c /= area;
    // exact second moment of the surface, ∫ x xᵀ dA = Σ A/12 (aaᵀ + bbᵀ + ccᵀ + ssᵀ), s = a + b + c:
    // independent of how planar faces are triangulated, so a mirrored mesh gives its exact plane
    let mut m = [[0.0f64; 3]; 3];
    for f in 0..mesh.num_faces() {
        let [a, b, cc] = mesh.tri(f).map(|p| p - c);
        let w = 0.5 * (b - a).cross(cc - a).length() / (12.0 * area);
        let s = a + b + cc;
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += w * (a[i] * a[j] + b[i] * b[j] + cc[i] * cc[j] + s[i] * s[j]);
            }
        }
    }
    let (_, axes) = crate::pca::symmetric_eigen(m);
    let diag = mesh.bbox_diagonal().max(1e-300);
    // The search runs on a third of the samples: each principal plane refined by up to 3 ICP
    // passes (refining only the best unrefined one picks the wrong axis on the ogre). The planes
    // within FINAL× the best search error are then finished on all samples (one more pass, kept
    // when it lowers the error), and the reported error is the mean over all samples.
    let coarse: Vec<DVec3> = pts.iter().step_by(3).copied().collect();
    let mut refined: Vec<(Plane, f64)> = Vec::with_capacity(3);
    for n in axes {
        let mut pl = Plane { normal: n, offset: n.dot(c) };
        let (mut err, mut next) = icp_step(&pl, &coarse, q);
        for _ in 0..3 {
            let Some(cand) = next else { break };
            let (e2, n2) = icp_step(&cand, &coarse, q);
            if e2 >= err {
                break;
            }
            (pl, err, next) = (cand, e2, n2);
        }
        refined.push((pl, err));
    }
    let lo = refined.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    let mut best: Option<Detected> = None;
    for (pl, _) in refined.into_iter().filter(|r| r.1 <= FINAL * lo) {
        let (err, next) = icp_step(&pl, &pts, q);
        let mut d = Detected { plane: pl, error: err / diag };
        if let Some(cand) = next {
            let (e2, _) = icp_step(&cand, &pts, q);
            if e2 < err {
                d = Detected { plane: cand, error: e2 / diag };
            }
        }
        if best.is_none_or(|b| d.error < b.error) {
            best = Some(d);
        }
    }
    best
}

/// Planes whose search error is within this factor of the best one are finished (see [`detect`]).
const FINAL: f64 = 1.5;

/// One ICP pass for a reflection plane: (mean distance of the reflected samples to the surface,
/// the refined plane — None when it degenerates).
fn icp_step(pl: &Plane, pts: &[DVec3], q: &MeshQuery) -> (f64, Option<Plane>) {
    let mut n = DVec3::ZERO;
    let mut err = 0.0;
    let mut mids = Vec::with_capacity(pts.len());
    // closest points in parallel, sums in point order (the same bits as a serial loop)
    let closest = crate::par::map(pts, |&p| q.closest_point(pl.reflect(p)).point);
    for (&p, c) in pts.iter().zip(closest) {
        let r = pl.reflect(p);
        err += (r - c).length();
        let d = p - c;
        n += if d.dot(pl.normal) >= 0.0 { d } else { -d };
        mids.push(0.5 * (p + c));
    }
    let err = err / pts.len().max(1) as f64;
    let Some(n) = n.try_normalize() else { return (err, None) };
    let d = mids.iter().map(|m| n.dot(*m)).sum::<f64>() / mids.len() as f64;
    (err, Some(Plane { normal: n, offset: d }))
}

/// What [`symmetrize`] did: matched pairs (i, j, σ: vertex k of j ↔ vertex σ[k] of i), self-matched
/// sections (i, σ), and the resulting mirror of every section vertex (section, vertex).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Matching {
    pub pairs: Vec<(u32, u32, Vec<u32>)>,
    pub selfs: Vec<(u32, Vec<u32>)>,
    /// mirror[i][k] = Some((j, l)): vertex k of section i mirrors vertex l of section j.
    pub mirror: Vec<Vec<Option<(u32, u32)>>>,
}

/// Pairing cost of reflected section `a` against `b`: the best σ (#n, vertex k of b ↔ σ[k] of a)
/// over shifts and (unless `reverse_only`) both directions, and its summed distance.
fn pairing(a: &[DVec3], b: &[DVec3], pl: &Plane, reverse_only: bool) -> (f64, Vec<u32>) {
    let n = a.len();
    let ra: Vec<DVec3> = a.iter().map(|&p| pl.reflect(p)).collect();
    let mut best = (f64::INFINITY, Vec::new());
    for dir in [false, true] {
        if reverse_only && !dir {
            continue;
        }
        for s in 0..n {
            let sigma: Vec<u32> = (0..n).map(|k| if dir { (s + n - k) % n } else { (k + s) % n } as u32).collect();
            let cost: f64 = (0..n).map(|k| (b[k] - ra[sigma[k] as usize]).length()).sum();
            if cost < best.0 {
                best = (cost, sigma);
            }
        }
    }
    best
}

fn size(p: &[DVec3]) -> f64 {
    let c = p.iter().copied().sum::<DVec3>() / p.len() as f64;
    p.iter().map(|q| (*q - c).length()).sum::<f64>() / p.len() as f64
}

/// Make the sections symmetric about `pl` (module docs). Sections must all have n vertices.
pub fn symmetrize(sections: &mut [Section], pl: &Plane) -> Matching {
    let m = sections.len();
    let mut cands: Vec<(f64, usize, usize, Vec<u32>)> = Vec::new();
    for i in 0..m {
        let mut best: Option<(f64, usize, Vec<u32>)> = None;
        for j in 0..m {
            let (c, sg) = pairing(&sections[i].points, &sections[j].points, pl, i == j);
            if best.as_ref().is_none_or(|b| c < b.0) {
                best = Some((c, j, sg));
            }
        }
        if let Some((c, j, sg)) = best {
            let n = sections[i].points.len() as f64;
            let tol = size(&sections[i].points).max(size(&sections[j].points));
            if c / n <= tol {
                cands.push((c, i, j, sg));
            }
        }
    }
    cands.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut used = vec![false; m];
    let mut out =
        Matching { mirror: sections.iter().map(|s| vec![None; s.points.len()]).collect(), ..Default::default() };
    for (_, i, j, sigma) in cands {
        if used[i] || used[j] {
            continue;
        }
        used[i] = true;
        used[j] = true;
        let n = sigma.len();
        if i == j {
            let q = sections[i].points.clone();
            let mut p = q.clone();
            for k in 0..n {
                let l = sigma[k] as usize;
                if l == k {
                    p[k] = pl.project(q[k]);
                } else if k < l {
                    p[k] = 0.5 * (q[k] + pl.reflect(q[l]));
                    p[l] = pl.reflect(p[k]);
                }
                out.mirror[i][k] = Some((i as u32, l as u32));
            }
            sections[i].points = p;
            out.selfs.push((i as u32, sigma));
        } else {
            let (qi, qj) = (sections[i].points.clone(), sections[j].points.clone());
            let mut pi = qi.clone();
            let mut pj = qj.clone();
            for k in 0..n {
                let l = sigma[k] as usize;
                pj[k] = 0.5 * (qj[k] + pl.reflect(qi[l]));
                pi[l] = pl.reflect(pj[k]);
                out.mirror[j][k] = Some((i as u32, l as u32));
                out.mirror[i][l] = Some((j as u32, k as u32));
            }
            sections[i].points = pi;
            sections[j].points = pj;
            out.pairs.push((i as u32, j as u32, sigma));
        }
    }
    out
}
