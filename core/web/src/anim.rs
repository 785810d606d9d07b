//! Worker-side animator API (issue 4): CageLab animation text, pose sampling for playback, and the
//! exports (.glb with morph targets, one OBJ / PLY per keyframe). Heavy parts (binding when no weights
//! are given, baking every key) report progress. Arrays are flat: poses and offsets K×C×3 (key-major,
//! then cage vertex, then xyz); weights column-major f32 cols × rows as the bind pool assembles them (`bindRows`).
//!
//! The plain-Rust halves ([`export_glb_bytes`], [`export_frame_files`]) hold the logic; the
//! `#[wasm_bindgen]` wrappers only convert types.

use cagelab_anim::animation::unflatten;
use cagelab_anim::bake::{bake, parse_coords, Weights};
use cagelab_anim::frames::{frame_files, FrameFormat};
use cagelab_anim::gltf_export::{write_glb, GlbCage, GlbScene};
use cagelab_anim::Interpolation;
use cagelab_coords::Cage;
use cagelab_mesh::{io, DVec3, TriMesh};

use crate::cage_view::cage_from_arrays;

/// Character, rest cage, keyframe times (sorted as given — checked), poses K × #C, baked keys K × #V.
struct Baked {
    mesh: TriMesh,
    cage: Cage,
    poses: Vec<Vec<DVec3>>,
    keys: Vec<Vec<DVec3>>,
}

#[allow(clippy::too_many_arguments)]
fn bake_inputs(
    mesh_bytes: &[u8],
    mesh_name: &str,
    weights: Option<Vec<f32>>,
    kind: &str,
    cage_positions: &[f64],
    sizes: &[u32],
    indices: &[u32],
    times: &[f64],
    poses: &[f64],
    progress: &mut dyn FnMut(f64),
) -> Result<Baked, String> {
    let kind = parse_coords(kind).map_err(|e| e.to_string())?;
    let mesh = io::read_bytes(mesh_bytes, mesh_name).map_err(|e| e.to_string())?;
    let cage = cage_from_arrays(cage_positions, sizes, indices).map_err(|e| cagelab_anim::AnimError::invalid(e).to_string())?;
    let c = cage.num_vertices();
    if times.is_empty() {
        return Err("The animation has no keyframes: add one first.".into());
    }
    let poses = unflatten(poses, times.len(), c).map_err(|e| e.to_string())?;
    // Same rules as a loaded animation file (finite, ≥ 0, increasing; no two keys at one time).
    let anim = cagelab_anim::Animation::from_poses(times.to_vec(), &poses, &cage.positions).map_err(|e| e.to_string())?;
    if anim.times != times {
        return Err("The keyframe times must be in increasing order.".into());
    }
    let w = match weights {
        Some(w) if !w.is_empty() => Weights::Columns(w),
        _ => Weights::Compute,
    };
    let keys = bake(&mesh.positions, &cage, kind, w, &poses, progress).map_err(|e| e.to_string())?;
    Ok(Baked { mesh, cage, poses, keys })
}

/// The .glb bytes (see `cagelab_anim::gltf_export`). `interp`: linear | smooth; `with_cage` adds the
/// cage as a second animated mesh.
#[allow(clippy::too_many_arguments)]
pub fn export_glb_bytes(
    mesh_bytes: &[u8],
    mesh_name: &str,
    weights: Option<Vec<f32>>,
    kind: &str,
    cage_positions: &[f64],
    sizes: &[u32],
    indices: &[u32],
    times: &[f64],
    poses: &[f64],
    interp: &str,
    with_cage: bool,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<u8>, String> {
    let interpolation =
        Interpolation::parse(interp).ok_or_else(|| format!("Unknown interpolation `{interp}` (use linear or smooth)."))?;
    let b = bake_inputs(mesh_bytes, mesh_name, weights, kind, cage_positions, sizes, indices, times, poses, progress)?;
    let name = stem(mesh_name);
    let scene = GlbScene {
        name,
        mesh: b.mesh,
        keys: b.keys,
        times: times.to_vec(),
        interpolation,
        cage: with_cage.then_some(GlbCage { rest: b.cage, keys: b.poses }),
        normals: true,
    };
    write_glb(&scene).map_err(|e| e.to_string())
}

/// (file name, bytes) per keyframe: character `<prefix><time>.<ext>` then cage `<prefix>cage_<time>.<ext>`.
#[allow(clippy::too_many_arguments)]
pub fn export_frame_files(
    mesh_bytes: &[u8],
    mesh_name: &str,
    weights: Option<Vec<f32>>,
    kind: &str,
    cage_positions: &[f64],
    sizes: &[u32],
    indices: &[u32],
    times: &[f64],
    poses: &[f64],
    format: &str,
    prefix: &str,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<(String, Vec<u8>)>, String> {
    let format = FrameFormat::parse(format).ok_or_else(|| format!("Unknown frame format `{format}` (use obj or ply)."))?;
    if prefix.contains(['/', '\\']) {
        return Err("The file name prefix cannot contain / or \\.".into());
    }
    let b = bake_inputs(mesh_bytes, mesh_name, weights, kind, cage_positions, sizes, indices, times, poses, progress)?;
    frame_files(prefix, times, &b.mesh, &b.keys, &b.cage, &b.poses, format).map_err(|e| e.to_string())
}

/// "beast.obj" → "beast" (the glTF scene and mesh name).
fn stem(name: &str) -> String {
    let base = name.rsplit(['/', '\\']).next().unwrap_or(name);
    let s = base.rsplit_once('.').map_or(base, |(s, _)| s);
    if s.is_empty() { "character".into() } else { s.into() }
}

#[cfg(target_arch = "wasm32")]
mod bindings {
    use super::*;
    use cagelab_anim::{anim_text, interp, Animation};
    use js_sys::{Array, Float64Array, Object, Reflect, Uint8Array};
    use wasm_bindgen::prelude::*;

    fn set(o: &Object, k: &str, v: impl Into<JsValue>) {
        let _ = Reflect::set(o, &JsValue::from_str(k), &v.into());
    }

    /// Progress callback into JS (`f(fraction)`), called at most ~100 times (as in worker.rs).
    fn js_progress(f: &js_sys::Function) -> impl FnMut(f64) + '_ {
        let mut last = -1.0;
        move |x: f64| {
            if x - last >= 0.01 || x >= 1.0 {
                last = x;
                let _ = f.call1(&JsValue::NULL, &JsValue::from_f64(x));
            }
        }
    }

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

    /// Read a CageLab animation for a cage with `cage_vertices` vertices. Returns `{ times:
    /// Float64Array(K), offsets: Float64Array(K×C×3) }`, sorted by time; throws a line-numbered message.
    #[wasm_bindgen(js_name = parseAnim)]
    pub fn parse_anim(text: &str, cage_vertices: usize) -> Result<Object, JsError> {
        let (a, notes) = anim_text::read_with_notes(text, cage_vertices).map_err(err)?;
        let flat: Vec<f64> = a.offsets.iter().flatten().flat_map(|d| d.to_array()).collect();
        let o = Object::new();
        set(&o, "times", Float64Array::from(&a.times[..]));
        set(&o, "offsets", Float64Array::from(&flat[..]));
        let js_notes = js_sys::Array::new();
        for n in &notes {
            js_notes.push(&JsValue::from_str(n));
        }
        set(&o, "notes", js_notes);
        Ok(o)
    }

    /// The cage (C×3) at time t from K absolute poses (K×C×3). `interp`: linear | smooth.
    #[wasm_bindgen(js_name = animSample)]
    pub fn anim_sample(times: &[f64], poses: &[f64], cage_vertices: usize, t: f64, interp: &str) -> Result<Vec<f64>, JsError> {
        let i = Interpolation::parse(interp)
            .ok_or_else(|| JsError::new(&format!("Unknown interpolation `{interp}` (use linear or smooth).")))?;
        interp::sample_flat(times, poses, cage_vertices, t, i).map_err(err)
    }

    /// The animation as .glb bytes. `weights`: column-major f32 (cols × rows) from the bind pool, or
    /// undefined to bind here; `kind`: mvc | green | none; cage: rest positions (C×3), polygon `sizes`,
    /// flat `indices`; `poses`: K×C×3 absolute; `interp`: linear | smooth.
    #[wasm_bindgen(js_name = exportGlb)]
    #[allow(clippy::too_many_arguments)]
    pub fn export_glb(
        mesh_bytes: &[u8],
        mesh_name: &str,
        weights: Option<Vec<f32>>,
        kind: &str,
        cage_positions: &[f64],
        sizes: &[u32],
        indices: &[u32],
        times: &[f64],
        poses: &[f64],
        interp: &str,
        with_cage: bool,
        progress: &js_sys::Function,
    ) -> Result<Vec<u8>, JsError> {
        let mut cb = js_progress(progress);
        export_glb_bytes(mesh_bytes, mesh_name, weights, kind, cage_positions, sizes, indices, times, poses, interp, with_cage, &mut cb)
            .map_err(|e| JsError::new(&e))
    }

    /// One file per keyframe: `[{ name: string, bytes: Uint8Array }]`, character files then cage files.
    /// `format`: obj | ply; names `<prefix><time>.<ext>` and `<prefix>cage_<time>.<ext>`.
    #[wasm_bindgen(js_name = exportFrames)]
    #[allow(clippy::too_many_arguments)]
    pub fn export_frames(
        mesh_bytes: &[u8],
        mesh_name: &str,
        weights: Option<Vec<f32>>,
        kind: &str,
        cage_positions: &[f64],
        sizes: &[u32],
        indices: &[u32],
        times: &[f64],
        poses: &[f64],
        format: &str,
        prefix: &str,
        progress: &js_sys::Function,
    ) -> Result<Array, JsError> {
        let mut cb = js_progress(progress);
        let files = export_frame_files(mesh_bytes, mesh_name, weights, kind, cage_positions, sizes, indices, times, poses, format, prefix, &mut cb)
            .map_err(|e| JsError::new(&e))?;
        let out = Array::new();
        for (name, bytes) in files {
            let o = Object::new();
            set(&o, "name", name);
            set(&o, "bytes", Uint8Array::from(&bytes[..]));
            out.push(&o);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn octa_obj() -> Vec<u8> {
        b"v 0.5 0 0\nv -0.5 0 0\nv 0 0.5 0\nv 0 -0.5 0\nv 0 0 0.5\nv 0 0 -0.5\nf 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n".to_vec()
    }

    fn cube() -> (Vec<f64>, Vec<u32>, Vec<u32>) {
        let p: Vec<f64> = (0..8).flat_map(|i| [(i & 1) as f64 * 2.0 - 1.0, ((i >> 1) & 1) as f64 * 2.0 - 1.0, ((i >> 2) & 1) as f64 * 2.0 - 1.0]).collect();
        let idx = vec![0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5];
        (p, vec![4; 6], idx)
    }

    #[test]
    fn glb_and_frames_from_flat_arrays() {
        let (p, s, i) = cube();
        let mut poses = p.clone();
        poses.extend(p.iter().map(|x| x * 1.5));
        let glb = export_glb_bytes(&octa_obj(), "octa.obj", None, "mvc", &p, &s, &i, &[0.0, 1.0], &poses, "smooth", true, &mut |_| {}).unwrap();
        assert_eq!(&glb[..4], b"glTF");
        let files = export_frame_files(&octa_obj(), "octa.obj", None, "green", &p, &s, &i, &[0.0, 1.0], &poses, "obj", "w", &mut |_| {}).unwrap();
        assert_eq!(files.iter().map(|f| f.0.as_str()).collect::<Vec<_>>(), ["w0.obj", "w1.obj", "wcage_0.obj", "wcage_1.obj"]);
        // Scaling the cage by 1.5 scales the character by 1.5 (affine reproduction).
        let m = io::read_bytes(&files[1].1, "x.obj").unwrap();
        assert!((m.positions[0] - DVec3::new(0.75, 0.0, 0.0)).length() < 1e-5);
        let e = |r: Result<Vec<u8>, String>| r.unwrap_err();
        assert!(e(export_glb_bytes(&octa_obj(), "o.obj", None, "mvc", &p, &s, &i, &[], &[], "linear", false, &mut |_| {})).contains("no keyframes"));
        assert!(e(export_glb_bytes(&octa_obj(), "o.obj", None, "mvc", &p, &s, &i, &[0.0, 1.0], &poses[3..], "linear", false, &mut |_| {})).contains("numbers"));
        assert!(e(export_glb_bytes(&octa_obj(), "o.obj", None, "mvc", &p, &s, &i, &[1.0, 0.0], &poses, "linear", false, &mut |_| {})).contains("increasing"));
        assert!(e(export_glb_bytes(&octa_obj(), "o.obj", Some(vec![0.0; 5]), "mvc", &p, &s, &i, &[0.0, 1.0], &poses, "linear", false, &mut |_| {})).contains("weights"));
        assert!(e(export_glb_bytes(&octa_obj(), "o.obj", None, "mvc", &p, &s, &i, &[0.0, 1.0], &poses, "cubic", false, &mut |_| {})).contains("interpolation"));
        assert_eq!(stem("a/b/beast.obj"), "beast");
    }
}
