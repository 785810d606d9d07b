//! Values that cross from JS as one object each: the cage (three flat arrays) and an export's input.
//! Their TypeScript types are declared here, next to the code that reads them, and reach the front
//! end through the generated `.d.ts` (web/src/protocol.ts re-exports them).

use cagelab_anim::export::ExportInput;
use cagelab_coords::Cage;
use js_sys::{Float32Array, Float64Array, Uint32Array, Uint8Array};
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TS_TYPES: &'static str = r#"
/** A cage as it crosses to the core: rest positions #C×3, polygon sizes #P, flat polygon indices. */
export interface CageArrays { positions: Float64Array; sizes: Uint32Array; indices: Uint32Array }
/** An export's input: the character file, its weights (column-major cols × rows, or null to bind
 * in the worker), the coordinates (mvc | green | none), the rest cage, key times #K and absolute
 * key poses K×C×3. */
export interface ExportInput {
  meshBytes: Uint8Array;
  meshName: string;
  weights: Float32Array | null;
  kind: string;
  cage: CageArrays;
  times: Float64Array;
  poses: Float64Array;
}
"#;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(typescript_type = "CageArrays")]
    pub type CageArrays;
    #[wasm_bindgen(method, getter)]
    fn positions(this: &CageArrays) -> Float64Array;
    #[wasm_bindgen(method, getter)]
    fn sizes(this: &CageArrays) -> Uint32Array;
    #[wasm_bindgen(method, getter)]
    fn indices(this: &CageArrays) -> Uint32Array;

    #[wasm_bindgen(typescript_type = "ExportInput")]
    pub type ExportInputJs;
    #[wasm_bindgen(method, getter, js_name = meshBytes)]
    fn mesh_bytes(this: &ExportInputJs) -> Uint8Array;
    #[wasm_bindgen(method, getter, js_name = meshName)]
    fn mesh_name(this: &ExportInputJs) -> String;
    #[wasm_bindgen(method, getter)]
    fn weights(this: &ExportInputJs) -> Option<Float32Array>;
    #[wasm_bindgen(method, getter)]
    fn kind(this: &ExportInputJs) -> String;
    #[wasm_bindgen(method, getter)]
    fn cage(this: &ExportInputJs) -> CageArrays;
    #[wasm_bindgen(method, getter)]
    fn times(this: &ExportInputJs) -> Float64Array;
    #[wasm_bindgen(method, getter)]
    fn poses(this: &ExportInputJs) -> Float64Array;
}

impl CageArrays {
    /// The cage these arrays describe (a clear message for bad counts or indices).
    pub fn to_cage(&self) -> Result<Cage, JsError> {
        Cage::from_flat(&self.positions().to_vec(), &self.sizes().to_vec(), &self.indices().to_vec())
            .map_err(|e| JsError::new(&e.to_string()))
    }
}

impl ExportInputJs {
    /// Copy the input out of JS and run `f` on it.
    pub fn with<R>(&self, f: impl FnOnce(ExportInput) -> R) -> Result<R, JsError> {
        let (mesh_bytes, mesh_name, kind) = (self.mesh_bytes().to_vec(), self.mesh_name(), self.kind());
        let (times, poses) = (self.times().to_vec(), self.poses().to_vec());
        let weights = self.weights().map(|w| w.to_vec());
        let cage = self.cage().to_cage()?;
        Ok(f(ExportInput { mesh_bytes: &mesh_bytes, mesh_name: &mesh_name, weights, kind: &kind, cage, times: &times, poses: &poses }))
    }
}
