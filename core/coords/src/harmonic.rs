//! Harmonic Coordinates (Joshi, Meyer, DeRose, Green, Sanocki 2007): h_i with Δh_i = 0 inside the
//! cage and h_i = the piecewise-linear hat function of cage vertex i on its (triangulated) surface.
//!
//! Discretisation: the guiding field's embedded-boundary Cartesian grid (`cagelab_field`): nodes
//! classified inside by signed ray crossings, grid edges cut by the cage at their exact crossing θh
//! entering the row symmetrically (Gibou et al. 2002 — second order, an M-matrix, so 0 ≤ h_i ≤ 1 by
//! the discrete maximum principle, and exact for linear functions), solved with the field's SSOR-PCG.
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
//! Grid: h = (longest side of the cage box) / `cells`, raised until the unknowns fit `max_unknowns`.
//! Uniform (the field's fine patches are not used here). Output: #P×#C row-major.

use crate::{Cage, CoordsError};
use cagelab_field::classify::{self, Cut, INSIDE};
use cagelab_field::solve::{pcg, System};
use cagelab_field::Grid;
use cagelab_mesh::query::MeshQuery;
use glam::DVec3;

const NONE: u32 = u32::MAX;

/// Resolution and solver settings.
#[derive(Clone, Debug)]
pub struct HarmonicOptions {
    /// Grid cells along the longest side of the cage's bounding box.
    pub cells: usize,
    /// At most this many unknowns (h is raised to respect it): bounds memory and time.
    pub max_unknowns: usize,
    /// CG stops at ‖r‖ ≤ tol‖b‖.
    pub tol: f64,
}

impl Default for HarmonicOptions {
    fn default() -> Self {
        HarmonicOptions { cells: 96, max_unknowns: 40_000, tol: 1e-10 }
    }
}

/// Figures of one bind.
#[derive(Clone, Debug, Default)]
pub struct HarmonicStats {
    /// Nodes per axis and spacing.
    pub grid: [usize; 3],
    pub h: f64,
    pub unknowns: usize,
    /// Grid edges cut by the cage.
    pub cuts: usize,
    /// CG iterations over all cage vertices, and the largest final relative residual.
    pub iterations: usize,
    pub max_residual: f64,
    /// Points evaluated by the closest-point fallback (cell with < 4 known corners).
    pub projected: usize,
    /// Peak working memory of the solve (system, ghosts, per-point stencils, one solution), bytes.
    pub bytes: usize,
}

/// Harmonic coordinates of `points` (P: #P×3). Returns #P×#C row-major.
pub fn harmonic(cage: &Cage, points: &[DVec3], progress: &mut dyn FnMut(f64)) -> Result<Vec<f64>, CoordsError> {
    harmonic_with(cage, points, &HarmonicOptions::default(), progress).map(|r| r.0)
}

/// Where a value used at a point comes from.
#[derive(Clone, Copy)]
enum Src {
    Unknown(u32),
    Ghost(u32),
}

/// A cut grid edge from unknown `u`: distance θ (cells) and the hat function at the crossing.
struct Boundary {
    u: u32,
    theta: f64,
    verts: [u32; 3],
    bary: [f64; 3],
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
    let vol = cage.signed_volume().abs();
    if vol / h.powi(3) > opts.max_unknowns as f64 {
        h = (vol / opts.max_unknowns as f64).cbrt();
    }
    // Classify; coarsen while the inside count exceeds the budget.
    let (grid, flags, cuts) = loop {
        // Shifted by an irrational fraction of h so axis-aligned cage faces do not pass through nodes.
        let grid = Grid::covering(lo - DVec3::new(0.307, 0.271, 0.223) * h, hi, h, 1);
        let scans: Vec<classify::Scan> = (0..3).map(|a| classify::scan(&mesh, &grid, a)).collect();
        let mut votes = vec![0u8; grid.len()];
        for s in &scans {
            classify::add_votes(s, &grid, &mut votes);
        }
        let (inside, _) = classify::resolve_votes(&votes, &grid, &query);
        let count = inside.iter().filter(|&&b| b).count();
        if count > opts.max_unknowns {
            h *= (count as f64 / opts.max_unknowns as f64).cbrt() * 1.01;
            continue;
        }
        let mut flags: Vec<u8> = inside.iter().map(|&b| if b { INSIDE } else { 0 }).collect();
        let mut cuts: Vec<Cut> = Vec::new();
        for s in &scans {
            classify::skin_cuts(s, &grid, &mut flags, &mut cuts);
        }
        cuts.sort_by(|a, b| a.key.cmp(&b.key).then(a.theta.total_cmp(&b.theta)));
        cuts.dedup_by_key(|c| c.key);
        break (grid, flags, cuts);
    };
    progress(0.02);
    let mut slot = vec![NONE; grid.len()];
    let mut node_of = Vec::new();
    for (id, &f) in flags.iter().enumerate() {
        if f & INSIDE != 0 {
            slot[id] = node_of.len() as u32;
            node_of.push(id as u32);
        }
    }
    let nu = node_of.len();
    if nu == 0 {
        return Err(CoordsError::Invalid("the cage is thinner than the harmonic grid everywhere".into()));
    }
    // Rows; boundary entries with their hat values; ghost nodes (outside ends of cut edges).
    let hat = |x: DVec3| -> ([u32; 3], [f64; 3]) {
        let cp = query.closest_point(x);
        let t = mesh.triangles[cp.face as usize];
        (t, barycentric(t.map(|i| mesh.positions[i as usize]), cp.point))
    };
    let mut sys = System { nbr: vec![[NONE; 6]; nu], diag: vec![0.0; nu], rhs: vec![0.0; nu] };
    let mut bnd: Vec<Boundary> = Vec::new();
    let mut ghost_of: std::collections::HashMap<u32, u32> = std::collections::HashMap::new();
    // Per ghost node: the boundary entries (index into `bnd`) that extrapolate to it.
    let mut ghost_from: Vec<Vec<u32>> = Vec::new();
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
                        sys.nbr[u][dir] = slot[m];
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
            let (verts, bary) = hat(grid.pos(c) + axis * (theta * grid.h));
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
    progress(0.05);
    // Per point: the weighted sources of its value, or the hat values of its closest cage point.
    let mut stencils: Vec<Vec<(Src, f64)>> = Vec::with_capacity(points.len());
    let mut projected: Vec<Option<([u32; 3], [f64; 3])>> = vec![None; points.len()];
    let mut n_projected = 0;
    for (p, &x) in points.iter().enumerate() {
        match point_stencil(&grid, &slot, &ghost_of, x) {
            Some(s) => stencils.push(s),
            None => {
                stencils.push(Vec::new());
                projected[p] = Some(hat(x));
                n_projected += 1;
            }
        }
    }
    // Boundary entries per cage vertex: rhs_i[u] += B_i(x_B) / θ.
    let mut by_vertex: Vec<Vec<(u32, f64)>> = vec![Vec::new(); nc];
    for b in &bnd {
        for k in 0..3 {
            if b.bary[k] != 0.0 {
                by_vertex[b.verts[k] as usize].push((b.u, b.bary[k] / b.theta));
            }
        }
    }
    let mut out = vec![0.0; points.len() * nc];
    let mut stats = HarmonicStats { grid: grid.n, h: grid.h, unknowns: nu, cuts: bnd.len(), projected: n_projected, ..Default::default() };
    stats.bytes = sys.bytes()
        + nu * 8 * 4
        + bnd.len() * std::mem::size_of::<Boundary>()
        + stencils.iter().map(|s| s.len() * 16 + 24).sum::<usize>()
        + grid.len() * 5;
    let mut ghost_val = vec![0.0; ghost_from.len()];
    for i in 0..nc {
        sys.rhs.iter_mut().for_each(|r| *r = 0.0);
        for &(u, v) in &by_vertex[i] {
            sys.rhs[u as usize] += v;
        }
        let sol = pcg(&sys, vec![0.0; nu], opts.tol, 10_000, &mut |_| {});
        stats.iterations += sol.iterations;
        stats.max_residual = stats.max_residual.max(sol.residual);
        let x = sol.x;
        let hat_i = |b: &Boundary| (0..3).filter(|&k| b.verts[k] as usize == i).map(|k| b.bary[k]).sum::<f64>();
        for (g, from) in ghost_from.iter().enumerate() {
            let (mut num, mut den) = (0.0, 0.0);
            for &bi in from {
                let b = &bnd[bi as usize];
                num += hat_i(b) - (1.0 - b.theta) * x[b.u as usize];
                den += b.theta;
            }
            ghost_val[g] = num / den;
        }
        for (p, st) in stencils.iter().enumerate() {
            let v = match projected[p] {
                Some((verts, bary)) => (0..3).filter(|&k| verts[k] as usize == i).map(|k| bary[k]).sum(),
                None => st
                    .iter()
                    .map(|&(s, w)| {
                        w * match s {
                            Src::Unknown(u) => x[u as usize],
                            Src::Ghost(g) => ghost_val[g as usize],
                        }
                    })
                    .sum(),
            };
            out[p * nc + i] = v;
        }
        progress(0.05 + 0.95 * (i + 1) as f64 / nc as f64);
    }
    Ok((out, stats))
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

/// The value at `x` as weights of unknowns and ghosts: trilinear in its cell, corners without a value
/// replaced by the least-squares linear fit of the known ones. None when fewer than four corners are
/// known (or they are coplanar) or `x` is outside the grid.
fn point_stencil(grid: &Grid, slot: &[u32], ghost_of: &std::collections::HashMap<u32, u32>, x: DVec3) -> Option<Vec<(Src, f64)>> {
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
