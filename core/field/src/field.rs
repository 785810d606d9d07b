//! The guiding field f (thesis §4.1.1): Δf = 0 inside M, f = 0 on the skeleton, f = 1 on the
//! skin, on an embedded-boundary Cartesian grid (see the crate docs for the choices).

use crate::classify::{self, Cut, INSIDE, SKIN_NEAR, TUBE};
use crate::embed;
use crate::grid::Grid;
use crate::options::{FieldError, FieldOptions, FieldStats, FieldWarning};
use crate::solve::{self, System};
use cagelab_mesh::{query::MeshQuery, topology, TriMesh};
use cagelab_skeleton::Skeleton;
use glam::DVec3;

const NONE: u32 = u32::MAX;

/// A solved guiding field with its grid, the mesh query used for exact hits, and the skeleton
/// it was solved for.
pub struct Field {
    pub(crate) grid: Grid,
    /// Per grid node: INSIDE | TUBE | SKIN_NEAR bits.
    pub(crate) flags: Vec<u8>,
    /// Per grid node: slot in `vals`/`grads`, or NONE (no value: far outside).
    pub(crate) slot: Vec<u32>,
    /// f at solved nodes, then extrapolated ("ghost") values just across the boundaries.
    pub(crate) vals: Vec<f64>,
    /// Node gradients (boundary-aware finite differences).
    pub(crate) grads: Vec<[f32; 3]>,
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
        let max_u = opts.max_unknowns.max(1000) as f64;
        let bbox_vol = (bhi - blo + DVec3::splat(4.0 * h_wanted)).element_product().max(1e-300);
        let h_min_u = (volume / max_u).cbrt();
        let h_min_g = (bbox_vol / (24.0 * max_u).min(2.0e9)).cbrt();
        let h = h_wanted.max(h_min_u).max(h_min_g).max(diag * 1e-5);
        if h > h_wanted * 1.0001 {
            warnings.push(FieldWarning::Coarsened { wanted: h_wanted, used: h, cells_across_thinnest: r_thin / h });
        }
        let grid = Grid::covering(blo, bhi, h, 2);
        progress(0.05);

        // Final skeleton and tube.
        let sk = embed::resample_by_radius(&emb.skeleton, &query, h);
        let mut origin: Vec<Option<usize>> = emb.origin.iter().map(|&i| Some(i)).collect();
        origin.resize(sk.nodes.len(), None);
        let rho = (opts.tube_cells.max(0.75) * h).max(opts.tube_radius.unwrap_or(0.0));
        let val = sk.valences();
        // Tube radius per segment: ρ, but at most half the local radius so that where a limb is
        // thinner than the grid resolves, the tube does not poke through the skin.
        let rad: Vec<f64> = sk.nodes.iter().map(|&p| query.distance(p)).collect();
        let mut segs: Vec<(DVec3, DVec3, f64)> = sk
            .edges
            .iter()
            .map(|e| {
                let (a, b) = (e[0] as usize, e[1] as usize);
                (sk.nodes[a], sk.nodes[b], rho.min(0.5 * rad[a].min(rad[b])))
            })
            .collect();
        segs.extend((0..sk.nodes.len()).filter(|&i| val[i] == 0).map(|i| (sk.nodes[i], sk.nodes[i], rho.min(0.5 * rad[i]))));

        // Inside/outside and skin crossings.
        let scans: Vec<classify::Scan> = (0..3).map(|a| classify::scan(mesh, &grid, a)).collect();
        progress(0.12);
        let mut votes = vec![0u8; grid.len()];
        for s in &scans {
            classify::add_votes(s, &grid, &mut votes);
        }
        let (inside, _ties) = classify::resolve_votes(&votes, &grid, &query);
        drop(votes);
        let mut flags: Vec<u8> = inside.iter().map(|&b| if b { INSIDE } else { 0 }).collect();
        drop(inside);
        let mut cuts: Vec<Cut> = Vec::new();
        for s in &scans {
            classify::skin_cuts(s, &grid, &mut flags, &mut cuts);
        }
        drop(scans);
        let skin_cuts = cuts.len();
        crate::tube::mark(&grid, &segs, &mut flags);
        crate::tube::cuts(&grid, &segs, &flags, &mut cuts);
        let tube_cuts = cuts.len() - skin_cuts;
        cuts.sort_by(|a, b| a.key.cmp(&b.key).then(a.theta.total_cmp(&b.theta)));
        cuts.dedup_by_key(|c| c.key);
        progress(0.2);

        // Unknowns and rows.
        let is_domain = |f: u8| f & (INSIDE | TUBE) == INSIDE;
        let mut slot = vec![NONE; grid.len()];
        let mut node_of: Vec<u32> = Vec::new();
        for (id, &f) in flags.iter().enumerate() {
            if is_domain(f) {
                slot[id] = node_of.len() as u32;
                node_of.push(id as u32);
            }
        }
        let nu = node_of.len();
        if nu == 0 {
            return Err(FieldError::Grid("no grid node lies between the skeleton and the skin".into()));
        }
        let mut sys = System { nbr: vec![[NONE; 6]; nu], diag: vec![0.0; nu], rhs: vec![0.0; nu] };
        let mut inconsistent = 0;
        let mut ci = 0usize;
        // cut_start[u]: first cut of unknown u's node (cuts are sorted by node, then direction).
        let mut cut_start = vec![0u32; nu];
        for (u, &id) in node_of.iter().enumerate() {
            let id = id as usize;
            let c = grid.ijk(id);
            while ci < cuts.len() && cuts[ci].key < id as u64 * 6 {
                ci += 1;
            }
            cut_start[u] = ci as u32;
            for dir in 0..6 {
                let key = id as u64 * 6 + dir as u64;
                while ci < cuts.len() && cuts[ci].key < key {
                    ci += 1;
                }
                let (theta, value) = if ci < cuts.len() && cuts[ci].key == key {
                    (cuts[ci].theta as f64, cuts[ci].value as f64)
                } else {
                    match grid.neighbour(id, c, dir) {
                        Some(m) if slot[m] != NONE => {
                            sys.diag[u] += 1.0;
                            sys.nbr[u][dir] = slot[m];
                            continue;
                        }
                        Some(m) => {
                            inconsistent += 1;
                            (0.5, if flags[m] & TUBE != 0 { 0.0 } else { 1.0 })
                        }
                        None => {
                            inconsistent += 1;
                            (0.5, 1.0)
                        }
                    }
                };
                let th = theta.max(1e-4);
                sys.diag[u] += 1.0 / th;
                sys.rhs[u] += value / th;
            }
        }
        progress(0.25);
        let solver_bytes = sys.bytes() + nu * 8 * 4;
        let x0 = vec![0.5; nu];
        let sol = solve::pcg(&sys, x0, opts.tol, opts.max_iters.max(1), &mut |t| progress(0.25 + 0.65 * t));
        if !sol.converged {
            warnings.push(FieldWarning::NotConverged { iterations: sol.iterations, residual: sol.residual });
        }
        drop(sys);

        // Values, ghost values across the boundaries, node gradients.
        let mut vals = sol.x;
        // Cut of unknown u's node in direction dir.
        let lookup = |u: usize, id: usize, dir: usize| -> Option<(f64, f64)> {
            let key = id as u64 * 6 + dir as u64;
            cuts[cut_start[u] as usize..]
                .iter()
                .take_while(|c| c.key < id as u64 * 6 + 6)
                .find(|c| c.key == key)
                .map(|c| (c.theta as f64, c.value as f64))
        };
        let mut ghosts: Vec<(u32, f64)> = Vec::new();
        for (u, &id) in node_of.iter().enumerate() {
            let id = id as usize;
            let c = grid.ijk(id);
            for dir in 0..6 {
                let Some(m) = grid.neighbour(id, c, dir) else { continue };
                if slot[m] != NONE {
                    continue;
                }
                let (th, v) = lookup(u, id, dir)
                    .unwrap_or((0.5, if flags[m] & TUBE != 0 { 0.0 } else { 1.0 }));
                let fa = vals[u];
                ghosts.push((m as u32, fa + (v - fa) / th.max(1e-3)));
            }
        }
        ghosts.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let mut k = 0;
        while k < ghosts.len() {
            let m = ghosts[k].0;
            let mut s = 0.0;
            let mut cnt = 0.0;
            while k < ghosts.len() && ghosts[k].0 == m {
                s += ghosts[k].1;
                cnt += 1.0;
                k += 1;
            }
            slot[m as usize] = vals.len() as u32;
            vals.push(s / cnt);
        }
        drop(ghosts);
        progress(0.93);
        let mut grads = vec![[0f32; 3]; vals.len()];
        for id in 0..grid.len() {
            let sl = slot[id];
            if sl == NONE {
                continue;
            }
            let c = grid.ijk(id);
            let fa = vals[sl as usize];
            let domain = (sl as usize) < nu;
            let mut g = [0f32; 3];
            for a in 0..3 {
                let side = |dir: usize| -> Option<(f64, f64)> {
                    if domain {
                        if let Some(cv) = lookup(sl as usize, id, dir) {
                            return Some((cv.0.max(1e-3), cv.1));
                        }
                    }
                    let m = grid.neighbour(id, c, dir)?;
                    (slot[m] != NONE).then(|| (1.0, vals[slot[m] as usize]))
                };
                let d = match (side(2 * a), side(2 * a + 1)) {
                    (Some((dl, fl)), Some((dr, fr))) => {
                        fr * dl / (dr * (dl + dr)) - fl * dr / (dl * (dl + dr)) + fa * (dr - dl) / (dl * dr)
                    }
                    (Some((dl, fl)), None) => (fa - fl) / dl,
                    (None, Some((dr, fr))) => (fr - fa) / dr,
                    (None, None) => 0.0,
                };
                g[a] = (d / h) as f32;
            }
            grads[sl as usize] = g;
        }
        progress(0.99);
        let memory_bytes = flags.len() + slot.len() * 4 + vals.len() * 8 + grads.len() * 12;
        let stats = FieldStats {
            dims: grid.n,
            h,
            h_wanted,
            r_thin,
            tube_radius: rho,
            unknowns: nu,
            skin_cuts,
            tube_cuts,
            inconsistent_edges: inconsistent,
            cg_iterations: sol.iterations,
            residual: sol.residual,
            memory_bytes,
            solver_bytes: solver_bytes.max(memory_bytes),
            skeleton_nodes: sk.nodes.len(),
        };
        drop(cuts);
        progress(1.0);
        Ok(Field {
            grid,
            flags,
            slot,
            vals,
            grads,
            query,
            skeleton: sk,
            origin,
            opts: opts.clone(),
            diag,
            stats,
            warnings,
        })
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
    pub fn grid(&self) -> &Grid {
        &self.grid
    }
    pub fn mesh_query(&self) -> &MeshQuery {
        &self.query
    }
    pub fn options(&self) -> &FieldOptions {
        &self.opts
    }

    /// f at the grid node `c`, if solved (None for nodes outside the domain, tube included).
    pub fn node_value(&self, c: [usize; 3]) -> Option<f64> {
        let id = self.grid.id(c[0], c[1], c[2]);
        let sl = self.slot[id];
        (sl != NONE && self.flags[id] & (INSIDE | TUBE) == INSIDE).then(|| self.vals[sl as usize])
    }

    /// All solved node values with their positions (#U).
    pub fn node_values(&self) -> Vec<(DVec3, f64)> {
        (0..self.grid.len())
            .filter_map(|id| self.node_value(self.grid.ijk(id)).map(|v| (self.grid.pos(self.grid.ijk(id)), v)))
            .collect()
    }

    /// Trilinear weights of the defined corners of p's cell, renormalised; None if none defined.
    fn corners(&self, p: DVec3) -> Option<([(u32, f64); 8], usize)> {
        let (c, t) = self.grid.cell(p)?;
        let mut out = [(NONE, 0.0); 8];
        let mut n = 0;
        let mut wsum = 0.0;
        for k in 0..8 {
            let (dx, dy, dz) = (k & 1, (k >> 1) & 1, (k >> 2) & 1);
            let id = self.grid.id(c[0] + dx, c[1] + dy, c[2] + dz);
            let sl = self.slot[id];
            if sl == NONE {
                continue;
            }
            let w = (if dx == 1 { t.x } else { 1.0 - t.x })
                * (if dy == 1 { t.y } else { 1.0 - t.y })
                * (if dz == 1 { t.z } else { 1.0 - t.z });
            out[n] = (sl, w);
            wsum += w;
            n += 1;
        }
        if n == 0 || wsum <= 1e-12 {
            return None;
        }
        for o in out.iter_mut().take(n) {
            o.1 /= wsum;
        }
        Some((out, n))
    }

    /// f(p): trilinear in the grid cell (NaN far outside M). Inside M and outside the
    /// skeleton tube it is in [0, 1] up to interpolation overshoot in boundary cells, where
    /// corners carry values linearly extrapolated across the boundary (so f is smooth across it).
    pub fn value(&self, p: DVec3) -> f64 {
        match self.corners(p) {
            Some((c, n)) => c[..n].iter().map(|&(s, w)| w * self.vals[s as usize]).sum(),
            None => f64::NAN,
        }
    }

    /// ∇f(p): trilinear interpolation of the node gradients (C0, so integral lines are smooth;
    /// the gradient of the trilinear f itself would jump at every cell face). NaN far outside.
    pub fn gradient(&self, p: DVec3) -> DVec3 {
        match self.corners(p) {
            Some((c, n)) => c[..n].iter().fold(DVec3::ZERO, |acc, &(s, w)| {
                let g = self.grads[s as usize];
                acc + DVec3::new(g[0] as f64, g[1] as f64, g[2] as f64) * w
            }),
            None => DVec3::splat(f64::NAN),
        }
    }

    /// Radius of the maximal ball centred at p inside M: distance from p to the skin.
    pub fn max_ball_radius(&self, p: DVec3) -> f64 {
        self.query.distance(p)
    }

    /// Is p in a cell whose 8 corners are inside M and touch no skin-crossing edge?
    /// Such a cell is crossed by the skin only if a feature thinner than a cell hides in it.
    pub(crate) fn clear_cell(&self, p: DVec3) -> bool {
        let Some((c, _)) = self.grid.cell(p) else { return false };
        for k in 0..8 {
            let id = self.grid.id(c[0] + (k & 1), c[1] + ((k >> 1) & 1), c[2] + ((k >> 2) & 1));
            if self.flags[id] & (INSIDE | SKIN_NEAR) != INSIDE {
                return false;
            }
        }
        true
    }

    /// Is grid node `c` inside M / in the skeleton tube (for the app's view and tests).
    pub fn node_flags(&self, c: [usize; 3]) -> (bool, bool) {
        let f = self.flags[self.grid.id(c[0], c[1], c[2])];
        (f & INSIDE != 0, f & TUBE != 0)
    }

    /// Length of the mesh's bbox diagonal.
    pub fn bbox_diagonal(&self) -> f64 {
        self.diag
    }
}
