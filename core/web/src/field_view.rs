//! The Field view (thesis §4.1.1): an axis-aligned slice through the character coloured by the
//! guiding field f, with isolines, as draw buffers. Pure Rust, tested natively.

use cagelab_field::{slice, Field};
use glam::DVec3;

/// Draw buffers of one slice.
/// * `tri_vertices` #N×6 (x y z r g b linear), `tri_indices` #T×3 — cells inside the skin;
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
    let vals = slice::plane(field, origin, u, v, w, h);
    let at = |x: f64, y: f64| origin + u * ((x + 0.5) / w as f64) + v * ((y + 0.5) / h as f64);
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
            if q.iter().all(|&k| !vals[k as usize].is_nan()) {
                ti.extend_from_slice(&[q[0], q[1], q[2], q[0], q[2], q[3]]);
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
