//! Reference tips of a mesh, independent of any skeleton code (issue 12): the protrusions a curve
//! skeleton must reach with a leaf, found on the surface alone.
//!
//! 1. Local radius at every vertex: the shrinking medial ball (Ma, Bai & Feng 2012) — the largest
//!    ball inside the mesh touching the vertex, grown along the inward normal.
//! 2. The mesh's centre: the largest of those balls (among balls ≥ 0.8 × the largest, the one
//!    nearest the area centroid); the vertices it touches are the sources of
//! 3. the geodesic distance g (Dijkstra on the mesh edges).
//! 4. Tips are local maxima of g that are *prominent* (topographic persistence: a maximum's
//!    superlevel component merges with a higher one at a saddle; prominence P = g(max) − g(saddle))
//!    by at least `min_prominence` × the median ball radius of that component: the part sticks out
//!    by that many of its own radii. Scale-free, so a finger, a tentacle and a leg all count, and
//!    a bump on a torso does not.
//! 5. A tip is a *sheet* (a wing, a flat ear, a plate's corner) when the part just below it is much
//!    wider than it is thick: the perimeter of the level set there (dA/dg) is over `sheet_ratio`
//!    times the 2π r of a tube of its ball radius (90th percentile of the balls there).
//! 6. The end of a protrusion is a cap: the piece of the superlevel set a few radii below the tip
//!    has one rim. Two rims (a band across a tube: the far side of a torus) is not a tip.

// `!(x > 0.0)` style tests are deliberate: they are also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::TriMesh;
use glam::DVec3;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Settings of [`find`].
#[derive(Clone, Debug)]
pub struct TipOptions {
    /// Minimum prominence in units of the protrusion's median ball radius. Default 2.
    pub min_prominence: f64,
    /// Level-set perimeter over 2π r above which a tip is a sheet's. Default 2.5.
    pub sheet_ratio: f64,
}

impl Default for TipOptions {
    fn default() -> Self {
        TipOptions { min_prominence: 2.0, sheet_ratio: 2.5 }
    }
}

/// One reference tip.
#[derive(Clone, Debug)]
pub struct Tip {
    /// The maximum of g (a vertex of the welded mesh) and its position.
    pub vertex: u32,
    pub position: DVec3,
    /// Local radius at the tip: the 90th percentile of the ball radii of the surface within 2 of
    /// its own radii of the tip (fixed point of that rule; the largest balls are the limb's
    /// inscribed radius, the small ones sit on edges and corners of the section).
    pub radius: f64,
    /// Prominence P and the protrusion's median ball radius (P / limb_radius ≥ min_prominence).
    pub prominence: f64,
    pub limb_radius: f64,
    /// Level-set perimeter / 2π r just below the tip (≈ 1 for a tube).
    pub sheetness: f64,
    pub sheet: bool,
    /// Vertices of the protrusion (the superlevel component at its saddle), welded-mesh ids.
    pub region: Vec<u32>,
    /// The tip as a patch: positions of the vertices within one local radius (geodesic) of the
    /// apex. On a flat end (a hoof's sole, a cut wrist) the apex is any rim vertex; the patch is
    /// the end.
    pub cap: Vec<DVec3>,
}

/// The reference tips of a mesh and what is needed to score a skeleton against them.
pub struct Reference {
    pub mesh: TriMesh,
    pub tips: Vec<Tip>,
    /// Per welded vertex: the outermost sheet tip whose region holds it (u32::MAX = none).
    pub sheet_of: Vec<u32>,
    query: MeshQuery,
}

/// Tips of `mesh` (V: #V×3, F: #F×3; closed or with small holes). Vertices are welded by exact
/// position first.
pub fn find(mesh: &TriMesh, opts: &TipOptions) -> Reference {
    let m = cagelab_mesh::io::weld_exact(mesh);
    let q = MeshQuery::new(&m);
    let n = m.num_vertices();
    let normals = m.vertex_normals();
    let diag = m.bbox_diagonal();
    let mut area = vec![0.0; n];
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.positions[i as usize]);
        let ar = 0.5 * (b - a).cross(c - a).length();
        for &i in t {
            area[i as usize] += ar / 3.0;
        }
    }
    let mut adj: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
    for [a, b] in cagelab_mesh::topology::unique_edges(&m) {
        let l = (m.positions[a as usize] - m.positions[b as usize]).length();
        adj[a as usize].push((b, l));
        adj[b as usize].push((a, l));
    }
    let ring: Vec<f64> = adj.iter().map(|a| a.iter().map(|e| e.1).fold(0.0, f64::max)).collect();
    let mut balls = vec![f64::NAN; n];
    let mut ball = |v: usize| -> f64 {
        if balls[v].is_nan() {
            balls[v] = shrinking_ball(&q, m.positions[v], -normals[v], ring[v]);
        }
        balls[v]
    };
    // geodesic distance from the centre of each connected piece
    let mut g = vec![f64::INFINITY; n];
    // per vertex: the radius of its piece's centre ball
    let mut body = vec![0.0; n];
    loop {
        let todo: Vec<usize> = (0..n).filter(|&v| g[v].is_infinite() && !adj[v].is_empty()).collect();
        if todo.is_empty() {
            break;
        }
        let stride = (todo.len() / 3000).max(1);
        let samples: Vec<(usize, f64)> = todo.iter().step_by(stride).map(|&v| (v, ball(v))).collect();
        let rmax = samples.iter().map(|s| s.1).fold(0.0, f64::max);
        let centroid = todo.iter().map(|&v| m.positions[v] * area[v]).sum::<DVec3>()
            / todo.iter().map(|&v| area[v]).sum::<f64>().max(1e-300);
        let centre_of = |&(v, r): &(usize, f64)| m.positions[v] - normals[v] * r;
        let best = samples
            .iter()
            .filter(|s| s.1 >= 0.8 * rmax)
            .min_by(|a, b| (centre_of(a) - centroid).length().total_cmp(&(centre_of(b) - centroid).length()))
            .copied()
            .unwrap();
        let c = centre_of(&best);
        for &v in &todo {
            body[v] = best.1;
        }
        let mut heap = BinaryHeap::new();
        for &v in &todo {
            if v == best.0 || (m.positions[v] - c).length() <= 1.05 * best.1 {
                g[v] = 0.0;
                heap.push(Reverse((0u64, v as u32)));
            }
        }
        let key = |d: f64| (d / diag * 1e15) as u64;
        while let Some(Reverse((k, v))) = heap.pop() {
            let v = v as usize;
            if k > key(g[v]) {
                continue;
            }
            for &(w, l) in &adj[v] {
                let d = g[v] + l;
                if d < g[w as usize] {
                    g[w as usize] = d;
                    heap.push(Reverse((key(d), w)));
                }
            }
        }
    }
    // persistence of the maxima of g: sweep from the top, union-find of the superlevel set
    let mut order: Vec<u32> = (0..n as u32).filter(|&v| g[v as usize].is_finite()).collect();
    order.sort_by(|&a, &b| g[b as usize].total_cmp(&g[a as usize]).then(a.cmp(&b)));
    let mut uf = cagelab_mesh::union_find::UnionFind::new(n);
    let mut seen = vec![false; n];
    let mut peak = vec![u32::MAX; n];
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); n];
    let mut dead: Vec<(u32, f64, Vec<u32>)> = Vec::new(); // (peak, saddle level, members)
                                                          // a quantile of the ball radii over (up to 64 of) the vertices vs
    let ball_quantile = |vs: &[u32], f: f64, ball: &mut dyn FnMut(usize) -> f64| -> f64 {
        let stride = (vs.len() / 64).max(1);
        let mut r: Vec<f64> = vs.iter().step_by(stride).map(|&v| ball(v as usize)).collect();
        r.sort_by(f64::total_cmp);
        r[((r.len() - 1) as f64 * f).round() as usize]
    };
    let median_ball = |vs: &[u32], ball: &mut dyn FnMut(usize) -> f64| ball_quantile(vs, 0.5, ball);
    for &v in &order {
        let v = v as usize;
        seen[v] = true;
        let mut roots: Vec<usize> =
            adj[v].iter().filter(|(w, _)| seen[*w as usize]).map(|(w, _)| uf.find(*w as usize)).collect();
        roots.sort_unstable();
        roots.dedup();
        if roots.is_empty() {
            peak[v] = v as u32;
            members[v].push(v as u32);
            continue;
        }
        let high = |r: usize| (g[peak[r] as usize], Reverse(peak[r]));
        let main = *roots.iter().max_by(|&&a, &&b| high(a).partial_cmp(&high(b)).unwrap()).unwrap();
        let top = peak[main];
        let mut cur = main;
        for &r in &roots {
            if r == main {
                continue;
            }
            // r's maximum dies at this saddle; keep it if it can be a tip
            let prom = g[peak[r] as usize] - g[v];
            if prom > 0.0 && members[r].len() >= 3 && prom >= opts.min_prominence * median_ball(&members[r], &mut ball)
            {
                dead.push((peak[r], g[v], members[r].clone()));
            }
            let (a, b) = (std::mem::take(&mut members[cur]), std::mem::take(&mut members[r]));
            uf.union(cur, r);
            cur = uf.find(cur);
            let (mut big, small) = if a.len() >= b.len() { (a, b) } else { (b, a) };
            big.extend(small);
            members[cur] = big;
            peak[cur] = top;
        }
        let list = std::mem::take(&mut members[cur]);
        uf.union(cur, v);
        cur = uf.find(cur);
        members[cur] = list;
        members[cur].push(v as u32);
        peak[cur] = top;
    }
    // each surviving component's maximum (the farthest point from the centre): its prominence is
    // measured above the centre ball's own surface, which reaches g = π/2 R from where the ball
    // touches (the far end of a plain body is not a tip: the bunny's haunch was one); its
    // protrusion is the upper half of its piece (the whole component would include the body)
    let mut survivors = Vec::new();
    for v in 0..n {
        if seen[v] && uf.find(v) == v && members[v].len() >= 3 {
            let pk = peak[v];
            let half = piece(&adj, &g, pk, 0.5 * g[pk as usize]);
            let region: Vec<u32> = (0..n as u32).filter(|&w| half[w as usize]).collect();
            if region.len() >= 3 {
                survivors.push((pk, std::f64::consts::FRAC_PI_2 * body[pk as usize], region));
            }
        }
    }
    if std::env::var("TIPS_DEBUG").is_ok() {
        eprintln!(
            "dead {:?}",
            dead.iter().map(|d| (m.positions[d.0 as usize], g[d.0 as usize] - d.1, d.2.len())).collect::<Vec<_>>()
        );
        eprintln!(
            "survivors {:?}",
            survivors.iter().map(|d| (m.positions[d.0 as usize], g[d.0 as usize] - d.1, d.2.len())).collect::<Vec<_>>()
        );
    }
    let first_survivor = dead.len();
    dead.extend(survivors);
    let mut tips = Vec::new();
    for (k, (pk, saddle, region)) in dead.into_iter().enumerate() {
        let apex = m.positions[pk as usize];
        let prom = g[pk as usize] - saddle;
        let limb = median_ball(&region, &mut ball);
        if !(prom >= opts.min_prominence * limb) {
            continue;
        }
        // local radius at the tip: median ball within 2 radii of the apex, to a fixed point
        let mut radius = limb;
        for _ in 0..4 {
            let near: Vec<u32> =
                region.iter().copied().filter(|&v| (m.positions[v as usize] - apex).length() <= 2.0 * radius).collect();
            if near.len() < 6 {
                break;
            }
            radius = ball_quantile(&near, 0.9, &mut ball);
        }
        // the upper half of a survivor's piece holds every protrusion near it (a bunny's ears
        // with its back), so its median ball understates the part: its own tip radius counts too
        if k >= first_survivor && !(prom >= opts.min_prominence * radius) {
            continue;
        }
        // level-set perimeter below the tip: dA/dg over the band [ℓ/2, ℓ] under the apex
        let ell = prom.min(12.0 * radius);
        let top = g[pk as usize];
        let band: Vec<u32> = region
            .iter()
            .copied()
            .filter(|&v| g[v as usize] <= top - 0.5 * ell && g[v as usize] >= top - ell)
            .collect();
        let sheetness = if band.len() >= 3 {
            let a: f64 = band.iter().map(|&v| area[v as usize]).sum();
            a / (0.5 * ell) / (std::f64::consts::TAU * ball_quantile(&band, 0.9, &mut ball))
        } else {
            1.0
        };
        // the end of a protrusion is a cap: the level set a few radii below it is one loop. Two
        // loops mean a band across a tube, the far side of a handle (a torus), not a tip.
        let level = top - prom.min(4.0 * limb);
        // the piece of {g ≥ level} holding the apex (other tips of the region may be as high)
        let cap = piece(&adj, &g, pk, level);
        if rim_loops(&adj, &cap) > 1 {
            continue;
        }
        let sheet = sheetness > opts.sheet_ratio;
        let tip_cap = piece(&adj, &g, pk, top - radius);
        let cap: Vec<DVec3> =
            region.iter().filter(|&&v| tip_cap[v as usize]).map(|&v| m.positions[v as usize]).collect();
        tips.push(Tip {
            vertex: pk,
            position: apex,
            radius,
            prominence: prom,
            limb_radius: limb,
            sheetness,
            sheet,
            region,
            cap,
        });
    }
    // outermost sheet per vertex: regions grow with the saddle order, later ones contain earlier ones
    let mut sheet_of = vec![u32::MAX; n];
    let mut sheets: Vec<usize> = (0..tips.len()).filter(|&k| tips[k].sheet).collect();
    sheets.sort_by_key(|&k| tips[k].region.len());
    for k in sheets {
        for &v in &tips[k].region {
            sheet_of[v as usize] = k as u32;
        }
    }
    Reference { mesh: m, tips, sheet_of, query: q }
}

/// The piece of {v : g(v) ≥ level} holding `from`, as #V flags. adj: #V lists of (neighbour, length).
fn piece(adj: &[Vec<(u32, f64)>], g: &[f64], from: u32, level: f64) -> Vec<bool> {
    let mut inp = vec![false; g.len()];
    inp[from as usize] = true;
    let mut stack = vec![from];
    while let Some(v) = stack.pop() {
        for &(w, _) in &adj[v as usize] {
            if !inp[w as usize] && g[w as usize] >= level {
                inp[w as usize] = true;
                stack.push(w);
            }
        }
    }
    inp
}

/// Connected pieces of the rim of the vertex set `cap` (#V flags): the vertices outside it with
/// a neighbour in it. adj: #V lists of (neighbour, length).
fn rim_loops(adj: &[Vec<(u32, f64)>], cap: &[bool]) -> usize {
    let mut rim: Vec<u32> = (0..cap.len() as u32)
        .filter(|&v| cap[v as usize])
        .flat_map(|v| adj[v as usize].iter().map(|e| e.0).filter(|&w| !cap[w as usize]))
        .collect();
    rim.sort_unstable();
    rim.dedup();
    let idx: std::collections::HashMap<u32, usize> = rim.iter().enumerate().map(|(k, &v)| (v, k)).collect();
    let mut uf = cagelab_mesh::union_find::UnionFind::new(rim.len());
    let mut pieces = rim.len();
    for (k, &v) in rim.iter().enumerate() {
        for e in &adj[v as usize] {
            if let Some(&j) = idx.get(&e.0) {
                if uf.union(k, j) {
                    pieces -= 1;
                }
            }
        }
    }
    pieces
}

/// Radius of the largest ball inside the mesh that touches `p` (a surface vertex) and is centred
/// on the inward normal `n_in` (unit): start at half the chord along `n_in` (no larger ball fits)
/// and shrink onto the closest skin point inside the ball (Ma, Bai & Feng 2012). Skin points
/// within `ring` of `p` (its own facets, the length of its longest edge) count as `p` itself:
/// on a faceted surface they would otherwise shrink the ball to nothing.
pub fn shrinking_ball(q: &MeshQuery, p: DVec3, n_in: DVec3, ring: f64) -> f64 {
    if n_in == DVec3::ZERO {
        return 0.0;
    }
    let far = 2.0 * q.mesh().bbox_diagonal();
    // the ray test is not watertight on edges and vertices (a symmetric mesh's opposite vertex):
    // tilt it by an irrational hair if it slips through
    let tilt =
        [DVec3::ZERO, DVec3::new(0.001_414, 0.001_732, 0.002_236), DVec3::new(-0.002_645, 0.003_162, -0.001_618)];
    let Some(hit) = tilt.iter().find_map(|&e| q.ray_hit(p + n_in * (1e-9 * far), (n_in + e).normalize(), far)) else {
        return 0.0;
    };
    let mut r = 0.5 * hit.t;
    for _ in 0..60 {
        let c = p + n_in * r;
        let Some(cp) = q.closest_point_within(c, r * (1.0 - 1e-9)) else { break };
        let pq = cp.point - p;
        if pq.length() <= ring {
            break;
        }
        let den = 2.0 * n_in.dot(pq);
        if !(den > 0.0) {
            break;
        }
        let rn = pq.length_squared() / den;
        if !(rn < r) {
            break;
        }
        r = rn;
    }
    r
}

/// Tip recall and leaf precision of a skeleton's leaves against a [`Reference`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Score {
    /// Tube tips (the ones a leaf must reach) and how many have a leaf within 1.5 local radii of
    /// the tip's patch ([`Tip::cap`]).
    pub tips: usize,
    pub reached: usize,
    /// Sheet tips (optional: a sheet may carry one leaf, or none).
    pub sheets: usize,
    /// Leaves, and how many are near a tip (within 1.5 local radii of any tip, or the first leaf
    /// in an outermost sheet protrusion).
    pub leaves: usize,
    pub precise: usize,
    /// The tube tips no leaf reached (positions), and the leaves near no tip.
    pub missed: Vec<DVec3>,
    pub stray: Vec<DVec3>,
}

impl Score {
    pub fn recall(&self) -> f64 {
        if self.tips == 0 {
            1.0
        } else {
            self.reached as f64 / self.tips as f64
        }
    }
    pub fn precision(&self) -> f64 {
        if self.leaves == 0 {
            1.0
        } else {
            self.precise as f64 / self.leaves as f64
        }
    }
}

impl Reference {
    /// Scores `leaves` (#L×3 leaf node positions).
    pub fn score(&self, leaves: &[DVec3]) -> Score {
        let near = |t: &Tip, l: DVec3| t.cap.iter().any(|&c| (l - c).length() <= 1.5 * t.radius);
        let mut s = Score { leaves: leaves.len(), ..Default::default() };
        for t in &self.tips {
            if t.sheet {
                s.sheets += 1;
                continue;
            }
            s.tips += 1;
            if leaves.iter().any(|&l| near(t, l)) {
                s.reached += 1;
            } else {
                s.missed.push(t.position);
            }
        }
        let mut sheet_used = vec![false; self.tips.len()];
        for &l in leaves {
            let ok = self.tips.iter().any(|t| near(t, l)) || {
                let cp = self.query.closest_point(l);
                let tri = self.mesh.triangles.get(cp.face as usize).copied().unwrap_or([0; 3]);
                let v = *tri
                    .iter()
                    .min_by(|&&a, &&b| {
                        (self.mesh.positions[a as usize] - cp.point)
                            .length()
                            .total_cmp(&(self.mesh.positions[b as usize] - cp.point).length())
                    })
                    .unwrap();
                match self.sheet_of.get(v as usize) {
                    Some(&k) if k != u32::MAX && !sheet_used[k as usize] => {
                        sheet_used[k as usize] = true;
                        true
                    }
                    _ => false,
                }
            };
            if ok {
                s.precise += 1;
            } else {
                s.stray.push(l);
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn ball_of_a_sphere_is_its_radius() {
        let m = crate::icosphere(3);
        let q = MeshQuery::new(&m);
        let n = m.vertex_normals();
        for v in [0usize, 17, 300] {
            let r = shrinking_ball(&q, m.positions[v], -n[v], 0.2);
            // faceted: a chord through flat facets is shorter than the diameter
            assert!(r > 0.9 && r < 1.01, "{r}");
        }
    }

    #[test]
    fn tips_of_the_analytic_shapes() {
        let t = shapes::tentacles(1.0 / 200.0);
        let r = find(&t.mesh, &TipOptions::default());
        let tubes: Vec<&Tip> = r.tips.iter().filter(|t| !t.sheet).collect();
        assert_eq!(
            tubes.len(),
            8,
            "{:?}",
            r.tips.iter().map(|t| (t.position, t.prominence / t.limb_radius, t.sheetness)).collect::<Vec<_>>()
        );
        for apex in &t.tips {
            let tip = tubes
                .iter()
                .min_by(|a, b| (a.position - *apex).length().total_cmp(&(b.position - *apex).length()))
                .unwrap();
            assert!((tip.position - *apex).length() <= t.tip_radius, "tip at {} vs apex {apex}", tip.position);
            assert!(
                tip.radius > 0.5 * t.tip_radius && tip.radius < 3.0 * t.tip_radius,
                "local radius {} vs {}",
                tip.radius,
                t.tip_radius
            );
        }
        let c = shapes::capsule(1.0, 0.25, 32, 8, 24);
        let r = find(&c, &TipOptions::default());
        let z: Vec<f64> = r.tips.iter().filter(|t| !t.sheet).map(|t| t.position.z).collect();
        assert_eq!(
            z.len(),
            2,
            "capsule: {z:?} {:?}",
            r.tips.iter().map(|t| (t.position, t.prominence, t.limb_radius, t.sheetness)).collect::<Vec<_>>()
        );
        assert!(z.iter().all(|z| z.abs() > 1.0), "capsule tips at the ends: {z:?}");
        let r = find(&shapes::torus(1.0, 0.3, 64, 24), &TipOptions::default());
        assert_eq!(r.tips.len(), 0, "torus: {:?}", r.tips.iter().map(|t| t.position).collect::<Vec<_>>());
        let p = shapes::bar_with_plate();
        let r = find(&p.mesh, &TipOptions::default());
        let ends: Vec<DVec3> = r.tips.iter().filter(|t| !t.sheet).map(|t| t.position).collect();
        assert_eq!(
            ends.len(),
            2,
            "bar: {ends:?} ({:?})",
            r.tips.iter().map(|t| (t.position, t.sheetness)).collect::<Vec<_>>()
        );
        assert!(ends.iter().all(|e| e.x < 0.05 || e.x > 1.15), "{ends:?}");
    }
}
