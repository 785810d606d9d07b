//! Viewer bindings of the validity highlight ([`cagelab_edit::validity_view`]): the Cage panel
//! hands over the offenders of the current cage's report; the viewer draws them (red faces on the
//! cage as posed, dots on the character's rest vertices) and gives the box around one to frame. A new cage or
//! character clears them until the panel gives the new report's.

use super::Viewer;
use cagelab_edit::validity_view::{dots, face_outlines, face_triangles, focus_box, Offenders};
use glam::DVec3;
use wasm_bindgen::prelude::*;

/// Framing an offender shows at least this fraction of the character's diagonal around it.
const FOCUS_FRAC: f64 = 0.08;

#[wasm_bindgen]
impl Viewer {
    /// Highlight a report's offenders: cage `polygons` (self-intersecting or touching the mesh),
    /// mesh vertices `outside` the cage and `too_close` to it (indices; out-of-range ones dropped).
    #[wasm_bindgen(js_name = setOffenders)]
    pub fn set_offenders(&mut self, polygons: &[u32], outside: &[u32], too_close: &[u32]) {
        let np = self.cage.as_ref().map_or(0, |c| c.cage.polygons.len());
        let o = Offenders { polygons: polygons.to_vec(), outside: outside.to_vec(), too_close: too_close.to_vec() };
        self.offenders = o.checked(np, self.rest_vertices.len() / 6);
        self.update_offender_layers();
    }

    #[wasm_bindgen(js_name = clearOffenders)]
    pub fn clear_offenders(&mut self) {
        self.offenders = Offenders::default();
        self.update_offender_layers();
    }

    /// Show or hide the highlight (the offenders are kept).
    #[wasm_bindgen(js_name = setShowOffenders)]
    pub fn set_show_offenders(&mut self, on: bool) {
        self.show_offenders = on;
        self.update_offender_layers();
    }

    /// What the renderer was given: [red cage faces, dots] (0, 0 when the highlight or the cage is hidden).
    #[wasm_bindgen(js_name = offenderCounts)]
    pub fn offender_counts(&self) -> Vec<u32> {
        if !self.show_offenders || !self.show_cage {
            return vec![0, 0];
        }
        let faces = if self.cage.is_some() { self.offenders.polygons.len() } else { 0 };
        vec![faces as u32, self.offenders.dot_count() as u32]
    }

    /// The box to frame cage polygon `i` as posed and its surroundings: [lo xyz, hi xyz], empty
    /// when there is no such polygon. The app frames it (its camera: a `framePart` move).
    #[wasm_bindgen(js_name = cagePolygonFocus)]
    pub fn cage_polygon_focus(&self, i: usize) -> Vec<f32> {
        let Some(c) = self.cage.as_ref() else { return Vec::new() };
        let Some(poly) = c.cage.polygons.get(i) else { return Vec::new() };
        self.focus_of(poly.iter().map(|&k| c.pose.current[k as usize]).collect())
    }

    /// The box to frame vertex `i` of the character (rest position), like `cagePolygonFocus`.
    #[wasm_bindgen(js_name = meshVertexFocus)]
    pub fn mesh_vertex_focus(&self, i: usize) -> Vec<f32> {
        let Some(v) = self.rest_vertices.get(6 * i..6 * i + 3) else { return Vec::new() };
        self.focus_of(vec![DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64)])
    }
}

impl Viewer {
    fn focus_of(&self, pts: Vec<DVec3>) -> Vec<f32> {
        let (slo, shi) = self.bbox.unwrap_or((glam::Vec3::splat(-1.0), glam::Vec3::splat(1.0)));
        let diag = (shi - slo).length() as f64;
        match focus_box(pts, FOCUS_FRAC * diag) {
            Some((lo, hi)) => [lo.to_array(), hi.to_array()].concat().into_iter().map(|x| x as f32).collect(),
            None => Vec::new(),
        }
    }

    /// Re-make the highlight (after the offenders, the character or a switch changed): the dots at
    /// the rest vertices, then both layers as posed.
    pub(super) fn update_offender_layers(&mut self) {
        // Hidden with the cage too: they are the cage's problems.
        self.offender_dots = if self.show_offenders && self.show_cage && !self.offenders.is_empty() {
            let pts: Vec<DVec3> =
                self.rest_vertices.chunks_exact(6).map(|v| DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64)).collect();
            let diag = self.bbox.map_or(1.0, |(lo, hi)| (hi - lo).length());
            dots(&pts, &self.offenders, diag * 0.003)
        } else {
            Vec::new()
        };
        self.update_offender_pose();
    }

    /// The red faces on the cage as posed and the dots on the character as posed (the same
    /// coordinates as the skin, like the skeleton; at rest when unbound). After every pose change.
    pub(super) fn update_offender_pose(&mut self) {
        let o = &self.offenders.polygons;
        let faces = match (&self.cage, self.show_offenders && self.show_cage && !o.is_empty()) {
            (Some(c), true) => Some((
                face_triangles(&c.pose.current, &c.cage.polygons, o),
                face_outlines(&c.pose.current, &c.cage.polygons, o),
            )),
            _ => None,
        };
        let ((tv, ti), (lv, li)) = faces.unwrap_or_default();
        self.gpu.set_triangles("offender-faces", &tv, &ti);
        self.gpu.set_lines("xray-offender-edges", &lv, &li);
        let mut inst = self.offender_dots.clone();
        let posed = self.cage.as_ref().and_then(|c| Some((c, c.bound.as_ref()?.0))).filter(|(c, _)| c.pose.current != c.cage.positions);
        if let (Some((c, kind)), false) = (posed, inst.is_empty()) {
            // An open cage has no coordinates: the dots stay at rest, like the character.
            let _ = self.offender_binding.pose_buffers(kind, &c.cage, &c.pose.current, &mut [(&mut inst, 8)]);
        }
        self.gpu.set_spheres("xray-offender-dots", &inst);
    }
}
