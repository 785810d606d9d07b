//! One grid level of the field: classification, rows, solve, ghost values and node gradients on
//! one Cartesian grid. The field is a coarse level over the whole mesh plus optional fine
//! patches around thin limbs, whose outer node layer takes its values from the coarse level
//! (a one-way composite grid).

use crate::classify::{self, Cut, INSIDE, SKIN_NEAR, TUBE};
use crate::grid::Grid;
use crate::nodes::number_nodes;
use crate::options::FieldOptions;
use crate::solve::{self, System};
use cagelab_mesh::{query::MeshQuery, TriMesh};
use glam::DVec3;

pub(crate) use crate::nodes::NONE;

/// Trilinear corners of a point's cell: (slot, renormalised weight) for the first n of 8.
pub(crate) type Corners = ([(u32, f64); 8], usize);

/// A solved grid.
pub struct Level {
    pub grid: Grid,
    /// Per grid node: INSIDE | TUBE | SKIN_NEAR bits.
    pub(crate) flags: Vec<u8>,
    /// Per grid node: slot in `vals`/`grads`, or NONE (no value: far outside).
    pub(crate) slot: Vec<u32>,
    /// f at the solved nodes (slots 0..nu), then fixed border nodes, then ghost values
    /// (linear extrapolation across the boundaries).
    pub(crate) vals: Vec<f64>,
    /// Node gradients (boundary-aware finite differences).
    pub(crate) grads: Vec<[f32; 3]>,
    pub(crate) nu: usize,
    /// Patches only: nodes of the outer layer are fixed, so queries use the inner box.
    pub(crate) patch: bool,
}

/// Figures of one level's solve.
#[derive(Clone, Debug, Default)]
pub struct LevelStats {
    pub unknowns: usize,
    pub skin_cuts: usize,
    pub tube_cuts: usize,
    pub inconsistent: usize,
    pub iterations: usize,
    pub residual: f64,
    pub converged: bool,
    pub solver_bytes: usize,
}

impl Level {
    pub fn bytes(&self) -> usize {
        self.flags.len() + self.slot.len() * 4 + self.vals.len() * 8 + self.grads.len() * 12
    }

    /// Classify `grid` and assemble its rows. `segs`: skeleton capsules (end, end, ρ). `fixed`:
    /// for a patch, the value imposed at the grid's outer node layer (NaN = treat as outside);
    /// later solves may change these values ([`Prepared::solve`]). None if no unknown.
    pub fn prepare(
        mesh: &TriMesh,
        query: &MeshQuery,
        grid: Grid,
        segs: &[(DVec3, DVec3, f64)],
        fixed: Option<&dyn Fn(DVec3) -> f64>,
        progress: &mut dyn FnMut(f64),
    ) -> Option<Prepared> {
        let (mut flags, mut cuts) = classify::classify_grid(mesh, query, &grid);
        progress(0.4);
        let skin_cuts = cuts.len();
        crate::tube::mark(&grid, segs, &mut flags);
        crate::tube::cuts(&grid, segs, &flags, &mut cuts);
        let tube_cuts = cuts.len() - skin_cuts;
        classify::sort_cuts(&mut cuts);
        progress(0.8);

        // Unknowns; for a patch the outer layer of domain nodes is fixed (not unknown).
        // A border node is fixed where `fixed` gives it a finite value.
        let mut border_vals = Vec::new();
        let mut keep = |id: usize| {
            let v = fixed.map_or(f64::NAN, |fx| fx(grid.pos(grid.ijk(id))));
            v.is_finite() && {
                border_vals.push(v);
                true
            }
        };
        let border = fixed.is_some().then_some(&mut keep as &mut dyn FnMut(usize) -> bool);
        let (slot, node_of, fixed_nodes) = number_nodes(&grid, &flags, |f| f & (INSIDE | TUBE) == INSIDE, border);
        let nu = node_of.len();
        if nu == 0 {
            return None;
        }
        let border_pos: Vec<DVec3> = fixed_nodes.iter().map(|&id| grid.pos(grid.ijk(id as usize))).collect();
        let mut sys = System { nbr: vec![[NONE; 6]; nu], diag: vec![0.0; nu], rhs: vec![0.0; nu] };
        let mut links: Vec<(u32, u32)> = Vec::new();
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
                        Some(m) if slot[m] != NONE && (slot[m] as usize) < nu => {
                            sys.diag[u] += 1.0;
                            sys.nbr[u][dir] = slot[m];
                            continue;
                        }
                        Some(m) if slot[m] != NONE => {
                            // Fixed border node of a patch: a known neighbour at distance h.
                            sys.diag[u] += 1.0;
                            links.push((u as u32, slot[m] - nu as u32));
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
        progress(1.0);
        let stats = LevelStats { unknowns: nu, skin_cuts, tube_cuts, inconsistent, ..Default::default() };
        Some(Prepared {
            grid,
            flags,
            slot,
            node_of,
            cuts,
            cut_start,
            sys,
            links,
            border_pos,
            border_vals,
            patch: fixed.is_some(),
            stats,
        })
    }

    /// Classify, assemble, solve and finish in one go (no coupling).
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        mesh: &TriMesh,
        query: &MeshQuery,
        grid: Grid,
        segs: &[(DVec3, DVec3, f64)],
        fixed: Option<&dyn Fn(DVec3) -> f64>,
        opts: &FieldOptions,
        progress: &mut dyn FnMut(f64),
    ) -> Option<(Level, LevelStats)> {
        let mut pr = Level::prepare(mesh, query, grid, segs, fixed, &mut |t| progress(0.25 * t))?;
        let x0 = vec![0.5; pr.stats.unknowns];
        let x = pr.solve(&[], x0, opts, &mut |t| progress(0.25 + 0.65 * t));
        let level = pr.finish(&x);
        progress(1.0);
        let mut st = pr.stats.clone();
        st.solver_bytes = st.solver_bytes.max(level.bytes());
        Some((level, st))
    }
    /// Does this level answer queries at p? (coarse: anywhere on its grid; patch: inside its
    /// box shrunk by one cell, where no corner is a fixed border node).
    pub fn covers(&self, p: DVec3) -> bool {
        if !self.patch {
            return true;
        }
        let q = (p - self.grid.lo) / self.grid.h;
        (0..3).all(|a| q[a] >= 1.0 && q[a] <= (self.grid.n[a] - 2) as f64)
    }

    /// Trilinear weights of the defined corners of p's cell, renormalised; None if none defined.
    pub(crate) fn corners(&self, p: DVec3) -> Option<Corners> {
        let (c, t) = self.grid.cell(p)?;
        let mut out = [(NONE, 0.0); 8];
        let mut n = 0;
        let mut wsum = 0.0;
        let base = self.grid.id(c[0], c[1], c[2]);
        let (sy, sz) = (self.grid.n[0], self.grid.n[0] * self.grid.n[1]);
        for k in 0..8 {
            let (dx, dy, dz) = (k & 1, (k >> 1) & 1, (k >> 2) & 1);
            let sl = self.slot[base + dx + dy * sy + dz * sz];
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

    /// f from p's corners ([`Self::corners`]).
    #[inline]
    pub(crate) fn value_at(&self, c: &Corners) -> f64 {
        c.0[..c.1].iter().map(|&(s, w)| w * self.vals[s as usize]).sum()
    }

    /// ∇f from p's corners ([`Self::corners`]).
    #[inline]
    pub(crate) fn gradient_at(&self, c: &Corners) -> DVec3 {
        c.0[..c.1].iter().fold(DVec3::ZERO, |acc, &(s, w)| {
            let g = self.grads[s as usize];
            acc + DVec3::new(g[0] as f64, g[1] as f64, g[2] as f64) * w
        })
    }

    pub fn value(&self, p: DVec3) -> f64 {
        self.corners(p).map_or(f64::NAN, |c| self.value_at(&c))
    }

    pub fn gradient(&self, p: DVec3) -> DVec3 {
        self.corners(p).map_or(DVec3::splat(f64::NAN), |c| self.gradient_at(&c))
    }

    /// Is p in a cell whose 8 corners are inside M and touch no skin-crossing edge?
    pub fn clear_cell(&self, p: DVec3) -> bool {
        let Some((c, _)) = self.grid.cell(p) else { return false };
        for k in 0..8 {
            let id = self.grid.id(c[0] + (k & 1), c[1] + ((k >> 1) & 1), c[2] + ((k >> 2) & 1));
            if self.flags[id] & (INSIDE | SKIN_NEAR) != INSIDE {
                return false;
            }
        }
        true
    }

    /// Number of unknowns whose node lies in the box [lo, hi].
    pub fn count_domain_in(&self, lo: DVec3, hi: DVec3) -> usize {
        let a = ((lo - self.grid.lo) / self.grid.h).ceil().max(DVec3::ZERO);
        let b = ((hi - self.grid.lo) / self.grid.h).floor();
        let mut n = 0;
        for k in a.z as usize..=(b.z.max(0.0) as usize).min(self.grid.n[2] - 1) {
            for j in a.y as usize..=(b.y.max(0.0) as usize).min(self.grid.n[1] - 1) {
                for i in a.x as usize..=(b.x.max(0.0) as usize).min(self.grid.n[0] - 1) {
                    let sl = self.slot[self.grid.id(i, j, k)];
                    n += (sl != NONE && (sl as usize) < self.nu) as usize;
                }
            }
        }
        n
    }

    /// f at grid node c if it is a solved unknown.
    pub fn node_value(&self, c: [usize; 3]) -> Option<f64> {
        let id = self.grid.id(c[0], c[1], c[2]);
        let sl = self.slot[id];
        (sl != NONE && (sl as usize) < self.nu).then(|| self.vals[sl as usize])
    }
}

/// A classified, assembled grid level whose Dirichlet data at patch borders (and at coarse
/// nodes overlapped by finer patches) may change between solves: the state of the Schwarz
/// iteration in [`crate::field`].
pub struct Prepared {
    pub grid: Grid,
    flags: Vec<u8>,
    slot: Vec<u32>,
    node_of: Vec<u32>,
    cuts: Vec<Cut>,
    cut_start: Vec<u32>,
    /// Rows with the fixed skin/tube data; border contributions are added per solve.
    sys: System,
    /// (unknown, border node k): unknown is a grid neighbour of fixed border node k.
    links: Vec<(u32, u32)>,
    /// Positions (#B) and current values (#B) of the fixed border nodes of a patch.
    pub border_pos: Vec<DVec3>,
    pub border_vals: Vec<f64>,
    patch: bool,
    pub stats: LevelStats,
}

impl Prepared {
    /// Unknowns (#U) positions.
    pub fn unknown_pos(&self, u: usize) -> DVec3 {
        self.grid.pos(self.grid.ijk(self.node_of[u] as usize))
    }
    pub fn unknowns(&self) -> usize {
        self.node_of.len()
    }

    /// Solve with the current border values and with the unknowns in `pinned` (unknown, value)
    /// held fixed (symmetric elimination: their couplings move to the neighbours' right-hand
    /// side). `x0`: #U start values. Returns #U values.
    pub fn solve(&mut self, pinned: &[(u32, f64)], x0: Vec<f64>, opts: &FieldOptions, progress: &mut dyn FnMut(f64)) -> Vec<f64> {
        let mut sys = System { nbr: self.sys.nbr.clone(), diag: self.sys.diag.clone(), rhs: self.sys.rhs.clone() };
        for &(u, k) in &self.links {
            sys.rhs[u as usize] += self.border_vals[k as usize];
        }
        if !pinned.is_empty() {
            let mut is_pinned = vec![false; sys.len()];
            for &(u, _) in pinned {
                is_pinned[u as usize] = true;
            }
            for &(u, v) in pinned {
                let u = u as usize;
                for dir in 0..6 {
                    let w = sys.nbr[u][dir];
                    if w != NONE && !is_pinned[w as usize] {
                        sys.nbr[w as usize][dir ^ 1] = NONE;
                        sys.rhs[w as usize] += v;
                    }
                }
                sys.nbr[u] = [NONE; 6];
                sys.diag[u] = 1.0;
                sys.rhs[u] = v;
            }
        }
        let mut x0 = x0;
        for &(u, v) in pinned {
            x0[u as usize] = v;
        }
        let sol = solve::pcg(&sys, x0, opts.tol, opts.max_iters.max(1), progress);
        self.stats.iterations += sol.iterations;
        self.stats.residual = sol.residual;
        self.stats.converged = sol.converged;
        self.stats.solver_bytes = self.stats.solver_bytes.max(sys.bytes() + sys.len() * 8 * 4);
        sol.x
    }

    /// Ghost values across the boundaries and node gradients for the solution `x` (#U).
    pub fn finish(&self, x: &[f64]) -> Level {
        let (grid, cuts, cut_start, node_of) = (&self.grid, &self.cuts, &self.cut_start, &self.node_of);
        let flags = &self.flags;
        let mut slot = self.slot.clone();
        let nu = node_of.len();
        let h = grid.h;
        let mut vals = x.to_vec();
        vals.extend_from_slice(&self.border_vals);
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
                let (th, v) = lookup(u, id, dir).unwrap_or((0.5, if flags[m] & TUBE != 0 { 0.0 } else { 1.0 }));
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
            for (a, ga) in g.iter_mut().enumerate() {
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
                *ga = (d / h) as f32;
            }
            grads[sl as usize] = g;
        }
        Level { grid: grid.clone(), flags: flags.clone(), slot, vals, grads, nu, patch: self.patch }
    }
}
