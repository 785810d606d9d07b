//! Leaves carried to the end of their limb on the exact distance to the skin, and the width of
//! a part across a branch: the two measures of the skeleton that do not depend on the voxels.
//!
//! Thinning loses the part of a limb thinner than about two voxels, so a tapering tentacle's
//! voxel branch stops well before its tip. [`reach_tips`] continues each leaf along the ridge
//! of the distance field with steps proportional to the local radius (scale-free, like the
//! field's patches), centring every step on the chord through it, until the skin ahead is about
//! one radius away (the end of the medial axis of a rounded tip).

// `!(x > 0.0)` style tests are deliberate: they are also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::Skeleton;
use cagelab_mesh::query::MeshQuery;
use glam::DVec3;

/// Extends every leaf of `s` (#N nodes with radii = distance to the skin) toward the tip of its
/// limb. Steps are `spacing × r`; the walk stops where the skin ahead (the farthest of 5 rays
/// within 25° of the branch direction) is closer than 1.25 r, where r falls below `min_r`,
/// where the part gets thicker (another part begins) or the path would go back, sideways by
/// more than a radius, or leave the solid. New nodes are appended with their
/// radius; every new edge crosses no triangle and every new node has winding number > ½.
pub fn reach_tips(s: &mut Skeleton, q: &MeshQuery, spacing: f64, min_r: f64) {
    let adj = s.adjacency();
    let leaves: Vec<usize> = (0..s.nodes.len()).filter(|&i| adj[i].len() == 1).collect();
    let far = 2.0 * q.mesh().bbox_diagonal();
    for leaf in leaves {
        let r0 = s.radii.as_ref().unwrap()[leaf];
        // direction: from the point about three radii back along the branch to the leaf
        let (mut prev, mut cur, mut acc) = (leaf, adj[leaf][0] as usize, 0.0);
        loop {
            acc += (s.nodes[cur] - s.nodes[prev]).length();
            if acc >= 3.0 * r0 || adj[cur].len() != 2 {
                break;
            }
            let next = (if adj[cur][0] as usize == prev { adj[cur][1] } else { adj[cur][0] }) as usize;
            (prev, cur) = (cur, next);
        }
        let mut dir = (s.nodes[leaf] - s.nodes[cur]).normalize_or_zero();
        if dir == DVec3::ZERO {
            continue;
        }
        let (mut p, mut r, mut last) = (s.nodes[leaf], r0, leaf as u32);
        for _ in 0..400 {
            // the longest way ahead within 25° of the direction: along the axis of a tube, along
            // the plane of a flat end (an ear) that the branch direction crosses at a slant
            let (u, v) = (dir.any_orthonormal_vector(), dir.cross(dir.any_orthonormal_vector()));
            let (c25, s25) = (25f64.to_radians().cos(), 25f64.to_radians().sin());
            let mut best: Option<(f64, DVec3)> = None;
            for d in [dir, dir * c25 + u * s25, dir * c25 - u * s25, dir * c25 + v * s25, dir * c25 - v * s25] {
                if let Some(h) = q.ray_hit(p, d, far) {
                    if best.is_none_or(|b| h.t > b.0) {
                        best = Some((h.t, d));
                    }
                }
            }
            let Some((ahead, way)) = best else { break };
            if ahead <= 1.25 * r {
                break;
            }
            let dir_step = (dir + way).normalize();
            let step = (spacing * r).min(0.5 * (ahead - r));
            let c = centre_on_chords(q, p + dir_step * step, dir_step);
            let rc = q.distance(c);
            let d = c - p;
            // forward, and not sideways by more than a radius (centring a flat part's thickness
            // can shift more than a step)
            let fwd = d.dot(dir_step);
            let off = (d - dir_step * fwd).length() > r.max(step);
            if !(rc > min_r)
                || rc > 1.5 * r + step
                || !(fwd > 0.0)
                || off
                || q.segment_intersects(p, c)
                || !q.is_inside(c)
            {
                break;
            }
            let id = s.nodes.len() as u32;
            s.nodes.push(c);
            s.radii.as_mut().unwrap().push(rc);
            s.edges.push([last, id]);
            last = id;
            dir = (dir + d.normalize()).normalize();
            (p, r) = (c, rc);
        }
    }
}

/// Moves `p` (inside) to the middle of the chord through it along the direction away from its
/// closest skin point, within the plane normal to `t`; three passes. Each move stays on a chord
/// between two first hits, so inside.
pub fn centre_on_chords(q: &MeshQuery, mut p: DVec3, t: DVec3) -> DVec3 {
    let far = 2.0 * q.mesh().bbox_diagonal();
    for _ in 0..3 {
        let c = q.closest_point(p);
        let mut a = p - c.point;
        a -= t * a.dot(t);
        let a = a.normalize_or_zero();
        if a == DVec3::ZERO {
            break;
        }
        let (Some(fwd), Some(back)) = (q.ray_hit(p, a, far), q.ray_hit(p, -a, far)) else { break };
        let shift = 0.5 * (fwd.t - back.t);
        if shift.abs() < 1e-3 * c.distance {
            break;
        }
        p += a * shift;
    }
    p
}

/// Half the widest chord through `p` in the plane normal to `t` (4 chords, 45° apart): ≈ the
/// radius for a round limb, half the width for a sheet (a wing, a plate) crossed by the branch.
pub fn half_width(q: &MeshQuery, p: DVec3, t: DVec3) -> f64 {
    let t = t.normalize_or_zero();
    if t == DVec3::ZERO {
        return q.distance(p);
    }
    let far = 2.0 * q.mesh().bbox_diagonal();
    let u = t.any_orthonormal_vector();
    let v = t.cross(u);
    let mut w: f64 = 0.0;
    for k in 0..4 {
        let a = k as f64 * std::f64::consts::FRAC_PI_4;
        let d = u * a.cos() + v * a.sin();
        let hit = |d: DVec3| q.ray_hit(p, d, far).map_or(far, |h| h.t);
        w = w.max(0.5 * (hit(d) + hit(-d)));
    }
    w
}
