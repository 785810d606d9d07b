//! The guiding field in the viewer: a slice (coloured triangles and iso-lines) that cuts the
//! character away on one side, integral lines, and hit tests on the slice plane.

use super::Viewer;
use glam::{DVec3, Vec3};
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Viewer {
    /// Show a field slice (see `field_view::SliceView`) and cut the character away on the
    /// plane's positive side so the slice is visible.
    #[wasm_bindgen(js_name = setSlice)]
    pub fn set_slice(&mut self, tri_v: &[f32], tri_i: &[u32], iso_v: &[f32], iso_i: &[u32], plane: &[f32]) -> Result<(), JsError> {
        if plane.len() != 4 || !tri_v.len().is_multiple_of(6) || !iso_v.len().is_multiple_of(6) {
            return Err(JsError::new("slice arrays do not match"));
        }
        self.gpu.set_triangles("slice", tri_v, tri_i);
        self.gpu.set_lines("slice-iso", iso_v, iso_i);
        self.style.clip = Some([plane[0], plane[1], plane[2], plane[3]]);
        let axis = (0..3).max_by(|&a, &b| plane[a].abs().total_cmp(&plane[b].abs())).unwrap_or(2);
        self.slice_tris = Some((tri_v.to_vec(), tri_i.to_vec(), axis));
        Ok(())
    }

    #[wasm_bindgen(js_name = clearSlice)]
    pub fn clear_slice(&mut self) {
        self.gpu.set_triangles("slice", &[], &[]);
        self.gpu.set_lines("slice-iso", &[], &[]);
        self.gpu.set_lines("xray-trace", &[], &[]);
        self.gpu.set_spheres("xray-trace-beads", &[]);
        self.style.clip = None;
        self.slice_tris = None;
    }

    /// Show an integral line (`path` #P×3) through the skin.
    #[wasm_bindgen(js_name = setTrace)]
    pub fn set_trace(&mut self, path: &[f64]) {
        let n = path.len() / 3;
        let v: Vec<f32> = path.chunks_exact(3).flat_map(|p| [p[0] as f32, p[1] as f32, p[2] as f32, 1.0, 0.1, 0.1]).collect();
        let idx: Vec<u32> = (1..n as u32).flat_map(|i| [i - 1, i]).collect();
        self.gpu.set_lines("xray-trace", &v, &idx);
        // A 1 px line a few pixels long is easy to miss: beads along it, seed and end marked.
        let pts: Vec<DVec3> = path.chunks_exact(3).map(|p| DVec3::new(p[0], p[1], p[2])).collect();
        let diag = self.bbox.map_or(1.0, |(lo, hi)| (hi - lo).length()) as f64;
        self.gpu.set_spheres("xray-trace-beads", &cagelab_edit::field_view::trace_beads(&pts, diag * 0.003, 400));
    }

    /// Show section polygons through the skin (the Cage generation preview): `points` #S·n×3,
    /// section by section; `is_bending` #S (1: at a bending node, drawn magenta; else cyan).
    #[wasm_bindgen(js_name = setSectionPreview)]
    pub fn set_section_preview(&mut self, points: &[f64], sides: usize, is_bending: &[u32]) -> Result<(), JsError> {
        let s = is_bending.len();
        if sides < 3 || points.len() != s * sides * 3 {
            return Err(JsError::new("section arrays do not match"));
        }
        let mut v = Vec::with_capacity(points.len() * 2);
        for (k, p) in points.chunks_exact(3).enumerate() {
            let c = if is_bending[k / sides] == 1 { [0.95f32, 0.2, 0.85] } else { [0.1, 0.85, 0.95] };
            v.extend_from_slice(&[p[0] as f32, p[1] as f32, p[2] as f32, c[0], c[1], c[2]]);
        }
        let n = sides as u32;
        let idx: Vec<u32> = (0..s as u32).flat_map(|j| (0..n).flat_map(move |k| [j * n + k, j * n + (k + 1) % n])).collect();
        self.gpu.set_lines("xray-sections", &v, &idx);
        let diag = self.bbox.map_or(1.0, |(lo, hi)| (hi - lo).length());
        let inst: Vec<f32> = v.chunks_exact(6).flat_map(|q| [q[0], q[1], q[2], diag * 0.002, q[3], q[4], q[5], 0.0]).collect();
        self.gpu.set_spheres("xray-sections-vertices", &inst);
        self.preview_sections = s;
        Ok(())
    }

    #[wasm_bindgen(js_name = clearSectionPreview)]
    pub fn clear_section_preview(&mut self) {
        self.gpu.set_lines("xray-sections", &[], &[]);
        self.gpu.set_spheres("xray-sections-vertices", &[]);
        self.preview_sections = 0;
    }

    /// Number of section polygons drawn by `setSectionPreview`.
    #[wasm_bindgen(js_name = sectionPreviewCount)]
    pub fn section_preview_count(&self) -> usize {
        self.preview_sections
    }

    /// Like `slicePoint`, but only where the slice is drawn (inside the skin): empty elsewhere.
    #[wasm_bindgen(js_name = sliceHit)]
    pub fn slice_hit(&self, x: f32, y: f32, w: f32, h: f32) -> Vec<f64> {
        let p = self.slice_point(x, y, w, h);
        match (&self.slice_tris, p.as_slice()) {
            (Some((tv, ti, axis)), [a, b, c]) if cagelab_edit::field_view::slice_contains(tv, ti, *axis, DVec3::new(*a, *b, *c)) => p,
            _ => Vec::new(),
        }
    }

    /// Where the view ray through (x, y) CSS px of a w×h view meets the slice plane
    /// ([x, y, z], or empty when there is no slice or the ray is parallel to it).
    #[wasm_bindgen(js_name = slicePoint)]
    pub fn slice_point(&self, x: f32, y: f32, w: f32, h: f32) -> Vec<f64> {
        let Some([nx, ny, nz, d]) = self.style.clip else { return Vec::new() };
        let n = Vec3::new(nx, ny, nz);
        let (o, dir) = self.camera.ray(x, y, w, h);
        let den = n.dot(dir);
        if den.abs() < 1e-9 {
            return Vec::new();
        }
        let t = (d - n.dot(o)) / den;
        if t <= 0.0 {
            return Vec::new();
        }
        let p = o + dir * t;
        vec![p.x as f64, p.y as f64, p.z as f64]
    }
}
