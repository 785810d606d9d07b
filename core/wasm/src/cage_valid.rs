//! Worker side of the validity report and *Auto cage* (issue 16): the report of
//! `cagelab_cage::validity` for any cage (loaded or generated), and the one-click pipeline
//! `cagelab_cage::pipeline::auto_cage` with progress labelled by stage.

use crate::cage_arg::CageArrays;
use crate::reports::ValidityReport;
use crate::results::AutoCage;
use cagelab_cage::pipeline::{auto_cage as run_auto, AutoOptions};
use cagelab_cage::validity::{check, ValidityOptions};
use cagelab_mesh::io;
use cagelab_mesh::query::MeshQuery;
use std::cell::RefCell;
use wasm_bindgen::prelude::*;

/// Close the running stage of `clock` into `laps` (adding to that stage's total).
fn lap(laps: &RefCell<Vec<(String, f64)>>, clock: &RefCell<(String, f64)>) {
    let (stage, t0) = clock.borrow().clone();
    if stage.is_empty() {
        return;
    }
    let ms = js_sys::Date::now() - t0;
    let mut l = laps.borrow_mut();
    match l.iter_mut().find(|(k, _)| *k == stage) {
        Some(e) => e.1 += ms,
        None => l.push((stage, ms)),
    }
}

/// Validity report of `cage` around the character (`mesh_bytes`, a mesh file named `mesh_name`).
/// The report's fields are the CLI report's (core/cage/src/validity_json.rs).
#[wasm_bindgen(js_name = cageValidity)]
pub fn cage_validity(cage: &CageArrays, mesh_bytes: &[u8], mesh_name: &str) -> Result<ValidityReport, JsError> {
    let cage = cage.to_cage()?;
    let mesh = io::read_bytes(mesh_bytes, mesh_name).map_err(|e| JsError::new(&e.to_string()))?;
    let q = MeshQuery::new(&mesh);
    Ok(check(&cage, &q, &ValidityOptions::default()).json().into())
}

/// *Auto cage* on the character: automatic skeleton → suggested bending nodes → field → base
/// complex → pre-inflation → inflation → validity. `progress(fraction, stage name)`.
#[wasm_bindgen(js_name = autoCage)]
pub fn auto_cage(mesh_bytes: &[u8], mesh_name: &str, progress: &js_sys::Function) -> Result<AutoCage, JsError> {
    let mesh = io::read_bytes(mesh_bytes, mesh_name).map_err(|e| JsError::new(&e.to_string()))?;
    // Per-stage wall times from the stage changes the pipeline reports (its own clock is
    // native-only): stage → milliseconds, summed over the fallback rounds, in first-seen order.
    let laps: RefCell<Vec<(String, f64)>> = RefCell::new(Vec::new());
    let clock = RefCell::new((String::new(), js_sys::Date::now()));
    let mut last_f = -1.0;
    let mut cb = |stage: &str, f: f64| {
        let changed = clock.borrow().0 != stage;
        if changed {
            lap(&laps, &clock);
            *clock.borrow_mut() = (stage.to_string(), js_sys::Date::now());
        }
        if changed || f - last_f >= 0.01 {
            last_f = f;
            let _ = progress.call2(&JsValue::NULL, &JsValue::from_f64(f), &JsValue::from_str(stage));
        }
    };
    // Cancel terminates the worker (the caller keeps its cage), so no cancel flag is polled here.
    let r = run_auto(&mesh, &AutoOptions::default(), &mut cb, &|| false).map_err(|e| JsError::new(&e.to_string()))?;
    lap(&laps, &clock);
    let stages: Vec<String> =
        laps.borrow().iter().filter(|(k, _)| k != "done").map(|(k, ms)| format!("{k} {ms:.0} ms")).collect();
    Ok(AutoCage {
        obj: r.cage.to_obj(),
        vertices: r.cage.num_vertices() as u32,
        faces: r.cage.polygons.len() as u32,
        report: r.report.json().into(),
        path: r.path_text(),
        stages: stages.join(", "),
    })
}
