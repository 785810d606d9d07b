//! Bounding volume hierarchy over triangles: flat node array in depth-first order, binned SAH split
//! (median fallback), f64 boxes. Used by every accelerated query in [`super::MeshQuery`].
//!
//! Layout: node `i` is a leaf when `count > 0` (triangles `start..start+count` of [`Bvh::tris`]);
//! otherwise its children are `i+1` (left) and `start` (right). Every subtree owns a contiguous
//! triangle range, which the winding-number precomputation relies on.

use super::{closest_point_on_triangle, ray_triangle, tri_box::tri_box_overlap};
use crate::minmax::{max, min, vmax, vmin};
use crate::{DVec3, TriMesh};

/// Max triangles per leaf.
const LEAF_SIZE: usize = 4;
/// Number of SAH bins per axis.
const BINS: usize = 16;
/// Beyond this depth only median splits are made, so the tree depth stays ≤ 32 + log2(F) < STACK.
const SAH_MAX_DEPTH: usize = 32;
/// Traversal stack size (depth bound + 1 is enough for depth-first traversal).
pub(crate) const STACK: usize = 96;

#[derive(Clone, Copy, Debug)]
pub(crate) struct Node {
    pub lo: DVec3,
    pub hi: DVec3,
    /// Leaf: first triangle. Interior: index of the right child.
    pub start: u32,
    /// Leaf: number of triangles (> 0). Interior: 0.
    pub count: u32,
}

impl Node {
    #[inline]
    pub fn is_leaf(&self) -> bool {
        self.count > 0
    }
}

pub(crate) struct Bvh {
    pub nodes: Vec<Node>,
    /// Triangle corners in BVH order (#T×3 positions).
    pub tris: Vec<[DVec3; 3]>,
    /// Original face index of each entry of `tris`.
    pub ids: Vec<u32>,
    /// Unit normal n of each entry of `tris` (zero when degenerate) and the triangle's
    /// thickness along it, max |n·(v − a)| (rounding, slivers): |n·(p − a)| − thickness is a
    /// cheap lower bound of the distance that skips most closest-point evaluations in leaves.
    pub normals: Vec<(DVec3, f64)>,
    /// For each node, the triangle range (first, end) of its subtree.
    pub ranges: Vec<(u32, u32)>,
}

/// The box [lo, hi] enlarged by a relative hair, so float box tests stay conservative.
pub fn pad_box(lo: DVec3, hi: DVec3) -> (DVec3, DVec3) {
    let pad = 1e-9 * ((hi - lo).max_element() + lo.abs().max(hi.abs()).max_element()) + f64::MIN_POSITIVE;
    (lo - DVec3::splat(pad), hi + DVec3::splat(pad))
}

/// Squared distance from `p` to the box [lo, hi] (0 inside).
#[inline]
pub(crate) fn box_dist2(p: DVec3, lo: DVec3, hi: DVec3) -> f64 {
    let dx = max(max(lo.x - p.x, p.x - hi.x), 0.0);
    let dy = max(max(lo.y - p.y, p.y - hi.y), 0.0);
    let dz = max(max(lo.z - p.z, p.z - hi.z), 0.0);
    dx * dx + dy * dy + dz * dz
}

/// The largest |component| of `v` (glam's `max_element` calls libm on wasm, see [`crate::minmax`]).
#[inline(always)]
fn max_abs(v: DVec3) -> f64 {
    max(max(v.x.abs(), v.y.abs()), v.z.abs())
}

#[inline]
fn half_area(lo: DVec3, hi: DVec3) -> f64 {
    let e = hi - lo;
    if !(e.x >= 0.0) {
        return 0.0;
    }
    e.x * e.y + e.y * e.z + e.z * e.x
}


struct Prim {
    lo: DVec3,
    hi: DVec3,
    c: DVec3,
    face: u32,
}

impl Bvh {
    /// Builds the tree. Faces with an out-of-range index or a non-finite corner are left out
    /// (they cannot be drawn either), so building never panics.
    pub fn build(mesh: &TriMesh) -> Bvh {
        let nv = mesh.positions.len();
        let mut prims: Vec<Prim> = Vec::with_capacity(mesh.triangles.len());
        for (f, t) in mesh.triangles.iter().enumerate() {
            if t.iter().any(|&i| i as usize >= nv) {
                continue;
            }
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            if !(a.is_finite() && b.is_finite() && c.is_finite()) {
                continue;
            }
            let lo = vmin(vmin(a, b), c);
            let hi = vmax(vmax(a, b), c);
            prims.push(Prim { lo, hi, c: (lo + hi) * 0.5, face: f as u32 });
        }
        let mut bvh = Bvh { nodes: Vec::new(), tris: Vec::new(), ids: Vec::new(), normals: Vec::new(), ranges: Vec::new() };
        if prims.is_empty() {
            return bvh;
        }
        bvh.nodes.reserve(2 * prims.len() / LEAF_SIZE + 1);
        let n = prims.len();
        build_rec(&mut bvh, &mut prims, 0, n, 0);
        bvh.ids = prims.iter().map(|p| p.face).collect();
        bvh.tris = bvh.ids.iter().map(|&f| mesh.tri(f as usize)).collect();
        bvh.normals = bvh
            .tris
            .iter()
            .map(|&[a, b, c]| {
                let n = (b - a).cross(c - a).normalize_or_zero();
                (n, max(n.dot(b - a).abs(), n.dot(c - a).abs()))
            })
            .collect();
        bvh
    }

    /// Closest triangle to `p` with squared distance < `best_d2` (≤ when `inclusive` and none found
    /// yet). Returns (index into `tris`, closest point, squared distance).
    pub fn closest(&self, p: DVec3, mut best_d2: f64, inclusive: bool) -> Option<(usize, DVec3, f64)> {
        if self.nodes.is_empty() {
            return None;
        }
        let mut best: Option<(usize, DVec3, f64)> = None;
        let root = &self.nodes[0];
        let d0 = box_dist2(p, root.lo, root.hi);
        if !(d0 < best_d2 || (inclusive && d0 <= best_d2)) {
            return None;
        }
        let mut stack = [(0u32, 0.0f64); STACK];
        let mut sp = 0usize;
        let mut node = 0usize;
        loop {
            let n = &self.nodes[node];
            if n.is_leaf() {
                let s = n.start as usize;
                for k in s..s + n.count as usize {
                    let [a, b, c] = self.tris[k];
                    let ap = p - a;
                    // Plane distance minus a slack for rounding (of it and of the closest-point
                    // distance), so ties with the true closest triangle are never skipped.
                    let slack = 1e-13 * (max_abs(ap) + max_abs(p));
                    let (nrm, thick) = self.normals[k];
                    let pd = nrm.dot(ap).abs() - thick - slack;
                    if pd > 0.0 && pd * pd > best_d2 {
                        continue;
                    }
                    let q = closest_point_on_triangle(p, a, b, c);
                    let d2 = (q - p).length_squared();
                    if d2 < best_d2 || (inclusive && best.is_none() && d2 <= best_d2) {
                        best_d2 = d2;
                        best = Some((k, q, d2));
                    }
                }
            } else {
                let (l, r) = (node + 1, n.start as usize);
                let (nl, nr) = (&self.nodes[l], &self.nodes[r]);
                let dl = box_dist2(p, nl.lo, nl.hi);
                let dr = box_dist2(p, nr.lo, nr.hi);
                // Ties (p inside both boxes) go to the box whose centre is nearer.
                let left_first = if dl == dr {
                    let cl = (nl.lo + nl.hi) * 0.5 - p;
                    let cr = (nr.lo + nr.hi) * 0.5 - p;
                    cl.length_squared() <= cr.length_squared()
                } else {
                    dl < dr
                };
                let (near, dn, far, df) = if left_first { (l, dl, r, dr) } else { (r, dr, l, dl) };
                let ok = |d: f64, found: bool, bd: f64| d < bd || (inclusive && !found && d <= bd);
                if ok(dn, best.is_some(), best_d2) {
                    if ok(df, best.is_some(), best_d2) {
                        stack[sp] = (far as u32, df);
                        sp += 1;
                    }
                    node = near;
                    continue;
                }
            }
            // Pop the next box still closer than the best so far.
            let mut next = None;
            while sp > 0 {
                sp -= 1;
                let (i, d) = stack[sp];
                if d < best_d2 || (inclusive && best.is_none() && d <= best_d2) {
                    next = Some(i as usize);
                    break;
                }
            }
            match next {
                Some(i) => node = i,
                None => break,
            }
        }
        best
    }

    /// First hit with t in (0, t_max] (`any`: stop at the first hit found, not the nearest).
    /// Returns (index into `tris`, t).
    pub fn ray(&self, o: DVec3, d: DVec3, t_max: f64, any: bool) -> Option<(usize, f64)> {
        if self.nodes.is_empty() || !(o.is_finite() && d.is_finite()) || d == DVec3::ZERO || !(t_max > 0.0) {
            return None;
        }
        let inv = DVec3::new(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
        let mut best_t = t_max;
        let mut best: Option<(usize, f64)> = None;
        let slab = |n: &Node, tmax: f64| -> Option<f64> {
            // NaN (0·inf: origin on a slab plane of a parallel ray) is ignored by f64::min/max,
            // which keeps the box: conservative.
            let t0 = (n.lo - o) * inv;
            let t1 = (n.hi - o) * inv;
            let tn = max(max(max(min(t0.x, t1.x), min(t0.y, t1.y)), min(t0.z, t1.z)), 0.0);
            let tf = min(min(min(max(t0.x, t1.x), max(t0.y, t1.y)), max(t0.z, t1.z)), tmax);
            // Small slack so hits on a box face are never lost to rounding.
            (tn <= tf * (1.0 + 1e-12) + 1e-300).then_some(tn)
        };
        slab(&self.nodes[0], best_t)?;
        let mut stack = [(0u32, 0.0f64); STACK];
        let mut sp = 0usize;
        let mut node = 0usize;
        loop {
            let n = &self.nodes[node];
            if n.is_leaf() {
                let s = n.start as usize;
                for k in s..s + n.count as usize {
                    let [a, b, c] = self.tris[k];
                    if let Some(t) = ray_triangle(o, d, a, b, c) {
                        if t <= best_t && best.is_none_or(|(_, bt)| t < bt) {
                            best_t = t;
                            best = Some((k, t));
                            if any {
                                return best;
                            }
                        }
                    }
                }
            } else {
                let (l, r) = (node + 1, n.start as usize);
                let hl = slab(&self.nodes[l], best_t);
                let hr = slab(&self.nodes[r], best_t);
                match (hl, hr) {
                    (Some(tl), Some(tr)) => {
                        let (near, far, tf) = if tl <= tr { (l, r, tr) } else { (r, l, tl) };
                        stack[sp] = (far as u32, tf);
                        sp += 1;
                        node = near;
                        continue;
                    }
                    (Some(_), None) => {
                        node = l;
                        continue;
                    }
                    (None, Some(_)) => {
                        node = r;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            let mut next = None;
            while sp > 0 {
                sp -= 1;
                let (i, t) = stack[sp];
                if t <= best_t {
                    next = Some(i as usize);
                    break;
                }
            }
            match next {
                Some(i) => node = i,
                None => break,
            }
        }
        best
    }

    /// Calls `f(index into tris)` for every triangle overlapping the closed box [lo, hi];
    /// stops early when `f` returns false. Returns false when stopped early.
    pub fn for_each_in_box(&self, lo: DVec3, hi: DVec3, mut f: impl FnMut(usize) -> bool) -> bool {
        if self.nodes.is_empty() || !(lo.is_finite() && hi.is_finite()) || lo.cmpgt(hi).any() {
            return true;
        }
        let overlaps = |n: &Node| n.lo.cmple(hi).all() && n.hi.cmpge(lo).all();
        if !overlaps(&self.nodes[0]) {
            return true;
        }
        let center = (lo + hi) * 0.5;
        let half = (hi - lo) * 0.5;
        let mut stack = [0u32; STACK];
        let mut sp = 0usize;
        let mut node = 0usize;
        loop {
            let n = &self.nodes[node];
            if n.is_leaf() {
                let s = n.start as usize;
                for k in s..s + n.count as usize {
                    let [a, b, c] = self.tris[k];
                    if tri_box_overlap(center, half, a, b, c) && !f(k) {
                        return false;
                    }
                }
            } else {
                let (l, r) = (node + 1, n.start as usize);
                let (ol, or) = (overlaps(&self.nodes[l]), overlaps(&self.nodes[r]));
                if ol {
                    if or {
                        stack[sp] = r as u32;
                        sp += 1;
                    }
                    node = l;
                    continue;
                } else if or {
                    node = r;
                    continue;
                }
            }
            if sp == 0 {
                return true;
            }
            sp -= 1;
            node = stack[sp] as usize;
        }
    }

    /// Calls `f(index into tris)` for every triangle that may touch triangle (a, b, c): the nodes
    /// whose box (padded by a relative hair) the triangle overlaps, then the leaf triangles that
    /// overlap the triangle's padded box. Conservative: every triangle sharing a point with
    /// (a, b, c) is among them, so an exact test after it decides. One traversal instead of a
    /// box query per piece of a large triangle.
    pub fn for_each_near_triangle(&self, a: DVec3, b: DVec3, c: DVec3, mut f: impl FnMut(usize)) {
        if self.nodes.is_empty() || !(a.is_finite() && b.is_finite() && c.is_finite()) {
            return;
        }
        let pad = |lo: DVec3, hi: DVec3| {
            let (lo, hi) = pad_box(lo, hi);
            ((lo + hi) * 0.5, (hi - lo) * 0.5)
        };
        let (tc, th) = pad(vmin(vmin(a, b), c), vmax(vmax(a, b), c));
        let (tlo, thi) = (tc - th, tc + th);
        self.walk(|node| {
            let n = &self.nodes[node];
            let (nc, nh) = pad(n.lo, n.hi);
            if !(n.lo.cmple(thi).all() && n.hi.cmpge(tlo).all() && tri_box_overlap(nc, nh, a, b, c)) {
                return false;
            }
            if n.is_leaf() {
                let s = n.start as usize;
                for k in s..s + n.count as usize {
                    let [p, q, r] = self.tris[k];
                    if tri_box_overlap(tc, th, p, q, r) {
                        f(k);
                    }
                }
            }
            true
        });
    }

    /// Depth-first walk from the root: `enter(node)` is called for each node reached and says
    /// whether to go on into its children (a leaf has none: `enter` handles its triangles).
    #[inline]
    pub(crate) fn walk(&self, mut enter: impl FnMut(usize) -> bool) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = [0u32; STACK];
        let mut sp = 0usize;
        let mut node = 0usize;
        loop {
            let n = &self.nodes[node];
            if enter(node) && !n.is_leaf() {
                stack[sp] = n.start;
                sp += 1;
                node += 1;
                continue;
            }
            if sp == 0 {
                return;
            }
            sp -= 1;
            node = stack[sp] as usize;
        }
    }
}

fn bounds(prims: &[Prim]) -> (DVec3, DVec3, DVec3, DVec3) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    let mut clo = lo;
    let mut chi = hi;
    for p in prims {
        lo = vmin(lo, p.lo);
        hi = vmax(hi, p.hi);
        clo = vmin(clo, p.c);
        chi = vmax(chi, p.c);
    }
    (lo, hi, clo, chi)
}

/// Builds the subtree over `prims[s..e]`, returns its node index.
fn build_rec(bvh: &mut Bvh, prims: &mut [Prim], s: usize, e: usize, depth: usize) -> usize {
    let idx = bvh.nodes.len();
    let (lo, hi, clo, chi) = bounds(&prims[s..e]);
    bvh.nodes.push(Node { lo, hi, start: s as u32, count: (e - s) as u32 });
    bvh.ranges.push((s as u32, e as u32));
    let n = e - s;
    if n <= LEAF_SIZE {
        return idx;
    }
    let ext = chi - clo;
    let axis = if ext.x >= ext.y && ext.x >= ext.z { 0 } else if ext.y >= ext.z { 1 } else { 2 };
    let mut mid = None;
    if depth < SAH_MAX_DEPTH && ext[axis] > 0.0 {
        mid = sah_split(&mut prims[s..e], clo, chi, half_area(lo, hi)).map(|m| s + m);
        if mid.is_none() && n <= 2 * LEAF_SIZE {
            // SAH says splitting costs more than it saves on a small node.
            return idx;
        }
    }
    let mid = match mid {
        Some(m) => m,
        None => {
            // Median split on the widest centroid axis (also handles identical centroids).
            let m = n / 2;
            prims[s..e].select_nth_unstable_by(m, |a, b| a.c[axis].total_cmp(&b.c[axis]));
            s + m
        }
    };
    build_rec(bvh, prims, s, mid, depth + 1);
    let right = build_rec(bvh, prims, mid, e, depth + 1);
    bvh.nodes[idx].start = right as u32;
    bvh.nodes[idx].count = 0;
    idx
}

/// Binned SAH on the longest centroid axis (all three axes cost 1.6× the build time for no
/// measurable query gain on the shared meshes). Partitions `prims` and returns the split
/// position, or None when no split beats a leaf (or one side would be empty).
fn sah_split(prims: &mut [Prim], clo: DVec3, chi: DVec3, parent_area: f64) -> Option<usize> {
    let n = prims.len();
    let mut best = (f64::INFINITY, 0usize, 0usize); // cost, axis, bin boundary
    let e = chi - clo;
    let longest = if e.x >= e.y && e.x >= e.z { 0 } else if e.y >= e.z { 1 } else { 2 };
    {
        let axis = longest;
        let ext = chi[axis] - clo[axis];
        if !(ext > 0.0) {
            return None;
        }
        let scale = BINS as f64 / ext;
        let mut cnt = [0usize; BINS];
        let mut blo = [DVec3::splat(f64::INFINITY); BINS];
        let mut bhi = [DVec3::splat(f64::NEG_INFINITY); BINS];
        for p in prims.iter() {
            let b = (((p.c[axis] - clo[axis]) * scale) as usize).min(BINS - 1);
            cnt[b] += 1;
            blo[b] = vmin(blo[b], p.lo);
            bhi[b] = vmax(bhi[b], p.hi);
        }
        // Right-to-left sweep: area and count of bins k..BINS.
        let mut rarea = [0.0; BINS];
        let mut rcnt = [0usize; BINS];
        let (mut lo, mut hi, mut c) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY), 0);
        for k in (1..BINS).rev() {
            lo = vmin(lo, blo[k]);
            hi = vmax(hi, bhi[k]);
            c += cnt[k];
            rarea[k] = half_area(lo, hi);
            rcnt[k] = c;
        }
        let (mut lo, mut hi, mut c) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY), 0);
        for k in 1..BINS {
            lo = vmin(lo, blo[k - 1]);
            hi = vmax(hi, bhi[k - 1]);
            c += cnt[k - 1];
            if c == 0 || rcnt[k] == 0 {
                continue;
            }
            let cost = half_area(lo, hi) * c as f64 + rarea[k] * rcnt[k] as f64;
            if cost < best.0 {
                best = (cost, axis, k);
            }
        }
    }
    // Leaf cost n·A vs split cost 1·A (traversal) + children (intersection cost 1).
    if !best.0.is_finite() || (n <= 2 * LEAF_SIZE && best.0 + parent_area >= n as f64 * parent_area) {
        return None;
    }
    let (_, axis, k) = best;
    let scale = BINS as f64 / (chi[axis] - clo[axis]);
    let bin = |p: &Prim| (((p.c[axis] - clo[axis]) * scale) as usize).min(BINS - 1);
    // In-place partition: bins < k to the left.
    let mut i = 0;
    let mut j = n;
    while i < j {
        if bin(&prims[i]) < k {
            i += 1;
        } else {
            j -= 1;
            prims.swap(i, j);
        }
    }
    (i > 0 && i < n).then_some(i)
}
