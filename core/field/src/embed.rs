//! Preparing the skeleton for the field (thesis §4.1.1 requires it inside M):
//! nodes outside the skin are moved inside along a bone (or excluded when no bone leads
//! inside), and long straight bones are resampled into polylines with spacing tied to the
//! local radius (distance to the skin), so every sample can seed a cutting section.

use crate::options::{FieldError, FieldWarning};
use cagelab_mesh::query::MeshQuery;
use cagelab_skeleton::{resample::resample, Skeleton};
use glam::DVec3;

/// Skeleton after moving/excluding outside nodes. `origin[i]` = input node id of node i.
pub struct Embedded {
    pub skeleton: Skeleton,
    pub origin: Vec<usize>,
}

/// Move outside nodes inside along a bone to an inside neighbour, or exclude them.
///
/// A node is outside when |winding number| ≤ 0.5. Its new place is on the bone towards its first
/// inside (or already moved) neighbour n: the skin crossing is found with a ray from n, then the
/// point backs off towards n until it has at least a quarter of n's clearance to the skin.
pub fn fit_inside(
    s: &Skeleton,
    q: &MeshQuery,
    warnings: &mut Vec<FieldWarning>,
) -> Result<Embedded, FieldError> {
    let n = s.nodes.len();
    let inside: Vec<bool> = s.nodes.iter().map(|&p| q.winding_number(p).abs() > 0.5).collect();
    if !inside.iter().any(|&b| b) {
        return Err(FieldError::SkeletonOutside);
    }
    let adj = s.adjacency();
    let mut pos = s.nodes.clone();
    let mut ok = inside.clone();
    let mut moved = Vec::new();
    loop {
        let mut changed = false;
        for i in 0..n {
            if ok[i] {
                continue;
            }
            let Some(&nb) = adj[i].iter().find(|&&j| ok[j as usize]) else { continue };
            let a = pos[nb as usize];
            let d = s.nodes[i] - a;
            let t_hit = q.ray_hit(a, d, 1.0).map_or(1.0, |h| h.t);
            let clear = 0.25 * q.distance(a);
            let mut best = a;
            for k in (0..20).rev() {
                let lam = k as f64 / 20.0;
                let p = a + d * (t_hit * lam);
                if q.distance(p) >= clear && q.winding_number(p).abs() > 0.5 {
                    best = p;
                    break;
                }
            }
            pos[i] = best;
            ok[i] = true;
            moved.push(i);
            changed = true;
        }
        if !changed {
            break;
        }
    }
    moved.sort_unstable();
    if !moved.is_empty() {
        warnings.push(FieldWarning::NodesProjected(moved));
    }
    let excluded: Vec<usize> = (0..n).filter(|&i| !ok[i]).collect();
    let mut map = vec![u32::MAX; n];
    let mut nodes = Vec::new();
    let mut origin = Vec::new();
    let mut radii = s.radii.as_ref().map(|_| Vec::new());
    for i in 0..n {
        if ok[i] {
            map[i] = nodes.len() as u32;
            nodes.push(pos[i]);
            origin.push(i);
            if let (Some(r), Some(src)) = (radii.as_mut(), s.radii.as_ref()) {
                r.push(src[i]);
            }
        }
    }
    if !excluded.is_empty() {
        warnings.push(FieldWarning::NodesExcluded(excluded));
    }
    let edges = s
        .edges
        .iter()
        .filter(|e| map[e[0] as usize] != u32::MAX && map[e[1] as usize] != u32::MAX)
        .map(|e| [map[e[0] as usize], map[e[1] as usize]])
        .collect();
    Ok(Embedded { skeleton: Skeleton { nodes, edges, radii }, origin })
}

/// Radius samples along the skeleton: (#S positions, #S distances to the skin, #S leaf flags
/// meaning "within twice its radius of a leaf node", where rig joints often touch the skin).
pub fn radius_samples(s: &Skeleton, q: &MeshQuery, spacing: f64) -> Vec<(DVec3, f64, bool)> {
    let dense = resample(s, |_, _| spacing);
    let val = s.valences();
    let leaves: Vec<DVec3> = (0..s.nodes.len()).filter(|&i| val[i] <= 1).map(|i| s.nodes[i]).collect();
    dense
        .nodes
        .iter()
        .map(|&p| {
            let r = q.distance(p);
            let near_leaf = leaves.iter().any(|&l| (l - p).length() < 2.0 * r);
            (p, r, near_leaf)
        })
        .collect()
}

/// The thinnest radius the grid must resolve: the 5th percentile of the radius over samples
/// away from leaf tips (or over all samples when every one is near a leaf, e.g. a one-point
/// skeleton). A percentile, not the minimum, because single rig joints often sit against the
/// skin (an elbow joint at the back of the elbow) without the limb being thin there.
pub fn thinnest_radius(samples: &[(DVec3, f64, bool)]) -> f64 {
    let mut r: Vec<f64> = samples.iter().filter(|s| !s.2 && s.1 > 0.0).map(|s| s.1).collect();
    if r.is_empty() {
        r = samples.iter().map(|s| s.1).filter(|&x| x > 0.0).collect();
    }
    if r.is_empty() {
        return f64::INFINITY;
    }
    r.sort_by(|a, b| a.total_cmp(b));
    r[(r.len() - 1) * 5 / 100]
}

/// Resample bones into polylines with pieces no longer than max(min radius of the ends, 2h).
pub fn resample_by_radius(s: &Skeleton, q: &MeshQuery, h: f64) -> Skeleton {
    resample(s, |a, b| q.distance(a).min(q.distance(b)).max(2.0 * h))
}

/// Local radius of the part at skeleton point `p` with unit skeleton direction `t`: half the
/// narrowest chord of M through p within the cross-section (8 chords orthogonal to t). It is the
/// radius function (distance to M) where the skeleton is centred in a round part, the
/// half-thickness of a flat part (an ear), and stays the part's radius where a rig joint sits
/// off-centre or against the skin (a finger-tip joint, the back of an elbow), where the plain
/// distance to M goes to 0. Never below the distance to M. `diag`: bbox diagonal.
pub fn section_radius(q: &MeshQuery, p: DVec3, t: DVec3, diag: f64) -> f64 {
    let dirs = crate::section_frame::circle(DVec3::ZERO, t, 1.0, 16);
    let hit = |u: DVec3| q.ray_hit(p, u * diag, 1.0).map(|h| h.t * diag);
    let dist = q.distance(p);
    let mut best = f64::INFINITY;
    for k in 0..8 {
        if let (Some(a), Some(b)) = (hit(dirs[k]), hit(dirs[k + 8])) {
            best = best.min(0.5 * (a + b));
        }
    }
    if best.is_finite() {
        best.max(dist)
    } else {
        dist
    }
}

/// Section-radius samples along the skeleton (#S positions and local radii, [`section_radius`]),
/// at most `spacing` apart.
pub fn section_samples(s: &Skeleton, q: &MeshQuery, spacing: f64, diag: f64) -> Vec<(DVec3, f64)> {
    let dense = resample(s, |_, _| spacing);
    (0..dense.nodes.len())
        .map(|i| {
            let p = dense.nodes[i];
            (p, section_radius(q, p, crate::section_frame::tangent(&dense, i), diag))
        })
        .collect()
}
