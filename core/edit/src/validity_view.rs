//! What the viewer draws for a cage's validity report (issue 16): the offending cage polygons
//! filled red with red outlines, the offending mesh vertices as dots, and the box a click on a
//! line of the report frames. Draw buffers only: the offenders come from the report as given.

use glam::DVec3;

/// Linear RGB: offending cage faces red; mesh vertices outside magenta, too close amber.
pub const FACE_COLOR: [f32; 3] = [0.85, 0.02, 0.02];
pub const OUTSIDE_COLOR: [f32; 3] = [0.9, 0.0, 0.75];
pub const TOO_CLOSE_COLOR: [f32; 3] = [1.0, 0.45, 0.0];
/// At most this many dots are drawn (a cage far off a large mesh can leave every vertex outside).
pub const MAX_DOTS: usize = 10_000;

/// The offenders of one report, as indices: cage polygons (self-intersecting or touching the
/// mesh), mesh vertices outside the cage and inside but closer than the clearance.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Offenders {
    pub polygons: Vec<u32>,
    pub outside: Vec<u32>,
    pub too_close: Vec<u32>,
}

impl Offenders {
    /// Keep the indices that exist (polygons < `n_polygons`, vertices < `n_vertices`), sorted and
    /// without repeats, so a report for another cage or mesh cannot index out of range.
    pub fn checked(mut self, n_polygons: usize, n_vertices: usize) -> Offenders {
        for (list, n) in [(&mut self.polygons, n_polygons), (&mut self.outside, n_vertices), (&mut self.too_close, n_vertices)] {
            list.retain(|&i| (i as usize) < n);
            list.sort_unstable();
            list.dedup();
        }
        self
    }

    pub fn is_empty(&self) -> bool {
        self.polygons.is_empty() && self.outside.is_empty() && self.too_close.is_empty()
    }

    /// Number of dots drawn: outside + too close, capped at [`MAX_DOTS`].
    pub fn dot_count(&self) -> usize {
        (self.outside.len() + self.too_close.len()).min(MAX_DOTS)
    }
}

/// The offending polygons, fan-triangulated: vertices #N×6 (x y z r g b), triangle indices #T×3.
/// positions: #C cage positions (posed or rest); polygons: the cage's polygons.
pub fn face_triangles(positions: &[DVec3], polygons: &[Vec<u32>], which: &[u32]) -> (Vec<f32>, Vec<u32>) {
    let (mut v, mut idx) = (Vec::new(), Vec::new());
    for poly in which.iter().filter_map(|&p| polygons.get(p as usize)) {
        let base = (v.len() / 6) as u32;
        v.extend(poly.iter().flat_map(|&i| vertex(positions[i as usize], FACE_COLOR)));
        idx.extend((1..poly.len().saturating_sub(1) as u32).flat_map(|k| [base, base + k, base + k + 1]));
    }
    (v, idx)
}

/// The offending polygons' outlines: vertices #N×6, segment indices #E×2.
pub fn face_outlines(positions: &[DVec3], polygons: &[Vec<u32>], which: &[u32]) -> (Vec<f32>, Vec<u32>) {
    let (mut v, mut idx) = (Vec::new(), Vec::new());
    for poly in which.iter().filter_map(|&p| polygons.get(p as usize)) {
        let base = (v.len() / 6) as u32;
        let n = poly.len() as u32;
        v.extend(poly.iter().flat_map(|&i| vertex(positions[i as usize], FACE_COLOR)));
        idx.extend((0..n).flat_map(|k| [base + k, base + (k + 1) % n]));
    }
    (v, idx)
}

/// Dots on the offending mesh vertices: sphere instances #S×8 (centre, radius, rgb, pad), outside
/// ones first, at most [`MAX_DOTS`]. points: #V mesh positions.
pub fn dots(points: &[DVec3], o: &Offenders, radius: f32) -> Vec<f32> {
    let outside = o.outside.iter().map(|&i| (i, OUTSIDE_COLOR));
    let close = o.too_close.iter().map(|&i| (i, TOO_CLOSE_COLOR));
    outside
        .chain(close)
        .filter_map(|(i, c)| points.get(i as usize).map(|p| (p, c)))
        .take(MAX_DOTS)
        .flat_map(|(p, c)| [p.x as f32, p.y as f32, p.z as f32, radius, c[0], c[1], c[2], 0.0])
        .collect()
}

/// The box to frame around `points` (an offending polygon's corners, or one vertex): their
/// bounding box, grown about its centre to at least `min_size` on every axis so a single vertex
/// is shown with its surroundings. None when `points` is empty.
pub fn focus_box(points: impl IntoIterator<Item = DVec3>, min_size: f64) -> Option<(DVec3, DVec3)> {
    let mut it = points.into_iter().peekable();
    it.peek()?;
    let (lo, hi) = it.fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(l, h), p| (l.min(p), h.max(p)));
    let c = (lo + hi) * 0.5;
    let half = ((hi - lo) * 0.5).max(DVec3::splat(min_size * 0.5));
    Some((c - half, c + half))
}

fn vertex(p: DVec3, c: [f32; 3]) -> [f32; 6] {
    [p.x as f32, p.y as f32, p.z as f32, c[0], c[1], c[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square_and_triangle() -> (Vec<DVec3>, Vec<Vec<u32>>) {
        let p = [[0., 0., 0.], [1., 0., 0.], [1., 1., 0.], [0., 1., 0.], [0., 0., 1.]].map(DVec3::from_array).to_vec();
        (p, vec![vec![0, 1, 2, 3], vec![0, 1, 4]])
    }

    #[test]
    fn faces_are_fans_covering_each_offending_polygon() {
        let (p, polys) = square_and_triangle();
        let (v, t) = face_triangles(&p, &polys, &[0, 1]);
        // quad → 2 triangles, triangle → 1; 4 + 3 corners
        assert_eq!((v.len() / 6, t.len() / 3), (7, 3));
        // The fan's area equals the polygons' area (1 + ½), computed from the buffers.
        let at = |i: u32| DVec3::new(v[6 * i as usize] as f64, v[6 * i as usize + 1] as f64, v[6 * i as usize + 2] as f64);
        let area: f64 = t.chunks(3).map(|k| 0.5 * (at(k[1]) - at(k[0])).cross(at(k[2]) - at(k[0])).length()).sum();
        assert!((area - 1.5).abs() < 1e-6, "{area}");
        assert!(v.chunks(6).all(|c| c[3..] == FACE_COLOR));
        // Only the polygons named: polygon 1 alone is one triangle.
        assert_eq!(face_triangles(&p, &polys, &[1]).1.len(), 3);
        let (lv, li) = face_outlines(&p, &polys, &[0]);
        assert_eq!((lv.len() / 6, li.len() / 2), (4, 4));
    }

    #[test]
    fn checked_drops_indices_out_of_range_and_repeats() {
        let o = Offenders { polygons: vec![5, 1, 1, 99], outside: vec![3, 2, 7], too_close: vec![0, 8] }.checked(6, 8);
        assert_eq!(o, Offenders { polygons: vec![1, 5], outside: vec![2, 3, 7], too_close: vec![0] });
        let (p, polys) = square_and_triangle();
        assert!(face_triangles(&p, &polys, &[7]).0.is_empty());
    }

    #[test]
    fn dots_sit_on_the_offending_vertices_outside_first_and_capped() {
        let pts: Vec<DVec3> = (0..20_000).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect();
        let o = Offenders { polygons: vec![], outside: vec![4, 9], too_close: vec![2] };
        let d = dots(&pts, &o, 0.5);
        assert_eq!(d.len(), 3 * 8);
        assert_eq!((d[0], d[8], d[16]), (4.0, 9.0, 2.0));
        assert_eq!((d[3], &d[4..7], &d[20..23]), (0.5, &OUTSIDE_COLOR[..], &TOO_CLOSE_COLOR[..]));
        let all = Offenders { polygons: vec![], outside: (0..15_000).collect(), too_close: vec![] };
        assert_eq!(dots(&pts, &all, 1.0).len() / 8, MAX_DOTS);
        assert_eq!(all.dot_count(), MAX_DOTS);
    }

    #[test]
    fn focus_box_holds_the_points_and_is_at_least_min_size() {
        let (lo, hi) = focus_box([DVec3::new(1.0, 2.0, 3.0)], 0.2).unwrap();
        assert!(((hi - lo) - DVec3::splat(0.2)).abs().max_element() < 1e-12);
        assert!((((lo + hi) * 0.5) - DVec3::new(1.0, 2.0, 3.0)).length() < 1e-12);
        let pts = [DVec3::ZERO, DVec3::new(4.0, 0.0, 0.0)];
        let (lo, hi) = focus_box(pts, 1.0).unwrap();
        assert_eq!((lo.x, hi.x), (0.0, 4.0));
        assert_eq!((lo.y, hi.y), (-0.5, 0.5));
        assert!(focus_box(std::iter::empty(), 1.0).is_none());
    }
}
