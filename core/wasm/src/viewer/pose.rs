//! Posing the viewer's cage: picking handles (the selection is the app's: the front end decides
//! and sets it, the viewer draws it and moves what is selected), drags, nudges, undo / redo.

use super::Viewer;
use cagelab_edit::posing::{drag_rotation, drag_translation};
use glam::DVec3;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Viewer {
    #[wasm_bindgen(js_name = setLocked)]
    pub fn set_locked(&mut self, on: bool) {
        if let Some(c) = self.cage.as_mut() {
            c.pose.locked = on;
        }
    }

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

    /// Mirror another view's pose: set the posed cage positions (#C×3) without an undo step.
    /// Ignored when the vertex count differs.
    #[wasm_bindgen(js_name = mirrorPose)]
    pub fn mirror_pose(&mut self, positions: &[f64]) {
        let Some(c) = self.cage.as_mut() else { return };
        if positions.len() != c.pose.current.len() * 3 {
            return;
        }
        c.pose.current = positions.chunks_exact(3).map(|p| DVec3::new(p[0], p[1], p[2])).collect();
        c.invalidate();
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

    /// Start a drag / wheel / nudge edit (one undo step). False when locked or nothing selected.
    #[wasm_bindgen(js_name = beginEdit)]
    pub fn begin_edit(&mut self) -> bool {
        self.cage.as_mut().is_some_and(|c| c.pose.begin_edit())
    }

    /// Right drag in deform mode: translate the selection. `axis`: -1 free, 0/1/2 = camera x/y/z.
    #[wasm_bindgen(js_name = dragTranslate)]
    pub fn drag_translate(&mut self, dx: f32, dy: f32, h: f32, axis: i32) {
        let Some(c) = self.cage.as_mut() else { return };
        let Some(at) = c.pose.barycentre() else { return };
        let d = drag_translation(&self.camera, h, at, dx, dy, (axis >= 0).then_some(axis as usize));
        c.pose.translate(d);
        self.after_edit();
    }

    /// Left drag in deform mode: rotate the selection about its barycentre.
    #[wasm_bindgen(js_name = dragRotate)]
    pub fn drag_rotate(&mut self, dx: f32, dy: f32, axis: i32) {
        let Some(c) = self.cage.as_mut() else { return };
        let (ax, angle) = drag_rotation(&self.camera, dx, dy, (axis >= 0).then_some(axis as usize));
        c.pose.rotate(ax, angle);
        self.after_edit();
    }

    /// Wheel in deform mode: scale the selection about its centroid by 1.05^steps.
    #[wasm_bindgen(js_name = scaleSelection)]
    pub fn scale_selection(&mut self, steps: f32) {
        let Some(c) = self.cage.as_mut() else { return };
        c.pose.scale(1.05f64.powf(steps as f64));
        self.after_edit();
    }

    /// Exact move of the selection by (dx, dy, dz) in world units (one undo step).
    pub fn nudge(&mut self, dx: f64, dy: f64, dz: f64) -> bool {
        if !self.begin_edit() {
            return false;
        }
        if let Some(c) = self.cage.as_mut() {
            c.pose.translate(DVec3::new(dx, dy, dz));
        }
        self.after_edit();
        true
    }

    pub fn undo(&mut self) -> bool {
        let done = self.cage.as_mut().is_some_and(|c| {
            c.invalidate();
            c.pose.undo()
        });
        if done {
            self.after_edit();
        }
        done
    }

    pub fn redo(&mut self) -> bool {
        let done = self.cage.as_mut().is_some_and(|c| {
            c.invalidate();
            c.pose.redo()
        });
        if done {
            self.after_edit();
        }
        done
    }

    #[wasm_bindgen(js_name = resetPose)]
    pub fn reset_pose(&mut self) {
        if let Some(c) = self.cage.as_mut() {
            c.invalidate();
            c.pose.reset();
        }
        self.after_edit();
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
