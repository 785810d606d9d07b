//! The worker-side API: heavy work runs here, off the UI thread. Results are plain JS objects
//! with typed arrays (transferable).

use cagelab_coords::layout::to_columns_f32;
use cagelab_coords::{enclosure, green, mvc, Cage, CoordsKind};
use cagelab_mesh::{io, topology, TriMesh};
use js_sys::{Float32Array, Float64Array, Uint32Array};
use wasm_bindgen::prelude::*;

use crate::cage_arg::CageArrays;
use crate::results::{BenchBind, FieldBuilt, FieldTrace, MeshInfo, ParsedCage, ParsedMesh, ParsedSkeleton, SliceData};
use cagelab_edit::mesh_payload::MeshPayload;

/// Facts about a mesh for the info panel.
pub fn mesh_info(mesh: &TriMesh) -> MeshInfo {
    let t = topology::analyze(mesh);
    let (lo, hi) = mesh.bbox();
    MeshInfo {
        vertices: t.vertices as u32,
        faces: t.faces as u32,
        edges: t.edges as u32,
        bbox_min: lo.to_array().to_vec(),
        bbox_max: hi.to_array().to_vec(),
        closed: t.closed,
        manifold: t.manifold,
        oriented: t.oriented,
        components: t.components as u32,
        genus: t.genus.map(|g| g as u32),
        warnings: t.warnings(),
    }
}

/// Parse a mesh file (a user-facing message when it cannot be read).
#[wasm_bindgen(js_name = parseMesh)]
pub fn parse_mesh(bytes: &[u8], name: &str) -> Result<ParsedMesh, JsError> {
    let mesh = io::read_bytes(bytes, name).map_err(|e| JsError::new(&e.to_string()))?;
    let p = MeshPayload::new(&mesh);
    let (lo, hi) = mesh.bbox();
    let pos: Vec<f64> = mesh.positions.iter().flat_map(|q| q.to_array()).collect();
    let bbox = [lo.x as f32, lo.y as f32, lo.z as f32, hi.x as f32, hi.y as f32, hi.z as f32];
    Ok(ParsedMesh {
        vertices: Float32Array::from(&p.vertices[..]),
        triangles: Uint32Array::from(&p.triangles[..]),
        edges: Uint32Array::from(&p.edges[..]),
        positions: Float64Array::from(&pos[..]),
        bbox: Float32Array::from(&bbox[..]),
        info: mesh_info(&mesh),
    })
}

/// Progress callback into JS (`f(fraction)`), called at most ~100 times.
pub(crate) fn js_progress(f: &js_sys::Function) -> impl FnMut(f64) + '_ {
    let mut last = -1.0;
    move |x: f64| {
        if x - last >= 0.01 || x >= 1.0 {
            last = x;
            let _ = f.call1(&JsValue::NULL, &JsValue::from_f64(x));
        }
    }
}

/// Parse a cage file. `outside` counts character vertices outside the cage (generalized winding
/// number < 0.5) when character bytes are given.
#[wasm_bindgen(js_name = parseCage)]
pub fn parse_cage(bytes: &[u8], name: &str, mesh_bytes: Option<Vec<u8>>, mesh_name: Option<String>) -> Result<ParsedCage, JsError> {
    let cage = Cage::read_bytes(bytes, name).map_err(|e| JsError::new(&e.to_string()))?;
    let (pos, sizes, idx) = cage.to_flat();
    let outside = match (mesh_bytes, mesh_name) {
        (Some(b), Some(n)) => {
            let mesh = io::read_bytes(&b, &n).map_err(|e| JsError::new(&e.to_string()))?;
            Some(enclosure::count_outside(&cage, &mesh.positions, &mut |_| {}) as u32)
        }
        _ => None,
    };
    Ok(ParsedCage {
        positions: Float64Array::from(&pos[..]),
        sizes: Uint32Array::from(&sizes[..]),
        indices: Uint32Array::from(&idx[..]),
        vertices: cage.num_vertices() as u32,
        polygons: cage.polygons.len() as u32,
        triangles: cage.num_triangles() as u32,
        closed_error: cage.check_closed().err().map(|e| e.to_string()),
        outside,
    })
}

/// CageLab weight text (one row per character vertex) from column-major f32 weights (cols × rows).
#[wasm_bindgen(js_name = weightsText)]
pub fn weights_text(wt: &[f32], rows: usize, cols: usize) -> Result<String, JsError> {
    if wt.len() != rows * cols {
        return Err(JsError::new("weight matrix size does not match rows × columns"));
    }
    let mut w = vec![0f64; rows * cols];
    for r in 0..rows {
        for c in 0..cols {
            w[r * cols + c] = wt[c * rows + r] as f64;
        }
    }
    Ok(cagelab_coords::weights_file::write(&w, cols))
}

/// Read a CageLab weight file for a character with `rows` vertices and the given coordinates
/// (`cols` columns). Returns column-major f32 (cols × rows); clear message on wrong counts.
#[wasm_bindgen(js_name = parseWeights)]
pub fn parse_weights(text: &str, rows: usize, cols: usize, kind: &str) -> Result<Float32Array, JsError> {
    let kind = CoordsKind::parse(kind).ok_or_else(|| JsError::new("unknown coordinates"))?;
    let w = cagelab_coords::weights_file::read(text, rows, cols, kind).map_err(|e| JsError::new(&e.to_string()))?;
    let wt = to_columns_f32(&w, rows, cols);
    Ok(Float32Array::from(&wt[..]))
}

/// Benchmark: bind the character to the cage with the scalar reference MVC (Ju et al. 2005, the
/// baseline), the optimised MVC and Green, in this worker, one thread (milliseconds); Green only
/// when `with_green`.
#[wasm_bindgen(js_name = benchBind)]
pub fn bench_bind(mesh_bytes: &[u8], mesh_name: &str, cage_bytes: &[u8], cage_name: &str, with_green: bool) -> Result<BenchBind, JsError> {
    let mesh = io::read_bytes(mesh_bytes, mesh_name).map_err(|e| JsError::new(&e.to_string()))?;
    let cage = Cage::read_bytes(cage_bytes, cage_name).map_err(|e| JsError::new(&e.to_string()))?;
    let now = js_sys::Date::now;
    let t = now();
    let r = mvc::mvc_reference(&cage, &mesh.positions, &mut |_| {}).map_err(|e| JsError::new(&e.to_string()))?;
    let reference = now() - t;
    let t = now();
    let m = mvc::mvc(&cage, &mesh.positions, &mut |_| {}).map_err(|e| JsError::new(&e.to_string()))?;
    let mvc = now() - t;
    let green = if with_green {
        let t = now();
        let _ = green::green(&cage, &mesh.positions, &mut |_| {}).map_err(|e| JsError::new(&e.to_string()))?;
        Some(now() - t)
    } else {
        None
    };
    Ok(BenchBind { rows: mesh.num_vertices() as u32, reference, mvc, entries: (r.len() + m.len()) as u32 / 2, green })
}

/// A posed cage as text, keeping its polygons: `format` "obj" | "off" | "ply" (ASCII).
#[wasm_bindgen(js_name = cageText)]
pub fn cage_text(cage: &CageArrays, format: &str) -> Result<String, JsError> {
    let cage = cage.to_cage()?;
    Ok(match format {
        "obj" => cage.to_obj(),
        "off" => cage.to_off(),
        "ply" => cage.to_ply(),
        _ => return Err(JsError::new("cage format must be obj, off or ply")),
    })
}

/// Skeleton result for the viewer, with radii and suggested bending nodes.
fn skeleton_object(s: &cagelab_skeleton::Skeleton, q: &cagelab_mesh::query::MeshQuery) -> Result<ParsedSkeleton, JsError> {
    use cagelab_skeleton::{bending, radius};
    use cagelab_edit::skeleton_edit::Doc;
    // Nodes far outside the character are refused first (every later step scales with the bones).
    let (lo, hi) = q.mesh().bbox();
    cagelab_skeleton::bounds::check_near_box(s, lo, hi).map_err(|e| JsError::new(&e.to_string()))?;
    // A rig: straight bones become polylines (spacing half the local radius), then r is sampled.
    let s = match s.radii {
        Some(_) => s.clone(),
        None => radius::resample_by_radius(s, q, 0.5, q.mesh().bbox_diagonal() / 400.0).map_err(|e| JsError::new(&e.to_string()))?,
    };
    let s = if s.radii.is_some() { s } else { radius::with_radii(&s, q) };
    let outside: Vec<bool> = s.nodes.iter().map(|p| !q.is_inside(*p)).collect();
    let bn = bending::suggest_inside(&s, q, &bending::SuggestOptions::default()).unwrap_or_default();
    Ok(ParsedSkeleton::from(&Doc::new(s, &bn, Some(outside), None)))
}

/// Automatic curve skeleton of the character (`resolution` voxels along the longest side,
/// `prune` spur scale), with radii and suggested bending nodes.
#[wasm_bindgen(js_name = autoSkeleton)]
pub fn auto_skeleton(mesh_bytes: &[u8], mesh_name: &str, resolution: usize, prune: f64, progress: &js_sys::Function) -> Result<ParsedSkeleton, JsError> {
    let mesh = io::read_bytes(mesh_bytes, mesh_name).map_err(|e| JsError::new(&e.to_string()))?;
    let q = cagelab_mesh::query::MeshQuery::new(&mesh);
    let opts = cagelab_skeleton::auto::AutoOptions { resolution, prune, ..Default::default() };
    let mut cb = js_progress(progress);
    let s = cagelab_skeleton::auto::skeletonize_with(&mesh, &q, &opts, &mut cb).map_err(|e| JsError::new(&e.to_string()))?;
    skeleton_object(&s, &q)
}

/// Import a skeleton file (.tgf, .skel, .cg, glTF skin) for the character; rig bones are
/// resampled by the local radius.
#[wasm_bindgen(js_name = parseSkeleton)]
pub fn parse_skeleton(bytes: &[u8], name: &str, mesh_bytes: &[u8], mesh_name: &str) -> Result<ParsedSkeleton, JsError> {
    let mesh = io::read_bytes(mesh_bytes, mesh_name).map_err(|e| JsError::new(&e.to_string()))?;
    let q = cagelab_mesh::query::MeshQuery::new(&mesh);
    let s = cagelab_skeleton::io::read_bytes(bytes, name).map_err(|e| JsError::new(&e.to_string()))?;
    skeleton_object(&s, &q)
}

/// A skeleton restored from a project: nodes (#N×3), edges (#E×2) and radii (#N, or empty to
/// measure them on the character). Checked like a file (indices in range, finite numbers).
#[wasm_bindgen(js_name = skeletonFromArrays)]
pub fn skeleton_from_arrays(nodes: &[f64], edges: &[u32], radii: &[f64], mesh_bytes: &[u8], mesh_name: &str) -> Result<ParsedSkeleton, JsError> {
    let mesh = io::read_bytes(mesh_bytes, mesh_name).map_err(|e| JsError::new(&e.to_string()))?;
    let q = cagelab_mesh::query::MeshQuery::new(&mesh);
    let n = nodes.len() / 3;
    if !nodes.len().is_multiple_of(3) || n == 0 || !edges.len().is_multiple_of(2) || (!radii.is_empty() && radii.len() != n) {
        return Err(JsError::new("skeleton arrays have inconsistent sizes"));
    }
    if nodes.iter().chain(radii).any(|x| !x.is_finite()) {
        return Err(JsError::new("skeleton has a number that is not finite"));
    }
    if let Some(&e) = edges.iter().find(|&&e| e as usize >= n) {
        return Err(JsError::new(&format!("skeleton edge refers to node {e}, but there are {n} nodes")));
    }
    let s = cagelab_skeleton::Skeleton {
        nodes: nodes.chunks_exact(3).map(|p| cagelab_mesh::DVec3::new(p[0], p[1], p[2])).collect(),
        edges: edges.chunks_exact(2).map(|e| [e[0], e[1]]).collect(),
        radii: (!radii.is_empty()).then(|| radii.to_vec()),
    };
    skeleton_object(&s, &q)
}

/// A skeleton (`nodes` #N×3, `edges` #E×2) as the text of `format` ("skel", "cg" or "tgf"): Save
/// skeleton on a page without a 3D view (with one, the viewer's Skeleton tool writes its own edit).
/// Errors: inconsistent arrays, unknown format.
#[wasm_bindgen(js_name = skeletonText)]
pub fn skeleton_text(nodes: &[f64], edges: &[u32], format: &str) -> Result<String, JsError> {
    if !nodes.len().is_multiple_of(3) || !edges.len().is_multiple_of(2) {
        return Err(JsError::new("skeleton arrays have inconsistent sizes"));
    }
    let s = cagelab_skeleton::Skeleton::new(
        nodes.chunks_exact(3).map(|p| cagelab_mesh::DVec3::new(p[0], p[1], p[2])).collect(),
        edges.chunks_exact(2).map(|e| [e[0], e[1]]).collect(),
    );
    s.validate().map_err(|e| JsError::new(&e.to_string()))?;
    cagelab_skeleton::io::write_str(&s, &format!("skeleton.{format}")).map_err(|e| JsError::new(&e.to_string()))
}

thread_local! {
    /// The last guiding field built in this worker, with the character's bbox (for slices).
    static FIELD: std::cell::RefCell<Option<(cagelab_field::Field, cagelab_mesh::DVec3, cagelab_mesh::DVec3)>> = const { std::cell::RefCell::new(None) };
}

/// Build the harmonic guiding field of the character for the skeleton (`nodes` #N×3, `edges`
/// #E×2) and keep it in this worker; returns its figures and warnings.
#[wasm_bindgen(js_name = fieldBuild)]
pub fn field_build(mesh_bytes: &[u8], mesh_name: &str, nodes: &[f64], edges: &[u32], progress: &js_sys::Function) -> Result<FieldBuilt, JsError> {
    let mesh = io::read_bytes(mesh_bytes, mesh_name).map_err(|e| JsError::new(&e.to_string()))?;
    let s = cagelab_skeleton::Skeleton::new(
        nodes.chunks_exact(3).map(|c| cagelab_mesh::DVec3::new(c[0], c[1], c[2])).collect(),
        edges.chunks_exact(2).map(|e| [e[0], e[1]]).collect(),
    );
    let mut cb = js_progress(progress);
    let f = cagelab_field::Field::build(&mesh, &s, &cagelab_field::FieldOptions::default(), &mut cb)
        .map_err(|e| JsError::new(&e.to_string()))?;
    let out = FieldBuilt { stats: format!("{:?}", f.stats()), warnings: f.warnings().iter().map(|w| w.to_string()).collect() };
    let (lo, hi) = mesh.bbox();
    FIELD.with(|c| *c.borrow_mut() = Some((f, lo, hi)));
    Ok(out)
}

/// Slice of the stored field orthogonal to `axis` at fraction `t` (see `field_view`).
#[wasm_bindgen(js_name = fieldSlice)]
pub fn field_slice(axis: usize, t: f64, res: usize) -> Result<SliceData, JsError> {
    FIELD.with(|c| {
        let c = c.borrow();
        let (f, lo, hi) = c.as_ref().ok_or_else(|| JsError::new("compute the field first"))?;
        let v = cagelab_edit::field_view::slice_view(f, *lo, *hi, axis, t, res.clamp(16, 1024));
        Ok(SliceData {
            tri_vertices: Float32Array::from(&v.tri_vertices[..]),
            tri_indices: Uint32Array::from(&v.tri_indices[..]),
            iso_vertices: Float32Array::from(&v.iso_vertices[..]),
            iso_indices: Uint32Array::from(&v.iso_indices[..]),
            plane: Float32Array::from(&v.plane[..]),
        })
    })
}

/// Integral line of the stored field from `p` to the skin.
#[wasm_bindgen(js_name = fieldTrace)]
pub fn field_trace(x: f64, y: f64, z: f64) -> Result<FieldTrace, JsError> {
    FIELD.with(|c| {
        let c = c.borrow();
        let (f, _, _) = c.as_ref().ok_or_else(|| JsError::new("compute the field first"))?;
        let tr = f.trace(cagelab_mesh::DVec3::new(x, y, z));
        let path: Vec<f64> = tr.path.iter().flat_map(|p| p.to_array()).collect();
        Ok(FieldTrace { path: Float64Array::from(&path[..]), status: format!("{:?}", tr.status) })
    })
}
