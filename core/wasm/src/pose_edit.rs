//! Pose edits as a pure function over plain values: (camera, pose, selection, input) → the next
//! pose ([`cagelab_edit::posing::edited`]). The app keeps the pose and its undo history
//! (web/src/app/pose.ts) and gives each new pose to the viewers to draw.

use crate::camera::CameraValue;
use cagelab_edit::posing::{barycentre, drag_rotation, drag_translation, edited, PoseEdit};
use cagelab_render::Camera;
use glam::DVec3;
use serde::Deserialize;
use tsify_next::Tsify;
use wasm_bindgen::prelude::*;

/// One deform input. Pixels are CSS px; `axis`: -1 free, 0 / 1 / 2 = the camera's x / y / z.
#[derive(Tsify, Deserialize, Clone, Copy, Debug)]
#[tsify(from_wasm_abi)]
#[serde(tag = "kind", rename_all = "camelCase")]
pub enum PoseInput {
    /// Right drag by (dx, dy) in a view `h` px tall: the selection follows the cursor at its depth.
    Translate { dx: f32, dy: f32, h: f32, axis: i32 },
    /// Left drag by (dx, dy): rotate the selection about its barycentre.
    Rotate { dx: f32, dy: f32, axis: i32 },
    /// Wheel: scale the selection about its barycentre by 1.05^steps.
    Scale { steps: f32 },
    /// Move the selection by exactly `d` (world units).
    Nudge { d: [f64; 3] },
}

/// The pose (#C×3) after `input` moves the handles flagged in `selected` (#C), seen with
/// `camera`. Unchanged when nothing is selected or the sizes disagree.
#[wasm_bindgen(js_name = poseEdit)]
pub fn pose_edit(camera: CameraValue, pose: &[f64], selected: &[u8], input: PoseInput) -> Vec<f64> {
    if pose.len() != selected.len() * 3 {
        return pose.to_vec();
    }
    let p: Vec<DVec3> = pose.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])).collect();
    let sel: Vec<bool> = selected.iter().map(|s| *s != 0).collect();
    let Some(at) = barycentre(&p, &sel) else { return pose.to_vec() };
    let cam = Camera::from(camera);
    let axis = |a: i32| (0..3).contains(&a).then_some(a as usize);
    let edit = match input {
        PoseInput::Translate { dx, dy, h, axis: a } => PoseEdit::Translate(drag_translation(&cam, h, at, dx, dy, axis(a))),
        PoseInput::Rotate { dx, dy, axis: a } => {
            let (axis, angle) = drag_rotation(&cam, dx, dy, axis(a));
            PoseEdit::Rotate { axis, angle }
        }
        PoseInput::Scale { steps } => PoseEdit::Scale(1.05f64.powf(steps as f64)),
        PoseInput::Nudge { d } => PoseEdit::Translate(DVec3::from_array(d)),
    };
    edited(&p, &sel, edit).iter().flat_map(|q| q.to_array()).collect()
}
