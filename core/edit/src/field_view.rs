//! The Field view (thesis §4.1.1): an axis-aligned slice through the character coloured by the
//! guiding field f, with isolines, as draw buffers. Pure Rust, tested natively.

use cagelab_field::{slice, Field};
use glam::DVec3;

/// Draw buffers of one slice.
/// * `tri_vertices` #N×6 (x y z r g b linear), `tri_indices` #T×3 — the slice inside the skin,
///   cut at the exact skin crossings (marching squares on the pixel grid);
/// * `iso_vertices` #M×6, `iso_indices` #S×2 — isolines at f = 0.1, 0.2, …, 0.9;
/// * `plane` (n, d): the slice plane n·p = d, with n pointing to the side that is cut away.
pub struct SliceView {
    pub tri_vertices: Vec<f32>,
    pub tri_indices: Vec<u32>,
    pub iso_vertices: Vec<f32>,
    pub iso_indices: Vec<u32>,
    pub plane: [f32; 4],
}

/// Sequential colour map for f ∈ [0, 1] (dark blue → teal → yellow), linear RGB.
pub fn field_color(f: f64) -> [f32; 3] {
    let stops = [[0.02, 0.02, 0.25], [0.0, 0.25, 0.45], [0.05, 0.55, 0.35], [0.9, 0.85, 0.1]];
    let t = f.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
    let k = (t.floor() as usize).min(stops.len() - 2);
    let a = t - k as f64;
    let c = |i: usize| stops[k][i] + (stops[k + 1][i] - stops[k][i]) * a;
    [c(0) as f32, c(1) as f32, c(2) as f32]
}

/// Slice `field` by the plane orthogonal to `axis` (0 x, 1 y, 2 z) at fraction `t` ∈ [0, 1] of
/// the box [lo, hi], sampled on about `res` pixels along its longer side.
pub fn slice_view(field: &Field, lo: DVec3, hi: DVec3, axis: usize, t: f64, res: usize) -> SliceView {
    let axis = axis.min(2);
    let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
    let ext = hi - lo;
    let mut origin = lo;
    origin[axis] = lo[axis] + ext[axis] * t.clamp(0.0, 1.0);
    let mut u = DVec3::ZERO;
    u[a] = ext[a];
    let mut v = DVec3::ZERO;
    v[b] = ext[b];
    let longer = ext[a].max(ext[b]).max(1e-12);
    let w = ((ext[a] / longer) * res as f64).round().max(2.0) as usize;
    let h = ((ext[b] / longer) * res as f64).round().max(2.0) as usize;
    let mut vals = slice::plane(field, origin, u, v, w, h);
    let at = |x: f64, y: f64| origin + u * ((x + 0.5) / w as f64) + v * ((y + 0.5) / h as f64);
    // The grid classifies a pixel by its nearest node, which can put pixels within a cell of the
    // skin on the wrong side; decide those by the mesh itself (winding number). Inside pixels
    // the grid dropped take f from the boundary cells' extrapolated corners.
    let query = field.mesh_query();
    let near = 1.5 * field.grid().h;
    for j in 0..h {
        for i in 0..w {
            let k = j * w + i;
            let p = at(i as f64, j as f64);
            if query.closest_point_within(p, near).is_none() {
                continue;
            }
            let inside = query.is_inside(p);
            if !vals[k].is_nan() && !inside {
                vals[k] = f64::NAN;
            } else if vals[k].is_nan() && inside {
                let f = field.value(p);
                if f.is_finite() {
                    vals[k] = f.clamp(0.0, 1.0);
                }
            }
        }
    }
    let mut tv = Vec::with_capacity(w * h * 6);
    for j in 0..h {
        for i in 0..w {
            let p = at(i as f64, j as f64);
            let c = field_color(vals[j * w + i]);
            tv.extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32, c[0], c[1], c[2]]);
        }
    }
    let mut ti = Vec::new();
    for j in 0..h - 1 {
        for i in 0..w - 1 {
            let id = |x: usize, y: usize| (y * w + x) as u32;
            let q = [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
            let inside = q.map(|k| !vals[k as usize].is_nan());
            if inside.iter().all(|&x| x) {
                ti.extend_from_slice(&[q[0], q[1], q[2], q[0], q[2], q[3]]);
                continue;
            }
            if !inside.iter().any(|&x| x) {
                continue;
            }
            // A cell across the boundary (marching squares): its inside corners plus, on each edge
            // from an inside to an outside corner, the exact skin crossing (f = 1 there), so the
            // slice ends at the true surface instead of in pixel steps.
            let corner = |k: usize| at((i + (k == 1 || k == 2) as usize) as f64, (j + (k >= 2) as usize) as f64);
            let mut poly: Vec<u32> = Vec::with_capacity(6);
            for k in 0..4 {
                let l = (k + 1) % 4;
                if inside[k] {
                    poly.push(q[k]);
                }
                if inside[k] != inside[l] {
                    let (a, b, fa) = if inside[k] { (corner(k), corner(l), vals[q[k] as usize]) } else { (corner(l), corner(k), vals[q[l] as usize]) };
                    // No skin between the two (the outside corner is in the skeleton tube): stop
                    // half-way at the inside value.
                    let (p, f) = match query.ray_hit(a, b - a, 1.0) {
                        Some(hit) => (hit.point, 1.0),
                        None => ((a + b) * 0.5, fa),
                    };
                    let c = field_color(f);
                    poly.push((tv.len() / 6) as u32);
                    tv.extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32, c[0], c[1], c[2]]);
                }
            }
            for k in 1..poly.len().saturating_sub(1) {
                ti.extend_from_slice(&[poly[0], poly[k], poly[k + 1]]);
            }
        }
    }
    let levels: Vec<f64> = (1..10).map(|k| k as f64 / 10.0).collect();
    let mut iv = Vec::new();
    let mut ii = Vec::new();
    for (_, seg) in slice::isolines(&vals, w, h, &levels) {
        for (x, y) in seg {
            let p = at(x, y);
            iv.extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32, 0.0, 0.0, 0.0]);
        }
        let n = (iv.len() / 6) as u32;
        ii.extend_from_slice(&[n - 2, n - 1]);
    }
    let mut n = [0f32; 3];
    n[axis] = 1.0;
    SliceView { tri_vertices: tv, tri_indices: ti, iso_vertices: iv, iso_indices: ii, plane: [n[0], n[1], n[2], origin[axis] as f32] }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cagelab_field::FieldOptions;
    use cagelab_mesh::TriMesh;
    use cagelab_skeleton::Skeleton;

    /// The slice of a cube [-1, 1]³ ends exactly on the cube's faces, not in pixel steps: every
    /// cut vertex lies on a face, and the band 0.9 ≤ max(|x|, |y|) ≤ 1 is covered in full.
    #[test]
    fn slice_is_cut_at_the_skin() {
        let v = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
        let positions = vec![v(-1., -1., -1.), v(1., -1., -1.), v(1., 1., -1.), v(-1., 1., -1.), v(-1., -1., 1.), v(1., -1., 1.), v(1., 1., 1.), v(-1., 1., 1.)];
        let triangles = vec![[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4], [2, 3, 7], [2, 7, 6], [1, 2, 6], [1, 6, 5], [0, 4, 7], [0, 7, 3]];
        let mesh = TriMesh { positions, triangles };
        let skel = Skeleton { nodes: vec![DVec3::ZERO], edges: vec![], radii: None };
        let opts = FieldOptions { max_unknowns: 40_000, ..Default::default() };
        let field = Field::build(&mesh, &skel, &opts, &mut |_| {}).expect("field");
        let s = slice_view(&field, DVec3::splat(-1.3), DVec3::splat(1.3), 2, 0.5, 160);
        let p = |k: u32| DVec3::new(s.tri_vertices[6 * k as usize] as f64, s.tri_vertices[6 * k as usize + 1] as f64, s.tri_vertices[6 * k as usize + 2] as f64);
        let n_grid = 160 * 160;
        let n = s.tri_vertices.len() / 6;
        assert!(n > n_grid, "boundary cells add cut vertices");
        let mut on_skin = 0;
        for k in n_grid..n {
            let q = p(k as u32);
            let linf = q.x.abs().max(q.y.abs());
            if linf > 0.5 {
                assert!((linf - 1.0).abs() < 1e-6, "cut vertex {q} is not on a face of the cube");
                on_skin += 1;
            }
        }
        assert!(on_skin > 400, "the square's outline is cut ({on_skin} vertices)");
        let mut band = 0.0;
        for t in s.tri_indices.chunks_exact(3) {
            let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
            let m = (a + b + c) / 3.0;
            if m.x.abs().max(m.y.abs()) >= 0.9 {
                band += 0.5 * (b - a).cross(c - a).length();
            }
        }
        // 4 − 1.8² = 0.76; a slice stopping at the last pixel centre inside loses ≈ 8 % of it.
        assert!((band - 0.76).abs() < 0.76 * 0.02, "band area {band}, expected 0.76");
    }

    #[test]
    fn colour_map_is_monotone_in_brightness() {
        let lum = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        let mut prev = -1.0;
        for k in 0..=20 {
            let l = lum(field_color(k as f64 / 20.0));
            assert!(l > prev, "luminance must increase with f");
            prev = l;
        }
    }
}
