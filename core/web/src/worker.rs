//! The worker-side API: heavy work runs here, off the UI thread. Results are plain JS objects
//! with typed arrays (transferable).

use cagelab_mesh::{io, topology, TriMesh};
use js_sys::{Array, Float32Array, Object, Reflect, Uint32Array};
use wasm_bindgen::prelude::*;

use crate::mesh_payload::MeshPayload;

fn set(o: &Object, k: &str, v: impl Into<JsValue>) {
    let _ = Reflect::set(o, &JsValue::from_str(k), &v.into());
}

/// Facts about a mesh for the info panel.
pub fn mesh_info(mesh: &TriMesh) -> Object {
    let t = topology::analyze(mesh);
    let (lo, hi) = mesh.bbox();
    let o = Object::new();
    set(&o, "vertices", t.vertices as u32);
    set(&o, "faces", t.faces as u32);
    set(&o, "edges", t.edges as u32);
    set(&o, "bboxMin", Array::of3(&lo.x.into(), &lo.y.into(), &lo.z.into()));
    set(&o, "bboxMax", Array::of3(&hi.x.into(), &hi.y.into(), &hi.z.into()));
    set(&o, "closed", t.closed);
    set(&o, "manifold", t.manifold);
    set(&o, "oriented", t.oriented);
    set(&o, "components", t.components as u32);
    set(&o, "genus", t.genus.map(|g| JsValue::from_f64(g as f64)).unwrap_or(JsValue::NULL));
    let warnings = Array::new();
    for w in t.warnings() {
        warnings.push(&JsValue::from_str(&w));
    }
    set(&o, "warnings", warnings);
    o
}

/// Parse a mesh file. Returns `{ vertices: Float32Array(#V×6), triangles: Uint32Array(#F×3),
/// edges: Uint32Array(#E×2), bbox: Float32Array(6), info }`; throws a user-facing message.
#[wasm_bindgen(js_name = parseMesh)]
pub fn parse_mesh(bytes: &[u8], name: &str) -> Result<Object, JsError> {
    let mesh = io::read_bytes(bytes, name).map_err(|e| JsError::new(&e.to_string()))?;
    let p = MeshPayload::new(&mesh);
    let (lo, hi) = mesh.bbox();
    let o = Object::new();
    set(&o, "vertices", Float32Array::from(&p.vertices[..]));
    set(&o, "triangles", Uint32Array::from(&p.triangles[..]));
    set(&o, "edges", Uint32Array::from(&p.edges[..]));
    set(
        &o,
        "bbox",
        Float32Array::from(&[lo.x as f32, lo.y as f32, lo.z as f32, hi.x as f32, hi.y as f32, hi.z as f32][..]),
    );
    set(&o, "info", mesh_info(&mesh));
    Ok(o)
}
