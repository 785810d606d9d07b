//! What the worker's operations return, as wasm-bindgen structs: their fields are the TypeScript
//! types (web/pkg/cagelab_web.d.ts), so renaming or retyping a field here breaks the front end's
//! build (web/src/protocol.ts takes its result types from these). The worker turns each into a
//! plain object (`plain()` in web/src/worker.ts) to post it; `Option` fields become `null`.
//! Typed arrays are JS values already: reading a field clones a reference, not the data.

use js_sys::{Float32Array, Float64Array, Uint32Array};
use crate::reports::{BaseReport, ValidityReport};
use wasm_bindgen::prelude::*;

/// Facts about a mesh for the Model panel (`topology::analyze`).
#[wasm_bindgen(getter_with_clone)]
#[derive(Clone)]
pub struct MeshInfo {
    #[wasm_bindgen(readonly)]
    pub vertices: u32,
    #[wasm_bindgen(readonly)]
    pub faces: u32,
    #[wasm_bindgen(readonly)]
    pub edges: u32,
    /// [x, y, z] of the bounding box's corners.
    #[wasm_bindgen(readonly, js_name = bboxMin)]
    pub bbox_min: Vec<f64>,
    #[wasm_bindgen(readonly, js_name = bboxMax)]
    pub bbox_max: Vec<f64>,
    #[wasm_bindgen(readonly)]
    pub closed: bool,
    #[wasm_bindgen(readonly)]
    pub manifold: bool,
    #[wasm_bindgen(readonly)]
    pub oriented: bool,
    #[wasm_bindgen(readonly)]
    pub components: u32,
    /// None when the mesh is not a closed manifold.
    #[wasm_bindgen(readonly)]
    pub genus: Option<u32>,
    #[wasm_bindgen(readonly)]
    pub warnings: Vec<String>,
}

/// A parsed character.
#[wasm_bindgen(getter_with_clone)]
pub struct ParsedMesh {
    /// #V×6 (position, normal) f32, for drawing.
    #[wasm_bindgen(readonly)]
    pub vertices: Float32Array,
    /// #F×3 triangles.
    #[wasm_bindgen(readonly)]
    pub triangles: Uint32Array,
    /// #E×2 edges.
    #[wasm_bindgen(readonly)]
    pub edges: Uint32Array,
    /// #V×3 f64 positions, for binding.
    #[wasm_bindgen(readonly)]
    pub positions: Float64Array,
    /// Bounding box: min xyz, max xyz.
    #[wasm_bindgen(readonly)]
    pub bbox: Float32Array,
    #[wasm_bindgen(readonly)]
    pub info: MeshInfo,
}

/// A parsed cage (the fields of `CageArrays` and its facts).
#[wasm_bindgen(getter_with_clone)]
pub struct ParsedCage {
    /// #C×3 rest positions.
    #[wasm_bindgen(readonly)]
    pub positions: Float64Array,
    /// #P polygon sizes.
    #[wasm_bindgen(readonly)]
    pub sizes: Uint32Array,
    /// Flat polygon indices (Σ sizes).
    #[wasm_bindgen(readonly)]
    pub indices: Uint32Array,
    #[wasm_bindgen(readonly)]
    pub vertices: u32,
    #[wasm_bindgen(readonly)]
    pub polygons: u32,
    #[wasm_bindgen(readonly)]
    pub triangles: u32,
    /// Why coordinates cannot use the cage (open, non-manifold), or None.
    #[wasm_bindgen(readonly, js_name = closedError)]
    pub closed_error: Option<String>,
    /// Character vertices outside the cage; None without a character.
    #[wasm_bindgen(readonly)]
    pub outside: Option<u32>,
}

/// Rows `start..start + rows` of a binding, column-major f32 (cols × rows).
#[wasm_bindgen(getter_with_clone)]
pub struct WeightChunk {
    #[wasm_bindgen(readonly)]
    pub weights: Float32Array,
    #[wasm_bindgen(readonly)]
    pub start: u32,
    #[wasm_bindgen(readonly)]
    pub rows: u32,
    #[wasm_bindgen(readonly)]
    pub cols: u32,
    /// Milliseconds in the worker: the coordinates (in f32 column-major), their copy out of wasm
    /// memory (the pool's per-stage figures).
    #[wasm_bindgen(readonly)]
    pub times: Float64Array,
}

/// A cage's tables for the compute-shader bind (web/src/gpu-bind.wgsl): vertices #C×8 (f32 hi and lo parts),
/// triangles #F×4, per-face constants #F×24, in the unit-diagonal frame around `centre` (3).
#[wasm_bindgen(getter_with_clone)]
pub struct GpuTables {
    #[wasm_bindgen(readonly)]
    pub vertices: Float32Array,
    #[wasm_bindgen(readonly)]
    pub triangles: js_sys::Uint32Array,
    #[wasm_bindgen(readonly)]
    pub faces: Float32Array,
    #[wasm_bindgen(readonly)]
    pub centre: js_sys::Float64Array,
    #[wasm_bindgen(readonly)]
    pub diag: f64,
}

/// A skeleton document (the app's store.skeleton.parsed): what the worker returns and what each
/// skeleton edit returns (core/wasm/src/skeleton_edit.rs).
#[wasm_bindgen(getter_with_clone)]
#[derive(Clone)]
pub struct ParsedSkeleton {
    /// #N×3 node positions.
    #[wasm_bindgen(readonly)]
    pub nodes: Float64Array,
    /// #E×2 node ids.
    #[wasm_bindgen(readonly)]
    pub edges: Uint32Array,
    /// #N radii (distance to the skin).
    #[wasm_bindgen(readonly)]
    pub radii: Float64Array,
    /// #N edge counts (1 = leaf, ≥ 3 = branching).
    #[wasm_bindgen(readonly)]
    pub valences: Uint32Array,
    #[wasm_bindgen(readonly)]
    pub leaves: u32,
    #[wasm_bindgen(readonly)]
    pub branching: u32,
    /// Number of branches (paths between leaf and branching nodes).
    #[wasm_bindgen(readonly)]
    pub branches: u32,
    /// #B×3 bending node positions (sorted by branch, then t; from the worker: suggested).
    #[wasm_bindgen(readonly)]
    pub bending: Float64Array,
    /// #B×2 (branch id, t = arc-length fraction along the branch) of the bending nodes, same order.
    #[wasm_bindgen(readonly, js_name = bendingParams)]
    pub bending_params: Float64Array,
    /// Number of nodes outside the character, and their ids.
    #[wasm_bindgen(readonly)]
    pub outside: u32,
    #[wasm_bindgen(readonly, js_name = outsideNodes)]
    pub outside_nodes: Uint32Array,
}

/// A built guiding field: its figures (debug text) and warnings.
#[wasm_bindgen(getter_with_clone)]
pub struct FieldBuilt {
    #[wasm_bindgen(readonly)]
    pub stats: String,
    #[wasm_bindgen(readonly)]
    pub warnings: Vec<String>,
}

/// A slice of the field (`cagelab_edit::field_view::SliceView`): coloured triangles (#N×6, #T×3),
/// iso-lines (#M×3, #L×2) and the plane's corners.
#[wasm_bindgen(getter_with_clone)]
pub struct SliceData {
    #[wasm_bindgen(readonly, js_name = triVertices)]
    pub tri_vertices: Float32Array,
    #[wasm_bindgen(readonly, js_name = triIndices)]
    pub tri_indices: Uint32Array,
    #[wasm_bindgen(readonly, js_name = isoVertices)]
    pub iso_vertices: Float32Array,
    #[wasm_bindgen(readonly, js_name = isoIndices)]
    pub iso_indices: Uint32Array,
    #[wasm_bindgen(readonly)]
    pub plane: Float32Array,
}

/// An integral line of the field: #P×3 points and how it ended.
#[wasm_bindgen(getter_with_clone)]
pub struct FieldTrace {
    #[wasm_bindgen(readonly)]
    pub path: Float64Array,
    #[wasm_bindgen(readonly)]
    pub status: String,
}

/// Bind timings in one worker thread (ms); `green` only when asked.
#[wasm_bindgen(getter_with_clone)]
pub struct BenchBind {
    #[wasm_bindgen(readonly)]
    pub rows: u32,
    #[wasm_bindgen(readonly)]
    pub reference: f64,
    #[wasm_bindgen(readonly)]
    pub mvc: f64,
    #[wasm_bindgen(readonly)]
    pub entries: u32,
    #[wasm_bindgen(readonly)]
    pub green: Option<f64>,
}

/// A CageLab animation file: key times #K and offsets K×C×3, with the reader's notes.
#[wasm_bindgen(getter_with_clone)]
pub struct ParsedAnim {
    #[wasm_bindgen(readonly)]
    pub times: Float64Array,
    #[wasm_bindgen(readonly)]
    pub offsets: Float64Array,
    #[wasm_bindgen(readonly)]
    pub notes: Vec<String>,
}

/// The base complex of the Cage generation panel.
#[wasm_bindgen(getter_with_clone)]
pub struct CageBase {
    /// The cage as OBJ text (polygons kept).
    #[wasm_bindgen(readonly)]
    pub obj: String,
    #[wasm_bindgen(readonly)]
    pub vertices: u32,
    #[wasm_bindgen(readonly)]
    pub faces: u32,
    #[wasm_bindgen(readonly)]
    pub sides: u32,
    /// #S·n×3 section vertices, section by section.
    #[wasm_bindgen(readonly)]
    pub sections: Float64Array,
    /// #S flags: 1 where the section sits at a bending node.
    #[wasm_bindgen(readonly, js_name = sectionIsBending)]
    pub section_is_bending: Uint32Array,
    #[wasm_bindgen(readonly)]
    pub report: BaseReport,
    #[wasm_bindgen(readonly, js_name = fieldMs)]
    pub field_ms: f64,
    #[wasm_bindgen(readonly, js_name = baseMs)]
    pub base_ms: f64,
    #[wasm_bindgen(readonly)]
    pub warnings: Vec<String>,
}

/// The sections the Cage generation panel would cut (its preview while adjusting).
#[wasm_bindgen(getter_with_clone)]
pub struct CageSections {
    /// #S·n×3 section vertices, section by section.
    #[wasm_bindgen(readonly)]
    pub sections: Float64Array,
    /// #S flags: 1 where the section sits at a bending node.
    #[wasm_bindgen(readonly, js_name = sectionIsBending)]
    pub section_is_bending: Uint32Array,
    #[wasm_bindgen(readonly)]
    pub sides: u32,
    #[wasm_bindgen(readonly)]
    pub warnings: Vec<String>,
    /// Field build time (0 when the field was cached) and the sections' time.
    #[wasm_bindgen(readonly, js_name = fieldMs)]
    pub field_ms: f64,
    #[wasm_bindgen(readonly)]
    pub ms: f64,
}

/// *Auto cage*'s cage with its validity report.
#[wasm_bindgen(getter_with_clone)]
pub struct AutoCage {
    /// The cage as OBJ text.
    #[wasm_bindgen(readonly)]
    pub obj: String,
    #[wasm_bindgen(readonly)]
    pub vertices: u32,
    #[wasm_bindgen(readonly)]
    pub faces: u32,
    #[wasm_bindgen(readonly)]
    pub report: ValidityReport,
    /// Which rung of the fallback ladder made the cage.
    #[wasm_bindgen(readonly)]
    pub path: String,
    /// Per-stage times, "skeleton 120 ms, …".
    #[wasm_bindgen(readonly)]
    pub stages: String,
}

/// One exported frame file.
#[wasm_bindgen(getter_with_clone)]
pub struct FrameFile {
    #[wasm_bindgen(readonly)]
    pub name: String,
    #[wasm_bindgen(readonly)]
    pub bytes: js_sys::Uint8Array,
}
