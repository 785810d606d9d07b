//! Resolution that follows the shape (issue 12): parts thinner than the coarse voxels (fingers,
//! toes, claws) get no voxel branch. The coarse skeleton says where that happened — skin that
//! none of its balls comes near — and each such patch is skeletonised again on a finer grid
//! restricted to its bounding box, sized from the patch's own thickness (rays along the inward
//! normal), and the new branches are grafted onto the coarse skeleton. Skin still uncovered
//! after that (toes next to each other on a foot whose patch looked thicker) goes again, up to
//! three rounds, each at least twice as fine as the last.

// `!(x > 0.0)` style tests are deliberate: they are also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::voxelize::Grid;
use super::{edt, graph, reach, thin, voxelize};
use crate::Skeleton;
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::TriMesh;
use glam::DVec3;

/// Half-width across a branch over its radius above which a part is a sheet, not a limb (a round
/// limb has 1, an elliptic one up to ~2).
pub const SHEET: f64 = 3.0;
/// Rounds of refinement, each at least twice as fine as the last (2×, 4×, 8× the coarse grid).
const ROUNDS: usize = 3;
/// Cells of one fine grid at most (a patch's grid is coarsened to stay under it).
const MAX_CELLS: f64 = 250_000.0;
/// Cells of all fine grids together at most: bounds the time on a mesh with many thin parts.
const TOTAL_CELLS: f64 = 1_600_000.0;

/// Grafts branches for the thin parts of `mesh` that the coarse skeleton `s` (#N nodes with radii,
/// coarse voxel size `h`) does not reach. `opts` are the coarse settings (the same pruning rules,
/// in units of the local radius, apply on the fine grids). Returns how many branches were grafted.
pub fn refine_thin_parts(s: &mut Skeleton, mesh: &TriMesh, q: &MeshQuery, h: f64, opts: &super::AutoOptions) -> usize {
    let mut grafted = 0;
    let mut cells_left = TOTAL_CELLS;
    let normals = mesh.vertex_normals();
    let boxes: Vec<(DVec3, DVec3)> = (0..mesh.num_faces())
        .map(|f| {
            let t = mesh.tri(f);
            (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]))
        })
        .collect();
    // the cell size each node was found at: its ball covers the skin up to 2 of its cells away
    let mut cell = vec![h; s.nodes.len()];
    for round in 0..ROUNDS {
        // each round at least twice as fine as the last: skin still uncovered after a round was
        // too thin for its grid (a patch's thickness is a percentile, a foot's toes are thinner)
        let finest = h / f64::from(2u32 << round);
        let mut this_round = 0;
        // reach back into the covered part: 3 cells of the grid that covered it
        let margin = 3.0 * (2.0 * finest).min(h);
        let patches = uncovered_patches(s, mesh, &cell, 2.0 * finest);
        let count = patches.len();
        for (k, patch) in patches.into_iter().enumerate() {
            let thin_r = patch_thickness(q, mesh, &normals, &patch);
            let (lo, hi) = bounds(mesh, &patch);
            let (lo, hi) = (lo - DVec3::splat(margin), hi + DVec3::splat(margin));
            let ext = hi - lo;
            // about 4 cells across the thinnest part, at most 16× finer than coarse
            let mut hf = (0.5 * thin_r).clamp(h / 16.0, finest);
            let vol = ext.x * ext.y * ext.z;
            // at most twice a fair share of what is left: the first patches found must not take
            // the budget of the others (dinopet's toes, found last)
            let budget = MAX_CELLS.min(cells_left).min(2.0 * cells_left / (count - k) as f64);
            hf = hf.max((vol / budget).cbrt());
            if budget <= 0.0 || !(hf < 1.5 * finest) {
                continue; // no budget left for a grid this fine
            }
            let g = sub_grid(lo, hi, hf);
            cells_left -= g.len() as f64;
            let (glo, ghi) = (g.origin, g.origin + DVec3::new(g.dims[0] as f64, g.dims[1] as f64, g.dims[2] as f64) * g.h);
            let faces: Vec<u32> = (0..boxes.len() as u32)
                .filter(|&f| {
                    let (a, b) = boxes[f as usize];
                    (0..3).filter(|&k| a[k] <= ghi[k] && b[k] >= glo[k]).count() >= 2
                })
                .collect();
            if let Some(piece) = fine_skeleton(mesh, &faces, q, &g, opts) {
                let k = graft(s, q, &piece, &g, opts.protrude);
                if std::env::var("REFINE_DEBUG").is_ok() {
                    eprintln!("round {round} patch {} verts lo {lo:.3} hi {hi:.3} h/h' {:.1} cells {} leaves {} grafted {k}", patch.len(), h / hf, g.len(), crate::branches::node_kinds(&piece).0);
                }
                this_round += k;
            }
            cell.resize(s.nodes.len(), hf);
        }
        grafted += this_round;
        if this_round == 0 {
            break;
        }
    }
    if grafted > 0 && opts.protrude > 0.0 {
        // a grafted toe must stick out of the foot it hangs from, not only of the coarse ball
        // it was hung on: the coarse rule again, on the whole skeleton
        let mut gr = graph::VoxGraph {
            pos: s.nodes.clone(),
            rad: s.radii.clone().unwrap(),
            adj: s.adjacency(),
            alive: vec![true; s.nodes.len()],
        };
        if super::prune_non_protrusions(&mut gr, q, opts.protrude) > 0 {
            *s = gr.to_skeleton().0;
        }
    }
    grafted
}

/// Connected patches (vertex ids) of the skin that no ball of `s` comes near: vertices farther
/// than r + max(r, 2 `cell`) from every node (a limb's skin is r away from its nodes; a bump on
/// it a little more; `cell`: #N, the cell size each node was found at). Patches spanning under
/// `min_span` are bumps, not parts.
fn uncovered_patches(s: &Skeleton, mesh: &TriMesh, cell: &[f64], min_span: f64) -> Vec<Vec<u32>> {
    let r = s.radii.as_ref().unwrap();
    let n = mesh.num_vertices();
    let far: Vec<bool> = (0..n)
        .map(|v| {
            let p = mesh.positions[v];
            (0..s.nodes.len()).all(|i| (p - s.nodes[i]).length() > r[i] + r[i].max(2.0 * cell[i]))
        })
        .collect();
    let mut adj: Vec<Vec<u32>> = vec![Vec::new(); n];
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            if far[a as usize] && far[b as usize] {
                adj[a as usize].push(b);
                adj[b as usize].push(a);
            }
        }
    }
    let mut seen = vec![false; n];
    let mut out = Vec::new();
    for v in 0..n {
        if !far[v] || seen[v] {
            continue;
        }
        seen[v] = true;
        let mut comp = vec![v as u32];
        let mut k = 0;
        while k < comp.len() {
            for &w in &adj[comp[k] as usize] {
                if !seen[w as usize] {
                    seen[w as usize] = true;
                    comp.push(w);
                }
            }
            k += 1;
        }
        let (lo, hi) = bounds(mesh, &comp);
        if (hi - lo).max_element() >= min_span {
            out.push(comp);
        }
    }
    out
}

/// Bounding box (lo, hi) of the vertices `vs` of `mesh`.
fn bounds(mesh: &TriMesh, vs: &[u32]) -> (DVec3, DVec3) {
    vs.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &v| {
        let p = mesh.positions[v as usize];
        (lo.min(p), hi.max(p))
    })
}

/// Half-thickness of the thin end of a patch: the 10th percentile, over up to 64 of its
/// vertices, of half the distance to the opposite skin along the inward normal.
fn patch_thickness(q: &MeshQuery, mesh: &TriMesh, normals: &[DVec3], patch: &[u32]) -> f64 {
    let far = 2.0 * mesh.bbox_diagonal();
    let stride = (patch.len() / 64).max(1);
    let mut t: Vec<f64> = patch
        .iter()
        .step_by(stride)
        .filter_map(|&v| {
            let (p, d) = (mesh.positions[v as usize], -normals[v as usize]);
            if d == DVec3::ZERO {
                return None;
            }
            q.ray_hit(p + d * (1e-9 * far), d, far).map(|hit| 0.5 * hit.t)
        })
        .filter(|&x| x > 0.0)
        .collect();
    if t.is_empty() {
        return f64::INFINITY;
    }
    t.sort_by(f64::total_cmp);
    t[t.len() / 10]
}

/// A grid of cell size `h` covering [lo, hi] with one empty layer around it.
fn sub_grid(lo: DVec3, hi: DVec3, h: f64) -> Grid {
    let jitter = DVec3::new(0.137_035_999, 0.271_828_182, 0.314_159_265) * h;
    let origin = lo - DVec3::splat(h) - jitter;
    let dims = [0, 1, 2].map(|a| (((hi - lo)[a] / h).ceil() as usize) + 3);
    Grid { dims, origin, h }
}

/// The curve skeleton of the solid inside grid `g` (the mesh clipped to the grid's box, the
/// box's outer layer emptied; `faces`: the triangles that can cross the grid's rows), by the
/// coarse pipeline's steps. Nodes are inside the mesh, radii exact. `None` when the box holds
/// no solid.
fn fine_skeleton(mesh: &TriMesh, faces: &[u32], q: &MeshQuery, g: &Grid, opts: &super::AutoOptions) -> Option<Skeleton> {
    // rows take every crossing from −∞ (triangles outside the box too), so winding is exact
    let (mut inside, _) = voxelize::voxelize_faces(mesh, Some(faces), g);
    let [nx, ny, nz] = g.dims;
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                if i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1 {
                    inside[g.index(i, j, k)] = 0;
                }
            }
        }
    }
    if !inside.iter().any(|&v| v != 0) {
        return None;
    }
    let dt2 = edt::squared_edt(g, &inside);
    let mut fg = inside;
    thin::thin(&mut fg, g.dims, &dt2, 2.0, &mut |_| {});
    let h = g.h;
    let rad_cell = |c: usize| (dt2[c].sqrt() - 0.5).max(0.5) * h;
    let cells: Vec<usize> = (0..fg.len()).filter(|&c| fg[c] != 0).collect();
    let mut gr = graph::from_voxels(g, &cells, &rad_cell, false, &|a, b| q.segment_intersects(a, b));
    super::clean_graph(&mut gr, q, opts, h);
    let inside_dist = |p: DVec3| super::grid_depth(g, &dt2, p);
    let params = graph::GraphParams::from(opts);
    let (mut s, anchors) = graph::polylines(&gr, g, &params, &inside_dist);
    let mut radii = Vec::with_capacity(s.nodes.len());
    for i in 0..s.nodes.len() {
        let mut p = s.nodes[i];
        if !(q.winding_number(p) > 0.5) || q.distance(p) <= 0.25 * h {
            p = anchors[i];
        }
        if !(q.winding_number(p) > 0.5) {
            return None;
        }
        s.nodes[i] = p;
        radii.push(q.distance(p));
    }
    s.radii = Some(radii);
    Some(s)
}

/// Adds to `s` the parts of the fine skeleton `piece` (built on grid `g`) that lie outside every
/// ball of `s` and end in a leaf away from the grid's box (a tip). Each tip is kept with its
/// shortest way, within those parts, to where it comes in: a node next to a covered one (a door),
/// or a leaf at the box (an exit: the part goes on past the box, uncovered); the ways sharing an
/// entry form one tree, hung from the coarse node nearest that entry (for an exit, the nearest
/// one it sees without crossing the skin). A stretch between two covered parts with a finger on
/// it thus gives the finger, not nothing. A tree must stick out of that node's ball by
/// `protrude ×` its own median radius (scale-free, as the coarse pruning), and a sheet gets none.
/// Returns how many trees were added.
fn graft(s: &mut Skeleton, q: &MeshQuery, piece: &Skeleton, g: &Grid, protrude: f64) -> usize {
    let (cn, rs, rp) = (s.nodes.clone(), s.radii.clone().unwrap(), piece.radii.as_ref().unwrap());
    let gap = |p: DVec3, i: usize| (p - cn[i]).length() - rs[i];
    let nearest = |p: DVec3| -> (usize, f64) {
        (0..cn.len()).map(|i| (i, gap(p, i))).min_by(|a, b| a.1.total_cmp(&b.1)).unwrap()
    };
    let lo = g.origin + DVec3::splat(g.h);
    let hi = g.origin + DVec3::new(g.dims[0] as f64, g.dims[1] as f64, g.dims[2] as f64) * g.h - DVec3::splat(g.h);
    let near_box = |p: DVec3| (p - lo).min_element().min((hi - p).min_element()) < 3.0 * g.h;
    let n = piece.nodes.len();
    let new: Vec<bool> = (0..n).map(|i| nearest(piece.nodes[i]).1 > 0.0).collect();
    let adj = piece.adjacency();
    let is_leaf = |v: usize| adj[v].len() == 1;
    let door = |v: usize| adj[v].iter().any(|&w| !new[w as usize]);
    let exit = |v: usize| is_leaf(v) && near_box(piece.nodes[v]);
    // shortest ways over the new nodes from every entry (Dijkstra from all at once)
    let mut dist = vec![f64::INFINITY; n];
    let mut from = vec![usize::MAX; n]; // the entry each node's way starts at
    let mut parent = vec![usize::MAX; n];
    let mut heap = std::collections::BinaryHeap::new();
    let key = |d: f64| std::cmp::Reverse((d * 1e12 / (1.0 + g.h)) as u64);
    let mut seen = vec![false; n];
    for start in 0..n {
        if !new[start] || seen[start] {
            continue;
        }
        // this component's entries; a floating piece comes in at its node nearest `s`
        let mut comp = vec![start];
        seen[start] = true;
        let mut k = 0;
        while k < comp.len() {
            for &w in &adj[comp[k]] {
                if new[w as usize] && !seen[w as usize] {
                    seen[w as usize] = true;
                    comp.push(w as usize);
                }
            }
            k += 1;
        }
        let mut entries: Vec<usize> = comp.iter().copied().filter(|&v| door(v) || exit(v)).collect();
        if entries.is_empty() {
            entries.push(*comp.iter().min_by(|&&a, &&b| nearest(piece.nodes[a]).1.total_cmp(&nearest(piece.nodes[b]).1)).unwrap());
        }
        for e in entries {
            dist[e] = 0.0;
            from[e] = e;
            heap.push((key(0.0), e));
        }
    }
    while let Some((_, v)) = heap.pop() {
        for &w in &adj[v] {
            let w = w as usize;
            let d = dist[v] + (piece.nodes[w] - piece.nodes[v]).length();
            if new[w] && d < dist[w] {
                (dist[w], from[w], parent[w]) = (d, from[v], v);
                heap.push((key(d), w));
            }
        }
    }
    // the tips and their ways, grouped by entry
    let mut trees: std::collections::BTreeMap<usize, (Vec<usize>, Vec<usize>)> = Default::default();
    let mut kept = vec![false; n];
    for v in 0..n {
        if !new[v] || !is_leaf(v) || exit(v) || from[v] == usize::MAX || from[v] == v && door(v) {
            continue;
        }
        let t = trees.entry(from[v]).or_default();
        t.1.push(v);
        let mut c = v;
        while c != usize::MAX && !kept[c] {
            kept[c] = true;
            t.0.push(c);
            c = parent[c];
        }
    }
    let mut added = 0;
    for (entry, (nodes, tips)) in trees {
        let c = if exit(entry) {
            // the coarse node it sees nearest (of the 8 nearest), or none
            let mut order: Vec<usize> = (0..cn.len()).collect();
            order.sort_by(|&a, &b| gap(piece.nodes[entry], a).total_cmp(&gap(piece.nodes[entry], b)));
            match order.into_iter().take(8).find(|&i| !q.segment_intersects(cn[i], piece.nodes[entry])) {
                Some(i) => i,
                None => continue,
            }
        } else {
            nearest(piece.nodes[entry]).0
        };
        let mut radii: Vec<f64> = nodes.iter().map(|&v| rp[v]).collect();
        radii.sort_by(f64::total_cmp);
        let median = radii[radii.len() / 2];
        // a sheet (a plate, a flat ear) is much wider across its branch than it is thick: it gets
        // no fan of branches (the coarse skeleton gave it one curve along its middle, or none)
        let mut flat: Vec<f64> = nodes
            .iter()
            .filter(|&&v| adj[v].len() == 2)
            .map(|&v| {
                let t = piece.nodes[adj[v][1] as usize] - piece.nodes[adj[v][0] as usize];
                reach::half_width(q, piece.nodes[v], t) / rp[v].max(1e-300)
            })
            .collect();
        flat.sort_by(f64::total_cmp);
        if flat.get(flat.len() / 2).is_some_and(|&f| f > SHEET) {
            continue;
        }
        let out = tips.iter().map(|&v| gap(piece.nodes[v], c)).fold(0.0, f64::max);
        if !(out >= protrude * median) {
            continue;
        }
        let base = s.nodes.len() as u32;
        let mut map = std::collections::HashMap::new();
        for (k, &v) in nodes.iter().enumerate() {
            map.insert(v, base + k as u32);
            s.nodes.push(piece.nodes[v]);
            s.radii.as_mut().unwrap().push(rp[v]);
        }
        for &v in &nodes {
            if parent[v] != usize::MAX {
                s.edges.push([map[&v], map[&parent[v]]]);
            }
        }
        s.edges.push([c as u32, map[&entry]]);
        added += 1;
    }
    added
}
