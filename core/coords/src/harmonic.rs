//! Harmonic Coordinates (Joshi, Meyer, DeRose, Green, Sanocki 2007): h_i with Δh_i = 0 inside the
//! cage and h_i = the piecewise-linear hat function of cage vertex i on its (triangulated) surface.
//!
//! Discretisation: the guiding field's embedded-boundary Cartesian grid (`cagelab_field`): nodes
//! classified inside by signed ray crossings, grid edges cut by the cage at their exact crossing θh
//! entering the row symmetrically (Gibou et al. 2002 — second order, an M-matrix, so 0 ≤ h_i ≤ 1 by
//! the discrete maximum principle, and exact for linear functions), solved with the field's SSOR-PCG
//! (two cage vertices per pass, `solve_pair`).
//! One matrix, one right-hand side per cage vertex: the boundary value at a crossing is the hat
//! function at the crossing's closest cage point.
//!
//! Evaluation at a point: trilinear in its cell. Corners outside the cage take ghost values, linear
//! extrapolations through the cut edges from their inside neighbours (Σ_n (h_B − (1 − θ_n) h_n) / Σ θ_n,
//! exact for linear data); corners with neither take the least-squares linear fit of the cell's known
//! corners (exact for linear data too). A point whose cell has fewer than four known corners (a part
//! thinner than the grid) takes the hat values of its closest cage point and is counted in
//! [`HarmonicStats::projected`].
//!
//! Grid (adaptive like the guiding field's, `cagelab_field::field`): a coarse grid, h = (longest side
//! of the cage box) / `cells`, raised until its unknowns fit `max_unknowns`; then fine patches where
//! the cage is thinner than (k − ½) coarse cells across its local radius (k = 4 as the field's
//! `cells_per_radius`), boxes from the field's `patch_boxes`, spacing = local radius / k (at least
//! h/16, coarser while all patches' unknowns exceed `patch_unknowns`). A patch's outer node layer
//! takes the coarse solution (one-way Schwarz, as the field's default); a point takes the patch's
//! value, blended with the coarse one over the patch's outer coarse cell (smoothstep) so weights stay
//! continuous. The local radius at a character point: half the chord of the cage from its closest
//! cage point inward along that face's normal, placed at the chord's midpoint (one sample per
//! occupied coarse cell). Not the distance to the cage from there, which is small near every edge
//! of a thick part. Output: #P×#C row-major.

use crate::{Cage, CoordsError};
use cagelab_field::classify::{self, Cut, INSIDE};
use cagelab_field::solve::System;
use cagelab_field::solve_pair::pcg_pair;
use cagelab_field::nodes::{number_nodes, NONE};
use cagelab_field::Grid;
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::TriMesh;
use glam::DVec3;
use std::collections::HashMap;

/// Cells across the local radius the patches aim at (the guiding field's `cells_per_radius`).
const CELLS_PER_RADIUS: f64 = 4.0;

/// Resolution and solver settings.
#[derive(Clone, Debug)]
pub struct HarmonicOptions {
    /// Grid cells along the longest side of the cage's bounding box (coarse grid).
    pub cells: usize,
    /// At most this many unknowns on the coarse grid (h is raised to respect it): bounds memory and time.
    pub max_unknowns: usize,
    /// CG stops at ‖r‖ ≤ tol‖b‖.
    pub tol: f64,
    /// Fine patches where the cage is thin (see the module doc).
    pub refine: bool,
    /// Unknown budget of all patches together.
    pub patch_unknowns: usize,
}

impl Default for HarmonicOptions {
    fn default() -> Self {
        HarmonicOptions { cells: 96, max_unknowns: 40_000, tol: 1e-10, refine: true, patch_unknowns: 40_000 }
    }
}

/// Figures of one bind.
#[derive(Clone, Debug, Default)]
pub struct HarmonicStats {
    /// Coarse nodes per axis and spacing.
    pub grid: [usize; 3],
    pub h: f64,
    /// Unknowns of the coarse grid and of all patches.
    pub unknowns: usize,
    pub patches: usize,
    pub patch_unknowns: usize,
    /// Finest patch spacing (h without patches).
    pub h_fine: f64,
    /// Grid edges cut by the cage (all levels).
    pub cuts: usize,
    /// CG iterations over all cage vertices and levels, and the largest final relative residual.
    pub iterations: usize,
    pub max_residual: f64,
    /// Points evaluated by the closest-point fallback (cell with < 4 known corners on every level).
    pub projected: usize,
    /// Peak working memory of the solve (systems, ghosts, per-point stencils, one solution), bytes.
    pub bytes: usize,
}

/// Harmonic coordinates of `points` (P: #P×3). Returns #P×#C row-major.
pub fn harmonic(cage: &Cage, points: &[DVec3], progress: &mut dyn FnMut(f64)) -> Result<Vec<f64>, CoordsError> {
    harmonic_with(cage, points, &HarmonicOptions::default(), progress).map(|r| r.0)
}

/// Where a value used at a point comes from, on one level.
#[derive(Clone, Copy)]
enum Src {
    /// Unknown, or (index ≥ #U) fixed border node #U + k of a patch.
    Unknown(u32),
    Ghost(u32),
}

/// A value as weights of one level's node values and ghosts.
type Stencil = Vec<(Src, f64)>;

/// A cut grid edge from unknown `u`: distance θ (cells) and the hat function at the crossing.
struct Boundary {
    u: u32,
    theta: f64,
    verts: [u32; 3],
    bary: [f64; 3],
}

/// One assembled grid level: the coarse grid or a patch.
struct Level {
    grid: Grid,
    /// Per node: unknown index, #U + k for fixed border node k (patches), or NONE.
    slot: Vec<u32>,
    nu: usize,
    sys: System,
    bnd: Vec<Boundary>,
    /// Ghost index of outside nodes at the end of a cut edge, and the boundary entries defining it.
    ghost_of: HashMap<u32, u32>,
    ghost_from: Vec<Vec<u32>>,
    /// (unknown, border node k): unknown's grid neighbour is fixed border node k.
    links: Vec<(u32, u32)>,
    /// Positions of the fixed border nodes (#B).
    border_pos: Vec<DVec3>,
    /// Right-hand side entries per cage vertex: (unknown, B_i(x_B) / θ).
    by_vertex: Vec<Vec<(u32, f64)>>,
    patch: bool,
}

/// Classify `grid`'s nodes against the cage (the field's classification): inside flags, the number
/// inside, the cut edges sorted.
fn classify_grid(mesh: &TriMesh, query: &MeshQuery, grid: &Grid) -> (Vec<u8>, usize, Vec<Cut>) {
    let (flags, mut cuts) = classify::classify_grid(mesh, query, grid);
    classify::sort_cuts(&mut cuts);
    let count = flags.iter().filter(|&&f| f & INSIDE != 0).count();
    (flags, count, cuts)
}

/// The triangle of the cage closest to `x` and the clamped barycentric coordinates there.
fn hat(mesh: &TriMesh, query: &MeshQuery, x: DVec3) -> ([u32; 3], [f64; 3]) {
    let cp = query.closest_point(x);
    let t = mesh.triangles[cp.face as usize];
    (t, barycentric(t.map(|i| mesh.positions[i as usize]), cp.point))
}

impl Level {
    /// Rows of the embedded-boundary Laplacian on a classified grid. `patch`: the inside nodes of
    /// the outer layer are fixed border nodes. None when no node is an unknown.
    fn assemble(mesh: &TriMesh, query: &MeshQuery, grid: Grid, flags: &[u8], cuts: &[Cut], nc: usize, patch: bool) -> Option<Level> {
        // A patch's outer layer of inside nodes is fixed (all of it).
        let mut all = |_: usize| true;
        let border = patch.then_some(&mut all as &mut dyn FnMut(usize) -> bool);
        let (slot, node_of, fixed) = number_nodes(&grid, flags, |f| f & INSIDE != 0, border);
        let nu = node_of.len();
        if nu == 0 {
            return None;
        }
        let border_pos: Vec<DVec3> = fixed.iter().map(|&id| grid.pos(grid.ijk(id as usize))).collect();
        let mut sys = System { nbr: vec![[NONE; 6]; nu], diag: vec![0.0; nu], rhs: vec![0.0; nu] };
        let mut bnd: Vec<Boundary> = Vec::new();
        let mut ghost_of: HashMap<u32, u32> = HashMap::new();
        let mut ghost_from: Vec<Vec<u32>> = Vec::new();
        let mut links = Vec::new();
        let mut ci = 0usize;
        for (u, &id) in node_of.iter().enumerate() {
            let id = id as usize;
            let c = grid.ijk(id);
            for dir in 0..6 {
                let key = id as u64 * 6 + dir as u64;
                while ci < cuts.len() && cuts[ci].key < key {
                    ci += 1;
                }
                let nbr = grid.neighbour(id, c, dir);
                let axis = DVec3::AXES[dir / 2] * if dir % 2 == 0 { -1.0 } else { 1.0 };
                let theta = if ci < cuts.len() && cuts[ci].key == key {
                    (cuts[ci].theta as f64).max(1e-4)
                } else {
                    match nbr {
                        Some(m) if slot[m] != NONE => {
                            sys.diag[u] += 1.0;
                            if (slot[m] as usize) < nu {
                                sys.nbr[u][dir] = slot[m];
                            } else {
                                links.push((u as u32, slot[m] - nu as u32));
                            }
                            continue;
                        }
                        // Classification and crossings disagree (the node on the cage, or a grazing
                        // crossing): the boundary where the edge's midpoint projects onto the cage.
                        _ => {
                            let cp = query.closest_point(grid.pos(c) + axis * (0.5 * grid.h)).point;
                            ((cp - grid.pos(c)).dot(axis) / grid.h).clamp(1e-4, 1.0)
                        }
                    }
                };
                let (verts, bary) = hat(mesh, query, grid.pos(c) + axis * (theta * grid.h));
                sys.diag[u] += 1.0 / theta;
                let b = bnd.len() as u32;
                bnd.push(Boundary { u: u as u32, theta, verts, bary });
                if let Some(m) = nbr.filter(|&m| slot[m] == NONE) {
                    let next = ghost_from.len() as u32;
                    let g = *ghost_of.entry(m as u32).or_insert(next);
                    if g == next {
                        ghost_from.push(Vec::new());
                    }
                    ghost_from[g as usize].push(b);
                }
            }
        }
        let mut by_vertex: Vec<Vec<(u32, f64)>> = vec![Vec::new(); nc];
        for b in &bnd {
            for k in 0..3 {
                if b.bary[k] != 0.0 {
                    by_vertex[b.verts[k] as usize].push((b.u, b.bary[k] / b.theta));
                }
            }
        }
        Some(Level { grid, slot, nu, sys, bnd, ghost_of, ghost_from, links, border_pos, by_vertex, patch })
    }

    fn bytes(&self) -> usize {
        self.sys.bytes()
            + self.nu * 8 * 4
            + self.bnd.len() * std::mem::size_of::<Boundary>()
            + self.grid.len() * 4
            + self.ghost_from.len() * 40
            + self.by_vertex.iter().map(|v| v.len() * 16).sum::<usize>()
    }

    /// Solve for cage vertices `ij` (two at once, the same matrix) with their border values
    /// (#B each). Per vertex: the node values (#U + #B, indexed like `slot`) and the ghost values;
    /// with CG iterations and residuals.
    #[allow(clippy::type_complexity)]
    fn solve_pair(&self, ij: [usize; 2], border: [&[f64]; 2], tol: f64) -> ([(Vec<f64>, Vec<f64>); 2], usize, f64) {
        let mut rhs = vec![[0.0; 2]; self.nu];
        for l in 0..2 {
            for &(u, v) in &self.by_vertex[ij[l]] {
                rhs[u as usize][l] += v;
            }
            for &(u, k) in &self.links {
                rhs[u as usize][l] += border[l][k as usize];
            }
        }
        let sol = pcg_pair(&self.sys, &rhs, tol, 10_000);
        let out = [0, 1].map(|l| {
            let i = ij[l];
            let mut x: Vec<f64> = sol.x.iter().map(|v| v[l]).collect();
            x.extend_from_slice(border[l]);
            let hat_i = |b: &Boundary| (0..3).filter(|&k| b.verts[k] as usize == i).map(|k| b.bary[k]).sum::<f64>();
            let ghosts = self
                .ghost_from
                .iter()
                .map(|from| {
                    let (mut num, mut den) = (0.0, 0.0);
                    for &bi in from {
                        let b = &self.bnd[bi as usize];
                        num += hat_i(b) - (1.0 - b.theta) * x[b.u as usize];
                        den += b.theta;
                    }
                    num / den
                })
                .collect();
            (x, ghosts)
        });
        (out, sol.iterations[0] + sol.iterations[1], sol.residual[0].max(sol.residual[1]))
    }

    /// Does this level answer at p? (coarse: its whole grid; patch: its box shrunk by one cell,
    /// where no cell corner is outside the patch.)
    fn covers(&self, p: DVec3) -> bool {
        let q = (p - self.grid.lo) / self.grid.h;
        !self.patch || (0..3).all(|a| q[a] >= 1.0 && q[a] <= (self.grid.n[a] - 2) as f64)
    }

    /// Blend weight of a patch at p: 1 deeper than one coarse cell (`hc`) inside its answering box,
    /// smoothly to 0 at its edge (the field's rule).
    fn blend(&self, p: DVec3, hc: f64) -> f64 {
        let g = &self.grid;
        let mut d = f64::INFINITY;
        for a in 0..3 {
            d = d.min(p[a] - (g.lo[a] + g.h)).min(g.lo[a] + (g.n[a] - 2) as f64 * g.h - p[a]);
        }
        let t = (d / hc).clamp(0.0, 1.0);
        t * t * (3.0 - 2.0 * t)
    }
}

/// The local radius of the cage at character points: one sample per occupied cell of `grid`,
/// (centre of the part, radius) — see the module doc.
fn radius_samples(mesh: &TriMesh, query: &MeshQuery, grid: &Grid, points: &[DVec3], outward: f64) -> Vec<(DVec3, f64)> {
    let diag = mesh.bbox_diagonal();
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for &p in points {
        let Some((c, _)) = grid.cell(p) else { continue };
        if !seen.insert(grid.id(c[0], c[1], c[2])) {
            continue;
        }
        let cp = query.closest_point(p);
        if cp.face == u32::MAX {
            continue;
        }
        let [a, b, cc] = mesh.triangles[cp.face as usize].map(|i| mesh.positions[i as usize]);
        let n = (b - a).cross(cc - a).normalize_or_zero() * -outward;
        if n == DVec3::ZERO {
            continue;
        }
        let o = cp.point + n * (1e-9 * diag);
        if let Some(hit) = query.ray_hit(o, n * (2.0 * diag), 1.0) {
            // Half the chord: the part's half-thickness across this face.
            out.push((o + n * (hit.t * diag), hit.t * diag));
        }
    }
    out
}

/// Harmonic coordinates with explicit options; also returns the bind's figures.
pub fn harmonic_with(
    cage: &Cage,
    points: &[DVec3],
    opts: &HarmonicOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<(Vec<f64>, HarmonicStats), CoordsError> {
    cage.check_closed()?;
    if opts.cells < 2 || opts.max_unknowns < 8 {
        return Err(CoordsError::Invalid("harmonic coordinates need at least 2 cells and 8 unknowns".into()));
    }
    let mesh = cage.trimesh();
    let query = MeshQuery::new(&mesh);
    let nc = cage.num_vertices();
    let (lo, hi) = mesh.bbox();
    let ext = hi - lo;
    let mut h = ext.max_element() / opts.cells as f64;
    let signed = cage.signed_volume();
    let vol = signed.abs();
    if vol / h.powi(3) > opts.max_unknowns as f64 {
        h = (vol / opts.max_unknowns as f64).cbrt();
    }
    // Shifted by an irrational fraction of h so axis-aligned cage faces do not pass through nodes.
    let shift = DVec3::new(0.307, 0.271, 0.223);
    // Classify; coarsen while the inside count exceeds the budget.
    let (grid, flags, cuts) = loop {
        let grid = Grid::covering(lo - shift * h, hi, h, 1);
        let (flags, count, cuts) = classify_grid(&mesh, &query, &grid);
        if count > opts.max_unknowns {
            h *= (count as f64 / opts.max_unknowns as f64).cbrt() * 1.01;
            continue;
        }
        break (grid, flags, cuts);
    };
    let coarse = Level::assemble(&mesh, &query, grid, &flags, &cuts, nc, false)
        .ok_or_else(|| CoordsError::Invalid("the cage is thinner than the harmonic grid everywhere".into()))?;
    drop((flags, cuts));
    progress(0.02);
    let mut levels = vec![coarse];
    if opts.refine && opts.patch_unknowns > 0 {
        let outward = if signed < 0.0 { -1.0 } else { 1.0 };
        let samples = radius_samples(&mesh, &query, &levels[0].grid, points, outward);
        let k = CELLS_PER_RADIUS;
        let boxes = cagelab_field::field::patch_boxes(&samples, h, k - 0.5, 2.0, lo, hi);
        let mut scale = 1.0f64;
        // Nodes of all patch grids at most 12× the unknown budget (as the field), then unknowns.
        let budget = opts.patch_unknowns as f64;
        let nodes = |s: f64| -> f64 {
            boxes.iter().map(|b| (b.1 - b.0 + DVec3::splat(2.0 * hf_of(b.2, h, s))).element_product() / hf_of(b.2, h, s).powi(3)).sum()
        };
        let n0 = nodes(1.0);
        if n0 > 12.0 * budget {
            scale = (n0 / (12.0 * budget)).cbrt() * 1.01;
        }
        loop {
            let mut patches = Vec::new();
            let mut unknowns = 0;
            for b in &boxes {
                let hf = hf_of(b.2, h, scale);
                if hf > 0.67 * h {
                    continue;
                }
                let g = Grid::covering(b.0 - shift * hf, b.1, hf, 1);
                let (flags, count, cuts) = classify_grid(&mesh, &query, &g);
                unknowns += count;
                if let Some(l) = Level::assemble(&mesh, &query, g, &flags, &cuts, nc, true) {
                    patches.push(l);
                }
            }
            if unknowns as f64 > budget {
                scale *= (unknowns as f64 / budget).cbrt() * 1.01;
                continue;
            }
            levels.extend(patches);
            break;
        }
    }
    progress(0.05);
    let hc = levels[0].grid.h;
    // Border nodes of each patch: their stencil on the coarse grid (None: closest-point hats).
    let border_st: Vec<Vec<Option<Stencil>>> =
        levels[1..].iter().map(|l| l.border_pos.iter().map(|&x| point_stencil(&levels[0], x)).collect()).collect();
    let border_hat: Vec<Vec<([u32; 3], [f64; 3])>> =
        levels[1..].iter().map(|l| l.border_pos.iter().map(|&x| hat(&mesh, &query, x)).collect()).collect();
    // Per point: (level, source, weight) entries, or the hat values of its closest cage point.
    let mut stencils: Vec<Vec<(u16, Src, f64)>> = Vec::with_capacity(points.len());
    let mut projected: Vec<Option<([u32; 3], [f64; 3])>> = vec![None; points.len()];
    let mut n_projected = 0;
    for (p, &x) in points.iter().enumerate() {
        let fine = (1..levels.len())
            .filter(|&l| levels[l].covers(x))
            .find_map(|l| point_stencil(&levels[l], x).map(|s| (l, s)));
        let coarse = point_stencil(&levels[0], x);
        let mut st: Vec<(u16, Src, f64)> = Vec::new();
        match (fine, coarse) {
            (Some((l, sf)), sc) => {
                let w = if sc.is_some() { levels[l].blend(x, hc) } else { 1.0 };
                st.extend(sf.into_iter().map(|(s, v)| (l as u16, s, w * v)));
                if w < 1.0 {
                    st.extend(sc.unwrap().into_iter().map(|(s, v)| (0, s, (1.0 - w) * v)));
                }
            }
            (None, Some(sc)) => st.extend(sc.into_iter().map(|(s, v)| (0, s, v))),
            (None, None) => {
                projected[p] = Some(hat(&mesh, &query, x));
                n_projected += 1;
            }
        }
        stencils.push(st);
    }
    let mut out = vec![0.0; points.len() * nc];
    let mut stats = HarmonicStats {
        grid: levels[0].grid.n,
        h,
        unknowns: levels[0].nu,
        patches: levels.len() - 1,
        patch_unknowns: levels[1..].iter().map(|l| l.nu).sum(),
        h_fine: levels.iter().map(|l| l.grid.h).fold(h, f64::min),
        cuts: levels.iter().map(|l| l.bnd.len()).sum(),
        projected: n_projected,
        ..Default::default()
    };
    stats.bytes = levels.iter().map(|l| l.bytes() + (l.nu + l.border_pos.len() + l.ghost_from.len()) * 8).sum::<usize>()
        + stencils.iter().map(|s| s.len() * std::mem::size_of::<(u16, Src, f64)>() + 24).sum::<usize>()
        + border_st.iter().flatten().map(|s| s.as_ref().map_or(0, |s| s.len() * 16) + 24).sum::<usize>();
    let hat_value = |(verts, bary): &([u32; 3], [f64; 3]), i: usize| -> f64 {
        (0..3).filter(|&k| verts[k] as usize == i).map(|k| bary[k]).sum()
    };
    let value = |vals: &[f64], ghosts: &[f64], st: &[(Src, f64)]| -> f64 {
        st.iter()
            .map(|&(s, w)| {
                w * match s {
                    Src::Unknown(u) => vals[u as usize],
                    Src::Ghost(g) => ghosts[g as usize],
                }
            })
            .sum()
    };
    // Two cage vertices per pass (an odd last one is solved twice; its copy is dropped).
    let mut sols: Vec<[(Vec<f64>, Vec<f64>); 2]> = Vec::with_capacity(levels.len());
    for i in (0..nc).step_by(2) {
        let ij = [i, (i + 1).min(nc - 1)];
        sols.clear();
        for l in 0..levels.len() {
            let border: [Vec<f64>; 2] = [0, 1].map(|lane| {
                if l == 0 {
                    return Vec::new();
                }
                let (cv, cg) = &sols[0][lane];
                border_st[l - 1]
                    .iter()
                    .zip(&border_hat[l - 1])
                    .map(|(st, hb)| st.as_ref().map_or_else(|| hat_value(hb, ij[lane]), |st| value(cv, cg, st)))
                    .collect()
            });
            let (x, it, res) = levels[l].solve_pair(ij, [&border[0], &border[1]], opts.tol);
            stats.iterations += it;
            stats.max_residual = stats.max_residual.max(res);
            sols.push(x);
        }
        for lane in 0..(ij[1] - ij[0] + 1) {
            let i = ij[lane];
            for (p, st) in stencils.iter().enumerate() {
                out[p * nc + i] = match &projected[p] {
                    Some(hb) => hat_value(hb, i),
                    None => st
                        .iter()
                        .map(|&(l, s, w)| {
                            let (vals, ghosts) = &sols[l as usize][lane];
                            w * match s {
                                Src::Unknown(u) => vals[u as usize],
                                Src::Ghost(g) => ghosts[g as usize],
                            }
                        })
                        .sum(),
                };
            }
        }
        progress(0.05 + 0.95 * (ij[1] + 1) as f64 / nc as f64);
    }
    Ok((out, stats))
}

/// Patch spacing for local radius `r`: r / k, at most h/2, at least h/16, times the budget's `scale`.
fn hf_of(r: f64, h: f64, scale: f64) -> f64 {
    (r / CELLS_PER_RADIUS).min(0.5 * h).max(h / 16.0) * scale
}

/// Barycentric coordinates of `p` (on or near the triangle `t`), clamped to the triangle.
fn barycentric(t: [DVec3; 3], p: DVec3) -> [f64; 3] {
    let (e1, e2, q) = (t[1] - t[0], t[2] - t[0], p - t[0]);
    let (a, b, c) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
    let (d, e) = (q.dot(e1), q.dot(e2));
    let det = a * c - b * b;
    if det <= 0.0 {
        return [1.0, 0.0, 0.0];
    }
    let v = ((c * d - b * e) / det).clamp(0.0, 1.0);
    let w = ((a * e - b * d) / det).clamp(0.0, 1.0 - v);
    [1.0 - v - w, v, w]
}

/// The value at `x` on `level` as weights of its nodes and ghosts: trilinear in its cell, corners
/// without a value replaced by the least-squares linear fit of the known ones. None when fewer than
/// four corners are known (or they are coplanar) or `x` is outside the grid.
fn point_stencil(level: &Level, x: DVec3) -> Option<Stencil> {
    let (grid, slot, ghost_of) = (&level.grid, &level.slot, &level.ghost_of);
    let (c, t) = grid.cell(x)?;
    let mut known: Vec<(Src, DVec3)> = Vec::with_capacity(8);
    let mut corners = [(None, 0.0, DVec3::ZERO); 8];
    for (k, corner) in corners.iter_mut().enumerate() {
        let o = [k & 1, (k >> 1) & 1, (k >> 2) & 1];
        let cc = [c[0] + o[0], c[1] + o[1], c[2] + o[2]];
        let id = grid.id(cc[0], cc[1], cc[2]);
        let w = (0..3).map(|a| if o[a] == 1 { t[a] } else { 1.0 - t[a] }).product::<f64>();
        let src = if slot[id] != NONE {
            Some(Src::Unknown(slot[id]))
        } else {
            ghost_of.get(&(id as u32)).map(|&g| Src::Ghost(g))
        };
        // Local coordinates in cells, for the fit.
        let local = DVec3::new(o[0] as f64, o[1] as f64, o[2] as f64);
        *corner = (src, w, local);
        if let Some(s) = src {
            known.push((s, local));
        }
    }
    let mut st: Vec<(Src, f64)> = Vec::with_capacity(8);
    if known.len() == 8 {
        for (s, w, _) in corners {
            st.push((s.unwrap(), w));
        }
        return Some(st);
    }
    if known.len() < 4 {
        return None;
    }
    // Least squares f(y) ≈ a + g·y over the known corners: the fit at y is Σ_k β_k(y) f_k with
    // β(y) = [1 y] (MᵀM)⁻¹ Mᵀ.
    let mut mtm = [[0.0; 4]; 4];
    for (_, y) in &known {
        let r = [1.0, y.x, y.y, y.z];
        for i in 0..4 {
            for j in 0..4 {
                mtm[i][j] += r[i] * r[j];
            }
        }
    }
    let inv = invert4(mtm)?;
    let fit = |y: DVec3| -> Vec<f64> {
        let q = [1.0, y.x, y.y, y.z];
        let coef: Vec<f64> = (0..4).map(|j| (0..4).map(|i| q[i] * inv[i][j]).sum()).collect();
        known.iter().map(|(_, yk)| coef[0] + coef[1] * yk.x + coef[2] * yk.y + coef[3] * yk.z).collect()
    };
    let mut acc: Vec<f64> = vec![0.0; known.len()];
    for (src, w, local) in corners {
        match src {
            Some(s) => st.push((s, w)),
            None => {
                for (a, b) in acc.iter_mut().zip(fit(local)) {
                    *a += w * b;
                }
            }
        }
    }
    for ((s, _), a) in known.iter().zip(acc) {
        st.push((*s, a));
    }
    Some(st)
}

/// Inverse of a symmetric 4×4 matrix by Gauss–Jordan with partial pivoting; None if (near) singular.
fn invert4(m: [[f64; 4]; 4]) -> Option<[[f64; 4]; 4]> {
    let mut a = m;
    let mut inv = [[0.0; 4]; 4];
    for (i, row) in inv.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    let scale = m.iter().flatten().fold(0.0f64, |s, x| s.max(x.abs()));
    for col in 0..4 {
        let piv = (col..4).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[piv][col].abs() <= 1e-9 * scale {
            return None;
        }
        a.swap(col, piv);
        inv.swap(col, piv);
        let d = a[col][col];
        for j in 0..4 {
            a[col][j] /= d;
            inv[col][j] /= d;
        }
        for i in 0..4 {
            if i != col {
                let f = a[i][col];
                for j in 0..4 {
                    a[i][j] -= f * a[col][j];
                    inv[i][j] -= f * inv[col][j];
                }
            }
        }
    }
    Some(inv)
}
