//! Worker side of the validity report and *Auto cage* (issue 16): the report of
//! `cagelab_cage::validity` for any cage (loaded or generated), and the one-click pipeline
//! `cagelab_cage::pipeline::auto_cage` with progress labelled by stage.

use crate::cage_arg::CageArrays;
use crate::worker::set;
use cagelab_cage::pipeline::{auto_cage as run_auto, AutoOptions};
use cagelab_cage::validity::{check, ValidityOptions};
use cagelab_mesh::io;
use cagelab_mesh::query::MeshQuery;
use js_sys::Object;
use wasm_bindgen::prelude::*;

/// Validity report of `cage` around the character (`mesh_bytes`, a mesh file named `mesh_name`).
/// Returns the report's JSON text (`ValidityReport::to_json`: valid, problems, closed, manifold,
/// genus, self_intersecting_pairs, triangles_crossing_mesh, vertices_outside, …).
#[wasm_bindgen(js_name = cageValidity)]
pub fn cage_validity(cage: &CageArrays, mesh_bytes: &[u8], mesh_name: &str) -> Result<String, JsError> {
    let cage = cage.to_cage()?;
    let mesh = io::read_bytes(mesh_bytes, mesh_name).map_err(|e| JsError::new(&e.to_string()))?;
    let q = MeshQuery::new(&mesh);
    Ok(check(&cage, &q, &ValidityOptions::default()).to_json().to_string())
}

/// *Auto cage* on the character: automatic skeleton → suggested bending nodes → field → base
/// complex → pre-inflation → inflation → validity. `progress(fraction, stage name)`.
/// Returns `{ obj: cage OBJ text, vertices, faces, report: validity JSON text, path: which rung
/// of the fallback ladder, stages: "skeleton 120 ms, …" }`.
#[wasm_bindgen(js_name = autoCage)]
pub fn auto_cage(mesh_bytes: &[u8], mesh_name: &str, progress: &js_sys::Function) -> Result<Object, JsError> {
    let mesh = io::read_bytes(mesh_bytes, mesh_name).map_err(|e| JsError::new(&e.to_string()))?;
    let mut last = (String::new(), -1.0);
    let mut cb = |stage: &str, f: f64| {
        if stage != last.0 || f - last.1 >= 0.01 {
            last = (stage.to_string(), f);
            let _ = progress.call2(&JsValue::NULL, &JsValue::from_f64(f), &JsValue::from_str(stage));
        }
    };
    // Cancel terminates the worker (the caller keeps its cage), so no cancel flag is polled here.
    let r = run_auto(&mesh, &AutoOptions::default(), &mut cb, &|| false).map_err(|e| JsError::new(&e.to_string()))?;
    let o = Object::new();
    set(&o, "obj", JsValue::from_str(&r.cage.to_obj()));
    set(&o, "vertices", r.cage.num_vertices() as u32);
    set(&o, "faces", r.cage.polygons.len() as u32);
    set(&o, "report", JsValue::from_str(&r.report.to_json().to_string()));
    set(&o, "path", JsValue::from_str(&r.path.describe()));
    let stages: Vec<String> = r.stage_ms.iter().map(|(k, ms)| format!("{k} {ms:.0} ms")).collect();
    set(&o, "stages", JsValue::from_str(&stages.join(", ")));
    Ok(o)
}
