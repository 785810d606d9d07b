//! Bending nodes (thesis §4.1–4.2): extra control points on branches where the cage gets a
//! cross section. Stored as (branch id, arc-length fraction t) so they survive node edits that
//! keep the branch, with the 3D position cached.
//!
//! [`suggest`] implements the §4.2 heuristic: along each branch, the radius function r (distance
//! to the skin) and its derivative r' = dr/ds, smoothed with a Gaussian over arc length. The
//! thesis' "compute r' and find its critical points" reads two ways, both offered ([`Criterion`]):
//! * `Extrema`: zeros of the smoothed r', i.e. local minima/maxima of r — constrictions
//!   (wrist, neck, where a limb leaves the torso) and bulges (elbow, knee) — kept when r varies
//!   by at least `threshold × r` between the extremum and a neighbouring one (large variation
//!   relative to the local radius). On the shared arm this finds shoulder, elbow and wrist.
//! * `Steepest`: extrema of the smoothed r' (steepest thickness change) with |r'| ≥ `threshold`;
//!   r' is dimensionless, so this too is scale-free.
//! * `Both` (default): the union of the two candidate sets. On the shared models this gives
//!   ~5–30 nodes per model, the range of the thesis' hand-picked counts (Table 4.1: 14–47).

use crate::branches::{self, Branch};
use crate::{Skeleton, SkeletonError};
use glam::DVec3;

/// A bending node on branch `branch` (index into [`branches::branches`]) at arc-length fraction `t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BendingNode {
    pub branch: u32,
    pub t: f64,
    pub position: DVec3,
}

/// Which critical points [`suggest`] uses (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Criterion {
    /// Local minima / maxima of the smoothed r (zeros of r').
    Extrema,
    /// Local maxima of |r'| (steepest change of r).
    Steepest,
    /// Both kinds of candidates, then the same spacing rule (default: constrictions, bulges and
    /// steep thickness changes, e.g. elbow bulge and the arm leaving the torso).
    #[default]
    Both,
}

/// Settings of [`suggest`].
#[derive(Clone, Debug, PartialEq)]
pub struct SuggestOptions {
    /// Gaussian σ for smoothing r', in multiples of the branch's mean radius. Default 1.0.
    pub smoothing: f64,
    /// Minimum relative variation of r (Extrema) or minimum |r'| (Steepest). Default 0.15.
    pub threshold: f64,
    /// Ignore the ends of a branch within `end_margin × r(end)` of each end node. Default 0.5.
    pub end_margin: f64,
    /// Two suggestions on a branch are at least `separation × r` apart. Default 1.5.
    pub separation: f64,
    pub criterion: Criterion,
}

impl Default for SuggestOptions {
    fn default() -> Self {
        SuggestOptions { smoothing: 1.0, threshold: 0.15, end_margin: 0.5, separation: 1.5, criterion: Criterion::Both }
    }
}

/// r(s) and smoothed r, r' sampled along one branch: (arc length #M, smoothed r #M, smoothed r' #M).
/// σ = `smoothing ×` the branch's mean radius. Empty without radii.
pub fn radius_profile(s: &Skeleton, b: &Branch, smoothing: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let len = b.length();
    let Some(rr) = s.radii.as_ref() else { return (Vec::new(), Vec::new(), Vec::new()) };
    let rmean = b.nodes.iter().map(|&v| rr[v as usize]).sum::<f64>() / b.nodes.len() as f64;
    let m = if len > 0.0 { ((len / (0.1 * rmean.max(1e-12))).ceil() as usize).clamp(32, 4000) } else { 2 };
    let ds = len / (m - 1) as f64;
    let arc: Vec<f64> = (0..m).map(|i| i as f64 * ds).collect();
    let raw: Vec<f64> = (0..m).map(|i| b.radius_at(s, i as f64 / (m - 1) as f64).unwrap_or(0.0)).collect();
    let sigma = smoothing * rmean;
    // smoothing r then differentiating = differentiating then smoothing (linear filters commute)
    let r = if sigma > 0.0 && ds > 0.0 { gaussian(&raw, sigma / ds) } else { raw };
    let mut d = vec![0.0; m];
    if ds > 0.0 {
        for i in 0..m {
            let (a, z) = (i.saturating_sub(1), (i + 1).min(m - 1));
            d[i] = (r[z] - r[a]) / ((z - a) as f64 * ds);
        }
    }
    (arc, r, d)
}

/// Gaussian smoothing of a sequence, σ in samples, truncated at 3σ, renormalised at the ends.
fn gaussian(x: &[f64], sigma: f64) -> Vec<f64> {
    let w = (3.0 * sigma).ceil() as isize;
    let k: Vec<f64> = (-w..=w).map(|i| (-0.5 * (i as f64 / sigma).powi(2)).exp()).collect();
    let n = x.len() as isize;
    (0..n)
        .map(|i| {
            let (mut acc, mut wsum) = (0.0, 0.0);
            for j in -w..=w {
                let q = i + j;
                if q >= 0 && q < n {
                    let kw = k[(j + w) as usize];
                    acc += kw * x[q as usize];
                    wsum += kw;
                }
            }
            acc / wsum
        })
        .collect()
}

/// Suggested bending nodes (thesis §4.2) for a skeleton with radii (#N).
///
/// Returns nodes sorted by branch then t. Errors when the skeleton has no radii
/// (compute them with [`crate::radius::with_radii`]) or options are not finite and ≥ 0.
pub fn suggest(s: &Skeleton, opts: &SuggestOptions) -> Result<Vec<BendingNode>, SkeletonError> {
    s.validate()?;
    if s.radii.is_none() {
        return Err(SkeletonError::Invalid("bending suggestion needs the radius at every node (load a .skel or give the mesh)".into()));
    }
    for (name, v) in [("smoothing", opts.smoothing), ("threshold", opts.threshold), ("end margin", opts.end_margin), ("separation", opts.separation)] {
        if !v.is_finite() || v < 0.0 {
            return Err(SkeletonError::Invalid(format!("the {name} must be a finite number ≥ 0")));
        }
    }
    let bs = branches::branches(s);
    let mut out = Vec::new();
    for (bi, b) in bs.iter().enumerate() {
        let len = b.length();
        if len <= 0.0 {
            continue;
        }
        let (arc, r, d) = radius_profile(s, b, opts.smoothing);
        let m = arc.len();
        let (r0, r1) = (r[0], r[m - 1]);
        let (lo, hi) = if b.is_loop() { (0.0, len) } else { (opts.end_margin * r0, len - opts.end_margin * r1) };
        let inside = |i: usize| arc[i] >= lo && arc[i] <= hi;
        let mut cands: Vec<(f64, usize)> = Vec::new();
        let (ext_on, steep_on) = match opts.criterion {
            Criterion::Extrema => (true, false),
            Criterion::Steepest => (false, true),
            Criterion::Both => (true, true),
        };
        if steep_on {
            for i in 1..m - 1 {
                let a = d[i].abs();
                if a >= opts.threshold && a > 0.0 && a >= d[i - 1].abs() && a > d[i + 1].abs() && inside(i) {
                    cands.push((a, i));
                }
            }
        }
        if ext_on {
            // zeros of r' (sign changes), with the branch ends as neighbours of the first/last
            let mut ext = vec![0usize];
            for i in 1..m - 1 {
                if (d[i - 1] > 0.0 && d[i] <= 0.0) || (d[i - 1] < 0.0 && d[i] >= 0.0) {
                    ext.push(i);
                }
            }
            ext.push(m - 1);
            for k in 1..ext.len() - 1 {
                let i = ext[k];
                let var = (r[i] - r[ext[k - 1]]).abs().max((r[i] - r[ext[k + 1]]).abs()) / r[i].max(1e-300);
                if var >= opts.threshold && inside(i) {
                    cands.push((var, i));
                }
            }
        }
        cands.sort_by(|x, y| y.0.total_cmp(&x.0));
        let mut kept: Vec<usize> = Vec::new();
        for (_, i) in cands {
            if kept.iter().all(|&k| (arc[k] - arc[i]).abs() >= opts.separation * r[i].max(r[k])) {
                kept.push(i);
            }
        }
        kept.sort();
        for i in kept {
            let t = arc[i] / len;
            out.push(BendingNode { branch: bi as u32, t, position: b.point_at(s, t) });
        }
    }
    Ok(out)
}

/// [`suggest`], then each node outside the mesh (a skeleton edge cutting a corner of a thin part)
/// moves to the nearest node of its branch that is inside, or is dropped if there is none.
pub fn suggest_inside(
    s: &Skeleton,
    q: &cagelab_mesh::query::MeshQuery,
    opts: &SuggestOptions,
) -> Result<Vec<BendingNode>, SkeletonError> {
    let bs = branches::branches(s);
    let mut out = Vec::new();
    for n in suggest(s, opts)? {
        if q.is_inside(n.position) {
            out.push(n);
            continue;
        }
        let b = &bs[n.branch as usize];
        let len = b.length();
        let best = (0..b.nodes.len())
            .filter(|&k| q.is_inside(s.nodes[b.nodes[k] as usize]))
            .min_by(|&x, &y| (b.cum[x] - n.t * len).abs().total_cmp(&(b.cum[y] - n.t * len).abs()));
        if let Some(k) = best {
            let t = if len > 0.0 { b.cum[k] / len } else { 0.0 };
            out.push(BendingNode { branch: n.branch, t, position: s.nodes[b.nodes[k] as usize] });
        }
    }
    Ok(out)
}

/// The bending node at fraction `t` (clamped to [0, 1]) of branch `branch`.
pub fn at(s: &Skeleton, bs: &[Branch], branch: u32, t: f64) -> Result<BendingNode, SkeletonError> {
    let b = bs
        .get(branch as usize)
        .ok_or_else(|| SkeletonError::Invalid(format!("branch {branch} does not exist (there are {})", bs.len())))?;
    if !t.is_finite() {
        return Err(SkeletonError::Invalid("the position along the branch is not a number".into()));
    }
    let t = t.clamp(0.0, 1.0);
    Ok(BendingNode { branch, t, position: b.point_at(s, t) })
}

/// Slide a bending node along its branch by `delta` of arc length (world units, sign = direction),
/// stopping at the branch ends.
pub fn slide(s: &Skeleton, bs: &[Branch], n: &BendingNode, delta: f64) -> Result<BendingNode, SkeletonError> {
    let len = bs.get(n.branch as usize).map(|b| b.length()).unwrap_or(0.0);
    let dt = if len > 0.0 { delta / len } else { 0.0 };
    at(s, bs, n.branch, n.t + dt)
}

/// Move a bending node to the point of its own branch nearest to `q` (dragging).
pub fn slide_to(s: &Skeleton, bs: &[Branch], n: &BendingNode, q: DVec3) -> Result<BendingNode, SkeletonError> {
    let b = bs.get(n.branch as usize).ok_or_else(|| SkeletonError::Invalid(format!("branch {} does not exist", n.branch)))?;
    let p = b.nearest(s, q);
    Ok(BendingNode { branch: n.branch, t: p.t, position: p.position })
}

/// The bending node a click at `q` would add: nearest point over all branches (None if no branch).
pub fn nearest_on_branch(s: &Skeleton, bs: &[Branch], q: DVec3) -> Option<BendingNode> {
    branches::nearest_on_any(s, bs, q).map(|(b, p)| BendingNode { branch: b, t: p.t, position: p.position })
}

/// Text form, one node per line: `branch_id t x y z`.
pub fn write_txt(nodes: &[BendingNode]) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    for n in nodes {
        let _ = writeln!(out, "{} {:?} {:?} {:?} {:?}", n.branch, n.t, n.position.x, n.position.y, n.position.z);
    }
    out
}

/// Parse [`write_txt`] output (`#` comments and blank lines allowed).
pub fn read_txt(text: &str) -> Result<Vec<BendingNode>, SkeletonError> {
    let mut out = Vec::new();
    for (ln, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let perr = |m: String| SkeletonError::Parse { format: "bending-node", line: ln + 1, message: m };
        let c: Vec<&str> = line.split_whitespace().collect();
        if c.len() < 5 {
            return Err(perr("a line needs `branch_id t x y z`".into()));
        }
        let branch: u32 = c[0].parse().map_err(|_| perr(format!("`{}` is not a branch id", c[0])))?;
        let mut v = [0.0; 4];
        for k in 0..4 {
            v[k] = c[k + 1].parse::<f64>().map_err(|_| perr(format!("`{}` is not a number", c[k + 1])))?;
            if !v[k].is_finite() {
                return Err(perr("a value is NaN or infinite".into()));
            }
        }
        if !(0.0..=1.0).contains(&v[0]) {
            return Err(perr(format!("t = {} is outside [0, 1]", v[0])));
        }
        out.push(BendingNode { branch, t: v[0], position: DVec3::new(v[1], v[2], v[3]) });
    }
    Ok(out)
}
