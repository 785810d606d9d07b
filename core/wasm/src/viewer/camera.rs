//! The camera the viewer draws and picks with: the app state's, given by the front end
//! (`setCamera` after every change; the moves are pure functions in `crate::camera`), never read
//! back. Also projecting points to the screen with it.

use super::Viewer;
use crate::camera::CameraValue;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Viewer {
    /// Draw and pick with `camera` from now on.
    #[wasm_bindgen(js_name = setCamera)]
    pub fn set_camera(&mut self, camera: CameraValue) {
        self.camera = camera.into();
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
