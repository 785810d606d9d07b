//! Resample straight bones into polylines so points along a bone can be addressed
//! (bending nodes, field boundary samples).

use crate::Skeleton;

/// Most nodes [`resample`] inserts in all; past it every bone gets proportionally fewer pieces.
pub const MAX_INSERTED: usize = 1 << 18;

/// Split every edge longer than `max_len(a, b)` into equal pieces no longer than it — as long as
/// that inserts at most [`MAX_INSERTED`] nodes in all; otherwise the piece counts are scaled down
/// in proportion (a bone to a joint far away must not allocate without bound).
///
/// * `s`: input skeleton (#N nodes, #E edges).
/// * `max_len`: allowed piece length for the edge between node positions a and b (> 0).
///
/// Returns a skeleton whose first #N nodes are the input nodes (same order) followed by the
/// inserted ones; edges keep the input direction (a → … → b). Radii, if present, are linearly
/// interpolated.
pub fn resample(s: &Skeleton, mut max_len: impl FnMut(glam::DVec3, glam::DVec3) -> f64) -> Skeleton {
    // Pieces asked per edge, as f64 so a huge ratio cannot overflow a cast.
    let wanted: Vec<f64> = s
        .edges
        .iter()
        .map(|e| {
            let (a, b) = (s.nodes[e[0] as usize], s.nodes[e[1] as usize]);
            let h = max_len(a, b);
            let p = if h > 0.0 && h.is_finite() { ((b - a).length() / h).ceil() } else { 1.0 };
            if p >= 1.0 { p.min(1e15) } else { 1.0 }
        })
        .collect();
    let extra: f64 = wanted.iter().map(|p| p - 1.0).sum();
    let scale = if extra > MAX_INSERTED as f64 { MAX_INSERTED as f64 / extra } else { 1.0 };
    let mut out = Skeleton { nodes: s.nodes.clone(), edges: Vec::new(), radii: s.radii.clone() };
    for (e, w) in s.edges.iter().zip(wanted) {
        let (a, b) = (s.nodes[e[0] as usize], s.nodes[e[1] as usize]);
        let pieces = 1 + ((w - 1.0) * scale).floor() as usize;
        let mut prev = e[0];
        for k in 1..pieces {
            let t = k as f64 / pieces as f64;
            out.nodes.push(a.lerp(b, t));
            if let Some(r) = out.radii.as_mut() {
                let (ra, rb) = (r[e[0] as usize], r[e[1] as usize]);
                r.push(ra + (rb - ra) * t);
            }
            let id = (out.nodes.len() - 1) as u32;
            out.edges.push([prev, id]);
            prev = id;
        }
        out.edges.push([prev, e[1]]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn pieces_are_short_enough_and_keep_endpoints() {
        let s = Skeleton::new(vec![DVec3::ZERO, DVec3::new(1.0, 0.0, 0.0)], vec![[0, 1]]);
        let r = resample(&s, |_, _| 0.3);
        assert_eq!(r.nodes.len(), 5); // ceil(1/0.3) = 4 pieces
        assert_eq!(r.edges.len(), 4);
        assert_eq!(r.nodes[..2], s.nodes[..]);
        for e in &r.edges {
            assert!((r.nodes[e[0] as usize] - r.nodes[e[1] as usize]).length() <= 0.3 + 1e-12);
        }
    }

    #[test]
    fn piece_count_is_bounded() {
        // A bone of length 1e300 at spacing 1e-3: 1e303 pieces asked.
        let s = Skeleton::new(vec![DVec3::ZERO, DVec3::new(1e300, 0.0, 0.0), DVec3::Y], vec![[0, 1], [0, 2]]);
        let r = resample(&s, |_, _| 1e-3);
        assert!(r.nodes.len() <= 3 + MAX_INSERTED, "{}", r.nodes.len());
        assert_eq!(r.edges.len(), r.nodes.len() - 1, "still a tree");
        let on_a_bone = |p: DVec3| p.z == 0.0 && ((p.y == 0.0 && p.x >= 0.0) || (p.x == 0.0 && (0.0..=1.0).contains(&p.y)));
        assert!(r.nodes.iter().all(|&p| on_a_bone(p)), "inserted nodes lie on their bones");
    }
}
