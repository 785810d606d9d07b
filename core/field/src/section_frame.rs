//! The frame of a cross-section at a skeleton node: the local skeleton direction and seeds on a
//! circle orthogonal to it. Shared by the cross-section sampler (§4.1.3) and the embedding's
//! section radius, so neither depends on the other.

use cagelab_skeleton::Skeleton;
use glam::DVec3;

/// Local skeleton direction at `node`: the principal axis of its incident edge directions
/// (the bone for a leaf, the bisector of the straight-through direction at a valence-2 node,
/// a compromise at a branching node). Unit; +z for an isolated node.
pub fn tangent(s: &Skeleton, node: usize) -> DVec3 {
    let p = s.nodes[node];
    let mut m = [[0.0f64; 3]; 3];
    let mut any = false;
    for e in &s.edges {
        let o = if e[0] as usize == node {
            e[1]
        } else if e[1] as usize == node {
            e[0]
        } else {
            continue;
        };
        let d = (s.nodes[o as usize] - p).normalize_or_zero();
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += d[i] * d[j];
            }
        }
        any = true;
    }
    if !any {
        return DVec3::Z;
    }
    // Power iteration on the 3×3 PSD matrix, from the largest diagonal axis.
    let mut v = DVec3::ZERO;
    let k = (0..3).max_by(|&a, &b| m[a][a].total_cmp(&m[b][b])).unwrap_or(2);
    v[k] = 1.0;
    for _ in 0..64 {
        let w = DVec3::new(
            m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z,
        );
        let l = w.length();
        if l.is_nan() || l <= 0.0 {
            break;
        }
        v = w / l;
    }
    v
}

/// Seeds on the circle (#`seeds` points): centre `c`, unit normal `t`, radius `r`; the first
/// seed lies along t × (axis least aligned with t), the rest follow counter-clockwise about t.
pub fn circle(c: DVec3, t: DVec3, r: f64, seeds: usize) -> Vec<DVec3> {
    let t = t.normalize_or(DVec3::Z);
    let a = if t.x.abs() <= t.y.abs() && t.x.abs() <= t.z.abs() {
        DVec3::X
    } else if t.y.abs() <= t.z.abs() {
        DVec3::Y
    } else {
        DVec3::Z
    };
    let u = t.cross(a).normalize();
    let v = t.cross(u);
    (0..seeds)
        .map(|k| {
            let th = std::f64::consts::TAU * k as f64 / seeds as f64;
            c + (u * th.cos() + v * th.sin()) * r
        })
        .collect()
}
