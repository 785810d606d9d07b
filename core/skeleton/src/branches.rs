//! Branches: the graph cut at nodes of valence ≠ 2 (leaf and branching nodes, thesis §4.1)
//! into maximal paths, each with an arc-length parameterisation so points along it
//! (bending nodes) are addressed by a fraction t ∈ [0, 1].
//!
//! The decomposition is deterministic (depends only on node and edge order), so a branch id
//! saved with bending nodes refers to the same branch after a reload.

use crate::Skeleton;
use glam::DVec3;

/// A maximal path between nodes of valence ≠ 2 (or a closed loop of valence-2 nodes).
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    /// Node ids in order along the branch (#K ≥ 2; a loop repeats its first node at the end).
    pub nodes: Vec<u32>,
    /// Cumulative arc length at each node (#K, starts at 0).
    pub cum: Vec<f64>,
}

/// A point on a branch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BranchPoint {
    /// Arc-length fraction in [0, 1].
    pub t: f64,
    pub position: DVec3,
    /// Distance from the query (for nearest-point queries; 0 otherwise).
    pub distance: f64,
}

impl Branch {
    fn from_nodes(s: &Skeleton, nodes: Vec<u32>) -> Branch {
        let mut cum = Vec::with_capacity(nodes.len());
        let mut acc = 0.0;
        for (k, &v) in nodes.iter().enumerate() {
            if k > 0 {
                acc += (s.nodes[v as usize] - s.nodes[nodes[k - 1] as usize]).length();
            }
            cum.push(acc);
        }
        Branch { nodes, cum }
    }

    /// Total arc length.
    pub fn length(&self) -> f64 {
        *self.cum.last().unwrap_or(&0.0)
    }

    pub fn is_loop(&self) -> bool {
        self.nodes.len() > 2 && self.nodes.first() == self.nodes.last()
    }

    /// (segment k, fraction u in the segment) for arc-length fraction t.
    pub fn locate(&self, t: f64) -> (usize, f64) {
        let nseg = self.nodes.len().saturating_sub(1).max(1);
        let len = self.length();
        if len <= 0.0 || self.nodes.len() < 2 {
            return (0, 0.0);
        }
        let s = t.clamp(0.0, 1.0) * len;
        let k = self.cum.partition_point(|&c| c <= s).saturating_sub(1).min(nseg - 1);
        let seg = self.cum[k + 1] - self.cum[k];
        let u = if seg > 0.0 { ((s - self.cum[k]) / seg).clamp(0.0, 1.0) } else { 0.0 };
        (k, u)
    }

    /// Position at arc-length fraction t ∈ [0, 1] (clamped).
    pub fn point_at(&self, s: &Skeleton, t: f64) -> DVec3 {
        if self.nodes.len() < 2 {
            return s.nodes[self.nodes[0] as usize];
        }
        let (k, u) = self.locate(t);
        s.nodes[self.nodes[k] as usize].lerp(s.nodes[self.nodes[k + 1] as usize], u)
    }

    /// Radius at t, linearly interpolated from `s.radii` (None without radii).
    pub fn radius_at(&self, s: &Skeleton, t: f64) -> Option<f64> {
        let r = s.radii.as_ref()?;
        if self.nodes.len() < 2 {
            return Some(r[self.nodes[0] as usize]);
        }
        let (k, u) = self.locate(t);
        let (a, b) = (r[self.nodes[k] as usize], r[self.nodes[k + 1] as usize]);
        Some(a + (b - a) * u)
    }

    /// Unit tangent at t (zero for a degenerate branch).
    pub fn tangent_at(&self, s: &Skeleton, t: f64) -> DVec3 {
        if self.nodes.len() < 2 {
            return DVec3::ZERO;
        }
        let (k, _) = self.locate(t);
        (s.nodes[self.nodes[k + 1] as usize] - s.nodes[self.nodes[k] as usize]).normalize_or_zero()
    }

    /// Nearest point of the branch polyline to `q`.
    pub fn nearest(&self, s: &Skeleton, q: DVec3) -> BranchPoint {
        let len = self.length();
        let mut best = BranchPoint { t: 0.0, position: s.nodes[self.nodes[0] as usize], distance: f64::INFINITY };
        best.distance = (best.position - q).length();
        for k in 0..self.nodes.len().saturating_sub(1) {
            let (a, b) = (s.nodes[self.nodes[k] as usize], s.nodes[self.nodes[k + 1] as usize]);
            let ab = b - a;
            let l2 = ab.length_squared();
            let u = if l2 > 0.0 { ((q - a).dot(ab) / l2).clamp(0.0, 1.0) } else { 0.0 };
            let p = a + ab * u;
            let d = (p - q).length();
            if d < best.distance {
                let arc = self.cum[k] + u * (self.cum[k + 1] - self.cum[k]);
                best = BranchPoint { t: if len > 0.0 { arc / len } else { 0.0 }, position: p, distance: d };
            }
        }
        best
    }
}

/// Decompose the skeleton into branches (#B).
///
/// Paths start at nodes of valence ≠ 2 in node order, following incident edges in edge order;
/// loops made only of valence-2 nodes start at their lowest node id. Isolated nodes give no branch.
pub fn branches(s: &Skeleton) -> Vec<Branch> {
    let n = s.nodes.len();
    // incident edge ids per node, in edge order
    let mut inc: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (k, e) in s.edges.iter().enumerate() {
        inc[e[0] as usize].push(k as u32);
        inc[e[1] as usize].push(k as u32);
    }
    let other = |e: u32, v: u32| {
        let [a, b] = s.edges[e as usize];
        if a == v {
            b
        } else {
            a
        }
    };
    let mut used = vec![false; s.edges.len()];
    let mut out = Vec::new();
    let trace = |start: u32, first_edge: u32, used: &mut Vec<bool>| {
        let mut path = vec![start];
        let (mut v, mut e) = (start, first_edge);
        loop {
            used[e as usize] = true;
            let w = other(e, v);
            path.push(w);
            if inc[w as usize].len() != 2 || w == start {
                break;
            }
            let next = inc[w as usize].iter().copied().find(|&f| !used[f as usize]);
            match next {
                Some(f) => {
                    v = w;
                    e = f;
                }
                None => break,
            }
        }
        path
    };
    for v in 0..n as u32 {
        if inc[v as usize].len() == 2 {
            continue;
        }
        for i in 0..inc[v as usize].len() {
            let e = inc[v as usize][i];
            if !used[e as usize] {
                let p = trace(v, e, &mut used);
                out.push(Branch::from_nodes(s, p));
            }
        }
    }
    for v in 0..n as u32 {
        if let Some(&e) = inc[v as usize].iter().find(|&&e| !used[e as usize]) {
            let p = trace(v, e, &mut used);
            out.push(Branch::from_nodes(s, p));
        }
    }
    out
}

/// Counts the UI and CLI report: (leaves = valence 1, branching = valence ≥ 3).
pub fn node_kinds(s: &Skeleton) -> (usize, usize) {
    let v = s.valences();
    (v.iter().filter(|&&d| d == 1).count(), v.iter().filter(|&&d| d >= 3).count())
}

/// The nearest point over all branches: (branch id, point). None when there are no branches.
pub fn nearest_on_any(s: &Skeleton, bs: &[Branch], q: DVec3) -> Option<(u32, BranchPoint)> {
    bs.iter()
        .enumerate()
        .map(|(i, b)| (i as u32, b.nearest(s, q)))
        .min_by(|a, b| a.1.distance.total_cmp(&b.1.distance))
}

/// Picking with a view ray (screen-space click): the branch point closest to the ray
/// origin + s·dir (s ≥ 0). Returns (branch id, point with `distance` = distance to the ray).
/// The UI accepts the pick when that distance is below its pixel tolerance in world units.
pub fn nearest_to_ray(s: &Skeleton, bs: &[Branch], origin: DVec3, dir: DVec3) -> Option<(u32, BranchPoint)> {
    let d = dir.normalize_or_zero();
    if d == DVec3::ZERO {
        return None;
    }
    let mut best: Option<(u32, BranchPoint)> = None;
    for (bi, b) in bs.iter().enumerate() {
        let len = b.length();
        for k in 0..b.nodes.len().saturating_sub(1) {
            let (a, c) = (s.nodes[b.nodes[k] as usize], s.nodes[b.nodes[k + 1] as usize]);
            let (u, p, dist) = segment_ray(a, c, origin, d);
            if best.as_ref().is_none_or(|x| dist < x.1.distance) {
                let arc = b.cum[k] + u * (b.cum[k + 1] - b.cum[k]);
                let t = if len > 0.0 { arc / len } else { 0.0 };
                best = Some((bi as u32, BranchPoint { t, position: p, distance: dist }));
            }
        }
    }
    best
}

/// Closest point of segment [a, c] to the ray o + s·d (d unit, s ≥ 0): (u along the segment,
/// point, distance). Minimises over u ∈ [0, 1] by the closed form, then clamps.
pub fn segment_ray(a: DVec3, c: DVec3, o: DVec3, d: DVec3) -> (f64, DVec3, f64) {
    let e = c - a;
    let w = a - o;
    let (ee, ed, we, wd) = (e.dot(e), e.dot(d), w.dot(e), w.dot(d));
    let den = ee - ed * ed; // |e|² sin² of the angle
    let mut u = if den > 1e-18 * ee.max(1e-300) { ((ed * wd - we) / den).clamp(0.0, 1.0) } else { 0.0 };
    let dist_at = |u: f64| {
        let p = a + e * u;
        let sr = (p - o).dot(d).max(0.0);
        (p - (o + d * sr)).length()
    };
    // the ray's s ≥ 0 clamp can move the optimum: check the ends too
    for cand in [0.0, 1.0] {
        if dist_at(cand) < dist_at(u) {
            u = cand;
        }
    }
    let p = a + e * u;
    (u, p, dist_at(u))
}
