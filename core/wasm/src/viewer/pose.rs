//! The viewer's cage as posed: picking handles, and drawing the pose and selection the app gives
//! it (both are app state: web/src/app/pose.ts edits the pose with `poseEdit` and keeps its undo
//! history; the viewer is never asked for them).

use super::Viewer;
use glam::DVec3;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Viewer {
    /// The handle under (x, y) CSS px in a w×h view (the nearest in front), or -1. The front end
    /// changes its selection and gives it back with `setSelection`.
    #[wasm_bindgen(js_name = pickHandle)]
    pub fn pick_handle(&self, x: f32, y: f32, w: f32, h: f32) -> i32 {
        let Some(c) = self.cage.as_ref() else { return -1 };
        c.pose.pick(&self.camera, w, h, x, y, 10.0).map_or(-1, |i| i as i32)
    }

    /// Rubber band: the handles inside the rectangle `band` = [x0, y0, x1, y1] (CSS px in a w×h
    /// view), in index order; hidden ones (behind the character) only when `include_hidden`.
    #[wasm_bindgen(js_name = handlesInRect)]
    pub fn handles_in_rect(&self, band: &[f32], w: f32, h: f32, include_hidden: bool) -> Vec<u32> {
        let (Some(c), &[x0, y0, x1, y1]) = (self.cage.as_ref(), band) else { return Vec::new() };
        let occluder = (!include_hidden && !self.triangles.is_empty()).then(|| self.current_character_query());
        let eye = self.camera.eye().as_dvec3();
        let inside = c.pose.in_rect(&self.camera, w, h, [x0, y0, x1, y1], |i| match &occluder {
            None => true,
            // Visible when nothing of the character lies between the eye and the handle.
            Some(q) => q.ray_hit(eye, c.pose.current[i] - eye, 0.999).is_none(),
        });
        inside.into_iter().map(|i| i as u32).collect()
    }

    /// Screen position [x, y] (CSS px in a w×h view) of handle `i`, or empty when off-screen.
    #[wasm_bindgen(js_name = handleScreen)]
    pub fn handle_screen(&self, i: usize, w: f32, h: f32) -> Vec<f32> {
        let Some(p) = self.cage.as_ref().and_then(|c| c.pose.current.get(i)) else { return Vec::new() };
        match self.camera.project(p.as_vec3(), w, h) {
            Some((x, y, _)) => vec![x, y],
            None => Vec::new(),
        }
    }

    /// Draw the cage posed at `positions` (#C×3, the app's pose) and deform the character with
    /// it. `exact`: a jump (undo, redo, reset, a key shown), so the character is recomputed in
    /// full, bit for bit as for that pose before; otherwise (a drag step) only the columns of
    /// the handles that moved are updated. Ignored when the vertex count differs.
    #[wasm_bindgen(js_name = setPose)]
    pub fn set_pose(&mut self, positions: &[f64], exact: bool) {
        let Some(c) = self.cage.as_mut() else { return };
        if positions.len() != c.pose.current.len() * 3 {
            return;
        }
        let p: Vec<DVec3> = positions.chunks_exact(3).map(|p| DVec3::new(p[0], p[1], p[2])).collect();
        if !exact && p == c.pose.current {
            return;
        }
        c.pose.current = p;
        if exact {
            c.invalidate();
        }
        self.after_edit();
    }

    /// Draw and pose with these selection flags (#C, the app's selection); ignored when the count
    /// differs.
    #[wasm_bindgen(js_name = setSelection)]
    pub fn set_selection(&mut self, flags: &[u8]) {
        if let Some(c) = self.cage.as_mut() {
            if flags.len() == c.pose.selected.len() {
                c.pose.selected = flags.iter().map(|f| *f != 0).collect();
            }
        }
        self.update_cage_overlay();
    }
}

impl Viewer {
    /// After any pose change: redraw the cage and re-deform the character.
    pub(super) fn after_edit(&mut self) {
        self.update_cage_overlay();
        self.redeform();
        self.skel_follow_pose();
    }
}
