//! From thinned voxels to a clean curve-skeleton graph:
//! 26-adjacency graph → shortest-path spanning forest (drops the 3-voxel "staircase" triangles
//! thinning leaves; long cycles = real tunnels are kept) → spur pruning relative to the local
//! radius → merging of junctions closer than a fraction of their radius → per-branch smoothing,
//! leaf extension and resampling with spacing proportional to the radius.

use super::voxelize::Grid;
use crate::{branches, Skeleton};
use glam::DVec3;
use std::cmp::Reverse;
use std::collections::{BTreeSet, BinaryHeap};

/// Parameters of the graph clean-up (see [`super::AutoOptions`]).
pub struct GraphParams {
    pub prune: f64,
    pub merge: f64,
    pub spacing: f64,
    pub smooth_iters: usize,
    pub extend_leaves: f64,
}

/// A plain graph with per-node radius estimates and the voxel each node came from.
#[derive(Clone, Debug, Default)]
pub struct VoxGraph {
    pub pos: Vec<DVec3>,
    pub rad: Vec<f64>,
    pub adj: Vec<Vec<u32>>,
    pub alive: Vec<bool>,
}

impl VoxGraph {
    fn deg(&self, v: usize) -> usize {
        self.adj[v].len()
    }
    fn remove_node(&mut self, v: usize) {
        let nb = std::mem::take(&mut self.adj[v]);
        for w in nb {
            self.adj[w as usize].retain(|&x| x as usize != v);
        }
        self.alive[v] = false;
    }
    pub fn to_skeleton(&self) -> (Skeleton, Vec<u32>) {
        let mut map = vec![u32::MAX; self.pos.len()];
        let mut nodes = Vec::new();
        let mut radii = Vec::new();
        let mut back = Vec::new();
        for v in 0..self.pos.len() {
            if self.alive[v] {
                map[v] = nodes.len() as u32;
                nodes.push(self.pos[v]);
                radii.push(self.rad[v]);
                back.push(v as u32);
            }
        }
        let mut edges = Vec::new();
        for v in 0..self.pos.len() {
            for &w in &self.adj[v] {
                if (v as u32) < w {
                    edges.push([map[v], map[w as usize]]);
                }
            }
        }
        (Skeleton { nodes, edges, radii: Some(radii) }, back)
    }
}

/// Build the graph of the thinned voxels `skel` (cell indices), radius per cell from `radius`;
/// `keep_cycles = false` gives a forest. `crosses(a, b)` says whether the segment between two
/// voxel centres crosses the skin: two parts closer together than a voxel (a hand resting on a
/// thigh) touch in the voxel set and thinning joins them there; such links are dropped unless
/// they are the only way to keep a component of the voxel skeleton in one piece.
pub fn from_voxels(
    g: &Grid,
    skel: &[usize],
    radius: &dyn Fn(usize) -> f64,
    keep_cycles: bool,
    crosses: &dyn Fn(DVec3, DVec3) -> bool,
) -> VoxGraph {
    let n = skel.len();
    let mut id = std::collections::HashMap::with_capacity(n);
    for (k, &c) in skel.iter().enumerate() {
        id.insert(c, k as u32);
    }
    let (nx, ny) = (g.dims[0] as isize, g.dims[1] as isize);
    let mut nbrs: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
    for (k, &c) in skel.iter().enumerate() {
        for dz in -1..=1isize {
            for dy in -1..=1isize {
                for dx in -1..=1isize {
                    if dx == 0 && dy == 0 && dz == 0 {
                        continue;
                    }
                    let o = c as isize + dx + nx * (dy + ny * dz);
                    if let Some(&j) = id.get(&(o as usize)) {
                        let w = ((dx * dx + dy * dy + dz * dz) as f64).sqrt();
                        nbrs[k].push((j, w));
                    }
                }
            }
        }
    }
    let pos: Vec<DVec3> = skel.iter().map(|&c| g.center(c)).collect();
    drop_skin_crossings(&mut nbrs, &pos, crosses);
    let rad: Vec<f64> = skel.iter().map(|&c| radius(c)).collect();
    // shortest-path forest from the thickest voxel of each component
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.sort_by(|&a, &b| rad[b as usize].total_cmp(&rad[a as usize]).then(a.cmp(&b)));
    let mut parent = vec![u32::MAX; n];
    let mut depth = vec![0u32; n];
    let mut done = vec![false; n];
    let mut dist = vec![f64::INFINITY; n];
    for &root in &order {
        if done[root as usize] {
            continue;
        }
        dist[root as usize] = 0.0;
        let mut heap = BinaryHeap::new();
        heap.push(Reverse((0u64, root)));
        while let Some(Reverse((_, v))) = heap.pop() {
            if done[v as usize] {
                continue;
            }
            done[v as usize] = true;
            for &(w, l) in &nbrs[v as usize] {
                let d = dist[v as usize] + l;
                if !done[w as usize] && d < dist[w as usize] - 1e-12 {
                    dist[w as usize] = d;
                    parent[w as usize] = v;
                    depth[w as usize] = depth[v as usize] + 1;
                    heap.push(Reverse(((d * 1e6) as u64, w)));
                }
            }
        }
    }
    let mut adj: Vec<Vec<u32>> = vec![Vec::new(); n];
    let add = |adj: &mut Vec<Vec<u32>>, a: u32, b: u32| {
        if !adj[a as usize].contains(&b) {
            adj[a as usize].push(b);
            adj[b as usize].push(a);
        }
    };
    for v in 0..n as u32 {
        if parent[v as usize] != u32::MAX {
            add(&mut adj, v, parent[v as usize]);
        }
    }
    // non-tree edges closing long cycles are tunnels of the shape: keep them (unless the caller
    // knows the shape has none: then they are voxelisation artefacts between touching thin parts)
    const MIN_CYCLE: u32 = 8;
    for v in 0..n as u32 {
        if !keep_cycles {
            break;
        }
        for &(w, _) in &nbrs[v as usize] {
            if v >= w || parent[v as usize] == w || parent[w as usize] == v {
                continue;
            }
            let (mut a, mut b) = (v, w);
            let mut hops = 0;
            while a != b && hops < MIN_CYCLE {
                if depth[a as usize] >= depth[b as usize] {
                    a = parent[a as usize];
                } else {
                    b = parent[b as usize];
                }
                hops += 1;
                if a == u32::MAX || b == u32::MAX {
                    break;
                }
            }
            if hops >= MIN_CYCLE {
                add(&mut adj, v, w);
            }
        }
    }
    VoxGraph { pos, rad, adj, alive: vec![true; n] }
}

/// Remove the links of `nbrs` (#N lists of (neighbour, length)) whose segment crosses the skin,
/// then put back the shortest of them that reconnect pieces the removal split (Kruskal on the
/// crossing links), so the number of components does not change.
fn drop_skin_crossings(nbrs: &mut [Vec<(u32, f64)>], pos: &[DVec3], crosses: &dyn Fn(DVec3, DVec3) -> bool) {
    let n = nbrs.len();
    let mut crossing: Vec<(f64, u32, u32)> = Vec::new();
    for v in 0..n {
        for &(w, l) in &nbrs[v] {
            if (v as u32) < w && crosses(pos[v], pos[w as usize]) {
                crossing.push((l, v as u32, w));
            }
        }
    }
    if crossing.is_empty() {
        return;
    }
    let cut: std::collections::HashSet<(u32, u32)> = crossing.iter().map(|&(_, a, b)| (a, b)).collect();
    for v in 0..n {
        let vv = v as u32;
        nbrs[v].retain(|&(w, _)| !cut.contains(&(vv.min(w), vv.max(w))));
    }
    let mut uf = cagelab_mesh::union_find::UnionFind::new(n);
    for v in 0..n {
        for &(w, _) in &nbrs[v] {
            uf.union(v, w as usize);
        }
    }
    crossing.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (l, v, w) in crossing {
        if uf.union(v as usize, w as usize) {
            nbrs[v as usize].push((w, l));
            nbrs[w as usize].push((v, l));
        }
    }
}

/// Remove spurs (leaf branches) shorter than `scale × max(r(junction), min_r)`, shortest
/// relative length first, re-evaluating after each round (a junction that drops to valence 2
/// joins its remaining branches into one).
pub fn prune_spurs(gr: &mut VoxGraph, scale: f64, min_r: f64) {
    loop {
        let mut cands: Vec<(f64, u32, Vec<u32>)> = Vec::new();
        for v in 0..gr.pos.len() {
            if !gr.alive[v] || gr.deg(v) != 1 {
                continue;
            }
            let mut path = vec![v as u32];
            let (mut prev, mut cur) = (v as u32, gr.adj[v][0]);
            let mut len = (gr.pos[v] - gr.pos[cur as usize]).length();
            while gr.deg(cur as usize) == 2 {
                path.push(cur);
                let next = if gr.adj[cur as usize][0] == prev { gr.adj[cur as usize][1] } else { gr.adj[cur as usize][0] };
                len += (gr.pos[cur as usize] - gr.pos[next as usize]).length();
                prev = cur;
                cur = next;
            }
            if gr.deg(cur as usize) < 3 {
                continue; // the component is a single path: nothing to prune
            }
            let ratio = len / gr.rad[cur as usize].max(min_r).max(1e-300);
            if ratio < scale {
                cands.push((ratio, cur, path));
            }
        }
        if cands.is_empty() {
            return;
        }
        cands.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut touched = BTreeSet::new();
        for (_, j, path) in cands {
            if !touched.insert(j) || path.iter().any(|p| touched.contains(p)) {
                continue;
            }
            if gr.deg(j as usize) < 3 {
                continue;
            }
            for p in path {
                gr.remove_node(p as usize);
            }
        }
    }
}

/// Contract branches joining two branching nodes that are shorter than `scale ×` the larger
/// end radius (one branching node per junction region, as the cage needs).
pub fn merge_junctions(gr: &mut VoxGraph, scale: f64) {
    if scale <= 0.0 {
        return;
    }
    loop {
        let (s, back) = gr.to_skeleton();
        let val = s.valences();
        let mut best: Option<(f64, Vec<u32>)> = None;
        for b in branches::branches(&s) {
            let (a, z) = (b.nodes[0] as usize, *b.nodes.last().unwrap() as usize);
            if a == z || val[a] < 3 || val[z] < 3 {
                continue;
            }
            let r = gr.rad[back[a] as usize].max(gr.rad[back[z] as usize]);
            let ratio = b.length() / r.max(1e-300);
            if ratio < scale && best.as_ref().is_none_or(|x| ratio < x.0) {
                best = Some((ratio, b.nodes.iter().map(|&v| back[v as usize]).collect()));
            }
        }
        let Some((_, path)) = best else { return };
        // keep the thickest node of the path; hook everything else onto it
        let keep = *path.iter().max_by(|&&a, &&b| gr.rad[a as usize].total_cmp(&gr.rad[b as usize])).unwrap();
        for &p in &path {
            if p == keep {
                continue;
            }
            let nb = std::mem::take(&mut gr.adj[p as usize]);
            for w in nb {
                gr.adj[w as usize].retain(|&x| x != p);
                if w != keep && !path.contains(&w) && !gr.adj[keep as usize].contains(&w) {
                    gr.adj[keep as usize].push(w);
                    gr.adj[w as usize].push(keep);
                }
            }
            gr.alive[p as usize] = false;
        }
    }
}

/// Final curve skeleton: branches smoothed, leaves extended toward the tip, resampled with
/// spacing `params.spacing × r` (at least one voxel). `inside_dist(p)` is the distance (cells)
/// to the outside at p, used to stop leaf extension.
pub fn polylines(gr: &VoxGraph, g: &Grid, p: &GraphParams, inside_dist: &dyn Fn(DVec3) -> f64) -> (Skeleton, Vec<DVec3>) {
    let (s, _) = gr.to_skeleton();
    let rad = s.radii.clone().unwrap();
    let val = s.valences();
    let mut nodes: Vec<DVec3> = Vec::new();
    let mut radii: Vec<f64> = Vec::new();
    let mut anchors: Vec<DVec3> = Vec::new(); // a voxel centre near each output node (inside)
    let mut edges = Vec::new();
    let mut map = vec![u32::MAX; s.nodes.len()];
    let mut end_node = |v: usize, pos: DVec3, nodes: &mut Vec<DVec3>, radii: &mut Vec<f64>, anchors: &mut Vec<DVec3>| {
        if map[v] == u32::MAX {
            map[v] = nodes.len() as u32;
            nodes.push(pos);
            radii.push(rad[v]);
            anchors.push(s.nodes[v]);
        }
        map[v]
    };
    for (v, &d) in val.iter().enumerate() {
        if d == 0 {
            end_node(v, s.nodes[v], &mut nodes, &mut radii, &mut anchors);
        }
    }
    for b in branches::branches(&s) {
        let mut pts: Vec<DVec3> = b.nodes.iter().map(|&v| s.nodes[v as usize]).collect();
        let mut rs: Vec<f64> = b.nodes.iter().map(|&v| rad[v as usize]).collect();
        let mut anc = pts.clone();
        // smoothing with fixed ends
        for _ in 0..p.smooth_iters {
            let prev = pts.clone();
            for k in 1..pts.len().saturating_sub(1) {
                pts[k] = prev[k] * 0.5 + (prev[k - 1] + prev[k + 1]) * 0.25;
            }
        }
        // leaf extension toward the tip along the end tangent
        let first = b.nodes[0] as usize;
        let last = *b.nodes.last().unwrap() as usize;
        let mut ext_first = None;
        let mut ext_last = None;
        if p.extend_leaves > 0.0 && pts.len() >= 2 {
            if val[first] == 1 {
                ext_first = extend(&pts, rs[0], g, p.extend_leaves, inside_dist);
            }
            if val[last] == 1 && last != first {
                let rev: Vec<DVec3> = pts.iter().rev().copied().collect();
                ext_last = extend(&rev, *rs.last().unwrap(), g, p.extend_leaves, inside_dist);
            }
        }
        if let Some(e) = ext_first {
            pts.insert(0, e);
            rs.insert(0, rs[0]);
            anc.insert(0, anc[0]);
        }
        if let Some(e) = ext_last {
            pts.push(e);
            rs.push(*rs.last().unwrap());
            anc.push(*anc.last().unwrap());
        }
        // resample: equal steps of ∫ ds / spacing(s)
        let sp = |r: f64| (p.spacing * r).max(g.h);
        let mut acc = vec![0.0];
        for k in 1..pts.len() {
            let ds = (pts[k] - pts[k - 1]).length();
            acc.push(acc[k - 1] + ds / sp(0.5 * (rs[k] + rs[k - 1])));
        }
        let total = *acc.last().unwrap();
        let pieces = (total.round() as usize).max(1);
        let a = end_node(first, pts[0], &mut nodes, &mut radii, &mut anchors);
        let z = end_node(last, *pts.last().unwrap(), &mut nodes, &mut radii, &mut anchors);
        let mut prev = a;
        let mut seg = 0;
        for i in 1..pieces {
            let target = total * i as f64 / pieces as f64;
            while seg + 1 < acc.len() - 1 && acc[seg + 1] < target {
                seg += 1;
            }
            let span = acc[seg + 1] - acc[seg];
            let u = if span > 0.0 { ((target - acc[seg]) / span).clamp(0.0, 1.0) } else { 0.0 };
            nodes.push(pts[seg].lerp(pts[seg + 1], u));
            radii.push(rs[seg] + (rs[seg + 1] - rs[seg]) * u);
            anchors.push(if u < 0.5 { anc[seg] } else { anc[seg + 1] });
            let id = (nodes.len() - 1) as u32;
            edges.push([prev, id]);
            prev = id;
        }
        if prev != z {
            edges.push([prev, z]);
        }
    }
    (Skeleton { nodes, edges, radii: Some(radii) }, anchors)
}

fn extend(pts: &[DVec3], r: f64, g: &Grid, scale: f64, inside_dist: &dyn Fn(DVec3) -> f64) -> Option<DVec3> {
    // direction from the point about one radius back to the leaf
    let mut back = pts[pts.len() - 1];
    let mut acc = 0.0;
    for k in 1..pts.len() {
        acc += (pts[k] - pts[k - 1]).length();
        back = pts[k];
        if acc >= r {
            break;
        }
    }
    let d = (pts[0] - back).normalize_or_zero();
    if d == DVec3::ZERO {
        return None;
    }
    let step = 0.5 * g.h;
    let max = scale * r;
    let mut t = 0.0;
    let mut last_ok = None;
    while t + step <= max {
        t += step;
        let q = pts[0] + d * t;
        if inside_dist(q) < 2.0 {
            break;
        }
        last_ok = Some(q);
    }
    last_ok
}

/// A node of a subtree as [`collapse_thin`]'s sheet test sees it: position, branch direction, radius.
pub type SheetSample = (DVec3, DVec3, f64);

/// Collapse thin appendages: a subtree hanging off a branching node J whose radii outside J's
/// ball all stay below `ratio × r(J)` and that has several leaves (the medial-axis tree of a thin sheet such as an
/// ear, or a limb end with small spurs) keeps only its longest path from J; so does one that
/// `is_sheet` says is a sheet, given (position, branch direction, radius) of up to 7 of its nodes
/// outside J's ball (a flat ear as thick as the head it hangs from is not thin, but it is flat).
/// `ratio` ≤ 0 turns the first rule off. Components with cycles are left unchanged.
pub fn collapse_thin(gr: &mut VoxGraph, ratio: f64, is_sheet: &dyn Fn(&[SheetSample]) -> bool) {
    let n = gr.pos.len();
    let mut comp_seen = vec![false; n];
    for start in 0..n {
        if !gr.alive[start] || comp_seen[start] {
            continue;
        }
        // component, its root (thickest node), BFS order and parents
        let mut comp = vec![start];
        comp_seen[start] = true;
        let mut k = 0;
        let mut edges2 = 0;
        while k < comp.len() {
            let v = comp[k];
            k += 1;
            for &w in &gr.adj[v] {
                edges2 += 1;
                if !comp_seen[w as usize] {
                    comp_seen[w as usize] = true;
                    comp.push(w as usize);
                }
            }
        }
        if edges2 / 2 + 1 != comp.len() {
            continue; // not a tree
        }
        let root = *comp.iter().max_by(|&&a, &&b| gr.rad[a].total_cmp(&gr.rad[b])).unwrap();
        let mut parent = vec![usize::MAX; n];
        let mut order = vec![root];
        parent[root] = root;
        let mut k = 0;
        while k < order.len() {
            let v = order[k];
            k += 1;
            for &w in &gr.adj[v] {
                if parent[w as usize] == usize::MAX {
                    parent[w as usize] = v;
                    order.push(w as usize);
                }
            }
        }
        // bottom-up: max radius, leaf count, height and deepest child per subtree
        let mut maxr = vec![0.0f64; n];
        let mut nleaf = vec![0usize; n];
        let mut height = vec![0.0f64; n];
        let mut best = vec![usize::MAX; n];
        for &v in order.iter().rev() {
            maxr[v] = maxr[v].max(gr.rad[v]);
            if nleaf[v] == 0 {
                nleaf[v] = 1;
            }
            if v != root {
                let p = parent[v];
                maxr[p] = maxr[p].max(maxr[v]);
                nleaf[p] += nleaf[v];
                let h = height[v] + (gr.pos[v] - gr.pos[p]).length();
                if best[p] == usize::MAX || h > height[p] {
                    height[p] = h;
                    best[p] = v;
                }
            }
        }
        // top-down: collapse the first qualifying subtree on each path
        let mut stack = vec![root];
        let mut remove = Vec::new();
        while let Some(v) = stack.pop() {
            for &w in &gr.adj[v] {
                let w = w as usize;
                if w == parent[v] && v != root {
                    continue;
                }
                // thickness of subtree(w) outside the ball of v (the part inside belongs to v)
                let thin_sub = gr.adj[v].len() >= 3 && nleaf[w] > 1 && {
                    let (c, rv) = (gr.pos[v], gr.rad[v]);
                    let mut m = 0.0f64;
                    let mut sub = vec![w];
                    let mut out = Vec::new();
                    while let Some(u) = sub.pop() {
                        if (gr.pos[u] - c).length() > rv {
                            m = m.max(gr.rad[u]);
                            out.push(u);
                        }
                        for &x in &gr.adj[u] {
                            if x as usize != parent[u] {
                                sub.push(x as usize);
                            }
                        }
                    }
                    (ratio > 0.0 && m < ratio * rv) || {
                        // direction along the branch: from two nodes back toward the root
                        let k = out.len().min(7);
                        let samples: Vec<SheetSample> = (0..k)
                            .map(|i| out[i * out.len() / k.max(1)])
                            .map(|u| (gr.pos[u], gr.pos[u] - gr.pos[parent[parent[u]]], gr.rad[u]))
                            .collect();
                        !samples.is_empty() && is_sheet(&samples)
                    }
                };
                if thin_sub {
                    // keep the longest path w → deepest leaf, drop the rest of subtree(w)
                    let mut keep = std::collections::HashSet::new();
                    let mut c = w;
                    while c != usize::MAX {
                        keep.insert(c);
                        c = best[c];
                    }
                    let mut sub = vec![w];
                    while let Some(u) = sub.pop() {
                        if !keep.contains(&u) {
                            remove.push(u);
                        }
                        for &x in &gr.adj[u] {
                            if x as usize != parent[u] {
                                sub.push(x as usize);
                            }
                        }
                    }
                } else {
                    stack.push(w);
                }
            }
        }
        for u in remove {
            gr.remove_node(u);
        }
    }
}

/// Remove leaf branches that do not stick out of the part they hang from: the branch's arc
/// length outside the ball of its branching node J, plus the way to the skin straight ahead of
/// the leaf (`ahead(leaf, direction)`: about one radius at a round tip, more where thinning lost
/// the thin end of a tapering limb), must reach `scale ×` the part's half-width across the
/// branch (`half_width(p, tangent)`, median over up to 5 nodes outside the ball). For a round
/// limb the half-width is its radius (a finger, a tail sticks out by several); for a sheet it is
/// half the sheet's width, so the fan of branches thinning leaves on a wing or a plate (each
/// shorter than the sheet is wide) goes, while a sheet longer than wide keeps one branch.
/// Scale-free: only ratios of lengths. Repeats until nothing changes; returns how many went.
pub fn prune_non_protrusions(
    gr: &mut VoxGraph,
    scale: f64,
    half_width: &dyn Fn(DVec3, DVec3) -> f64,
    ahead: &dyn Fn(DVec3, DVec3) -> f64,
) -> usize {
    let mut removed = 0;
    // ratio per (leaf, branching node, path length): unchanged while the branch is
    let mut cache: std::collections::HashMap<(u32, u32, usize), f64> = std::collections::HashMap::new();
    loop {
        let mut worst: Option<(f64, Vec<u32>)> = None;
        for v in 0..gr.pos.len() {
            if !gr.alive[v] || gr.deg(v) != 1 {
                continue;
            }
            let mut path = vec![v as u32];
            let (mut prev, mut cur) = (v as u32, gr.adj[v][0]);
            while gr.deg(cur as usize) == 2 {
                path.push(cur);
                let next = if gr.adj[cur as usize][0] == prev { gr.adj[cur as usize][1] } else { gr.adj[cur as usize][0] };
                prev = cur;
                cur = next;
            }
            if gr.deg(cur as usize) < 3 {
                continue;
            }
            let key = (v as u32, cur, path.len());
            if let Some(&ratio) = cache.get(&key) {
                if ratio < scale && worst.as_ref().is_none_or(|x| ratio < x.0) {
                    worst = Some((ratio, path));
                }
                continue;
            }
            let (pj, rj) = (gr.pos[cur as usize], gr.rad[cur as usize]);
            let out: Vec<usize> = (0..path.len()).filter(|&k| (gr.pos[path[k] as usize] - pj).length() > rj).collect();
            let mut len_out = 0.0;
            for k in 1..path.len() {
                let (a, b) = (gr.pos[path[k - 1] as usize], gr.pos[path[k] as usize]);
                if (a - pj).length() > rj && (b - pj).length() > rj {
                    len_out += (b - a).length();
                }
            }
            let back = gr.pos[path[path.len().min(4) - 1] as usize];
            let dir = if path.len() > 1 { gr.pos[v] - back } else { gr.pos[v] - pj };
            let reach = if out.is_empty() { 0.0 } else { len_out + ahead(gr.pos[v], dir).max(gr.rad[v]) };
            let mut w: Vec<f64> = (0..out.len().min(5))
                .map(|i| {
                    let k = out[i * out.len() / out.len().min(5)];
                    let a = gr.pos[path[k.saturating_sub(2)] as usize];
                    let b = if k + 2 < path.len() { gr.pos[path[k + 2] as usize] } else { pj };
                    half_width(gr.pos[path[k] as usize], b - a)
                })
                .collect();
            w.sort_by(f64::total_cmp);
            let width = w.get(w.len() / 2).copied().unwrap_or(rj);
            let ratio = reach / width.max(1e-300);
            cache.insert(key, ratio);
            if ratio < scale && worst.as_ref().is_none_or(|x| ratio < x.0) {
                worst = Some((ratio, path));
            }
        }
        let Some((_, path)) = worst else { return removed };
        for p in path {
            gr.remove_node(p as usize);
        }
        removed += 1;
    }
}
