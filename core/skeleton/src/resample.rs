//! Resample straight bones into polylines so points along a bone can be addressed
//! (bending nodes, field boundary samples).

use crate::Skeleton;

/// Split every edge longer than `max_len(a, b)` into equal pieces no longer than it.
///
/// * `s`: input skeleton (#N nodes, #E edges).
/// * `max_len`: allowed piece length for the edge between node positions a and b (> 0).
///
/// Returns a skeleton whose first #N nodes are the input nodes (same order) followed by the
/// inserted ones; edges keep the input direction (a → … → b). Radii, if present, are linearly
/// interpolated.
pub fn resample(s: &Skeleton, mut max_len: impl FnMut(glam::DVec3, glam::DVec3) -> f64) -> Skeleton {
    let mut out = Skeleton { nodes: s.nodes.clone(), edges: Vec::new(), radii: s.radii.clone() };
    for e in &s.edges {
        let (a, b) = (s.nodes[e[0] as usize], s.nodes[e[1] as usize]);
        let len = (b - a).length();
        let h = max_len(a, b);
        let pieces = if h > 0.0 && h.is_finite() { (len / h).ceil().max(1.0) as usize } else { 1 };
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
}
