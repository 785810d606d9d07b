//! Automatic curve skeleton of a closed mesh (issue 6; input of thesis §4.1–4.2).
//!
//! # Method, and why
//! 1. **Solid voxelisation** ([`voxelize`]): `resolution` cells along the longest bbox side;
//!    inside = winding number along grid rows, majority of the 3 axes. This is the generalized
//!    winding number's job (robust inside/outside, tolerant of small holes) done in O(F + cells)
//!    instead of O(F) per cell, so it stays well under a second on 50k-face meshes in the browser.
//!    Two parts lying against each other closer than a voxel (bars side by side) merge there;
//!    the rows' skin crossings show the gap, and a contact over ≥ 16 voxel pairs, ≥ 3 voxels
//!    deep in the merged solid, is emptied so the parts thin separately.
//! 2. **Distance to the skin** ([`edt`]): exact Euclidean distance transform of the voxel set.
//! 3. **Distance-ordered homotopic thinning** ([`thin`], Pudney 1998): delete simple points from
//!    the outside in; the survivors are a 1-voxel curve set on the ridge of the distance field —
//!    centred by construction and with the topology of the solid (one connected curve set per
//!    solid component, tunnels kept). Curve end points are kept, so limbs keep their branch.
//! 4. **Graph clean-up** ([`graph`]): spanning forest of the 26-adjacency graph (kills voxel
//!    staircase triangles; long cycles are kept unless the mesh is closed manifold genus 0),
//!    spur pruning where a leaf branch is shorter than
//!    `prune × r(junction)` (a surface bump makes a spur about as long as the local radius; a limb
//!    is longer), collapse of thin many-leaved subtrees to their longest path (thinning turns a
//!    thin sheet such as an ear into the tree of its 2D medial axis; the cage wants one branch),
//!    merging of branching nodes closer than `merge × r`, then removal of leaf branches that do
//!    not stick out (issue 12, [`graph::prune_non_protrusions`]): a leaf must reach beyond its
//!    branching node's ball by `protrude ×` the half-width of the part across it — its radius on
//!    a limb, half the width on a sheet, so the fan of spurs thinning leaves on a wing or a
//!    plate goes (scale-free: ratios of lengths only). Laplacian smoothing, leaf extension
//!    toward the limb tip, resampling with spacing `spacing × r`.
//! 5. **Centring** on the exact distance: each chain node steps away from its closest skin point
//!    within its normal plane while the distance grows (a few mean-shift passes onto the ridge).
//! 6. **Radii and safety** : r(p) = exact distance to the mesh ([`crate::radius`]); a node whose
//!    winding number is ≤ 0.5 or whose distance is 0 falls back to its voxel centre.
//! 7. **Sheet fans** ([`sheet`]): a big part next to a flat one (a head beside an elephant's ear)
//!    sends several branches into it; those heading the same way through the same flat part
//!    become the one reaching farthest.
//! 8. **Resolution that follows the shape** ([`refine`]): skin that no ball of the
//!    skeleton comes near (a hand's fingers, a foot's toes thinner than a voxel) is skeletonised
//!    again on a grid over its bounding box, with ~4 cells across its thin end (2–16× finer), and
//!    the new branches that stick out are grafted on; sheets (wider than 3 radii across) are not.
//!    Skin still uncovered goes again on grids at least 4×, then 8× finer than the coarse one.
//! 9. **Tips reached** ([`reach`]): thinning loses the end of a limb thinner than ~2 voxels;
//!    each leaf walks on along the ridge of the exact distance, steps `spacing × r`, until the
//!    skin ahead is ~1 r away — the resolution follows the shape there, not the voxels.
//! 10. **Edges inside**: an edge that crosses a triangle gets a node in the middle of the part
//!     (a chord cutting a bend); one that still crosses joins two parts closer than a voxel, which
//!     thinning merged, and is rerouted through the solid by a local lattice search
//!     ([`reroute`]). Voxel-graph links whose centres straddle the skin are dropped before the
//!     spanning forest for the same reason (unless they hold a component together).
//!
//! Mean-curvature-flow contraction (Tagliasacchi 2012) gives nicer curves but needs a
//! well-conditioned Laplacian solve per iteration and remeshing, and can stall on thin parts;
//! thinning is linear-time, has no failure mode on bad triangles, and always terminates.
//! Limits: a limb thinner than ~2 fine voxels (h/16) along its whole length has no voxel branch
//! to walk on from, so it gets no leaf (raise `resolution`); solid components
//! under 0.5 % of the inside volume are dropped.

pub mod edt;
pub mod graph;
pub mod reach;
pub mod refine;
pub mod reroute;
pub mod sheet;
pub mod thin;
pub mod voxelize;

use crate::{Skeleton, SkeletonError};
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::TriMesh;
use glam::DVec3;

/// Settings of [`skeletonize`].
#[derive(Clone, Debug, PartialEq)]
pub struct AutoOptions {
    /// Voxels along the longest bbox side (16..=512). Default 96.
    pub resolution: usize,
    /// Spur pruning scale: leaf branches shorter than `prune × r(junction)` are removed. Default 1.5.
    pub prune: f64,
    /// Branching nodes joined by a branch shorter than `merge × r` become one. Default 0.75.
    pub merge: f64,
    /// Node spacing along branches as a multiple of the local radius. Default 0.5.
    pub spacing: f64,
    /// Laplacian smoothing passes on each branch. Default 4.
    pub smooth_iters: usize,
    /// Extend each leaf toward the tip by up to this many local radii. Default 1.0.
    pub extend_leaves: f64,
    /// Centring passes on the exact distance to the skin. Default 3.
    pub center_iters: usize,
    /// A many-leaved subtree whose radii stay below `collapse_thin × r` of the branching node it
    /// hangs from (a thin sheet like an ear) keeps only its longest path; 0 disables (a subtree
    /// wider than 3 radii across its branches at most nodes, a flat sheet, always does). Default 0.6.
    pub collapse_thin: f64,
    /// A leaf branch must stick out of the ball of its branching node by `protrude ×` the
    /// half-width of the part across it (its radius for a limb, half its width for a sheet), or
    /// it is removed; 0 disables. Default 1.5.
    pub protrude: f64,
    /// Continue each leaf along the ridge of the exact distance to the end of its limb. Default on.
    pub reach_tips: bool,
    /// Skeletonise the thin parts the voxels miss (skin no ball of the skeleton comes near) again
    /// on finer grids over their bounding boxes, and graft their branches ([`refine`]). Default on.
    pub refine: bool,
    /// Collapse the fans of branches thinning leaves on a flat part (an elephant's ear: several
    /// branches from the head into one ear) to the one reaching farthest ([`sheet`]). Default on.
    pub sheets: bool,
}

impl Default for AutoOptions {
    fn default() -> Self {
        AutoOptions { resolution: 96, prune: 1.5, merge: 0.75, spacing: 0.5, smooth_iters: 4, extend_leaves: 1.0, collapse_thin: 0.6, center_iters: 6, protrude: 1.5, reach_tips: true, refine: true, sheets: true }
    }
}

/// Curve skeleton of a closed mesh.
///
/// * `mesh`: V: #V×3, F: #F×3, closed and outward oriented (small holes are tolerated).
/// * `opts`: see [`AutoOptions`].
/// * `progress`: fractions in [0, 1].
///
/// Returns a skeleton with #N nodes, #E edges and radii (#N, distance to the skin); every node
/// has winding number > 0.5 and positive distance.
pub fn skeletonize(mesh: &TriMesh, opts: &AutoOptions, progress: &mut dyn FnMut(f64)) -> Result<Skeleton, SkeletonError> {
    let q = MeshQuery::new(mesh);
    skeletonize_with(mesh, &q, opts, progress)
}

/// [`skeletonize`] reusing a [`MeshQuery`] the caller already built for `mesh`.
pub fn skeletonize_with(
    mesh: &TriMesh,
    q: &MeshQuery,
    opts: &AutoOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<Skeleton, SkeletonError> {
    mesh.validate().map_err(|e| SkeletonError::Invalid(format!("the mesh cannot be skeletonised: {e}")))?;
    if !(16..=512).contains(&opts.resolution) {
        return Err(SkeletonError::Invalid(format!("resolution {} is outside 16..=512", opts.resolution)));
    }
    for (name, v) in [("prune", opts.prune), ("merge", opts.merge), ("spacing", opts.spacing), ("extend", opts.extend_leaves), ("collapse_thin", opts.collapse_thin), ("protrude", opts.protrude)] {
        if !v.is_finite() || v < 0.0 {
            return Err(SkeletonError::Invalid(format!("{name} must be a finite number ≥ 0")));
        }
    }
    if mesh.bbox_diagonal() <= 0.0 {
        return Err(SkeletonError::Invalid("the mesh is flat (zero-size bounding box)".into()));
    }
    progress(0.0);
    let g = voxelize::Grid::around(mesh, opts.resolution, 2);
    let (mut inside, gaps) = voxelize::voxelize_with_gaps(mesh, &g);
    progress(0.2);
    let parts = drop_small_components(&g, &mut inside, 0.005);
    let total_inside = inside.iter().filter(|&&v| v != 0).count();
    if total_inside == 0 {
        return Err(SkeletonError::Invalid(
            "the mesh encloses no volume at this resolution (is it closed? try a higher resolution)".into(),
        ));
    }
    let mut dt2 = edt::squared_edt(&g, &inside);
    // Parts lying against each other over an area (two bars side by side, closer than a voxel)
    // merge into one thick voxel solid, which thins to one curve through one of them: open such
    // contacts and take the distance again. Small contacts are left to the edge rerouting below,
    // since emptying cells there changes the skeleton more than it helps.
    // Opening may split the voxel set only into as many pieces as the mesh has components (two
    // touching meshes come apart; a part hanging on a stalk thinner than a voxel stays merged).
    let topo = cagelab_mesh::topology::analyze(mesh);
    let carve = contacts(&g, &dt2, &gaps, CONTACT_DEPTH, CONTACT_PAIRS);
    if !carve.is_empty() {
        let mut opened = inside.clone();
        for c in carve {
            opened[c] = 0;
        }
        if drop_small_components(&g, &mut opened, 0.005) <= parts.max(topo.components) {
            inside = opened;
            dt2 = edt::squared_edt(&g, &inside);
        }
    }
    progress(0.3);
    let mut fg = inside.clone();
    thin::thin(&mut fg, g.dims, &dt2, 2.0, &mut |f| progress(0.3 + 0.4 * f));
    progress(0.7);
    let h = g.h;
    let rad_cell = |c: usize| (dt2[c].sqrt() - 0.5).max(0.5) * h;
    let skel_cells: Vec<usize> = (0..fg.len()).filter(|&c| fg[c] != 0).collect();
    // A closed manifold genus-0 mesh has a tree skeleton; cycles then are voxel artefacts.
    let keep_cycles = topo.genus != Some(0);
    let mut gr = graph::from_voxels(&g, &skel_cells, &rad_cell, keep_cycles, &|a, b| q.segment_intersects(a, b));
    clean_graph(&mut gr, q, opts, h);
    let diag = mesh.bbox_diagonal();
    progress(0.75);
    let inside_dist = |p: DVec3| grid_depth(&g, &dt2, p);
    let params = graph::GraphParams::from(opts);
    let (mut s, anchors) = graph::polylines(&gr, &g, &params, &inside_dist);
    progress(0.8);
    // exact radii; nodes that slipped outside (or onto the skin) fall back to their voxel centre
    let n = s.nodes.len();
    let mut radii = Vec::with_capacity(n);
    let mut inside = Vec::with_capacity(n);
    for i in 0..n {
        let p = s.nodes[i];
        let mut d = q.distance(p);
        let mut ok = q.winding_number(p) > 0.5;
        // at least a quarter cell from the skin (extended leaf tips can end right at it)
        if d <= 0.25 * h || !ok {
            let a = anchors[i];
            let da = q.distance(a);
            if (da > d || !ok) && q.winding_number(a) > 0.5 {
                s.nodes[i] = a;
                d = da;
                ok = true;
            }
        }
        radii.push(d);
        inside.push(ok);
    }
    progress(0.85);
    // centring on the exact distance (mean-shift on the ridge): move each inside chain node within
    // the plane normal to its branch, away from its closest skin point, while the distance grows.
    // A step of d/4 stays in the empty ball of radius d around the node, so it stays inside.
    let adj = s.adjacency();
    for it in 0..opts.center_iters {
        for i in 0..n {
            if adj[i].len() != 2 || !inside[i] {
                continue;
            }
            let p = s.nodes[i];
            let t = (s.nodes[adj[i][1] as usize] - s.nodes[adj[i][0] as usize]).normalize_or_zero();
            let c = q.closest_point(p);
            let away = p - c.point;
            let dir = (away - t * away.dot(t)).normalize_or_zero();
            if dir == DVec3::ZERO {
                continue;
            }
            let cand = p + dir * (0.25 * c.distance);
            let dc = q.distance(cand);
            if dc > c.distance {
                s.nodes[i] = cand;
                radii[i] = dc;
            }
        }
        progress(0.85 + 0.1 * (it + 1) as f64 / opts.center_iters.max(1) as f64);
    }
    s.radii = Some(radii);
    trim_thin_tips(&mut s, &inside, 0.25 * h);
    if opts.sheets {
        sheet::collapse_sheets(&mut s, q);
    }
    // nodes from here on (tip walks, inside repairs) are centred on the ridge at the end
    let before = s.nodes.len();
    if opts.refine {
        refine::refine_thin_parts(&mut s, mesh, q, h, opts);
    }
    if opts.reach_tips {
        reach::reach_tips(&mut s, q, opts.spacing.max(0.1), 1e-4 * diag);
    }
    keep_edges_inside(&mut s, q, h);
    centre_new_nodes(&mut s, q, before);
    s.validate()?;
    progress(1.0);
    Ok(s)
}

/// The graph clean-up of the voxel skeleton `gr` (cell size `h`, mesh query `q`): spur pruning,
/// junction merging, thin-sheet collapse, removal of leaves that do not stick out (§ 4 of the
/// module comment). Shared by the coarse grid and the finer grids of [`refine`].
fn clean_graph(gr: &mut graph::VoxGraph, q: &MeshQuery, opts: &AutoOptions, h: f64) {
    // radii under ~3 cells are quantisation noise: do not let them make spurs look long
    let min_r = 3.0 * h;
    graph::prune_spurs(gr, opts.prune, min_r);
    graph::merge_junctions(gr, opts.merge);
    graph::prune_spurs(gr, opts.prune, min_r);
    // a sheet: wider across its branches than `SHEET` radii at most of its nodes
    let is_sheet = |nodes: &[graph::SheetSample]| {
        let flat = nodes.iter().filter(|&&(p, t, r)| reach::half_width(q, p, t) > refine::SHEET * r.max(1e-300)).count();
        2 * flat > nodes.len()
    };
    graph::collapse_thin(gr, opts.collapse_thin, &is_sheet);
    graph::prune_spurs(gr, opts.prune, min_r);
    if opts.protrude > 0.0 && prune_non_protrusions(gr, q, opts.protrude) > 0 {
        graph::merge_junctions(gr, opts.merge);
        graph::prune_spurs(gr, opts.prune, min_r);
    }
}

/// [`graph::prune_non_protrusions`] with the exact measures of the mesh: the half-width across a
/// branch and the way to the skin ahead of a leaf. Returns how many leaf branches went.
fn prune_non_protrusions(gr: &mut graph::VoxGraph, q: &MeshQuery, scale: f64) -> usize {
    let far = 2.0 * q.mesh().bbox_diagonal();
    let ahead = |p: DVec3, d: DVec3| q.ray_hit(p, d.normalize_or_zero(), far).map_or(0.0, |hit| hit.t);
    graph::prune_non_protrusions(gr, scale, &|p, t| reach::half_width(q, p, t), &ahead)
}

/// Distance (cells) from `p` to the outside of the voxel set by its squared EDT `dt2` on grid
/// `g`, at the nearest cell centre; 0 outside the grid.
fn grid_depth(g: &voxelize::Grid, dt2: &[f64], p: DVec3) -> f64 {
    let c = g.to_grid(p).round();
    if c.min_element() < 0.0 || (0..3).any(|a| c[a] as usize >= g.dims[a]) {
        return 0.0;
    }
    dt2[g.index(c.x as usize, c.y as usize, c.z as usize)].sqrt()
}

impl From<&AutoOptions> for graph::GraphParams {
    fn from(o: &AutoOptions) -> Self {
        graph::GraphParams {
            prune: o.prune,
            merge: o.merge,
            spacing: o.spacing,
            smooth_iters: o.smooth_iters,
            extend_leaves: o.extend_leaves,
        }
    }
}

/// Depth in the voxel set (cells to its outside) from which a gap pair counts as a contact of
/// parts: shallower pairs lie in parts a few voxels thick, where emptying two cells would
/// punch a hole through the part.
const CONTACT_DEPTH: f64 = 3.0;
/// Gap pairs a contact must have (26-connected) to be opened: 16 is a patch about 4 × 4 voxels.
const CONTACT_PAIRS: usize = 16;

/// Cells of the contacts between parts. A contact is a 26-connected group of `gaps` pairs (from
/// [`voxelize::voxelize_with_gaps`]); it is returned whole (rim included) when at least
/// `min_pairs` of its pairs lie `depth` cells or more inside the voxel set at both cells, by
/// `dt2` (squared distance in cells).
fn contacts(g: &voxelize::Grid, dt2: &[f64], gaps: &[[u32; 2]], depth: f64, min_pairs: usize) -> Vec<usize> {
    let d2 = depth * depth;
    let is_deep = |p: &[u32; 2]| dt2[p[0] as usize] >= d2 && dt2[p[1] as usize] >= d2;
    if gaps.iter().filter(|p| is_deep(p)).count() < min_pairs {
        return Vec::new();
    }
    // union-find over the pairs: two pairs are linked when a cell of one is a 26-neighbour (or
    // the same cell) of a cell of the other
    let mut owner: std::collections::HashMap<usize, usize> = std::collections::HashMap::new();
    for (k, p) in gaps.iter().enumerate() {
        for &c in p {
            owner.insert(c as usize, k);
        }
    }
    let mut uf = cagelab_mesh::union_find::UnionFind::new(gaps.len());
    let (nx, ny) = (g.dims[0] as isize, g.dims[1] as isize);
    for (k, p) in gaps.iter().enumerate() {
        for &c in p {
            for dz in -1..=1isize {
                for dy in -1..=1isize {
                    for dx in -1..=1isize {
                        let o = (c as isize + dx + nx * (dy + ny * dz)) as usize;
                        if let Some(&j) = owner.get(&o) {
                            uf.union(k, j);
                        }
                    }
                }
            }
        }
    }
    let mut deep = vec![0usize; gaps.len()];
    for (k, p) in gaps.iter().enumerate() {
        if is_deep(p) {
            deep[uf.find(k)] += 1;
        }
    }
    let mut out = Vec::new();
    for (k, p) in gaps.iter().enumerate() {
        if deep[uf.find(k)] >= min_pairs {
            out.extend([p[0] as usize, p[1] as usize]);
        }
    }
    out
}

/// Zero out 26-connected inside components smaller than `frac` of the inside volume; returns
/// how many components are kept.
fn drop_small_components(g: &voxelize::Grid, inside: &mut [u8], frac: f64) -> usize {
    let total = inside.iter().filter(|&&v| v != 0).count();
    let (nx, ny) = (g.dims[0] as isize, g.dims[1] as isize);
    let mut label = vec![u32::MAX; inside.len()];
    let mut comps: Vec<Vec<usize>> = Vec::new();
    for s in 0..inside.len() {
        if inside[s] == 0 || label[s] != u32::MAX {
            continue;
        }
        let id = comps.len() as u32;
        let mut cells = vec![s];
        label[s] = id;
        let mut k = 0;
        while k < cells.len() {
            let c = cells[k] as isize;
            k += 1;
            for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let o = (c + dx + nx * (dy + ny * dz)) as usize;
                        if inside[o] != 0 && label[o] == u32::MAX {
                            label[o] = id;
                            cells.push(o);
                        }
                    }
                }
            }
        }
        comps.push(cells);
    }
    let mut kept = 0;
    for cells in comps {
        if (cells.len() as f64) < frac * total as f64 {
            for c in cells {
                inside[c] = 0;
            }
        } else {
            kept += 1;
        }
    }
    kept
}

/// An edge that crosses the skin gets fixed in two ways. A chord cutting a concave bend (or a
/// part thinner than the voxels) gets a node in the middle of the part at the outside stretch:
/// from the midpoint of the stretch, through its closest skin point, halfway to where that line
/// leaves the part again (two levels). An edge still crossing after that joins two parts closer
/// together than a voxel, which the thinning merged: it is rerouted through the solid
/// ([`reroute::inside_path`]). Bending nodes are interpolated along edges, so edges must stay
/// inside too. A segment between two inside points that crosses no triangle is inside (closed
/// mesh), so the test is exact and needs no sampling.
fn keep_edges_inside(s: &mut Skeleton, q: &MeshQuery, h: f64) {
    let min_depth = 0.25 * h;
    let mut work: Vec<(usize, u32)> = (0..s.edges.len()).map(|e| (e, 0)).collect();
    // lattice points all reroutes may expand (~2 µs each natively): bounds the time on a bad mesh
    let mut budget = 400_000;
    while let Some((e, depth)) = work.pop() {
        let [a, b] = s.edges[e];
        let (pa, pb) = (s.nodes[a as usize], s.nodes[b as usize]);
        let r = s.radii.as_ref().unwrap();
        let (ra, rb) = (r[a as usize], r[b as usize]);
        // the empty balls at both ends cover the whole edge: inside without a query
        let covered = (pb - pa).length() < ra + rb;
        if depth > 2 || covered || !q.segment_intersects(pa, pb) {
            continue;
        }
        let near = if depth < 2 { inside_point_near(q, pa, pb, min_depth) } else { None };
        let rerouted = near.is_none();
        let mid = match near {
            Some(p) => vec![p],
            None => {
                // a quarter voxel, finer in parts thinner than that
                let step = (h / 4.0).min(0.5 * ra.min(rb)).max(h / 32.0);
                match reroute::inside_path(q, pa, pb, step, &mut budget) {
                    Some(path) if !path.is_empty() => path,
                    _ => continue,
                }
            }
        };
        let mut prev = a;
        for p in mid {
            let id = s.nodes.len() as u32;
            s.nodes.push(p);
            let d = q.distance(p);
            s.radii.as_mut().unwrap().push(d);
            s.edges.push([prev, id]);
            prev = id;
        }
        s.edges.push([prev, b]);
        // the last new edge takes the old edge's slot; a rerouted path is clear by construction
        s.edges.swap_remove(e);
        if !rerouted {
            work.push((e, depth + 1));
            work.push((s.edges.len() - 1, depth + 1));
        }
    }
}

/// Nodes from index `first` on (added by [`reach::reach_tips`] and [`keep_edges_inside`]) are placed
/// by local rules (middle of a chord through the part, corners of a path around a gap): centre them
/// on the distance ridge like the chain nodes, keeping their edges clear of the skin.
fn centre_new_nodes(s: &mut Skeleton, q: &MeshQuery, first: usize) {
    let adj = s.adjacency();
    for _ in 0..2 {
        for i in first..s.nodes.len() {
            if let [a, b] = adj[i][..] {
                s.nodes[i] = reroute::centre_between(q, s.nodes[i], s.nodes[a as usize], s.nodes[b as usize]);
            }
        }
    }
    let r = s.radii.as_mut().unwrap();
    for i in first..s.nodes.len() {
        r[i] = q.distance(s.nodes[i]);
    }
}

/// A point inside the mesh, centred in the part, near the stretch of the segment pa→pb (both
/// ends inside) that lies outside. `None` when no such point is found.
fn inside_point_near(q: &MeshQuery, pa: DVec3, pb: DVec3, min_depth: f64) -> Option<DVec3> {
    let d = pb - pa;
    let exit = q.ray_hit(pa, d, 1.0)?.t;
    let entry = 1.0 - q.ray_hit(pb, -d, 1.0).map_or(0.0, |h| h.t);
    let m = pa + d * (0.5 * (exit + entry.max(exit)));
    let c = q.closest_point(m);
    let mut dir = (c.point - m).normalize_or_zero();
    if dir == DVec3::ZERO || c.distance < 1e-12 * (1.0 + d.length()) {
        // m on the skin: step along the skin normal side that points into the solid
        let t = q.mesh().tri(c.face as usize);
        dir = -(t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero();
    }
    if dir == DVec3::ZERO {
        return None;
    }
    // thickness of the part along dir, from just past the skin point
    let eps = 1e-9 * (1.0 + d.length());
    let start = c.point + dir * eps;
    let far = 4.0 * d.length().max(min_depth);
    let thick = q.ray_hit(start, dir, far).map_or(far, |h| h.t);
    let cand = [start + dir * (0.5 * thick), start + dir * (0.5 * thick).min(min_depth)];
    cand.into_iter().find(|&p| q.is_inside(p))
}

/// Leaf branches that reach a node closer than `min_r` to the skin (or outside) are cut back to
/// just before the bad node nearest their branching end: such tips are parts thinner than the
/// voxels resolve (fingers at a coarse resolution) and would put cage sections on the skin.
fn trim_thin_tips(s: &mut Skeleton, inside: &[bool], min_r: f64) {
    let r = s.radii.clone().unwrap();
    let bad = |i: usize| r[i] <= min_r || !inside[i];
    let val = s.valences();
    let mut keep = vec![true; s.nodes.len()];
    for b in crate::branches::branches(s) {
        let (a, z) = (b.nodes[0] as usize, *b.nodes.last().unwrap() as usize);
        let path: Vec<usize> = if val[a] == 1 && val[z] >= 3 {
            b.nodes.iter().map(|&v| v as usize).collect()
        } else if val[z] == 1 && val[a] >= 3 {
            b.nodes.iter().rev().map(|&v| v as usize).collect()
        } else {
            continue;
        };
        // path runs leaf → junction; cut at the last bad node before the junction
        if let Some(k) = (0..path.len() - 1).rev().find(|&k| bad(path[k])) {
            for &v in &path[..=k] {
                keep[v] = false;
            }
        }
    }
    keep_nodes(s, &keep);
}

/// Keeps the nodes of `s` with `keep[i]` (#N) and the edges between them; radii follow.
pub(crate) fn keep_nodes(s: &mut Skeleton, keep: &[bool]) {
    if keep.iter().all(|&k| k) {
        return;
    }
    let r = s.radii.clone();
    let mut map = vec![u32::MAX; s.nodes.len()];
    let (mut nodes, mut radii) = (Vec::new(), Vec::new());
    for i in 0..s.nodes.len() {
        if keep[i] {
            map[i] = nodes.len() as u32;
            nodes.push(s.nodes[i]);
            if let Some(r) = &r {
                radii.push(r[i]);
            }
        }
    }
    let edges = s
        .edges
        .iter()
        .filter(|e| keep[e[0] as usize] && keep[e[1] as usize])
        .map(|e| [map[e[0] as usize], map[e[1] as usize]])
        .collect();
    *s = Skeleton { nodes, edges, radii: r.map(|_| radii) };
}
