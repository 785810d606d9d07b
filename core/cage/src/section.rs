//! Cross sections (thesis §4.1.3): at a control node p, seeds on a circle orthogonal to the
//! skeleton (radius a fraction of the max-ball radius) are traced along ∇f to the skin, giving
//! G_p; the PCA of G_p gives a plane frame (x, y) with eigenvalues λ1 ≥ λ2; the section is an
//! n-gon with its vertices at points of G_p.
//!
//! # The n-gon rule, and why
//! Vertex k is the point of G_p maximising ⟨(λ1 cos θk, λ2 sin θk), (x, y)⟩ with
//! θk = (2k + 1)·π/n, k = 0..n. For n = 4 the directions are (±λ1, ±λ2)/√2 in the order ++, −+,
//! −−, +−: exactly the thesis's quad. A maximiser of a linear function is a vertex of the convex
//! hull of the projected G_p, and the maximisers of directions in angular order follow the hull
//! in the same order, so the polygon is convex in its PCA plane, hence simple, and it keeps the
//! thesis's weighting (more vertices spread along the section's long axis). The half-step offset
//! makes the polygon symmetric about both principal axes for every even n, as the thesis's quad is.
//!
//! When two directions pick the same point (G_p too sparse for n), the n vertices are instead the
//! n distinct points, taken in angular order about the centroid, that maximise the sum of the
//! same n support values (a small dynamic programme): star-shaped about the centroid, hence
//! still simple, and equal to the first rule whenever that one gives n distinct points.

use crate::control_nodes::ControlNode;
use crate::pca::pca;
use crate::CageError;
use cagelab_field::{cross_section, Field, TraceStatus};
use glam::{DVec2, DVec3};

/// One cross section.
#[derive(Clone, Debug, PartialEq)]
pub struct Section {
    /// Index of its control node.
    pub node: u32,
    /// #n vertices on the skin, counter-clockwise about `axis` (right-hand rule).
    pub points: Vec<DVec3>,
    /// The control node's position and skeleton direction (towards increasing t).
    pub center: DVec3,
    pub axis: DVec3,
    /// PCA frame of G_p: centroid, the two main directions (e1 × e2 along `axis`), λ1, λ2.
    pub centroid: DVec3,
    pub e1: DVec3,
    pub e2: DVec3,
    pub lambda: [f64; 2],
    /// G_p: the traced hit points (#reached), and how many seeds were traced.
    pub hits: Vec<DVec3>,
    pub seeds: usize,
}

/// Settings of the section step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionOptions {
    pub sides: usize,
    pub seeds: usize,
    pub radius_frac: f64,
}

/// Section at control node `node` (#n = `o.sides` vertices on the skin).
///
/// Seeds: `o.seeds` on the circle of radius `o.radius_frac`·r(p) orthogonal to the node's tangent.
/// If fewer than n distinct points reach the skin, once more with 3× the seeds and half the
/// radius. Errors name the node: outside the mesh, traces stuck, too few distinct hits, flat G_p.
pub fn section(field: &Field, id: u32, node: &ControlNode, o: &SectionOptions) -> Result<Section, CageError> {
    let err = |reason: String| CageError::Section { node: node.describe(), reason };
    let p = node.position;
    let q = field.mesh_query();
    if q.winding_number(p).abs() <= 0.5 {
        return Err(err("the skeleton lies outside the mesh there".into()));
    }
    let r = field.max_ball_radius(p);
    let diag = field.bbox_diagonal();
    if !(r > 1e-9 * diag) {
        return Err(err("the skeleton touches the skin there (no room for a section)".into()));
    }
    let mut tries = [(o.seeds, o.radius_frac), (3 * o.seeds, 0.5 * o.radius_frac)].into_iter();
    let mut last = String::new();
    loop {
        let Some((seeds, frac)) = tries.next() else { return Err(err(last)) };
        let circle = cross_section::circle(p, node.tangent, frac * r, seeds);
        // with frac < 1 the seeds lie within the max ball of p, so on p's side of the skin: inside
        let traces: Vec<_> =
            circle.iter().map(|&c| if frac < 1.0 { field.trace_inside(c) } else { field.trace(c) }).collect();
        let hits: Vec<DVec3> = traces.iter().filter(|t| t.status == TraceStatus::Reached).map(|t| t.hit).collect();
        let stuck = traces.iter().filter(|t| t.status == TraceStatus::Stuck).count();
        let left = traces.iter().filter(|t| t.status == TraceStatus::LeftVolume).count();
        let distinct = dedup(&hits, 1e-9 * diag);
        if distinct.len() < o.sides {
            last = format!(
                "only {} distinct traced points reached the skin ({} seeds, {stuck} stuck, {left} left the volume); \
                 {} are needed for {}-sided sections",
                distinct.len(),
                seeds,
                o.sides,
                o.sides
            );
            continue;
        }
        let (c, lam, e) = pca(&distinct);
        if !(lam[1] > 1e-18 * diag * diag) {
            last = "the traced points lie on a line (flat cutting surface)".into();
            continue;
        }
        // e1 × e2 along the skeleton direction, so every section turns the same way about it.
        let (e1, e2) = if e[2].dot(node.tangent) >= 0.0 { (e[0], e[1]) } else { (e[0], -e[1]) };
        let xy: Vec<DVec2> = distinct.iter().map(|&g| DVec2::new((g - c).dot(e1), (g - c).dot(e2))).collect();
        let pick = polygon(&xy, [lam[0], lam[1]], o.sides)
            .ok_or_else(|| err(format!("the traced points do not span {}-gon", o.sides)))?;
        return Ok(Section {
            node: id,
            points: pick.iter().map(|&i| distinct[i]).collect(),
            center: p,
            axis: node.tangent,
            centroid: c,
            e1,
            e2,
            lambda: [lam[0], lam[1]],
            hits,
            seeds,
        });
    }
}

/// Points of `pts` with near duplicates (closer than `tol`) removed, first kept.
fn dedup(pts: &[DVec3], tol: f64) -> Vec<DVec3> {
    let mut out: Vec<DVec3> = Vec::new();
    for &p in pts {
        if out.iter().all(|q| (*q - p).length() > tol) {
            out.push(p);
        }
    }
    out
}

/// Support directions of the n-gon rule: (λ1 cos θk, λ2 sin θk), θk = (2k+1)π/n (#n).
pub fn directions(lambda: [f64; 2], n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|k| {
            let th = (2 * k + 1) as f64 * std::f64::consts::PI / n as f64;
            DVec2::new(lambda[0] * th.cos(), lambda[1] * th.sin())
        })
        .collect()
}

/// The n-gon of the module docs: indices into `xy` (#P×2 points in the PCA plane, centroid at
/// the origin), counter-clockwise. None when fewer than n points have distinct angles.
pub fn polygon(xy: &[DVec2], lambda: [f64; 2], n: usize) -> Option<Vec<usize>> {
    let dirs = directions(lambda, n);
    let argmax = |d: DVec2| (0..xy.len()).max_by(|&a, &b| d.dot(xy[a]).total_cmp(&d.dot(xy[b])).then(b.cmp(&a)));
    let first: Vec<usize> = dirs.iter().map(|&d| argmax(d)).collect::<Option<_>>()?;
    let mut uniq = first.clone();
    uniq.sort_unstable();
    uniq.dedup();
    if uniq.len() == n {
        return Some(first);
    }
    // DP over points in angular order: choose n of them, cyclically ordered, maximising the sum
    // of ⟨d_k, x⟩. Angles are measured from direction d_0 so that d_0's pick comes first.
    let a0 = dirs[0].y.atan2(dirs[0].x);
    let mut order: Vec<(f64, usize)> = xy
        .iter()
        .enumerate()
        .filter(|(_, p)| p.length() > 0.0)
        .map(|(i, p)| {
            ((p.y.atan2(p.x) - a0 + 0.5 * std::f64::consts::PI / n as f64).rem_euclid(std::f64::consts::TAU), i)
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    order.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12);
    let m = order.len();
    if m < n {
        return None;
    }
    let val = |k: usize, j: usize| dirs[k].dot(xy[order[j].1]);
    // best[k][j]: best sum with direction k assigned to point j (points increasing in angle)
    let neg = f64::NEG_INFINITY;
    let mut best = vec![vec![neg; m]; n];
    let mut from = vec![vec![usize::MAX; m]; n];
    for j in 0..m {
        best[0][j] = val(0, j);
    }
    for k in 1..n {
        let mut run = (neg, usize::MAX);
        for j in 0..m {
            if j >= 1 && best[k - 1][j - 1] > run.0 {
                run = (best[k - 1][j - 1], j - 1);
            }
            if run.0 > neg {
                best[k][j] = run.0 + val(k, j);
                from[k][j] = run.1;
            }
        }
    }
    let (mut j, _) = (0..m).map(|j| (j, best[n - 1][j])).max_by(|a, b| a.1.total_cmp(&b.1))?;
    let mut out = vec![0usize; n];
    for k in (0..n).rev() {
        out[k] = order[j].1;
        if k > 0 {
            j = from[k][j];
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quad_rule_is_the_thesis_sign_pattern() {
        // points on an ellipse; the thesis's maximisers of ±λ1x ± λ2y in the order ++, −+, −−, +−
        let xy: Vec<DVec2> = (0..20)
            .map(|k| (k as f64 + 0.5) * std::f64::consts::TAU / 20.0 + 0.01)
            .map(|a| DVec2::new(3.0 * a.cos(), a.sin()))
            .collect();
        let lam = [4.5, 0.5];
        let got = polygon(&xy, lam, 4).unwrap();
        for (k, (sx, sy)) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)].into_iter().enumerate() {
            let best = (0..20)
                .max_by(|&a, &b| {
                    (sx * lam[0] * xy[a].x + sy * lam[1] * xy[a].y)
                        .total_cmp(&(sx * lam[0] * xy[b].x + sy * lam[1] * xy[b].y))
                })
                .unwrap();
            assert_eq!(got[k], best);
        }
    }

    #[test]
    fn sparse_points_still_give_distinct_ccw_vertices() {
        // 7 points, 6 sides: some support directions share a maximiser; the DP picks 6 distinct ones
        let xy: Vec<DVec2> = [(3.0, 0.0), (2.9, 0.2), (0.0, 1.0), (-3.0, 0.1), (-2.0, -0.9), (0.5, -1.0), (2.0, -0.8)]
            .iter()
            .map(|&(x, y)| DVec2::new(x, y))
            .collect();
        let got = polygon(&xy, [4.0, 0.5], 6).unwrap();
        let mut u = got.clone();
        u.sort();
        u.dedup();
        assert_eq!(u.len(), 6);
        // star-shaped about the origin, counter-clockwise: angles strictly increase (cyclically once)
        let ang: Vec<f64> = got.iter().map(|&i| xy[i].y.atan2(xy[i].x)).collect();
        let drops = (0..6).filter(|&k| ang[(k + 1) % 6] < ang[k]).count();
        assert_eq!(drops, 1, "{ang:?}");
    }
}
