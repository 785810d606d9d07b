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
    let g = field.grid();
    for j in 0..h {
        for i in 0..w {
            let p = origin + u * ((i as f64 + 0.5) / w as f64) + v * ((j as f64 + 0.5) / h as f64);
            let q = (p - g.lo) / g.h;
            let c = [q.x.round(), q.y.round(), q.z.round()];
            let ok = (0..3).all(|a| c[a] >= 0.0 && c[a] < g.n[a] as f64)
                && field.node_flags([c[0] as usize, c[1] as usize, c[2] as usize]) == (true, false);
            out.push(if ok { field.value(p).clamp(0.0, 1.0) } else { f64::NAN });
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
