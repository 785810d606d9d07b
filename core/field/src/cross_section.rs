//! Cutting-surface sampling at a skeleton node (thesis §4.1.3): seeds on a circle centred at
//! the node, orthogonal to the local skeleton direction, with radius a fraction of the
//! max-ball radius; each seed is traced to the skin, giving the point set G_p.
//! (Seeding on a circle instead of at p itself avoids the poor lines that start right on S.)

use crate::field::Field;
use crate::options::FieldError;
use crate::trace::Trace;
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
        if !(l > 0.0) {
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

/// G_p at node `node` of `skeleton` (usually [`Field::skeleton`]): `seeds` traces (#seeds) from
/// a circle of radius `radius_frac`·max_ball_radius(p). Thesis values: 0.2 and 20.
pub fn sample(
    field: &Field,
    skeleton: &Skeleton,
    node: usize,
    radius_frac: f64,
    seeds: usize,
) -> Result<Vec<Trace>, FieldError> {
    if node >= skeleton.nodes.len() {
        return Err(FieldError::Argument(format!(
            "node {} does not exist (the skeleton has {} nodes)",
            node + 1,
            skeleton.nodes.len()
        )));
    }
    if !(radius_frac > 0.0 && radius_frac < 1.0) {
        return Err(FieldError::Argument(format!("radius fraction {radius_frac} must be in (0, 1)")));
    }
    if seeds == 0 || seeds > 100_000 {
        return Err(FieldError::Argument(format!("seed count {seeds} must be in 1..100000")));
    }
    let p = skeleton.nodes[node];
    let r = radius_frac * field.max_ball_radius(p);
    let pts = circle(p, tangent(skeleton, node), r, seeds);
    Ok(field.trace_all(&pts))
}
