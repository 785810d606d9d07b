//! The viewer: camera + renderer on the page's canvas. The front end forwards input to these
//! methods and asks for a frame when something changed; it never computes geometry itself.

use cagelab_render::{gpu::Gpu, style, Camera, Shading, Style};
use glam::Vec3;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
pub struct Viewer {
    gpu: Gpu,
    camera: Camera,
    style: Style,
    bbox: Option<(Vec3, Vec3)>,
    saved: Option<Camera>,
}

/// Create a viewer on `canvas` (drawing buffer w×h device pixels).
#[wasm_bindgen(js_name = createViewer)]
pub async fn create_viewer(canvas: web_sys::HtmlCanvasElement, w: u32, h: u32) -> Result<Viewer, JsError> {
    let gpu = Gpu::new(canvas, w, h).await.map_err(|e| JsError::new(&e))?;
    Ok(Viewer { gpu, camera: Camera::default(), style: Style::default(), bbox: None, saved: None })
}

#[wasm_bindgen]
impl Viewer {
    /// "WebGPU" or "WebGL2".
    pub fn backend(&self) -> String {
        self.gpu.backend().to_string()
    }

    pub fn resize(&mut self, w: u32, h: u32) {
        self.gpu.resize(w, h);
    }

    /// Show a mesh: `vertices` #V×6 (position, normal), `triangles` #F×3, `edges` #E×2,
    /// `bbox` [minx, miny, minz, maxx, maxy, maxz]. `frame`: re-centre the camera on it.
    #[wasm_bindgen(js_name = setMesh)]
    pub fn set_mesh(&mut self, vertices: &[f32], triangles: &[u32], edges: &[u32], bbox: &[f32], frame: bool) {
        self.gpu.set_mesh(vertices, triangles, edges);
        if bbox.len() == 6 {
            let b = (Vec3::new(bbox[0], bbox[1], bbox[2]), Vec3::new(bbox[3], bbox[4], bbox[5]));
            self.bbox = Some(b);
            if frame {
                self.camera.reset_view(b.0, b.1);
            }
        }
    }

    #[wasm_bindgen(js_name = clearMesh)]
    pub fn clear_mesh(&mut self) {
        self.gpu.clear_mesh();
        self.bbox = None;
    }

    /// Draw one frame.
    pub fn render(&mut self) -> Result<(), JsError> {
        self.gpu.render(&self.camera, &self.style).map_err(|e| JsError::new(&e))
    }

    // ---- style ----
    #[wasm_bindgen(js_name = setShading)]
    pub fn set_shading(&mut self, name: &str) -> Result<(), JsError> {
        self.style.shading = Shading::from_name(name).ok_or_else(|| JsError::new("unknown shading"))?;
        Ok(())
    }
    #[wasm_bindgen(js_name = setWireframe)]
    pub fn set_wireframe(&mut self, on: bool) {
        self.style.wireframe = on;
    }
    #[wasm_bindgen(js_name = setShowMesh)]
    pub fn set_show_mesh(&mut self, on: bool) {
        self.style.show_mesh = on;
    }
    #[wasm_bindgen(js_name = setOpacity)]
    pub fn set_opacity(&mut self, a: f32) {
        self.style.opacity = a.clamp(0.05, 1.0);
    }
    /// `#rrggbb`.
    #[wasm_bindgen(js_name = setColor)]
    pub fn set_color(&mut self, hex: &str) -> Result<(), JsError> {
        self.style.color = style::parse_hex_color(hex).ok_or_else(|| JsError::new("colour must be #rrggbb"))?;
        Ok(())
    }

    // ---- camera ----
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
            self.camera.frame(lo, hi);
        }
    }
    /// Front view, framed.
    #[wasm_bindgen(js_name = resetView)]
    pub fn reset_view(&mut self) {
        if let Some((lo, hi)) = self.bbox {
            self.camera.reset_view(lo, hi);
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
}
