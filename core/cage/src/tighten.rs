//! Tightening, after a VALID inflation: the pushes move whole triangles, so a corner often ends
//! far outside where only the middle of its face had to go. Each vertex now goes back toward
//! a point inside (the pipeline gives its closest skin point) by the largest fraction 2^-k of the way
//! that keeps the cage VALID: no new self-intersection, no cage triangle touching the mesh,
//! every test point inside at `clearance + keep` or more. Steps that fail are undone (with
//! their mirror partners) and retried at half the fraction in the next round, so the cage stays
//! VALID after every accepted step, as in the inflation's guard.
//!
//! Only triangles that moved can change a point's side or distance, and during the move they
//! stay in the box of their old and new corners: the points far from every such box are not
//! re-tested.

use crate::inflate::{box_distance, keep_sides, swept_box, symmetrize_positions, union_box};
use crate::side::Sides;
use crate::validity::{self, Mirror};
use crate::Cage;
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::DVec3;

/// Settings (fractions of the mesh's bbox diagonal).
#[derive(Clone, Debug)]
pub struct TightenOptions {
    pub clearance: f64,
    /// Distance kept beyond the clearance (the inflation aimed at clearance + its margin).
    pub keep: f64,
    /// Rounds of "go back, undo what fails".
    pub rounds: usize,
}

impl Default for TightenOptions {
    fn default() -> Self {
        TightenOptions { clearance: validity::DEFAULT_CLEARANCE, keep: 4e-4, rounds: 12 }
    }
}

/// Outcome of [`tighten`].
#[derive(Clone, Debug)]
pub struct Tightened {
    pub cage: Cage,
    /// Accepted vertex steps over all rounds.
    pub accepted: usize,
    /// Steps undone because they broke validity.
    pub undone: usize,
}

/// Tighten the VALID `cage` (#C vertices) around the mesh of `mesh`: vertex v moves toward
/// `toward[v]` (#C×3, e.g. the closest skin points) as far as validity allows (module doc).
/// `points`: the test points that must stay inside (the mesh's vertices first, e.g.
/// [`crate::inflate::test_points`]). `mirror`: pairs kept mirror images. The input must be free
/// of self-intersections (inside tests use pseudo-normals); the result is too.
pub fn tighten(
    cage: &Cage,
    toward: &[DVec3],
    mesh: &MeshQuery,
    points: &[DVec3],
    mirror: Option<&Mirror>,
    opts: &TightenOptions,
    cancel: &dyn Fn() -> bool,
) -> Tightened {
    let nv = cage.positions.len();
    let diag = mesh.mesh().bbox_diagonal();
    let need = (opts.clearance + opts.keep) * diag;
    let mut pos = cage.positions.clone();
    let mut frac = vec![0.5f64; nv];
    let (mut accepted, mut undone) = (0, 0);
    if toward.len() != nv {
        return Tightened { cage: cage.clone(), accepted, undone };
    }
    let partner = mirror.map(|m| m.partners(nv)).unwrap_or_else(|| vec![None; nv]);
    // Per point a lower bound of its (inside) distance to the cage at `pos`; 0: unknown.
    let mut lb = vec![0.0f64; points.len()];
    for _ in 0..opts.rounds {
        if cancel() {
            break;
        }
        let old = pos.clone();
        let mut trial: Vec<DVec3> =
            (0..nv).map(|v| if frac[v] >= 1.0 / 64.0 { old[v] + frac[v] * (toward[v] - old[v]) } else { old[v] }).collect();
        if let Some(mi) = mirror {
            symmetrize_positions(&mut trial, mi);
            keep_sides(&mut trial, &old, mi, 2.0 * opts.clearance * diag);
        }
        loop {
            let moving: Vec<bool> = (0..nv).map(|v| trial[v] != old[v]).collect();
            if !moving.iter().any(|&m| m) {
                break;
            }
            let tc = cage.with_positions(trial.clone()).unwrap_or_else(|_| cage.clone());
            let moved_tri: Vec<bool> = tc.triangles.iter().map(|t| t.iter().any(|&v| moving[v as usize])).collect();
            let mut fail_tris: Vec<u32> = validity::self_intersections(&tc, Some(&moved_tri)).into_iter().flatten().collect();
            if fail_tris.is_empty() {
                fail_tris.extend(validity::mesh_crossings(&tc, mesh, Some(&moved_tri)).into_iter().map(|p| p[0]));
            }
            let mut fail_points: Vec<DVec3> = Vec::new();
            if fail_tris.is_empty() {
                let delta = (0..nv).map(|v| (trial[v] - old[v]).length()).fold(0.0, f64::max);
                let (fails, found) = points_too_close(&tc, &old, &moved_tri, points, need, &lb, delta);
                fail_points = fails;
                if fail_points.is_empty() {
                    // Accepted: bounds for the new positions (exact where measured).
                    let mut exact = vec![false; lb.len()];
                    for &(i, d) in &found {
                        lb[i as usize] = d.max(0.0);
                        exact[i as usize] = true;
                    }
                    for (l, e) in lb.iter_mut().zip(&exact) {
                        if !e {
                            *l = (*l - delta).max(0.0);
                        }
                    }
                    break;
                }
                // Rejected: what was measured still bounds the distance at `old`.
                for &(i, d) in &found {
                    lb[i as usize] = lb[i as usize].max(d - delta);
                }
            }
            // Undo the moving corners of the failing triangles, and of every moved triangle
            // whose swept box comes near a failing point.
            let mut undo = vec![false; nv];
            for &t in &fail_tris {
                for &v in &tc.triangles[t as usize] {
                    undo[v as usize] |= moving[v as usize];
                }
            }
            for x in &fail_points {
                for (t, tri) in tc.triangles.iter().enumerate() {
                    if moved_tri[t] && box_distance(*x, swept_box(tri, &old, &trial)) < need {
                        for &v in tri {
                            undo[v as usize] |= moving[v as usize];
                        }
                    }
                }
            }
            for v in 0..nv {
                if let Some(p) = partner[v] {
                    undo[v] |= undo[p as usize];
                }
            }
            for v in 0..nv {
                if undo[v] && moving[v] {
                    trial[v] = old[v];
                    frac[v] *= 0.5;
                    undone += 1;
                }
            }
        }
        accepted += (0..nv).filter(|&v| trial[v] != old[v]).count();
        pos = trial;
    }
    let cage = cage.with_positions(pos).unwrap_or_else(|_| cage.clone());
    Tightened { cage, accepted, undone }
}

/// Points (of `points`) near the moved triangles that are outside the cage `c` or closer to it
/// than `need`, and the distances found (point, distance; −1 when outside). `old`: the positions
/// before the move (for the swept boxes); `lb`: per point a lower bound of its distance to the
/// cage at `old`, inside (a point with lb − `delta` ≥ need is skipped: no corner moved more than
/// `delta`, so neither did the surface near it).
fn points_too_close(
    c: &Cage,
    old: &[DVec3],
    moved: &[bool],
    points: &[DVec3],
    need: f64,
    lb: &[f64],
    delta: f64,
) -> (Vec<DVec3>, Vec<(u32, f64)>) {
    let boxes: Vec<(DVec3, DVec3)> =
        c.triangles.iter().enumerate().filter(|(t, _)| moved[*t]).map(|(_, tri)| swept_box(tri, old, &c.positions)).collect();
    let union = union_box(&boxes);
    let tm = c.trimesh();
    let q = MeshQuery::new(&tm);
    let sides = Sides::new(&tm);
    let sign_out = tm.signed_volume() < 0.0;
    let (mut out, mut found) = (Vec::new(), Vec::new());
    for (i, &x) in points.iter().enumerate() {
        if lb[i] - delta >= need || box_distance(x, union) >= need {
            continue;
        }
        let cp = q.closest_point(x);
        let inside = match sides.outside(&tm, x, &cp) {
            Some(o) => o == sign_out,
            None => false,
        };
        found.push((i as u32, if inside { cp.distance } else { -1.0 }));
        if !inside || cp.distance < need {
            out.push(x);
        }
    }
    (out, found)
}

/// Settings of [`tighten_loose`] (fractions of the mesh's bbox diagonal where lengths).
#[derive(Clone, Debug)]
pub struct LooseOptions {
    /// Only a cage whose volume ratio cage/mesh is above this is refined.
    pub above: f64,
    /// Rounds of "split the loosest edges, tighten again".
    pub rounds: usize,
    /// Edges split per round (before mirroring).
    pub edges: usize,
    /// A triangle whose centroid is nearer the mesh than this is not loose.
    pub min_gap: f64,
    /// No round starts once the cage has this many vertices.
    pub max_vertices: usize,
    /// A round is kept only if it lowers the volume ratio by this fraction or more (cheburashka:
    /// rounds 2–5 gained 0.3, 0.7, 0, 0.05 % for 16 vertices each).
    pub min_gain: f64,
}

impl Default for LooseOptions {
    fn default() -> Self {
        LooseOptions { above: 2.0, rounds: 6, edges: 8, min_gap: 0.02, max_vertices: 120, min_gain: 0.005 }
    }
}

/// Outcome of [`tighten_loose`]: the last round that kept the cage VALID and made it tighter.
#[derive(Clone, Debug)]
pub struct Loosened {
    pub cage: Cage,
    pub mirror: Option<Mirror>,
    pub report: validity::ValidityReport,
    /// Vertices added (the cage's last `added`).
    pub added: usize,
}

/// Where the tightened VALID `cage` stays loose (volume ratio in `report` above `lo.above`: a
/// limb merged into its neighbour's tube leaves a coarse tube around two parts), split the
/// loosest triangles' longest edges at their midpoints ([`crate::refine::loose_edges`]; the
/// surface does not move, so the cage stays VALID) and [`tighten`] again, so the new vertices go
/// to the skin. A round is kept only if it ends VALID (checked by `validity::check` with `vo`)
/// and tighter by `lo.min_gain`; None when no round was kept. `points`, `mirror`, `to`, `cancel`: as for
/// [`tighten`].
#[allow(clippy::too_many_arguments)]
pub fn tighten_loose(
    cage: &Cage,
    report: &validity::ValidityReport,
    mirror: Option<&Mirror>,
    mesh: &MeshQuery,
    points: &[DVec3],
    vo: &validity::ValidityOptions,
    lo: &LooseOptions,
    to: &TightenOptions,
    cancel: &dyn Fn() -> bool,
) -> Option<Loosened> {
    let diag = mesh.mesh().bbox_diagonal();
    let nv = cage.positions.len();
    let mut best: Option<Loosened> = None;
    for _ in 0..lo.rounds {
        let (c, m, rep) = match &best {
            Some(b) => (&b.cage, b.mirror.as_ref(), &b.report),
            None => (cage, mirror, report),
        };
        if !rep.valid || rep.volume_ratio <= lo.above || c.positions.len() >= lo.max_vertices || cancel() {
            break;
        }
        let edges = crate::refine::loose_edges(c, m, mesh, lo.min_gap * diag, lo.edges);
        let rf = crate::refine::split_edges(c, &edges, m);
        if rf.added == 0 {
            break;
        }
        // The new vertices and their neighbours go to the skin; the rest stay (they were
        // tightened already: moving every vertex again took animal, refined above 1.5, from 432
        // to 628 ms for a volume ratio within 0.007).
        let n0 = c.positions.len() as u32;
        let mut moves = vec![false; rf.cage.positions.len()];
        for t in rf.cage.triangles.iter().filter(|t| t.iter().any(|&v| v >= n0)) {
            for &v in t {
                moves[v as usize] = true;
            }
        }
        let toward: Vec<DVec3> = rf
            .cage
            .positions
            .iter()
            .zip(&moves)
            .map(|(&p, &m)| if m { mesh.closest_point(p).point } else { p })
            .collect();
        let t = tighten(&rf.cage, &toward, mesh, points, rf.mirror.as_ref(), to, cancel);
        let vo = validity::ValidityOptions { mirror: rf.mirror.clone(), ..vo.clone() };
        let r = validity::check(&t.cage, mesh, &vo);
        if !r.valid || r.volume_ratio > rep.volume_ratio * (1.0 - lo.min_gain) {
            break;
        }
        let added = t.cage.positions.len() - nv;
        best = Some(Loosened { cage: t.cage, mirror: rf.mirror, report: r, added });
    }
    best
}
