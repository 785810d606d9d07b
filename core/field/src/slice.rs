//! Sampling f on a planar slice, for the app's "Field" view (colour by f, isolines).

use crate::field::Field;
use glam::DVec3;

/// f on a W×H raster of the parallelogram `origin + s·u + t·v`, s, t ∈ [0, 1], at pixel
/// centres. Returns #W·H values, row-major (row j = t index), NaN outside M or in the tube.
///
/// Inside/outside per pixel uses the grid's node classification (a pixel is kept when its cell
/// has a solved value and the nearest node is inside M and outside the tube), so the cost is
/// O(W·H) with no mesh queries.
pub fn plane(field: &Field, origin: DVec3, u: DVec3, v: DVec3, w: usize, h: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(w * h);
    for j in 0..h {
        for i in 0..w {
            let p = origin + u * ((i as f64 + 0.5) / w as f64) + v * ((j as f64 + 0.5) / h as f64);
            out.push(if field.in_domain(p) { field.value(p).clamp(0.0, 1.0) } else { f64::NAN });
        }
    }
    out
}

/// The plane through `center` with normal `normal` clipped to the mesh bbox, as (origin, u, v)
/// for [`plane`]: a square of side = bbox diagonal, u and v orthonormal directions scaled.
pub fn plane_frame(field: &Field, center: DVec3, normal: DVec3) -> (DVec3, DVec3, DVec3) {
    let n = normal.normalize_or(DVec3::Z);
    let a = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let u = n.cross(a).normalize();
    let v = n.cross(u);
    let d = field.bbox_diagonal();
    (center - (u + v) * (0.5 * d), u * d, v * d)
}

/// Isolines of a W×H raster (from [`plane`]) by marching squares: segments (#S) in pixel-centre
/// coordinates (x = column, y = row) for each level; NaN pixels break the lines.
pub fn isolines(values: &[f64], w: usize, h: usize, levels: &[f64]) -> Vec<(f64, [(f64, f64); 2])> {
    let mut out = Vec::new();
    if values.len() < w * h || w < 2 || h < 2 {
        return out;
    }
    let at = |i: usize, j: usize| values[j * w + i];
    for &lv in levels {
        for j in 0..h - 1 {
            for i in 0..w - 1 {
                // Corners counter-clockwise: (i,j) (i+1,j) (i+1,j+1) (i,j+1).
                let c = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
                let v = c.map(|(x, y)| at(x, y));
                if v.iter().any(|x| x.is_nan()) {
                    continue;
                }
                let mut pts = Vec::with_capacity(4);
                for k in 0..4 {
                    let (a, b) = (k, (k + 1) % 4);
                    if (v[a] < lv) != (v[b] < lv) {
                        let t = (lv - v[a]) / (v[b] - v[a]);
                        let (xa, ya) = (c[a].0 as f64, c[a].1 as f64);
                        let (xb, yb) = (c[b].0 as f64, c[b].1 as f64);
                        pts.push((xa + (xb - xa) * t, ya + (yb - ya) * t));
                    }
                }
                if pts.len() == 2 {
                    out.push((lv, [pts[0], pts[1]]));
                } else if pts.len() == 4 {
                    out.push((lv, [pts[0], pts[1]]));
                    out.push((lv, [pts[2], pts[3]]));
                }
            }
        }
    }
    out
}
