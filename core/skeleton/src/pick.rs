//! Screen-space picking and dragging on a skeleton (issue 6 "Bending nodes", "Editing"): the UI
//! projects branch polylines to pixels, takes the nearest segment within a pixel tolerance, and
//! turns it into an arc-length fraction t along the branch. Projection is the caller's (any
//! camera), so this stays plain geometry with native tests.

use crate::branches::{segment_ray, Branch};
use crate::Skeleton;
use glam::{DVec2, DVec3};

/// The nearest point of a 2D polyline to a query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolylineHit {
    /// Segment index k (between points k and k+1).
    pub segment: usize,
    /// Fraction along the segment in screen space, [0, 1].
    pub u: f64,
    /// Distance to the query (pixels when the polyline is in pixels).
    pub distance: f64,
}

/// Nearest point of the polyline `pts` (#K 2D points; `None` = not projectable, e.g. behind the
/// eye — segments touching it are skipped) to `q`. None when no segment is usable.
pub fn nearest_on_polyline_2d(pts: &[Option<DVec2>], q: DVec2) -> Option<PolylineHit> {
    let mut best: Option<PolylineHit> = None;
    for k in 0..pts.len().saturating_sub(1) {
        let (Some(a), Some(b)) = (pts[k], pts[k + 1]) else { continue };
        let ab = b - a;
        let l2 = ab.length_squared();
        let u = if l2 > 0.0 { ((q - a).dot(ab) / l2).clamp(0.0, 1.0) } else { 0.0 };
        let d = (a + ab * u - q).length();
        if best.is_none_or(|h| d < h.distance) {
            best = Some(PolylineHit { segment: k, u, distance: d });
        }
    }
    best
}

/// Arc-length fraction t ∈ [0, 1] of the point at fraction `u` of segment `k` of branch `b`.
pub fn arc_fraction(b: &Branch, k: usize, u: f64) -> f64 {
    let len = b.length();
    if len <= 0.0 || k + 1 >= b.cum.len() {
        return 0.0;
    }
    ((b.cum[k] + u.clamp(0.0, 1.0) * (b.cum[k + 1] - b.cum[k])) / len).clamp(0.0, 1.0)
}

/// The point of segment `k` of branch `b` nearest to the view ray o + s·d (perspective-correct,
/// unlike the screen fraction): (t along the branch, 3D point).
pub fn on_segment_under_ray(s: &Skeleton, b: &Branch, k: usize, o: DVec3, d: DVec3) -> (f64, DVec3) {
    let (a, c) = (s.nodes[b.nodes[k] as usize], s.nodes[b.nodes[k + 1] as usize]);
    let (u, p, _) = segment_ray(a, c, o, d.normalize_or_zero());
    (arc_fraction(b, k, u), p)
}

/// Where the ray o + s·d meets the plane through `p0` with normal `n` (s > 0), or None.
/// Dragging a node in the camera's view plane keeps its depth: n = view direction.
pub fn ray_plane(o: DVec3, d: DVec3, p0: DVec3, n: DVec3) -> Option<DVec3> {
    let den = n.dot(d);
    if den.abs() < 1e-12 * n.length() * d.length() {
        return None;
    }
    let s = n.dot(p0 - o) / den;
    (s > 0.0 && s.is_finite()).then(|| o + d * s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::branches::branches;

    #[test]
    fn nearest_point_on_a_polyline_is_the_perpendicular_foot() {
        let pts = [Some(DVec2::new(0.0, 0.0)), Some(DVec2::new(10.0, 0.0)), Some(DVec2::new(10.0, 10.0))];
        let h = nearest_on_polyline_2d(&pts, DVec2::new(4.0, 3.0)).unwrap();
        assert_eq!(h.segment, 0);
        assert!((h.u - 0.4).abs() < 1e-12 && (h.distance - 3.0).abs() < 1e-12);
        let h = nearest_on_polyline_2d(&pts, DVec2::new(12.0, 7.0)).unwrap();
        assert_eq!(h.segment, 1);
        assert!((h.u - 0.7).abs() < 1e-12 && (h.distance - 2.0).abs() < 1e-12);
        // beyond the end: clamped to the end point
        let h = nearest_on_polyline_2d(&pts, DVec2::new(-3.0, -4.0)).unwrap();
        assert!((h.u).abs() < 1e-12 && (h.distance - 5.0).abs() < 1e-12);
    }

    #[test]
    fn unprojectable_points_skip_their_segments() {
        let pts = [Some(DVec2::ZERO), None, Some(DVec2::new(0.0, 10.0)), Some(DVec2::new(10.0, 10.0))];
        let h = nearest_on_polyline_2d(&pts, DVec2::new(0.0, 5.0)).unwrap();
        assert_eq!(h.segment, 2, "only the last segment is usable");
        assert!(nearest_on_polyline_2d(&[Some(DVec2::ZERO), None], DVec2::ZERO).is_none());
    }

    #[test]
    fn arc_fraction_is_arc_length_over_total() {
        // segments of length 1 and 3: the middle of the second one is at (1 + 1.5) / 4
        let s = Skeleton::new(vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 3.0, 0.0)], vec![[0, 1], [1, 2]]);
        let b = &branches(&s)[0];
        assert!((arc_fraction(b, 1, 0.5) - 2.5 / 4.0).abs() < 1e-12);
        assert!((arc_fraction(b, 0, 1.0) - 0.25).abs() < 1e-12);
        // and point_at inverts it
        let p = b.point_at(&s, arc_fraction(b, 1, 0.5));
        assert!((p - DVec3::new(1.0, 1.5, 0.0)).length() < 1e-12);
    }

    #[test]
    fn ray_pick_on_a_segment_is_perspective_correct() {
        // segment along z from depth 1 to 9 seen from an eye at (1, 0, 0) looking down -x:
        // the ray through the point (0, 0, 6) hits it at u = 5/8 (screen fractions would differ)
        let s = Skeleton::new(vec![DVec3::new(0.0, 0.0, 1.0), DVec3::new(0.0, 0.0, 9.0)], vec![[0, 1]]);
        let b = &branches(&s)[0];
        let eye = DVec3::new(1.0, 0.0, 0.0);
        let (t, p) = on_segment_under_ray(&s, b, 0, eye, DVec3::new(0.0, 0.0, 6.0) - eye);
        assert!((t - 5.0 / 8.0).abs() < 1e-9, "t = {t}");
        assert!((p - DVec3::new(0.0, 0.0, 6.0)).length() < 1e-9);
    }

    #[test]
    fn view_plane_drag_keeps_the_depth() {
        let p0 = DVec3::new(0.0, 0.0, -5.0);
        let n = DVec3::Z;
        let hit = ray_plane(DVec3::ZERO, DVec3::new(0.1, 0.2, -1.0), p0, n).unwrap();
        assert!((hit.z + 5.0).abs() < 1e-12);
        assert!((hit - DVec3::new(0.5, 1.0, -5.0)).length() < 1e-12);
        assert!(ray_plane(DVec3::ZERO, DVec3::X, p0, n).is_none(), "parallel");
        assert!(ray_plane(DVec3::ZERO, DVec3::Z, p0, n).is_none(), "behind");
    }
}
