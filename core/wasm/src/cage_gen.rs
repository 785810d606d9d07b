//! Worker side of the *Cage generation* panel (issue 11): the base complex (thesis §4.1.3–§4.1.4)
//! for the current skeleton and bending nodes, and the preview of its sections. The guiding field
//! is cached per (mesh, skeleton) and the detected symmetry plane per mesh, so changing *Sides*,
//! the seeds or a bending node only re-cuts the sections.

use crate::results::{CageBase, CageSections};
use cagelab_cage::symmetry::{self, Detected};
use cagelab_cage::{base_complex, preview_sections, BaseOptions, ControlKind, Section, SymmetryMode};
use cagelab_field::{Field, FieldOptions};
use cagelab_mesh::{io, DVec3, TriMesh};
use cagelab_skeleton::bending::BendingNode;
use cagelab_skeleton::{branches, Skeleton};
use js_sys::{Float64Array, Uint32Array};
use serde::Deserialize;
use tsify_next::Tsify;
use std::cell::RefCell;
use wasm_bindgen::prelude::*;

/// (mesh name, mesh bytes length, skeleton nodes, skeleton edges) → mesh and field.
type Key = (String, usize, Vec<u64>, Vec<u32>);

thread_local! {
    static CACHE: RefCell<Option<(Key, TriMesh, Field)>> = const { RefCell::new(None) };
    /// (mesh name, bytes length) → the detected plane (None: no plane found).
    static PLANE: RefCell<Option<((String, usize), Option<Detected>)>> = const { RefCell::new(None) };
}

/// The panel's settings and skeleton, checked.
struct Inputs {
    skel: Skeleton,
    bending: Vec<BendingNode>,
    opts: BaseOptions,
    key: Key,
}

/// Run `f` on the cached mesh and field for `inp` (built first when the key changed, progress
/// 0..0.8) and the detected symmetry plane (cached per mesh, `Auto` only); `opts` comes with the
/// plane fixed (`Plane` when its error is under the threshold, else `Off`). Returns f's value and
/// whether the field was built.
fn with_field<T>(
    mesh_bytes: &[u8],
    mesh_name: &str,
    inp: &Inputs,
    progress: &mut dyn FnMut(f64, &str),
    f: impl FnOnce(&TriMesh, &Field, &BaseOptions, Option<Detected>, bool) -> Result<T, JsError>,
) -> Result<T, JsError> {
    let err = |m: String| JsError::new(&m);
    let cached = CACHE.with(|c| c.borrow().as_ref().is_some_and(|(k, _, _)| *k == inp.key));
    if !cached {
        progress(0.0, "field");
        let mesh = io::read_bytes(mesh_bytes, mesh_name).map_err(|e| err(e.to_string()))?;
        let field = Field::build(&mesh, &inp.skel, &FieldOptions::default(), &mut |f| progress(0.8 * f, "field"))
            .map_err(|e| err(e.to_string()))?;
        CACHE.with(|c| *c.borrow_mut() = Some((inp.key.clone(), mesh, field)));
    }
    CACHE.with(|c| {
        let c = c.borrow();
        let (_, mesh, field) = c.as_ref().ok_or_else(|| err("no field".into()))?;
        let mut opts = inp.opts;
        let mut detected = None;
        if opts.symmetry == SymmetryMode::Auto {
            let mk = (mesh_name.to_string(), mesh_bytes.len());
            detected = PLANE.with(|p| p.borrow().as_ref().filter(|(k, _)| *k == mk).map(|(_, d)| *d)).unwrap_or_else(|| {
                progress(if cached { 0.0 } else { 0.8 }, "symmetry plane");
                let d = symmetry::detect(mesh, field.mesh_query(), 400);
                PLANE.with(|p| *p.borrow_mut() = Some((mk, d)));
                d
            });
            opts.symmetry = match detected.filter(|d| d.error <= opts.symmetry_threshold) {
                Some(d) => SymmetryMode::Plane(d.plane),
                None => SymmetryMode::Off,
            };
        }
        f(mesh, field, &opts, detected, !cached)
    })
}

/// Section vertices, section by section (#S·n×3), and whether each section is at a bending node (#S).
fn section_arrays(sections: &[Section], kinds: impl Iterator<Item = ControlKind>) -> (Float64Array, Uint32Array) {
    let sec: Vec<f64> = sections.iter().flat_map(|s| s.points.iter().flat_map(|p| p.to_array())).collect();
    let bend: Vec<u32> = kinds.map(|k| matches!(k, ControlKind::Bending(_)) as u32).collect();
    (Float64Array::from(&sec[..]), Uint32Array::from(&bend[..]))
}

fn stage_progress(progress: &js_sys::Function) -> impl FnMut(f64, &str) + '_ {
    let mut last = (-1.0, String::new());
    move |x: f64, stage: &str| {
        if x - last.0 >= 0.01 || x >= 1.0 || stage != last.1 {
            last = (x, stage.to_string());
            let _ = progress.call2(&JsValue::NULL, &JsValue::from_f64(x), &JsValue::from_str(stage));
        }
    }
}

/// The Cage generation panel's inputs, one JS object (the worker's `CageGenArgs`): the character
/// file, the skeleton (`nodes` #N×3, `edges` #E×2, `radii` #N or empty), its bending nodes
/// (`bending` #B×2: branch id, t) and the settings (`seeds` and their circle radius `radiusFrac`
/// as a fraction of the max ball; `symmetry`).
#[derive(Tsify, Deserialize)]
#[tsify(from_wasm_abi)]
#[serde(rename_all = "camelCase")]
pub struct CageGenArgs {
    #[tsify(type = "ArrayBuffer")]
    #[serde(with = "serde_bytes")]
    pub mesh_bytes: Vec<u8>,
    pub mesh_name: String,
    #[tsify(type = "Float64Array")]
    pub nodes: Vec<f64>,
    #[tsify(type = "Uint32Array")]
    pub edges: Vec<u32>,
    #[tsify(type = "Float64Array")]
    pub radii: Vec<f64>,
    #[tsify(type = "Float64Array")]
    pub bending: Vec<f64>,
    pub sides: usize,
    pub seeds: usize,
    pub radius_frac: f64,
    pub symmetry: Symmetry,
}

/// Symmetry of the generated cage: detect a plane (`auto`) or none (`off`).
#[derive(Tsify, Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
pub enum Symmetry {
    Auto,
    Off,
}

/// The base complex (Generate); [`cage_sections`] gives the preview's sections from the same
/// inputs. `progress(fraction, stage)` with stages "field", "symmetry plane", "control nodes",
/// "sections", "symmetry", "tubes", "branch joints", "assemble", "done".
///
/// Results: [`CageBase`] and [`CageSections`] (core/wasm/src/results.rs).
#[wasm_bindgen(js_name = cageGen)]
pub fn cage_gen(args: CageGenArgs, progress: &js_sys::Function) -> Result<CageBase, JsError> {
    base(&args.mesh_bytes, &args.mesh_name, &inputs(&args)?, progress)
}

/// The sections `cageGen` would cut with the same inputs (the panel's preview), without the cage.
#[wasm_bindgen(js_name = cageSections)]
pub fn cage_sections(args: CageGenArgs, progress: &js_sys::Function) -> Result<CageSections, JsError> {
    sections(&args.mesh_bytes, &args.mesh_name, &inputs(&args)?, progress)
}

fn inputs(a: &CageGenArgs) -> Result<Inputs, JsError> {
    let err = |m: String| JsError::new(&m);
    let (nodes, edges, radii, bending) = (&a.nodes, &a.edges, &a.radii, &a.bending);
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
        let node = cagelab_skeleton::bending::at(&skel, &bs, c[0] as u32, c[1])
            .map_err(|e| err(format!("bending node {}: {e}", i + 1)))?;
        bn.push(node);
    }
    let symmetry = match a.symmetry {
        Symmetry::Auto => SymmetryMode::Auto,
        Symmetry::Off => SymmetryMode::Off,
    };
    let opts = BaseOptions { sides: a.sides, seeds: a.seeds, radius_frac: a.radius_frac, symmetry, ..Default::default() };
    let key: Key =
        (a.mesh_name.clone(), a.mesh_bytes.len(), nodes.iter().map(|x| x.to_bits()).collect(), edges.to_vec());
    Ok(Inputs { skel, bending: bn, opts, key })
}

fn base(mesh_bytes: &[u8], mesh_name: &str, inp: &Inputs, progress: &js_sys::Function) -> Result<CageBase, JsError> {
    let now = js_sys::Date::now;
    let mut cb = stage_progress(progress);
    let t0 = now();
    with_field(mesh_bytes, mesh_name, inp, &mut cb, |mesh, field, opts, detected, built| {
        let t1 = now();
        let base = if built { 0.8 } else { 0.0 };
        let mut cb = stage_progress(progress);
        let bc = base_complex(mesh, &inp.skel, field, &inp.bending, opts, &mut |st, f| cb(base + (1.0 - base) * f, st))
            .map_err(|e| JsError::new(&e.to_string()))?;
        let t2 = now();
        let (sec, bend) = section_arrays(&bc.sections, bc.control_nodes.iter().map(|c| c.kind));
        let mut rep = bc.report.clone();
        if let Some(d) = detected {
            rep.symmetry_plane = Some(d.plane);
            rep.symmetry_error = Some(d.error);
        }
        rep.stage_ms = vec![("field".into(), t1 - t0), ("base_complex".into(), t2 - t1)];
        Ok(CageBase {
            obj: bc.cage.to_obj(),
            vertices: bc.cage.num_vertices() as u32,
            faces: bc.cage.polygons.len() as u32,
            sides: opts.sides as u32,
            sections: sec,
            section_is_bending: bend,
            field_ms: t1 - t0,
            base_ms: t2 - t1,
            warnings: rep.warnings.clone(),
            report: rep.into(),
        })
    })
}

fn sections(mesh_bytes: &[u8], mesh_name: &str, inp: &Inputs, progress: &js_sys::Function) -> Result<CageSections, JsError> {
    let now = js_sys::Date::now;
    let mut cb = stage_progress(progress);
    let t0 = now();
    with_field(mesh_bytes, mesh_name, inp, &mut cb, |mesh, field, opts, _, _| {
        let t1 = now();
        let pv = preview_sections(mesh, &inp.skel, field, &inp.bending, opts).map_err(|e| JsError::new(&e.to_string()))?;
        let (sec, bend) = section_arrays(&pv.sections, pv.control_nodes.iter().map(|c| c.kind));
        Ok(CageSections {
            sections: sec,
            section_is_bending: bend,
            sides: opts.sides as u32,
            warnings: pv.warnings.clone(),
            field_ms: t1 - t0,
            ms: now() - t1,
        })
    })
}
