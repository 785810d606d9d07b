//! Worker side of the *Cage generation* panel (issue 11): the base complex (thesis §4.1.3–§4.1.4)
//! for the current skeleton and bending nodes. The guiding field is cached per (mesh, skeleton)
//! so changing *Sides* or *Symmetry* only re-runs the base complex.

use crate::results::CageBase;
use crate::worker::js_progress;
use cagelab_cage::{base_complex, BaseOptions, SymmetryMode};
use cagelab_field::{Field, FieldOptions};
use cagelab_mesh::{io, DVec3, TriMesh};
use cagelab_skeleton::{branches, Skeleton};
use js_sys::{Float64Array, Uint32Array};
use std::cell::RefCell;
use wasm_bindgen::prelude::*;

/// (mesh name, mesh bytes length, skeleton nodes, skeleton edges) → mesh and field.
type Key = (String, usize, Vec<u64>, Vec<u32>);

thread_local! {
    static CACHE: RefCell<Option<(Key, TriMesh, Field)>> = const { RefCell::new(None) };
}

/// Base complex of the character for the skeleton (`nodes` #N×3, `edges` #E×2, `radii` #N or
/// empty) and bending nodes (`bending` #B×2: branch id, t). `symmetry`: "auto" | "off".
#[allow(clippy::too_many_arguments)]
#[wasm_bindgen(js_name = cageBase)]
pub fn cage_base(
    mesh_bytes: &[u8],
    mesh_name: &str,
    nodes: &[f64],
    edges: &[u32],
    radii: &[f64],
    bending: &[f64],
    sides: usize,
    symmetry: &str,
    progress: &js_sys::Function,
) -> Result<CageBase, JsError> {
    let err = |m: String| JsError::new(&m);
    let n = nodes.len() / 3;
    if !nodes.len().is_multiple_of(3) || !edges.len().is_multiple_of(2) || !bending.len().is_multiple_of(2) || (!radii.is_empty() && radii.len() != n)
    {
        return Err(err("skeleton or bending arrays have inconsistent sizes".into()));
    }
    let skel = Skeleton {
        nodes: nodes.chunks_exact(3).map(|p| DVec3::new(p[0], p[1], p[2])).collect(),
        edges: edges.chunks_exact(2).map(|e| [e[0], e[1]]).collect(),
        radii: (!radii.is_empty()).then(|| radii.to_vec()),
    };
    skel.validate().map_err(|e| err(e.to_string()))?;
    let bs = branches::branches(&skel);
    let mut bn = Vec::with_capacity(bending.len() / 2);
    for (i, c) in bending.chunks_exact(2).enumerate() {
        let b = c[0] as u32;
        let node = cagelab_skeleton::bending::at(&skel, &bs, b, c[1])
            .map_err(|e| err(format!("bending node {}: {e}", i + 1)))?;
        bn.push(node);
    }
    let symmetry = match symmetry {
        "auto" => SymmetryMode::Auto,
        "off" => SymmetryMode::Off,
        s => return Err(err(format!("symmetry must be auto or off, not {s}"))),
    };
    let opts = BaseOptions { sides, symmetry, ..Default::default() };
    let key: Key =
        (mesh_name.to_string(), mesh_bytes.len(), nodes.iter().map(|x| x.to_bits()).collect(), edges.to_vec());
    let now = js_sys::Date::now;
    let mut cb = js_progress(progress);
    let t0 = now();
    let cached = CACHE.with(|c| c.borrow().as_ref().is_some_and(|(k, _, _)| *k == key));
    if !cached {
        let mesh = io::read_bytes(mesh_bytes, mesh_name).map_err(|e| err(e.to_string()))?;
        let field = Field::build(&mesh, &skel, &FieldOptions::default(), &mut |f| cb(0.8 * f))
            .map_err(|e| err(e.to_string()))?;
        CACHE.with(|c| *c.borrow_mut() = Some((key, mesh, field)));
    }
    let t1 = now();
    CACHE.with(|c| {
        let c = c.borrow();
        let (_, mesh, field) = c.as_ref().ok_or_else(|| err("no field".into()))?;
        let base = if cached { 0.0 } else { 0.8 };
        let bc = base_complex(mesh, &skel, field, &bn, &opts, &mut |_, f| cb(base + (1.0 - base) * f))
            .map_err(|e| err(e.to_string()))?;
        let t2 = now();
        let sec: Vec<f64> = bc.sections.iter().flat_map(|s| s.points.iter().flat_map(|p| p.to_array())).collect();
        let kinds: Vec<u32> =
            bc.control_nodes.iter().map(|c| matches!(c.kind, cagelab_cage::ControlKind::Bending(_)) as u32).collect();
        let mut rep = bc.report.clone();
        rep.stage_ms = vec![("field".into(), t1 - t0), ("base_complex".into(), t2 - t1)];
        Ok(CageBase {
            obj: bc.cage.to_obj(),
            vertices: bc.cage.num_vertices() as u32,
            faces: bc.cage.polygons.len() as u32,
            sides: sides as u32,
            sections: Float64Array::from(&sec[..]),
            section_is_bending: Uint32Array::from(&kinds[..]),
            report: rep.to_json(),
            field_ms: t1 - t0,
            base_ms: t2 - t1,
            warnings: rep.warnings.clone(),
        })
    })
}
