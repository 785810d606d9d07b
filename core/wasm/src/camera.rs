//! The camera as a plain JS value (the app state's `camera`), and the pure moves over it
//! ([`cagelab_render::camera_move`]): the front end keeps the camera, asks here for the next one
//! and gives it to the viewers to draw with. Types come to TypeScript from these structs (tsify).

use cagelab_render::camera_move::{moved, CameraMove};
use cagelab_render::Camera;
use glam::Vec3;
use serde::{Deserialize, Serialize};
use tsify_next::Tsify;
use wasm_bindgen::prelude::*;

/// Turntable camera: angles in radians.
#[derive(Tsify, Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
#[tsify(into_wasm_abi, from_wasm_abi)]
#[serde(rename_all = "camelCase")]
pub struct CameraValue {
    /// [x, y, z] of the point orbited about.
    pub target: [f32; 3],
    pub distance: f32,
    pub yaw: f32,
    pub pitch: f32,
    pub fov_y: f32,
    /// Radius of the framed scene (near / far planes).
    pub scene_radius: f32,
}

/// One camera input; pixels are CSS px of the view it came from; boxes are [x, y, z] corners.
#[derive(Tsify, Serialize, Deserialize, Clone, Copy, Debug)]
#[tsify(from_wasm_abi)]
#[serde(tag = "kind", rename_all = "camelCase", rename_all_fields = "camelCase")]
pub enum CameraInput {
    Orbit { dx: f32, dy: f32 },
    Pan { dx: f32, dy: f32 },
    Zoom { steps: f32, x: f32, y: f32 },
    Frame { lo: [f32; 3], hi: [f32; 3] },
    FrontView { lo: [f32; 3], hi: [f32; 3] },
    KeepInView { lo: [f32; 3], hi: [f32; 3] },
    FramePart { lo: [f32; 3], hi: [f32; 3], scene_lo: [f32; 3], scene_hi: [f32; 3] },
}

impl From<CameraValue> for Camera {
    fn from(c: CameraValue) -> Camera {
        let ok = |x: f32, d: f32| if x.is_finite() { x } else { d };
        let t = c.target.map(|x| ok(x, 0.0));
        Camera {
            target: Vec3::from_array(t),
            distance: ok(c.distance, 3.0).max(1e-9),
            yaw: ok(c.yaw, 0.0),
            pitch: ok(c.pitch, 0.0).clamp(-1.55, 1.55),
            fov_y: ok(c.fov_y, 40f32.to_radians()).clamp(1f32.to_radians(), 179f32.to_radians()),
            scene_radius: ok(c.scene_radius, 1.0).max(1e-9),
        }
    }
}

impl From<&Camera> for CameraValue {
    fn from(c: &Camera) -> CameraValue {
        CameraValue {
            target: c.target.to_array(),
            distance: c.distance,
            yaw: c.yaw,
            pitch: c.pitch,
            fov_y: c.fov_y,
            scene_radius: c.scene_radius,
        }
    }
}

impl From<CameraInput> for CameraMove {
    fn from(m: CameraInput) -> CameraMove {
        let v = Vec3::from_array;
        match m {
            CameraInput::Orbit { dx, dy } => CameraMove::Orbit { dx, dy },
            CameraInput::Pan { dx, dy } => CameraMove::Pan { dx, dy },
            CameraInput::Zoom { steps, x, y } => CameraMove::Zoom { steps, x, y },
            CameraInput::Frame { lo, hi } => CameraMove::Frame { lo: v(lo), hi: v(hi) },
            CameraInput::FrontView { lo, hi } => CameraMove::FrontView { lo: v(lo), hi: v(hi) },
            CameraInput::KeepInView { lo, hi } => CameraMove::KeepInView { lo: v(lo), hi: v(hi) },
            CameraInput::FramePart { lo, hi, scene_lo, scene_hi } => {
                CameraMove::FramePart { lo: v(lo), hi: v(hi), scene_lo: v(scene_lo), scene_hi: v(scene_hi) }
            }
        }
    }
}

/// The camera a new view starts with.
#[wasm_bindgen(js_name = defaultCamera)]
pub fn default_camera() -> CameraValue {
    (&Camera::default()).into()
}

/// The camera after `input` in a view `w`×`h` CSS px.
#[wasm_bindgen(js_name = cameraMove)]
pub fn camera_move(camera: CameraValue, input: CameraInput, w: f32, h: f32) -> CameraValue {
    (&moved(&camera.into(), &input.into(), w, h)).into()
}

/// `cagelab-camera 1 tx ty tz distance yaw° pitch° fov° radius` (copy / paste, projects, share links).
#[wasm_bindgen(js_name = cameraText)]
pub fn camera_text(camera: CameraValue) -> String {
    Camera::from(camera).to_text()
}

/// Parse [`camera_text`] output; a clear message when it is not a camera.
#[wasm_bindgen(js_name = cameraFromText)]
pub fn camera_from_text(text: &str) -> Result<CameraValue, JsError> {
    Camera::from_text(text).map(|c| (&c).into()).map_err(|e| JsError::new(&e))
}
