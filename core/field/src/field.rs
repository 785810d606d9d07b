//! The guiding field f (thesis §4.1.1): Δf = 0 inside M, f = 0 on the skeleton, f = 1 on the
//! skin, on an embedded-boundary Cartesian grid (see the crate docs for the choices).

use crate::classify::{INSIDE, TUBE};
use crate::embed;
use crate::grid::Grid;
use crate::level::{Corners, Level};
use crate::options::{FieldError, FieldOptions, FieldStats, FieldWarning};
use cagelab_mesh::{query::MeshQuery, topology, TriMesh};
use cagelab_skeleton::Skeleton;
use glam::DVec3;

/// Capsules of the skeleton (end, end, ρ): ρ, but at most half the local radius so that where a
/// limb is thinner than the grid resolves, the tube does not poke through the skin.
fn tube_segments(sk: &Skeleton, rad: &[f64], rho: f64) -> Vec<(DVec3, DVec3, f64)> {
    let val = sk.valences();
    let mut segs: Vec<(DVec3, DVec3, f64)> = sk
        .edges
        .iter()
        .map(|e| {
            let (a, b) = (e[0] as usize, e[1] as usize);
            (sk.nodes[a], sk.nodes[b], rho.min(0.5 * rad[a].min(rad[b])))
        })
        .collect();
    segs.extend((0..sk.nodes.len()).filter(|&i| val[i] == 0).map(|i| (sk.nodes[i], sk.nodes[i], rho.min(0.5 * rad[i]))));
    segs
}

/// Boxes (lo, hi, thinnest local radius) around section samples (p, r) with r < `below`·h,
/// each p ± (1.5r + m·h) (the part's cross-section plus m = `margin` coarse cells — the field uses
/// 2 — so the patch border lies where the coarse grid resolves the shape), clipped to the mesh bbox; overlapping boxes
/// are merged, so patches are disjoint. Also decides the patches of harmonic coordinates
/// (`cagelab_coords::harmonic`), with the cage's local radius as `samples`.
pub fn patch_boxes(
    samples: &[(DVec3, f64)],
    h: f64,
    below: f64,
    margin: f64,
    blo: DVec3,
    bhi: DVec3,
) -> Vec<(DVec3, DVec3, f64)> {
    let mut boxes: Vec<(DVec3, DVec3, f64)> = samples
        .iter()
        .filter(|s| s.1 > 0.0 && s.1 < below * h)
        .map(|&(p, r)| {
            let e = DVec3::splat(1.5 * r + margin * h);
            ((p - e).max(blo - DVec3::splat(h)), (p + e).min(bhi + DVec3::splat(h)), r)
        })
        .collect();
    loop {
        let mut merged = false;
        let mut out: Vec<(DVec3, DVec3, f64)> = Vec::new();
        for b in boxes {
            if let Some(o) = out.iter_mut().find(|o| (0..3).all(|a| o.0[a] <= b.1[a] && b.0[a] <= o.1[a])) {
                *o = (o.0.min(b.0), o.1.max(b.1), o.2.min(b.2));
                merged = true;
            } else {
                out.push(b);
            }
        }
        boxes = out;
        if !merged {
            return boxes;
        }
    }
}

type Patch = (crate::level::Prepared, Vec<f64>, Vec<(u32, DVec3)>);

/// A solved guiding field with its grid, the mesh query used for exact hits, and the skeleton
/// it was solved for.
pub struct Field {
    /// levels[0] covers the whole mesh; later ones are fine patches around thin limbs.
    pub(crate) levels: Vec<Level>,
    pub(crate) query: MeshQuery,
    pub(crate) skeleton: Skeleton,
    pub(crate) origin: Vec<Option<usize>>,
    pub(crate) opts: FieldOptions,
    pub(crate) diag: f64,
    stats: FieldStats,
    warnings: Vec<FieldWarning>,
}

impl Field {
    /// Build the field.
    ///
    /// * `mesh`: the skin M (#V×3, #F×3); closed or nearly (inside/outside uses winding numbers).
    /// * `skeleton`: nodes (#N×3) and edges (#E×2) inside M; nodes outside are moved or excluded
    ///   (see [`Field::warnings`]).
    /// * `progress`: fraction done in 0..1, called ≤ ~100 times.
    ///
    /// Errors: empty/invalid mesh or skeleton, skeleton entirely outside, grid impossible.
    pub fn build(
        mesh: &TriMesh,
        skeleton: &Skeleton,
        opts: &FieldOptions,
        progress: &mut dyn FnMut(f64),
    ) -> Result<Field, FieldError> {
        mesh.validate().map_err(|e| FieldError::Mesh(e.to_string()))?;
        skeleton.validate().map_err(|e| FieldError::Skeleton(e.to_string()))?;
        let mut warnings = Vec::new();
        let topo = topology::analyze(mesh);
        if topo.degenerate_faces == topo.faces {
            return Err(FieldError::Mesh("every triangle is degenerate (zero area)".into()));
        }
        if topo.boundary_edges > 0 {
            warnings.push(FieldWarning::OpenMesh(topo.boundary_edges));
        }
        if topo.degenerate_faces > 0 {
            warnings.push(FieldWarning::DegenerateFaces(topo.degenerate_faces));
        }
        if mesh.signed_volume() < 0.0 {
            warnings.push(FieldWarning::InwardOrientation);
        }
        let (_, ncomp) = skeleton.components();
        if ncomp > 1 {
            warnings.push(FieldWarning::Disconnected(ncomp));
        }
        progress(0.01);
        // Degenerate faces carry no surface; queries (and the grid) ignore them.
        let cleaned;
        let mesh = if topo.degenerate_faces > 0 {
            let keep = |t: &&[u32; 3]| {
                let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
                t[0] != t[1] && t[1] != t[2] && t[0] != t[2] && (b - a).cross(c - a).length_squared() > 0.0
            };
            cleaned = TriMesh::new(mesh.positions.clone(), mesh.triangles.iter().filter(keep).copied().collect());
            &cleaned
        } else {
            mesh
        };
        let query = MeshQuery::new(mesh);
        let diag = mesh.bbox_diagonal();
        let (blo, bhi) = mesh.bbox();
        let emb = embed::fit_inside(skeleton, &query, &mut warnings)?;
        progress(0.03);

        // Resolution from the radius function.
        let samples = embed::radius_samples(&emb.skeleton, &query, diag / 64.0);
        let r_thin = embed::thinnest_radius(&samples);
        if !(r_thin > 0.0 && r_thin.is_finite()) {
            return Err(FieldError::Skeleton("the skeleton touches the skin (zero radius)".into()));
        }
        let k = if opts.cells_per_radius > 0.0 { opts.cells_per_radius } else { 4.0 };
        let h_wanted = opts.spacing.filter(|&s| s > 0.0 && s.is_finite()).unwrap_or(r_thin / k);
        let volume = mesh.signed_volume().abs().max(1e-300);
        // Hard caps keep memory sane whatever the options say (≈ 1 GB at the limits).
        let max_u = opts.max_unknowns.clamp(1000, 20_000_000) as f64;
        let bbox_vol = (bhi - blo + DVec3::splat(4.0 * h_wanted)).element_product().max(1e-300);
        let h_min_u = (volume / max_u).cbrt();
        let h_min_g = (bbox_vol / (24.0 * max_u).min(1.0e8)).cbrt();
        let h = h_wanted.max(h_min_u).max(h_min_g).max(diag * 1e-5);
        let grid = Grid::covering(blo, bhi, h, 2);
        progress(0.05);

        // Final skeleton and tube.
        let sk = embed::resample_by_radius(&emb.skeleton, &query, h);
        let mut origin: Vec<Option<usize>> = emb.origin.iter().map(|&i| Some(i)).collect();
        origin.resize(sk.nodes.len(), None);
        let rho_for = |h: f64| (opts.tube_cells.max(0.75) * h).max(opts.tube_radius.unwrap_or(0.0));
        let rho = rho_for(h);
        let rad: Vec<f64> = sk.nodes.iter().map(|&p| query.distance(p)).collect();
        let segs = tube_segments(&sk, &rad, rho);

        let Some(mut cp) = Level::prepare(mesh, &query, grid, &segs, None, &mut |t| progress(0.05 + 0.25 * t)) else {
            return Err(FieldError::Grid("no grid node lies between the skeleton and the skin".into()));
        };
        let refine = opts.refine && opts.patch_unknowns > 0;
        let first = if refine { 0.3 } else { 0.65 };
        let x0 = vec![0.5; cp.unknowns()];
        let mut xc = cp.solve(&[], x0, opts, &mut |t| progress(0.3 + first * t));
        let mut coarse = cp.finish(&xc);

        // Fine patches around parts thinner than (k − ½) coarse cells, two-way coupled to the
        // coarse grid by the overlapping Schwarz alternating method (see `FieldOptions::refine`).
        let mut h_fine = h;
        // (patch system, its solution, coarse unknowns it pins with their positions)
        let mut patches: Vec<Patch> = Vec::new();
        let mut patch_levels: Vec<Level> = Vec::new();
        let mut schwarz = 0;
        // Local section radius along the skeleton: decides the patches and the warning below.
        let sec = embed::section_samples(&emb.skeleton, &query, (0.5 * h).max(diag / 400.0), diag);
        if refine {
            let boxes = patch_boxes(&sec, h, k - 0.5, 2.0, blo, bhi);
            // Fine spacing per box: thinnest local radius / k, at least h/16; then one common
            // factor so the estimated fine unknowns (inside volume of the box / hf³, from the
            // coarse nodes and from the section samples) and grid nodes stay in budget.
            let mut hfs: Vec<f64> = boxes.iter().map(|b| (b.2 / k).min(0.5 * h).max(h / 16.0)).collect();
            let est = |hfs: &[f64]| -> (f64, f64) {
                let mut unk = 0.0;
                let mut nodes = 0.0;
                for (b, &hf) in boxes.iter().zip(hfs) {
                    let inside_c = coarse.count_domain_in(b.0, b.1) as f64 * h * h * h;
                    let inside_s: f64 = sec
                        .iter()
                        .filter(|s| (0..3).all(|a| s.0[a] >= b.0[a] && s.0[a] <= b.1[a]))
                        .map(|s| std::f64::consts::PI * s.1 * s.1 * (0.5 * h).max(diag / 400.0))
                        .sum();
                    unk += inside_c.max(inside_s) / (hf * hf * hf);
                    nodes += (b.1 - b.0 + DVec3::splat(2.0 * hf)).element_product() / (hf * hf * hf);
                }
                (unk, nodes)
            };
            let budget = opts.patch_unknowns.min(20_000_000) as f64;
            let (unk, nodes) = est(&hfs);
            let scale = (unk / budget).max(nodes / (12.0 * budget)).max(1.0).cbrt();
            for hf in hfs.iter_mut() {
                *hf *= scale;
            }
            let nb = boxes.len().max(1) as f64;
            for (bi, ((lo, hi, _), &hf)) in boxes.iter().zip(&hfs).enumerate() {
                if hf > 0.67 * h {
                    continue;
                }
                let g = Grid::covering(*lo, *hi, hf, 1);
                // The tube at the patch's own resolution (ρ = 0.75·hf, at most half the local
                // radius): thinner than the coarse one, so section seeds at 20 % of the radius
                // stay outside it where the patch resolves the part with ~4 cells.
                let segs_f: Vec<_> = tube_segments(&sk, &rad, rho_for(hf))
                    .into_iter()
                    .filter(|(a, b, r)| {
                        (0..3).all(|ax| a[ax].min(b[ax]) - r <= hi[ax] + hf && a[ax].max(b[ax]) + r >= lo[ax] - hf)
                    })
                    .collect();
                // Border data clamped to [0, 1]: trilinear coarse values overshoot a little in
                // skin cells (extrapolated corners), which would break the maximum principle.
                let fx = |p: DVec3| coarse.value(p).clamp(0.0, 1.0);
                let base = 0.6 + 0.15 * bi as f64 / nb;
                let Some(pp) = Level::prepare(mesh, &query, g, &segs_f, Some(&fx), &mut |t| progress(base + 0.15 / nb * t))
                else {
                    continue;
                };
                // Start from the coarse solution where it is defined.
                let x0: Vec<f64> = (0..pp.unknowns())
                    .map(|u| coarse.value(pp.unknown_pos(u)))
                    .map(|v| if v.is_finite() { v.clamp(0.0, 1.0) } else { 0.5 })
                    .collect();
                // Coarse unknowns at least one coarse cell inside the patch take its values.
                let ov = h + 2.0 * hf;
                let (ilo, ihi) = (*lo + DVec3::splat(ov), *hi - DVec3::splat(ov));
                let pinned: Vec<(u32, DVec3)> = (0..cp.unknowns())
                    .map(|u| (u as u32, cp.unknown_pos(u)))
                    .filter(|(_, p)| (0..3).all(|a| p[a] >= ilo[a] && p[a] <= ihi[a]))
                    .collect();
                h_fine = h_fine.min(hf);
                patches.push((pp, x0, pinned));
            }
            let max_it = opts.schwarz_iters.max(1);
            for it in 0..max_it {
                schwarz = if patches.is_empty() { 0 } else { it + 1 };
                let mut delta = 0.0f64;
                patch_levels.clear();
                for (pp, x, _) in patches.iter_mut() {
                    if it > 0 {
                        for (k, p) in pp.border_pos.iter().enumerate() {
                            let v = coarse.value(*p).clamp(0.0, 1.0);
                            if v.is_finite() {
                                delta = delta.max((v - pp.border_vals[k]).abs());
                                pp.border_vals[k] = v;
                            }
                        }
                    }
                    *x = pp.solve(&[], std::mem::take(x), opts, &mut |_| {});
                    patch_levels.push(pp.finish(x));
                }
                progress(0.75 + 0.23 * (it + 1) as f64 / max_it as f64);
                if (it > 0 && delta <= opts.schwarz_tol) || it + 1 == max_it || patches.is_empty() {
                    break;
                }
                let mut pin: Vec<(u32, f64)> = Vec::new();
                for ((_, _, pinned), lv) in patches.iter().zip(&patch_levels) {
                    for &(u, p) in pinned {
                        let v = lv.value(p);
                        if v.is_finite() {
                            pin.push((u, v.clamp(0.0, 1.0)));
                        }
                    }
                }
                xc = cp.solve(&pin, xc, opts, &mut |_| {});
                coarse = cp.finish(&xc);
            }
        }
        // Cells across the local radius where it is thinnest, with the patches.
        let thinnest = sec
            .iter()
            .map(|&(p, r)| r / patch_levels.iter().find(|l| l.covers(p)).map_or(h, |l| l.grid.h))
            .fold(f64::INFINITY, f64::min);
        if h > h_wanted * 1.0001 && thinnest < k - 0.5 {
            warnings.push(FieldWarning::Coarsened { wanted: h_wanted, used: h, cells_across_thinnest: thinnest });
        }
        let mut lstats = vec![cp.stats.clone()];
        lstats.extend(patches.iter().map(|p| p.0.stats.clone()));
        let mut levels = vec![coarse];
        levels.extend(patch_levels);
        for st in &lstats {
            if !st.converged {
                warnings.push(FieldWarning::NotConverged { iterations: st.iterations, residual: st.residual });
            }
        }
        let c = &lstats[0];
        let memory_bytes = levels.iter().map(|l| l.bytes()).sum::<usize>();
        let stats = FieldStats {
            dims: levels[0].grid.n,
            h,
            h_wanted,
            r_thin,
            tube_radius: rho,
            unknowns: c.unknowns,
            skin_cuts: c.skin_cuts,
            tube_cuts: c.tube_cuts,
            inconsistent_edges: lstats.iter().map(|s| s.inconsistent).sum(),
            cg_iterations: c.iterations,
            residual: lstats.iter().map(|s| s.residual).fold(0.0, f64::max),
            memory_bytes,
            solver_bytes: lstats.iter().map(|s| s.solver_bytes).max().unwrap_or(0).max(memory_bytes),
            skeleton_nodes: sk.nodes.len(),
            patches: levels.len() - 1,
            patch_unknowns: lstats[1..].iter().map(|s| s.unknowns).sum(),
            patch_iterations: lstats[1..].iter().map(|s| s.iterations).sum(),
            h_fine,
            schwarz_iterations: schwarz,
            min_cells_across: thinnest,
        };
        progress(1.0);
        Ok(Field { levels, query, skeleton: sk, origin, opts: opts.clone(), diag, stats, warnings })
    }

    pub fn stats(&self) -> &FieldStats {
        &self.stats
    }
    /// Warnings of the build, for the UI (Display gives the user-facing text).
    pub fn warnings(&self) -> &[FieldWarning] {
        &self.warnings
    }
    /// The skeleton the field was solved for: input nodes inside M (moved if needed, same order,
    /// excluded ones dropped) followed by the nodes added by resampling.
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }
    /// Input node id of each node of [`Field::skeleton`] (None for resampled nodes).
    pub fn input_node(&self, i: usize) -> Option<usize> {
        self.origin.get(i).copied().flatten()
    }
    /// The coarse grid (covering the whole mesh).
    pub fn grid(&self) -> &Grid {
        &self.levels[0].grid
    }
    /// Grids of the fine patches around thin limbs (may be empty).
    pub fn patch_grids(&self) -> Vec<&Grid> {
        self.levels[1..].iter().map(|l| &l.grid).collect()
    }
    pub fn mesh_query(&self) -> &MeshQuery {
        &self.query
    }
    pub fn options(&self) -> &FieldOptions {
        &self.opts
    }

    /// f at node `c` of the coarse grid, if solved (None outside the domain, tube included).
    pub fn node_value(&self, c: [usize; 3]) -> Option<f64> {
        self.levels[0].node_value(c)
    }

    /// All solved node values of all levels with their positions (#U).
    pub fn node_values(&self) -> Vec<(DVec3, f64)> {
        let mut out = Vec::new();
        for l in &self.levels {
            for id in 0..l.grid.len() {
                let c = l.grid.ijk(id);
                if let Some(v) = l.node_value(c) {
                    out.push((l.grid.pos(c), v));
                }
            }
        }
        out
    }

    /// The level answering queries at p: the first fine patch covering p with a defined value
    /// there, else the coarse grid.
    pub(crate) fn level_at(&self, p: DVec3) -> &Level {
        self.patch_at(p).map_or(&self.levels[0], |(l, _)| l)
    }

    /// The patch covering p with a defined value there, and its blend weight: 1 deeper than one
    /// coarse cell inside the patch, falling smoothly to 0 at its border.
    fn patch_at(&self, p: DVec3) -> Option<(&Level, f64)> {
        self.patch_probe(p).map(|(l, _, w)| (l, w))
    }

    /// [`Self::patch_at`] with p's trilinear corners in that patch, so that value and gradient
    /// queries find the cell once.
    fn patch_probe(&self, p: DVec3) -> Option<(&Level, Corners, f64)> {
        let h = self.levels[0].grid.h;
        for l in &self.levels[1..] {
            if !l.covers(p) {
                continue;
            }
            if let Some(c) = l.corners(p) {
                let g = &l.grid;
                let mut d = f64::INFINITY;
                for a in 0..3 {
                    let lo = g.lo[a] + g.h;
                    let hi = g.lo[a] + (g.n[a] - 2) as f64 * g.h;
                    d = d.min(p[a] - lo).min(hi - p[a]);
                }
                let t = (d / h).clamp(0.0, 1.0);
                return Some((l, c, t * t * (3.0 - 2.0 * t)));
            }
        }
        None
    }

    /// (f(p), ∇f(p), the level answering at p) with one cell lookup per level: what
    /// [`Self::value`], [`Self::gradient`] and [`Self::level_at`] give, bit for bit. The tracer
    /// calls it once per step point.
    pub(crate) fn probe(&self, p: DVec3) -> (f64, DVec3, &Level) {
        let nan = (f64::NAN, DVec3::splat(f64::NAN));
        let coarse = &self.levels[0];
        match self.patch_probe(p) {
            Some((l, c, w)) if w < 1.0 => {
                let (vf, gf) = (l.value_at(&c), l.gradient_at(&c));
                let (vc, gc) = coarse.corners(p).map_or(nan, |cc| (coarse.value_at(&cc), coarse.gradient_at(&cc)));
                let v = if vc.is_finite() { w * vf + (1.0 - w) * vc } else { vf };
                let g = if gc.is_finite() { gf * w + gc * (1.0 - w) } else { gf };
                (v, g, l)
            }
            Some((l, c, _)) => (l.value_at(&c), l.gradient_at(&c), l),
            None => {
                let (v, g) = coarse.corners(p).map_or(nan, |c| (coarse.value_at(&c), coarse.gradient_at(&c)));
                (v, g, coarse)
            }
        }
    }

    /// f(p): trilinear in the grid cell (NaN far outside M). Inside M and outside the
    /// skeleton tube it is in [0, 1] up to interpolation overshoot in boundary cells, where
    /// corners carry values linearly extrapolated across the boundary (so f is smooth across it).
    pub fn value(&self, p: DVec3) -> f64 {
        match self.patch_probe(p) {
            Some((l, c, w)) if w < 1.0 => {
                let (vf, vc) = (l.value_at(&c), self.levels[0].value(p));
                if vc.is_finite() {
                    w * vf + (1.0 - w) * vc
                } else {
                    vf
                }
            }
            Some((l, c, _)) => l.value_at(&c),
            None => self.levels[0].value(p),
        }
    }

    /// ∇f(p): trilinear interpolation of the node gradients (C0, so integral lines are smooth;
    /// the gradient of the trilinear f itself would jump at every cell face). NaN far outside.
    pub fn gradient(&self, p: DVec3) -> DVec3 {
        let coarse = &self.levels[0];
        let grad = |l: &Level| l.corners(p).map_or(DVec3::splat(f64::NAN), |c| l.gradient_at(&c));
        match self.patch_probe(p) {
            Some((l, c, w)) if w < 1.0 => {
                let (gf, gc) = (l.gradient_at(&c), grad(coarse));
                if gc.is_finite() {
                    gf * w + gc * (1.0 - w)
                } else {
                    gf
                }
            }
            Some((l, c, _)) => l.gradient_at(&c),
            None => grad(coarse),
        }
    }

    /// Grid spacing of the level answering at p.
    pub fn spacing_at(&self, p: DVec3) -> f64 {
        self.levels[1..].iter().find(|l| l.covers(p)).map_or(self.levels[0].grid.h, |l| l.grid.h)
    }

    /// Radius of the maximal ball centred at p inside M: distance from p to the skin.
    pub fn max_ball_radius(&self, p: DVec3) -> f64 {
        self.query.distance(p)
    }

    /// Is p in a cell whose 8 corners are inside M and touch no skin-crossing edge?
    /// Such a cell is crossed by the skin only if a feature thinner than a cell hides in it.
    pub(crate) fn clear_cell(&self, p: DVec3) -> bool {
        self.level_at(p).clear_cell(p)
    }

    /// Is coarse grid node `c` inside M / in the skeleton tube (for the app's view and tests).
    pub fn node_flags(&self, c: [usize; 3]) -> (bool, bool) {
        let l = &self.levels[0];
        let f = l.flags[l.grid.id(c[0], c[1], c[2])];
        (f & INSIDE != 0, f & TUBE != 0)
    }

    /// Is p inside M and outside the skeleton tube, by the nearest node of the level at p?
    pub fn in_domain(&self, p: DVec3) -> bool {
        let l = self.level_at(p);
        let q = (p - l.grid.lo) / l.grid.h;
        let c = [q.x.round(), q.y.round(), q.z.round()];
        if !(0..3).all(|a| c[a] >= 0.0 && c[a] < l.grid.n[a] as f64) {
            return false;
        }
        let f = l.flags[l.grid.id(c[0] as usize, c[1] as usize, c[2] as usize)];
        f & (INSIDE | TUBE) == INSIDE
    }

    /// Length of the mesh's bbox diagonal.
    pub fn bbox_diagonal(&self) -> f64 {
        self.diag
    }
}
