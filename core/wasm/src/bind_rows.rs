//! Worker-pool side of binding: each pool worker keeps the character's positions (sent once per
//! model) and binds a range of rows on request, so N workers split one bind.

use cagelab_coords::{Cage, CoordsKind};
use glam::DVec3;
use js_sys::{Float32Array, Float64Array};
use std::cell::RefCell;
use wasm_bindgen::prelude::*;

use crate::cage_arg::CageArrays;
use crate::results::{GpuTables, WeightChunk};
use crate::worker::js_progress;

thread_local! {
    /// The character's vertex positions (#V×3), as last set by `setBindPoints`.
    static POINTS: RefCell<Vec<DVec3>> = const { RefCell::new(Vec::new()) };
}

/// Keep the character's positions (`points` #V×3 f64) in this worker for later `bindRows`.
/// Returns #V.
#[wasm_bindgen(js_name = setBindPoints)]
pub fn set_bind_points(points: &[f64]) -> Result<u32, JsError> {
    if !points.len().is_multiple_of(3) {
        return Err(JsError::new("character positions must come in triples"));
    }
    let p: Vec<DVec3> = points.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])).collect();
    let n = p.len() as u32;
    POINTS.with(|c| *c.borrow_mut() = p);
    Ok(n)
}

/// Bind the rows `start..end` of the stored character to the cage (positions #C×3, polygon
/// `sizes`, flat `indices`); `kind` "mvc" | "green" | "qmvc" | "harmonic". The weights are
/// column-major cols × (end − start).
#[wasm_bindgen(js_name = bindRows)]
pub fn bind_rows(cage: &CageArrays, kind: &str, start: usize, end: usize, progress: &js_sys::Function) -> Result<WeightChunk, JsError> {
    bind_stored(cage, kind, start, progress, |kind, cage, p, cb| {
        cagelab_coords::bind_rows_columns(kind, cage, p, start..end, cb).map_err(|e| JsError::new(&e.to_string()))
    })
}

/// Bind the listed rows (`rows`, indices into the stored character) only: the points a GPU bind
/// left to the CPU (near the cage, outside it). Returns `{ weights: Float32Array (column-major
/// cols × #rows, in `rows` order), start: 0, rows: #rows, cols }`.
#[wasm_bindgen(js_name = bindPicked)]
pub fn bind_picked(cage: &CageArrays, kind: &str, rows: &[u32], progress: &js_sys::Function) -> Result<WeightChunk, JsError> {
    bind_stored(cage, kind, 0, progress, |kind, cage, p, cb| {
        let picked = rows
            .iter()
            .map(|&r| p.get(r as usize).copied().ok_or_else(|| JsError::new(&format!("row {r} is not a character vertex"))))
            .collect::<Result<Vec<DVec3>, JsError>>()?;
        cagelab_coords::bind_rows_columns(kind, cage, &picked, 0..picked.len(), cb).map_err(|e| JsError::new(&e.to_string()))
    })
}

/// Parse the kind and cage, run `bind` on the stored points, and wrap its column-major result as a
/// chunk `{ weights, start, rows, cols, times }`.
fn bind_stored(
    cage: &CageArrays,
    kind: &str,
    start: usize,
    progress: &js_sys::Function,
    bind: impl FnOnce(CoordsKind, &Cage, &[DVec3], &mut dyn FnMut(f64)) -> Result<Vec<f32>, JsError>,
) -> Result<WeightChunk, JsError> {
    let kind = CoordsKind::parse(kind).ok_or_else(|| JsError::new("unknown coordinates (use mvc, green, qmvc or harmonic)"))?;
    let cage = cage.to_cage()?;
    cage.check_closed().map_err(|e| JsError::new(&e.to_string()))?;
    let mut cb = js_progress(progress);
    let t0 = now();
    let w = POINTS.with(|p| {
        let p = p.borrow();
        if p.is_empty() {
            return Err(JsError::new("the bind worker has no character (setBindPoints first)"));
        }
        bind(kind, &cage, &p, &mut cb)
    })?;
    let t1 = now();
    let cols = kind.columns(cage.num_vertices(), cage.num_triangles());
    let rows = w.len() / cols.max(1);
    let weights = Float32Array::from(&w[..]);
    let times = Float64Array::from(&[t1 - t0, now() - t1][..]);
    Ok(WeightChunk { weights, start: start as u32, rows: rows as u32, cols: cols as u32, times })
}

#[wasm_bindgen]
extern "C" {
    /// `performance.now()` (ms), in the worker's scope.
    #[wasm_bindgen(js_namespace = performance, js_name = now)]
    fn now() -> f64;
}

/// The cage's tables for the compute-shader bind (cagelab_coords::gpu_tables). Errors: a cage
/// the CPU would refuse.
#[wasm_bindgen(js_name = gpuTables)]
pub fn gpu_tables(cage: &CageArrays) -> Result<GpuTables, JsError> {
    let cage = cage.to_cage()?;
    let t = cagelab_coords::gpu_tables::gpu_tables(&cage).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(GpuTables {
        vertices: Float32Array::from(&t.vertices[..]),
        triangles: js_sys::Uint32Array::from(&t.triangles[..]),
        faces: Float32Array::from(&t.faces[..]),
        centre: js_sys::Float64Array::from(&t.centre.to_array()[..]),
        diag: t.diag,
    })
}
