//! Worker-side animator API (issue 4): CageLab animation text, pose sampling for playback, and the
//! exports (`cagelab_anim::export`). Glue only: each function converts types and calls the core.

use crate::cage_arg::ExportInputJs;
use crate::results::{FrameFile, ParsedAnim};
use crate::worker::js_progress;
use cagelab_anim::animation::unflatten;
use cagelab_anim::export::{export_frame_files, export_glb_bytes};
use cagelab_anim::Interpolation;
use cagelab_anim::{anim_text, interp, Animation};
use js_sys::{Float64Array, Uint8Array};
use wasm_bindgen::prelude::*;

fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// CageLab animation text from K times and K×C×3 offsets from the rest cage.
#[wasm_bindgen(js_name = animText)]
pub fn anim_text(times: &[f64], offsets: &[f64], cage_vertices: usize) -> Result<String, JsError> {
    let o = unflatten(offsets, times.len(), cage_vertices).map_err(err)?;
    let a = Animation::new(times.to_vec(), o).map_err(err)?;
    Ok(anim_text::write(&a))
}

/// Read a CageLab animation for a cage with `cage_vertices` vertices, sorted by time; throws a
/// line-numbered message.
#[wasm_bindgen(js_name = parseAnim)]
pub fn parse_anim(text: &str, cage_vertices: usize) -> Result<ParsedAnim, JsError> {
    let (a, notes) = anim_text::read_with_notes(text, cage_vertices).map_err(err)?;
    let flat: Vec<f64> = a.offsets.iter().flatten().flat_map(|d| d.to_array()).collect();
    Ok(ParsedAnim { times: Float64Array::from(&a.times[..]), offsets: Float64Array::from(&flat[..]), notes })
}

/// The cage (C×3) at time t from K absolute poses (K×C×3). `interp`: linear | smooth.
#[wasm_bindgen(js_name = animSample)]
pub fn anim_sample(times: &[f64], poses: &[f64], cage_vertices: usize, t: f64, interp: &str) -> Result<Vec<f64>, JsError> {
    let i = Interpolation::parse(interp)
        .ok_or_else(|| JsError::new(&format!("Unknown interpolation `{interp}` (use linear or smooth).")))?;
    interp::sample_flat(times, poses, cage_vertices, t, i).map_err(err)
}

/// The animation as .glb bytes (`cagelab_anim::export`); `interp`: linear | smooth; `with_cage`
/// adds the cage as a second animated mesh.
#[wasm_bindgen(js_name = exportGlb)]
pub fn export_glb(input: &ExportInputJs, interp: &str, with_cage: bool, progress: &js_sys::Function) -> Result<Vec<u8>, JsError> {
    let mut cb = js_progress(progress);
    input.with(|i| export_glb_bytes(i, interp, with_cage, &mut cb))?.map_err(|e| JsError::new(&e))
}

/// One file per keyframe, character files then cage files.
/// `format`: obj | ply; names `<prefix><time>.<ext>` and `<prefix>cage_<time>.<ext>`.
#[wasm_bindgen(js_name = exportFrames)]
pub fn export_frames(input: &ExportInputJs, format: &str, prefix: &str, progress: &js_sys::Function) -> Result<Vec<FrameFile>, JsError> {
    let mut cb = js_progress(progress);
    let files = input.with(|i| export_frame_files(i, format, prefix, &mut cb))?.map_err(|e| JsError::new(&e))?;
    Ok(files.into_iter().map(|(name, bytes)| FrameFile { name, bytes: Uint8Array::from(&bytes[..]) }).collect())
}
