//! Final inflation: push the (pre-inflated) cage out until it is VALID, keeping its connectivity
//! and symmetry, as tight as the pushes allow, never creating a self-intersection.
//!
//! Method (iterative push-out with exact checks and backtracking; our own, not Nested Cages):
//! 1. *Violations*: mesh vertices outside the cage or closer than the target distance
//!    (clearance + margin), and, once there are none, mesh triangles touching a cage triangle
//!    (exact test; an edge of the cage can poke through a mesh face between its vertices).
//! 2. *Pushes*: each violation x is assigned to its closest cage triangle t (point q, barycentric
//!    b); the triangle must move δ = n_t·(x − q) + target along its normal n_t at q, which the
//!    least-norm split gives to its corners as s_k = δ·b_k / Σb² (a push at a corner moves only
//!    that corner). A vertex moves along the normalised mean of its requests by their largest
//!    projection on it (the thesis's pre-inflation rule). With `ways_in` (per mesh vertex its
//!    integral line of −∇f into the interior), an outside vertex x pushes the triangle where
//!    that line first leaves the cage from its inner end, toward x: the cage part the field
//!    says owns x, not a neighbouring limb's closer face. (The straight segment to the nearest
//!    skeleton point, used before, picked the horn's tube for a vertex on spot's head between
//!    horn and ear; with the field's line spot went from INVALID after 92 iterations to VALID
//!    in 5.)
//! 3. *Symmetry*: mirrored vertices take the longer of their two steps (mirrored), and the
//!    positions are re-mirrored exactly; a mirrored pair never crosses the plane (it stops
//!    2·clearance short of it), else two parts facing each other across it (legs at the
//!    crotch) swap sides and lock each other.
//! 4. *Guard*: the triangles around moved vertices are tested exactly against every triangle;
//!    vertices of intersecting pairs go back halfway (with their mirror partners), up to
//!    `backtracks` times, then back to where they were — so no step creates a self-intersection
//!    (pairs the input already had do not block; they stay INVALID unless the pushes undo them).
//!
//! Inside/outside during the iterations comes from the closest point's pseudo-normal
//! ([`crate::side`]), exact for a cage without self-intersections (which the guard keeps), and
//! about twice as fast as winding numbers near a coarse cage; the final report is exact.
//!
//! Only mesh vertices that may have become violations are re-tested: a vertex found inside at
//! distance d stays inside at distance ≥ d − Δ while the cage's vertices move at most Δ in total
//! (every point of a linear triangle moves at most as far as its farthest corner).
//!
//! What can still fail (reported, never silent; seen on the shared meshes):
//! * two parts whose tubes must pass between close parts of the mesh (legs at the crotch, an arm
//!   against the body): the pushes of both sides collide, the guard blocks them, violations stay;
//! * a protrusion a coarse cage part cannot wrap: pushes toward it do not bring it inside, the
//!   vertex travels until `max_travel` (loose cage there, and still INVALID);
//! * a base complex that already intersects itself: those pairs stay (new ones are refused).
//!
//! The result's `stuck` lists where, for the fallback ladder in [`crate::pipeline`].

use crate::side::Sides;
use crate::validity::{self, check, Mirror, ValidityOptions, ValidityReport};
use crate::Cage;
use crate::box_tree::BoxTree;
use cagelab_mesh::minmax::{min, vmax, vmin};
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::DVec3;

/// Settings (fractions are of the mesh's bbox diagonal).
#[derive(Clone, Debug)]
pub struct InflateOptions {
    /// The validity clearance (see [`crate::validity::ValidityOptions::clearance`]).
    pub clearance: f64,
    /// Extra distance the pushes aim for beyond the clearance (tightness vs iterations).
    pub margin: f64,
    pub max_iterations: usize,
    /// Halvings of a blocked step before its vertices go back.
    pub backtracks: usize,
    /// Longest vertex move per iteration (fraction of the diagonal).
    pub max_step: f64,
    /// Farthest a vertex may end from its start (fraction of the diagonal).
    pub max_travel: f64,
    /// Stop when the violation count has not dropped by 1 % over this many iterations.
    pub patience: usize,
    /// Genus the result must have (the base complex's), checked in the final report.
    pub expected_genus: Option<i64>,
    /// Answer a colliding step first by sliding (see [`inflate`]), then by halving.
    pub slide: bool,
    /// Spacing (fraction of the diagonal) of extra points sampled on mesh faces longer than it
    /// ([`test_points`]); they are pushed like vertices. On a coarse mesh a cage edge can poke
    /// through a large face between its vertices (knight's armpits: 0 vertices outside, 22 cage
    /// triangles crossing); samples turn that into violations the pushes understand. 0: none.
    pub face_samples: f64,
}

impl Default for InflateOptions {
    fn default() -> Self {
        InflateOptions {
            clearance: validity::DEFAULT_CLEARANCE,
            margin: 2e-3,
            max_iterations: 200,
            backtracks: 5,
            max_step: 0.05,
            max_travel: 0.2,
            patience: 25,
            expected_genus: None,
            slide: true,
            face_samples: 0.02,
        }
    }
}

/// Outcome of [`inflate`].
#[derive(Clone, Debug)]
pub struct Inflated {
    pub cage: Cage,
    /// The exact validity report of `cage` (the final word; `report.valid` is the result).
    pub report: ValidityReport,
    pub iterations: usize,
    /// Vertex moves the guard shortened or undid (self-intersections avoided).
    pub blocked_moves: usize,
    /// Positions of violations still left when the budget ran out (empty when valid).
    pub stuck: Vec<DVec3>,
    pub cancelled: bool,
    /// Per iteration: (violations pushed, largest vertex move).
    pub log: Vec<(usize, f64)>,
    /// Cage triangle pairs that blocked a step in the last iteration (where the pushes collide).
    pub blocked_pairs: Vec<[u32; 2]>,
    /// Set when the run stopped for want of progress (`patience`): where to go on from with
    /// more patience ([`inflate_with_patience`]).
    pub resume: Option<Box<Resume>>,
}

/// The state of an inflation between two iterations, beyond what [`Inflated`] holds.
#[derive(Clone, Debug)]
pub struct Resume {
    pos: Vec<DVec3>,
    slack: Vec<f64>,
    clean: bool,
}

/// The log length (iterations) at which patience `p` stops a run whose per-iteration log is
/// `log`, if it does within it: the violations pushed have not dropped by 1 % over `p`
/// iterations.
pub fn patience_stop(log: &[(usize, f64)], p: usize) -> Option<usize> {
    (p + 1..=log.len()).find(|&n| log[n - 1].0 as f64 > 0.99 * log[n - 1 - p].0 as f64)
}

/// What [`inflate`] with `opts` would return, from `done`, a finished run from the same start,
/// mirror, ways in and options except the patience: `done` itself, `done` continued (when its
/// own patience stopped it and the new one would not have, within its log), or `None` when
/// the new patience would have stopped it earlier (run it anew). Every answer is bit for bit
/// the one [`inflate`] gives.
pub fn inflate_with_patience(
    done: &Inflated,
    cage: &Cage,
    mesh: &MeshQuery,
    mirror: Option<&Mirror>,
    ways_in: Option<&[Vec<DVec3>]>,
    opts: &InflateOptions,
    progress: &mut dyn FnMut(f64),
    cancel: &dyn Fn() -> bool,
) -> Option<Inflated> {
    let n = done.log.len();
    match (patience_stop(&done.log, opts.patience), done.resume.is_some()) {
        // Its own patience stopped it, and the new one would have at the same iteration.
        (Some(k), true) if k == n => Some(done.clone()),
        (Some(_), _) => None,
        // The new patience would not have stopped it: it ended for a reason patience does not
        // touch (VALID, every push blocked, iterations used up), or it goes on.
        (None, false) => Some(done.clone()),
        (None, true) => Some(run(cage, mesh, mirror, ways_in, opts, Some(done), progress, cancel)),
    }
}

/// Inflate `cage` around the mesh of `mesh` (see the module doc). `mirror`: vertex pairs kept
/// mirror images. `ways_in`: per test point (#P polylines, [`test_points`] with the options'
/// `face_samples`; ignored when the count differs) its way into the interior, the
/// vertex first (e.g. its integral line of −∇f, [`cagelab_field::Field::trace_down`], or the
/// segment to its nearest skeleton point); an outside vertex then pushes the cage triangle where
/// that line first leaves the cage from its inner end — the cage part that owns the vertex —
/// instead of merely the closest cage triangle (which may belong to a neighbouring limb). `progress(iteration fraction)`; `cancel()` true stops at the next iteration
/// (the result then says `cancelled`, with the last accepted, self-intersection-free cage).
pub fn inflate(
    cage: &Cage,
    mesh: &MeshQuery,
    mirror: Option<&Mirror>,
    ways_in: Option<&[Vec<DVec3>]>,
    opts: &InflateOptions,
    progress: &mut dyn FnMut(f64),
    cancel: &dyn Fn() -> bool,
) -> Inflated {
    run(cage, mesh, mirror, ways_in, opts, None, progress, cancel)
}

#[allow(clippy::too_many_arguments)]
fn run(
    cage: &Cage,
    mesh: &MeshQuery,
    mirror: Option<&Mirror>,
    ways_in: Option<&[Vec<DVec3>]>,
    opts: &InflateOptions,
    from: Option<&Inflated>,
    progress: &mut dyn FnMut(f64),
    cancel: &dyn Fn() -> bool,
) -> Inflated {
    let m = mesh.mesh();
    let diag = m.bbox_diagonal();
    let clearance = opts.clearance * diag;
    let target = clearance + opts.margin * diag;
    let mut pos = cage.positions.clone();
    if let Some(mi) = mirror {
        symmetrize_positions(&mut pos, mi);
    }
    let nv = pos.len();
    let points = test_points(m, opts.face_samples);
    let ways_in = ways_in.filter(|w| w.len() == points.len());
    let nm = points.len();
    // Budget per mesh vertex: how far the cage may still move before it must be re-tested.
    let mut slack = vec![f64::NEG_INFINITY; nm];
    let mut iterations = 0;
    let mut blocked_moves = 0;
    let mut stuck = Vec::new();
    let mut cancelled = false;
    let mut log = Vec::new();
    let mut blocked_pairs: Vec<[u32; 2]> = Vec::new();
    let mut resume = None;
    let mut cur = cage.with_positions(pos.clone()).unwrap_or_else(|_| cage.clone());
    // Pseudo-normal side tests are exact only without self-intersections; the guard never adds
    // any, so a clean start stays clean. Otherwise winding numbers throughout.
    let clean = match from.and_then(|f| f.resume.as_deref().map(|r| (f, r))) {
        Some((f, r)) => {
            (pos, slack) = (r.pos.clone(), r.slack.clone());
            (iterations, blocked_moves, log) = (f.iterations, f.blocked_moves, f.log.clone());
            cur = f.cage.clone();
            r.clean
        }
        None => validity::self_intersections(&cur, None).is_empty(),
    };
    while iterations < opts.max_iterations {
        if cancel() {
            cancelled = true;
            break;
        }
        iterations += 1;
        progress(iterations as f64 / opts.max_iterations as f64);
        let tm = cur.trimesh();
        let cq = MeshQuery::new(&tm);
        let sign = if tm.signed_volume() < 0.0 { -1.0 } else { 1.0 };
        let sides = clean.then(|| Sides::new(&tm));
        // Inside the cage? From the closest point's pseudo-normal when the cage is clean, else
        // (or when undecided) the winding number.
        let is_inside = |x: DVec3, cp: &cagelab_mesh::query::ClosestPoint| -> bool {
            match sides.as_ref().and_then(|s| s.outside(&tm, x, cp)) {
                Some(out) => out == (sign < 0.0),
                None => sign * cq.winding_number(x) > 0.5,
            }
        };
        // 1. Violations: (point, closest cage triangle) with the needed push δ.
        let mut pushes: Vec<(u32, DVec3, DVec3)> = Vec::new(); // (cage triangle, point on it, push)
        let mut hard = 0; // mesh vertices outside or closer than the clearance
        for i in 0..nm {
            if slack[i] > 0.0 {
                continue;
            }
            let x = points[i];
            let cp = cq.closest_point(x);
            if cp.face == u32::MAX {
                continue;
            }
            let inside = is_inside(x, &cp);
            let d = if inside { cp.distance } else { -cp.distance };
            slack[i] = d - target;
            if d < clearance {
                hard += 1;
            }
            if slack[i] <= 0.0 {
                // Outside: the triangle the segment anchor → x leaves the cage through (the
                // part of the cage that owns x) moves toward x, to `target` beyond it; else the
                // closest triangle. Inside but too close: the closest one, away from x.
                let n = sign * tri_normal(&cur, cp.face as usize);
                let owner = ways_in.filter(|_| !inside).and_then(|w| exit_along(&cq, &is_inside, &w[i]));
                match owner {
                    Some(h) => {
                        let dir = (x - h.point).try_normalize().unwrap_or(n);
                        pushes.push((h.face, h.point, dir * ((x - h.point).length() + target)));
                    }
                    None => {
                        // A quarter margin more, so a vertex just inside `target` gets a real push.
                        let dir = if inside { cp.point - x } else { x - cp.point }.try_normalize().unwrap_or(n);
                        pushes.push((cp.face, cp.point, dir * (target - d + 0.25 * (target - clearance))));
                    }
                }
            }
        }
        if hard == 0 {
            // Every mesh vertex is inside with clearance: look for cage triangles touching mesh
            // faces (a cage vertex or edge poking into the skin between mesh vertices).
            for [t, f] in validity::mesh_crossings(&cur, mesh, None) {
                let tri = validity::tri(&cur, t as usize);
                let mt = m.tri(f as usize);
                // Cage corners under the mesh face (a cage vertex or edge poking into the skin):
                // out along the face's outward normal, past it by `target`.
                let nf = (mt[1] - mt[0]).cross(mt[2] - mt[0]).normalize_or_zero();
                let mut any = false;
                for c in tri {
                    let depth = nf.dot(mt[0] - c);
                    if depth > -target && nf != DVec3::ZERO {
                        pushes.push((t, c, nf * (depth + target)));
                        any = true;
                    }
                }
                if !any {
                    // The mesh pokes through the cage face: the face moves out along its normal
                    // past the mesh's farthest corner.
                    let n = sign * tri_normal(&cur, t as usize);
                    let a = tri[0];
                    let x = mt.into_iter().max_by(|p, q| n.dot(*p - a).total_cmp(&n.dot(*q - a))).unwrap_or(a);
                    let q = cagelab_mesh::query::closest_point_on_triangle(x, tri[0], tri[1], tri[2]);
                    pushes.push((t, q, n * (n.dot(x - a).max(0.0) + target)));
                }
            }
            if pushes.is_empty() {
                break;
            }
        }
        // 2. Per-vertex requests.
        let mut requests: Vec<Vec<DVec3>> = vec![Vec::new(); nv];
        for &(t, q, push) in &pushes {
            let tri = cur.triangles[t as usize];
            let [a, b, c] = validity::tri(&cur, t as usize);
            let bary = barycentric(q, a, b, c);
            let s2: f64 = bary.iter().map(|x| x * x).sum();
            for k in 0..3 {
                if bary[k] > 1e-9 {
                    requests[tri[k] as usize].push(push * (bary[k] / s2));
                }
            }
        }
        // Long steps are cut (the rest follows in the next iterations, re-aimed).
        let max_step = opts.max_step * diag;
        let reach = opts.max_travel * diag;
        let mut step: Vec<DVec3> = requests
            .iter()
            .enumerate()
            .map(|(v, r)| {
                // No vertex travels farther than `max_travel` from where it started: a push that
                // cannot be satisfied (a fold of a faulty input, a thin part pulled from two
                // sides) must not run away.
                let s = combine(r).clamp_length_max(max_step);
                let to = cage.positions[v] + (pos[v] + s - cage.positions[v]).clamp_length_max(reach);
                to - pos[v]
            })
            .collect();
        if let Some(mi) = mirror {
            symmetrize_steps(&mut step, mi);
        }
        // 3. Guarded move.
        let old = pos.clone();
        let mut scale = vec![1.0f64; nv];
        let moving: Vec<bool> = step.iter().map(|s| *s != DVec3::ZERO).collect();
        if !moving.iter().any(|&b| b) {
            break;
        }
        // Pairs that already intersect (only a faulty input has any) do not block a step; the
        // guard refuses new ones.
        let flags0: Vec<bool> = cur.triangles.iter().map(|t| t.iter().any(|&v| moving[v as usize])).collect();
        let before = validity::self_intersections(&cur, Some(&flags0));
        let mut rounds = 0;
        blocked_pairs.clear();
        loop {
            for v in 0..nv {
                pos[v] = old[v] + step[v] * scale[v];
            }
            if let Some(mi) = mirror {
                symmetrize_positions(&mut pos, mi);
                keep_sides(&mut pos, &cage.positions, mi, 2.0 * clearance);
            }
            let trial = cur.with_positions(pos.clone()).unwrap_or_else(|_| cur.clone());
            let flags: Vec<bool> = (0..trial.triangles.len())
                .map(|t| trial.triangles[t].iter().any(|&v| moving[v as usize] && scale[v as usize] > 0.0))
                .collect();
            let mut bad = validity::self_intersections(&trial, Some(&flags));
            bad.retain(|p| before.binary_search(p).is_err());
            if bad.is_empty() {
                cur = trial;
                break;
            }
            rounds += 1;
            blocked_pairs.extend_from_slice(&bad);
            if rounds == 1 && opts.slide {
                // First answer to a collision: slide. The corners of each colliding triangle
                // lose the part of their step that goes toward the other triangle's plane (as
                // it was before the step), so they still cover what they can sideways.
                for &[a, b] in &bad {
                    for (t, o) in [(a, b), (b, a)] {
                        let [p, q, r] = validity::tri(&cur, o as usize);
                        let n = (q - p).cross(r - p).normalize_or_zero();
                        for &v in &cur.triangles[t as usize] {
                            let v = v as usize;
                            let side = n.dot(old[v] - p).signum();
                            let along = step[v].dot(n);
                            if along * side < 0.0 {
                                step[v] -= along * n;
                            }
                        }
                    }
                }
                if let Some(mi) = mirror {
                    symmetrize_steps(&mut step, mi);
                }
                continue;
            }
            let hit = vertices_of_pairs(&trial, &bad, mirror);
            let mut shortened = false;
            for v in 0..nv {
                if hit[v] && scale[v] > 0.0 && moving[v] {
                    blocked_moves += 1;
                    shortened = true;
                    scale[v] = if rounds >= opts.backtracks { 0.0 } else { scale[v] * 0.5 };
                }
            }
            if !shortened {
                // Cannot happen (every new pair has a moving vertex); undo the step to be safe.
                pos.clone_from(&old);
                break;
            }
        }
        // Budgets: a mesh vertex gets closer to the cage only through a moved triangle, which
        // stayed in the box of its old and new corners during the move.
        let moved = pos.iter().zip(&old).map(|(a, b)| (*a - *b).length()).fold(0.0, f64::max);
        let boxes: Vec<(DVec3, DVec3)> = cur
            .triangles
            .iter()
            .filter(|t| t.iter().any(|&v| pos[v as usize] != old[v as usize]))
            .map(|t| swept_box(t, &old, &pos))
            .collect();
        let union = union_box(&boxes);
        let tree = BoxTree::new(&boxes);
        for (s, &x) in slack.iter_mut().zip(&points) {
            if *s <= 0.0 || box_distance(x, union) - target >= *s {
                continue;
            }
            // Only a box nearer than s + target lowers the budget (a hair more, so that rounding
            // in d − target cannot hide one): the same budgets as the scan over every box.
            let bound = (*s + target) * (1.0 + 1e-9) + f64::MIN_POSITIVE;
            if let Some(d) = tree.min_distance_below(x, bound) {
                *s = min(*s, d - target);
            }
        }
        log.push((pushes.len(), moved));
        if patience_stop(&log[log.len().saturating_sub(opts.patience + 1)..], opts.patience).is_some() {
            stuck = pushes.iter().map(|p| p.1).collect();
            resume = Some(Box::new(Resume { pos: pos.clone(), slack: slack.clone(), clean }));
            break;
        }
        if moved == 0.0 {
            // Every push was blocked: these violations persist.
            stuck = pushes.iter().map(|p| p.1).collect();
            break;
        }
    }
    let report = check(
        &cur,
        mesh,
        &ValidityOptions { clearance: opts.clearance, expected_genus: opts.expected_genus, mirror: mirror.cloned() },
    );
    if !report.valid && stuck.is_empty() {
        stuck = report.outside.iter().take(64).map(|&i| m.positions[i as usize]).collect();
        stuck.extend(report.too_close.iter().take(64).map(|&i| m.positions[i as usize]));
        for &t in report.triangles_crossing_mesh.iter().take(64) {
            let [a, b, c] = validity::tri(&cur, t as usize);
            stuck.push((a + b + c) / 3.0);
        }
    }
    Inflated { cage: cur, report, iterations, blocked_moves, stuck, cancelled, log, blocked_pairs, resume }
}

/// The points the inflation keeps inside (#P×3): the mesh's vertices (first, in order), then,
/// on every face whose longest edge exceeds `spacing`·diagonal, the points of a barycentric grid
/// of that spacing (corners excluded; points on a shared edge come once per face).
pub fn test_points(m: &cagelab_mesh::TriMesh, spacing: f64) -> Vec<DVec3> {
    let mut pts = m.positions.clone();
    let h = spacing * m.bbox_diagonal();
    if !(h > 0.0) {
        return pts;
    }
    for t in &m.triangles {
        let [a, b, c] = t.map(|v| m.positions[v as usize]);
        let longest = (b - a).length().max((c - b).length()).max((a - c).length());
        let n = (longest / h).ceil() as usize;
        if !(2..=64).contains(&n) {
            continue;
        }
        for i in 0..=n {
            for j in 0..=(n - i) {
                let k = n - i - j;
                if i == n || j == n || k == n {
                    continue;
                }
                pts.push((a * i as f64 + b * j as f64 + c * k as f64) / n as f64);
            }
        }
    }
    pts
}

/// Where the polyline `way` (outer end first) first leaves the cage, walking from its inner end
/// (which must be inside the cage; None otherwise or when it never leaves).
fn exit_along(
    cq: &MeshQuery,
    is_inside: &dyn Fn(DVec3, &cagelab_mesh::query::ClosestPoint) -> bool,
    way: &[DVec3],
) -> Option<cagelab_mesh::query::RayHit> {
    let inner = *way.last()?;
    let cp = cq.closest_point(inner);
    if way.len() < 2 || !is_inside(inner, &cp) {
        return None;
    }
    // The first segment from the inner end that meets the cage, as one ray per segment would
    // find it (the same hit), but passing over segments that lie within the ball around the last
    // point whose distance to the cage was asked (sphere tracing along the polyline: a point at
    // arc length s from it is within s of it). A ray per segment was half of bunny's run.
    // `reach` is shortened by 1e-3 so that no rounding lets a skipped segment touch the cage.
    let shrink = 1.0 - 1e-3;
    let mut reach = shrink * cp.distance;
    let mut arc = 0.0; // arc length from the last asked point to the current segment's far end
    let mut asked_here = true;
    for k in (0..way.len() - 1).rev() {
        let (a, b) = (way[k + 1], way[k]);
        let len = (b - a).length();
        arc += len;
        if arc < reach {
            asked_here = false;
            continue;
        }
        if !asked_here {
            (reach, arc) = (shrink * cq.distance(a), len);
            if arc < reach {
                asked_here = false;
                continue;
            }
        }
        if let Some(h) = cq.ray_hit(a, b - a, 1.0) {
            return Some(h);
        }
        asked_here = false;
    }
    None
}

/// Box of a triangle's corners before (`old`) and after (`new`) a move: the triangle stays in it
/// during the move (every point of a linear triangle moves within its corners' hull).
pub(crate) fn swept_box(tri: &[u32; 3], old: &[DVec3], new: &[DVec3]) -> (DVec3, DVec3) {
    tri.iter()
        .flat_map(|&v| [old[v as usize], new[v as usize]])
        .fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(lo, hi), p| (vmin(lo, p), vmax(hi, p)))
}

/// The box around `boxes` (an empty box, lo > hi, when there are none).
pub(crate) fn union_box(boxes: &[(DVec3, DVec3)]) -> (DVec3, DVec3) {
    boxes.iter().fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(lo, hi), b| (vmin(lo, b.0), vmax(hi, b.1)))
}

/// Distance from p to the box (lo, hi) (0 inside).
pub(crate) fn box_distance(p: DVec3, (lo, hi): (DVec3, DVec3)) -> f64 {
    vmax(vmax(lo - p, p - hi), DVec3::ZERO).length()
}

/// Unit normal of cage triangle t (zero when degenerate).
fn tri_normal(c: &Cage, t: usize) -> DVec3 {
    let [a, b, c] = validity::tri(c, t);
    (b - a).cross(c - a).normalize_or_zero()
}

/// Barycentric coordinates of q (on or near triangle abc), clamped to the triangle.
fn barycentric(q: DVec3, a: DVec3, b: DVec3, c: DVec3) -> [f64; 3] {
    let (v0, v1, v2) = (b - a, c - a, q - a);
    let (d00, d01, d11, d20, d21) = (v0.dot(v0), v0.dot(v1), v1.dot(v1), v2.dot(v0), v2.dot(v1));
    let den = d00 * d11 - d01 * d01;
    if !(den.abs() > 0.0) {
        return [1.0 / 3.0; 3];
    }
    let v = ((d11 * d20 - d01 * d21) / den).clamp(0.0, 1.0);
    let w = ((d00 * d21 - d01 * d20) / den).clamp(0.0, 1.0);
    let u = (1.0 - v - w).max(0.0);
    let s = u + v + w;
    [u / s, v / s, w / s]
}

/// One vector for a vertex's requests, the thesis's pre-inflation rule: the normalised mean
/// direction, by the largest projection of the requests on it. (Asking for a projection ≥ |r| on
/// every request instead runs away sideways when a thin part pulls a vertex from two sides.)
fn combine(req: &[DVec3]) -> DVec3 {
    let sum: DVec3 = req.iter().copied().sum();
    let Some(dir) = sum.try_normalize() else { return DVec3::ZERO };
    dir * req.iter().map(|r| r.dot(dir)).fold(0.0, f64::max)
}

/// Mirror partners get the average of their steps (one reflected); vertices on the plane lose
/// the normal component.
pub(crate) fn symmetrize_steps(step: &mut [DVec3], mi: &Mirror) {
    let refl = |v: DVec3| v - 2.0 * mi.normal.dot(v) * mi.normal;
    for &[i, j] in &mi.pairs {
        let (i, j) = (i as usize, j as usize);
        if i >= step.len() || j >= step.len() {
            continue;
        }
        if i == j {
            let s = step[i];
            step[i] = s - mi.normal.dot(s) * mi.normal;
        } else {
            // Keep the larger of the two (mirrored) so neither side loses its push.
            let (a, b) = (step[i], refl(step[j]));
            let s = if a.length_squared() >= b.length_squared() { a } else { b };
            step[i] = s;
            step[j] = refl(s);
        }
    }
}

/// Exact mirror images: p_j = reflect(p_i) for i < j (the pair's average position first),
/// p_i on the plane for self-pairs.
pub fn symmetrize_positions(pos: &mut [DVec3], mi: &Mirror) {
    for &[i, j] in &mi.pairs {
        let (i, j) = (i as usize, j as usize);
        if i >= pos.len() || j >= pos.len() {
            continue;
        }
        if i == j {
            pos[i] -= (mi.normal.dot(pos[i]) - mi.offset) * mi.normal;
        } else if i < j {
            let a = 0.5 * (pos[i] + mi.reflect(pos[j]));
            pos[i] = a;
            pos[j] = mi.reflect(a);
        }
    }
}

/// A mirrored pair never crosses the plane: two parts facing each other across it (legs at
/// the crotch, arms against the body) would swap sides and collide, each pushed by the other's
/// mesh. Vertex i of a pair (i ≠ j) stays on the side it started on (`start`), at least
/// min(`gap`, half its starting distance) from the plane; its partner follows.
pub(crate) fn keep_sides(pos: &mut [DVec3], start: &[DVec3], mi: &Mirror, gap: f64) {
    for &[i, j] in &mi.pairs {
        let (i, j) = (i as usize, j as usize);
        if i == j || i >= pos.len() || j >= pos.len() || i >= start.len() {
            continue;
        }
        let d0 = mi.normal.dot(start[i]) - mi.offset;
        let keep = gap.min(0.5 * d0.abs());
        let d = mi.normal.dot(pos[i]) - mi.offset;
        if d0 != 0.0 && d * d0.signum() < keep {
            pos[i] += (d0.signum() * keep - d) * mi.normal;
            pos[j] = mi.reflect(pos[i]);
        }
    }
}

/// Vertices of the polygons of the given triangle pairs, with their mirror partners (#C flags).
pub(crate) fn vertices_of_pairs(c: &Cage, pairs: &[[u32; 2]], mirror: Option<&Mirror>) -> Vec<bool> {
    let mut hit = vec![false; c.positions.len()];
    for &t in pairs.iter().flatten() {
        for &v in &c.polygons[c.triangle_polygon[t as usize] as usize] {
            hit[v as usize] = true;
        }
    }
    if let Some(mi) = mirror {
        for &[i, j] in &mi.pairs {
            if let (Some(&a), Some(&b)) = (hit.get(i as usize), hit.get(j as usize)) {
                hit[i as usize] = a || b;
                hit[j as usize] = a || b;
            }
        }
    }
    hit
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sphere-traced exit is the first hit one ray per segment gives, bit for bit, on random
    /// wiggly polylines (short and long segments, some crossing the cage several times).
    #[test]
    fn exit_along_equals_a_ray_per_segment() {
        let mut m = cagelab_testkit::icosphere(2);
        for p in &mut m.positions {
            *p *= 1.0 + 0.2 * (3.0 * p.x).sin() * (2.0 * p.y).cos();
        }
        let cq = MeshQuery::new(&m);
        let inside = |x: DVec3, _: &cagelab_mesh::query::ClosestPoint| cq.winding_number(x) > 0.5;
        let mut rng = cagelab_testkit::fuzz::Rng(7);
        let mut u = || (rng.next() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
        let (mut hits, mut misses) = (0, 0);
        for _ in 0..2000 {
            // From outside (up to 2 radii) toward a point near the centre, wiggling.
            let start = DVec3::new(u(), u(), u()) * 2.0;
            let end = DVec3::new(u(), u(), u()) * 0.3;
            let n = 2 + (u().abs() * 80.0) as usize;
            let wiggle = u().abs() * 0.3;
            let mut way: Vec<DVec3> = (0..=n).map(|i| start.lerp(end, i as f64 / n as f64) + DVec3::new(u(), u(), u()) * wiggle).collect();
            *way.last_mut().unwrap() = end;
            let naive = inside(end, &cq.closest_point(end)).then(|| way.windows(2).rev().find_map(|s| cq.ray_hit(s[1], s[0] - s[1], 1.0))).flatten();
            let fast = exit_along(&cq, &inside, &way);
            match (&naive, &fast) {
                (Some(a), Some(b)) => {
                    assert_eq!((a.face, a.t.to_bits()), (b.face, b.t.to_bits()));
                    hits += 1;
                }
                (None, None) => misses += 1,
                _ => panic!("{naive:?} vs {fast:?}"),
            }
        }
        assert!(hits > 500 && misses > 50, "both cases seen: {hits} hits, {misses} without");
    }
}
