//! Proxy mesh for large characters (thesis §4.3.2): quadric error decimation (Garland & Heckbert
//! 1997). Above a face count the skeleton, field and base complex are computed on the proxy;
//! inflation and the validity check always use the full mesh.
//!
//! Edge collapses in order of quadric error, to the point minimising the summed quadric (the
//! edge's best end or midpoint when the 3×3 system is singular). A collapse is refused when it
//! would break the 2-manifold (link condition), flip or nearly flatten a face, or touch a
//! boundary edge, so a closed manifold input stays a closed manifold of the same genus.

use cagelab_mesh::{DVec3, TriMesh};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Default face count above which a proxy is used.
pub const DEFAULT_PROXY_FACES: usize = 50_000;

/// Symmetric 4×4 quadric, upper triangle: [a², ab, ac, ad, b², bc, bd, c², cd, d²].
#[derive(Clone, Copy, Default)]
struct Quadric([f64; 10]);

impl Quadric {
    fn plane(n: DVec3, d: f64, w: f64) -> Quadric {
        let (a, b, c) = (n.x, n.y, n.z);
        Quadric([a * a, a * b, a * c, a * d, b * b, b * c, b * d, c * c, c * d, d * d].map(|x| x * w))
    }
    fn add(&self, o: &Quadric) -> Quadric {
        let mut r = self.0;
        for (x, y) in r.iter_mut().zip(o.0) {
            *x += y;
        }
        Quadric(r)
    }
    fn eval(&self, p: DVec3) -> f64 {
        let q = &self.0;
        let (x, y, z) = (p.x, p.y, p.z);
        q[0] * x * x + 2.0 * q[1] * x * y + 2.0 * q[2] * x * z + 2.0 * q[3] * x + q[4] * y * y + 2.0 * q[5] * y * z
            + 2.0 * q[6] * y
            + q[7] * z * z
            + 2.0 * q[8] * z
            + q[9]
    }
    /// Minimiser of the quadric, when the 3×3 block is well conditioned.
    fn optimum(&self) -> Option<DVec3> {
        let q = &self.0;
        let m = glam::DMat3::from_cols(
            DVec3::new(q[0], q[1], q[2]),
            DVec3::new(q[1], q[4], q[5]),
            DVec3::new(q[2], q[5], q[7]),
        );
        let det = m.determinant();
        let scale = (q[0] + q[4] + q[7]).powi(3);
        if !(det.abs() > 1e-10 * scale) {
            return None;
        }
        let p = m.inverse() * -DVec3::new(q[3], q[6], q[8]);
        p.is_finite().then_some(p)
    }
}

#[derive(PartialEq)]
struct Cand {
    cost: f64,
    u: u32,
    v: u32,
    stamp: u64,
}
impl Eq for Cand {}
impl Ord for Cand {
    fn cmp(&self, o: &Self) -> Ordering {
        o.cost.total_cmp(&self.cost) // min-heap
    }
}
impl PartialOrd for Cand {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// Decimate `mesh` (V: #V×3, F: #F×3) to at most `target_faces` faces (fewer collapses when
/// every remaining one would damage the surface). Returns the proxy (unreferenced vertices
/// removed). A mesh already at or below the target is returned unchanged.
pub fn decimate(mesh: &TriMesh, target_faces: usize) -> TriMesh {
    let nv = mesh.positions.len();
    if mesh.triangles.len() <= target_faces || nv == 0 {
        return mesh.clone();
    }
    let mut pos = mesh.positions.clone();
    let mut faces: Vec<[u32; 3]> = mesh.triangles.clone();
    let mut alive = vec![true; faces.len()];
    let mut vf: Vec<Vec<u32>> = vec![Vec::new(); nv];
    for (f, t) in faces.iter().enumerate() {
        for &v in t {
            if (v as usize) < nv {
                vf[v as usize].push(f as u32);
            }
        }
    }
    let mut quad = vec![Quadric::default(); nv];
    for t in &faces {
        if t.iter().any(|&v| v as usize >= nv) {
            continue;
        }
        let [a, b, c] = t.map(|i| pos[i as usize]);
        let n2 = (b - a).cross(c - a);
        let area = 0.5 * n2.length();
        let Some(n) = n2.try_normalize() else { continue };
        let qf = Quadric::plane(n, -n.dot(a), area);
        for &v in t {
            quad[v as usize] = quad[v as usize].add(&qf);
        }
    }
    let mut stamp = vec![0u64; nv];
    let mut heap = BinaryHeap::new();
    let place = |q: &Quadric, a: DVec3, b: DVec3| -> (DVec3, f64) {
        let mut best = (0.5 * (a + b), q.eval(0.5 * (a + b)));
        for p in [a, b].into_iter().chain(q.optimum()) {
            let c = q.eval(p);
            if c < best.1 {
                best = (p, c);
            }
        }
        best
    };
    let push_edges = |v: u32, vf: &Vec<Vec<u32>>, faces: &Vec<[u32; 3]>, pos: &Vec<DVec3>, quad: &Vec<Quadric>, stamp: &Vec<u64>, heap: &mut BinaryHeap<Cand>| {
        let mut nb: Vec<u32> = vf[v as usize].iter().flat_map(|&f| faces[f as usize]).filter(|&w| w != v).collect();
        nb.sort_unstable();
        nb.dedup();
        for w in nb {
            let q = quad[v as usize].add(&quad[w as usize]);
            let (_, cost) = place(&q, pos[v as usize], pos[w as usize]);
            let (u, x) = if v < w { (v, w) } else { (w, v) };
            heap.push(Cand { cost, u, v: x, stamp: stamp[u as usize] + stamp[x as usize] });
        }
    };
    for v in 0..nv as u32 {
        // Each edge once, from its smaller end.
        let mut nb: Vec<u32> = vf[v as usize].iter().flat_map(|&f| faces[f as usize]).filter(|&w| w > v).collect();
        nb.sort_unstable();
        nb.dedup();
        for w in nb {
            let q = quad[v as usize].add(&quad[w as usize]);
            let (_, cost) = place(&q, pos[v as usize], pos[w as usize]);
            heap.push(Cand { cost, u: v, v: w, stamp: 0 });
        }
    }
    let mut live_faces = faces.len();
    while live_faces > target_faces {
        let Some(c) = heap.pop() else { break };
        let (u, v) = (c.u as usize, c.v as usize);
        if c.stamp != stamp[u] + stamp[v] || vf[u].is_empty() || vf[v].is_empty() {
            continue; // stale
        }
        // Faces on the edge; exactly two for an interior edge of a manifold.
        let shared: Vec<u32> = vf[u].iter().copied().filter(|&f| faces[f as usize].contains(&c.v)).collect();
        if shared.len() != 2 {
            continue;
        }
        // Link condition: the common neighbours of u and v are the two opposite corners only.
        let nbrs = |x: usize| -> Vec<u32> {
            let mut n: Vec<u32> = vf[x].iter().flat_map(|&f| faces[f as usize]).filter(|&w| w as usize != x).collect();
            n.sort_unstable();
            n.dedup();
            n
        };
        let (nu, nvv) = (nbrs(u), nbrs(v));
        let common = nu.iter().filter(|w| nvv.binary_search(w).is_ok()).count();
        if common != 2 {
            continue;
        }
        let q = quad[u].add(&quad[v]);
        let (p, _) = place(&q, pos[u], pos[v]);
        // No face around u or v may flip or collapse to a sliver.
        let ok = vf[u].iter().chain(vf[v].iter()).all(|&f| {
            if shared.contains(&f) {
                return true;
            }
            let t = faces[f as usize];
            let before = t.map(|i| pos[i as usize]);
            let after = t.map(|i| if i as usize == u || i as usize == v { p } else { pos[i as usize] });
            let n0 = (before[1] - before[0]).cross(before[2] - before[0]);
            let n1 = (after[1] - after[0]).cross(after[2] - after[0]);
            n0.dot(n1) > 0.2 * n0.length() * n1.length() && n1.length_squared() > 0.0
        });
        if !ok {
            continue;
        }
        // Collapse v into u.
        pos[u] = p;
        quad[u] = q;
        for &f in &shared {
            alive[f as usize] = false;
            live_faces -= 1;
            for w in faces[f as usize] {
                if w as usize != v {
                    vf[w as usize].retain(|&g| g != f);
                }
            }
        }
        let moved: Vec<u32> = vf[v].iter().copied().filter(|f| alive[*f as usize]).collect();
        for f in moved {
            for w in faces[f as usize].iter_mut() {
                if *w as usize == v {
                    *w = c.u;
                }
            }
            vf[u].push(f);
        }
        vf[v].clear();
        stamp[u] += 1;
        stamp[v] += 1;
        push_edges(c.u, &vf, &faces, &pos, &quad, &stamp, &mut heap);
    }
    // Compact.
    let mut map = vec![u32::MAX; nv];
    let mut out_pos = Vec::new();
    let mut out_tri = Vec::new();
    for (f, t) in faces.iter().enumerate() {
        if !alive[f] {
            continue;
        }
        out_tri.push(t.map(|i| {
            if map[i as usize] == u32::MAX {
                map[i as usize] = out_pos.len() as u32;
                out_pos.push(pos[i as usize]);
            }
            map[i as usize]
        }));
    }
    TriMesh::new(out_pos, out_tri)
}
