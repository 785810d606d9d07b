//! The viewer's camera: turntable orbit, pan, zoom toward the cursor, framing, the camera as
//! text (persisted and shared), a saved view, and projecting points to the screen.

use super::Viewer;
use cagelab_render::Camera;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Viewer {
    /// Left drag: orbit by (dx, dy) CSS pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.camera.orbit(dx, dy);
    }

    /// Right drag: pan by (dx, dy) CSS pixels in a viewport `height` CSS pixels tall.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        self.camera.pan(dx, dy, height);
    }

    /// Wheel: `steps` notches (positive = in) toward the cursor at (x, y) CSS px in a w×h view.
    #[wasm_bindgen(js_name = zoomAt)]
    pub fn zoom_at(&mut self, steps: f32, x: f32, y: f32, w: f32, h: f32) {
        let ndc_x = 2.0 * x / w.max(1.0) - 1.0;
        let ndc_y = 1.0 - 2.0 * y / h.max(1.0);
        self.camera.zoom_at(steps, ndc_x, ndc_y, w / h.max(1.0));
    }

    /// Frame the current mesh (keeps the viewing direction).
    pub fn frame(&mut self) {
        if let Some((lo, hi)) = self.bbox {
            self.camera.frame(lo, hi, self.aspect());
        }
    }

    /// Move back (same target and angles) until the character fits this view: a camera made
    /// on a wider screen (share link) opened on a narrow one.
    #[wasm_bindgen(js_name = keepInView)]
    pub fn keep_in_view(&mut self) {
        if let Some((lo, hi)) = self.bbox {
            let a = self.aspect();
            self.camera.keep_in_view(lo, hi, a);
        }
    }

    /// Front view, framed.
    #[wasm_bindgen(js_name = resetView)]
    pub fn reset_view(&mut self) {
        if let Some((lo, hi)) = self.bbox {
            self.camera.reset_view(lo, hi, self.aspect());
        }
    }

    #[wasm_bindgen(js_name = cameraText)]
    pub fn camera_text(&self) -> String {
        self.camera.to_text()
    }

    /// Set the camera from [`Viewer::camera_text`] output; errors leave the camera unchanged.
    #[wasm_bindgen(js_name = setCameraText)]
    pub fn set_camera_text(&mut self, text: &str) -> Result<(), JsError> {
        self.camera = Camera::from_text(text).map_err(|e| JsError::new(&e))?;
        Ok(())
    }

    #[wasm_bindgen(js_name = saveCamera)]
    pub fn save_camera(&mut self) {
        self.saved = Some(self.camera.clone());
    }

    /// Restore the saved camera; false when none was saved.
    #[wasm_bindgen(js_name = restoreCamera)]
    pub fn restore_camera(&mut self) -> bool {
        match &self.saved {
            Some(c) => {
                self.camera = c.clone();
                true
            }
            None => false,
        }
    }

    /// Screen position [x, y] (CSS px in a w×h view) of the point (x, y, z), or empty when it is
    /// behind the camera.
    #[wasm_bindgen(js_name = projectPoint)]
    pub fn project_point(&self, x: f64, y: f64, z: f64, w: f32, h: f32) -> Vec<f32> {
        match self.camera.project(glam::Vec3::new(x as f32, y as f32, z as f32), w, h) {
            Some((sx, sy, _)) => vec![sx, sy],
            None => Vec::new(),
        }
    }
}
