//! The app's exports from flat inputs (what the browser holds): the .glb with morph targets and
//! one OBJ / PLY per keyframe, baking every key with the app's deformer. Poses are K×C×3
//! (key-major, then cage vertex, then xyz); weights column-major f32 cols × rows, as the bind
//! pool assembles them. Heavy parts (binding when no weights are given, baking) report progress.

use crate::animation::unflatten;
use crate::bake::{bake, parse_coords, Weights};
use crate::frames::{frame_files, FrameFormat};
use crate::gltf_export::{write_glb, GlbCage, GlbScene};
use crate::Interpolation;
use cagelab_coords::Cage;
use cagelab_mesh::{io, DVec3, TriMesh};

/// Character, rest cage, keyframe times (sorted as given — checked), poses K × #C, baked keys K × #V.
struct Baked {
    mesh: TriMesh,
    cage: Cage,
    poses: Vec<Vec<DVec3>>,
    keys: Vec<Vec<DVec3>>,
}

/// What an export takes, as the app holds it.
/// * `mesh_bytes`, `mesh_name`: the character's file;
/// * `weights`: column-major f32 (cols × rows) bound to `cage`, or None to bind here;
/// * `kind`: mvc | green | none; `cage`: the rest cage;
/// * `times`: #K keyframe times (increasing); `poses`: K×C×3 absolute cage poses, key-major.
pub struct ExportInput<'a> {
    pub mesh_bytes: &'a [u8],
    pub mesh_name: &'a str,
    pub weights: Option<Vec<f32>>,
    pub kind: &'a str,
    pub cage: Cage,
    pub times: &'a [f64],
    pub poses: &'a [f64],
}

fn bake_inputs(input: ExportInput, progress: &mut dyn FnMut(f64)) -> Result<Baked, String> {
    let ExportInput { mesh_bytes, mesh_name, weights, kind, cage, times, poses } = input;
    let kind = parse_coords(kind).map_err(|e| e.to_string())?;
    let mesh = io::read_bytes(mesh_bytes, mesh_name).map_err(|e| e.to_string())?;
    let c = cage.num_vertices();
    if times.is_empty() {
        return Err("The animation has no keyframes: add one first.".into());
    }
    let poses = unflatten(poses, times.len(), c).map_err(|e| e.to_string())?;
    // Same rules as a loaded animation file (finite, ≥ 0, increasing; no two keys at one time).
    let anim = crate::Animation::from_poses(times.to_vec(), &poses, &cage.positions).map_err(|e| e.to_string())?;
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

/// The .glb bytes (see [`crate::gltf_export`]). `interp`: linear | smooth; `with_cage` adds the
/// cage as a second animated mesh.
pub fn export_glb_bytes(input: ExportInput, interp: &str, with_cage: bool, progress: &mut dyn FnMut(f64)) -> Result<Vec<u8>, String> {
    let interpolation =
        Interpolation::parse(interp).ok_or_else(|| format!("Unknown interpolation `{interp}` (use linear or smooth)."))?;
    let (name, times) = (stem(input.mesh_name), input.times.to_vec());
    let b = bake_inputs(input, progress)?;
    let scene = GlbScene {
        name,
        mesh: b.mesh,
        keys: b.keys,
        times,
        interpolation,
        cage: with_cage.then_some(GlbCage { rest: b.cage, keys: b.poses }),
        normals: true,
    };
    write_glb(&scene).map_err(|e| e.to_string())
}

/// (file name, bytes) per keyframe: character `<prefix><time>.<ext>` then cage `<prefix>cage_<time>.<ext>`.
pub fn export_frame_files(
    input: ExportInput,
    format: &str,
    prefix: &str,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<(String, Vec<u8>)>, String> {
    let format = FrameFormat::parse(format).ok_or_else(|| format!("Unknown frame format `{format}` (use obj or ply)."))?;
    if prefix.contains(['/', '\\']) {
        return Err("The file name prefix cannot contain / or \\.".into());
    }
    let times = input.times;
    let b = bake_inputs(input, progress)?;
    frame_files(prefix, times, &b.mesh, &b.keys, &b.cage, &b.poses, format).map_err(|e| e.to_string())
}

/// "beast.obj" → "beast" (the glTF scene and mesh name).
fn stem(name: &str) -> String {
    let base = name.rsplit(['/', '\\']).next().unwrap_or(name);
    let s = base.rsplit_once('.').map_or(base, |(s, _)| s);
    if s.is_empty() { "character".into() } else { s.into() }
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

    /// The octahedron in the cube with `weights`, `kind`, keys at `times` with `poses`.
    fn input<'a>(mesh: &'a [u8], weights: Option<Vec<f32>>, kind: &'a str, times: &'a [f64], poses: &'a [f64]) -> ExportInput<'a> {
        let (p, s, i) = cube();
        ExportInput { mesh_bytes: mesh, mesh_name: "octa.obj", weights, kind, cage: Cage::from_flat(&p, &s, &i).unwrap(), times, poses }
    }

    #[test]
    fn glb_and_frames_from_flat_arrays() {
        let (p, _, _) = cube();
        let mut poses = p.clone();
        poses.extend(p.iter().map(|x| x * 1.5));
        let o = octa_obj();
        let glb = export_glb_bytes(input(&o, None, "mvc", &[0.0, 1.0], &poses), "smooth", true, &mut |_| {}).unwrap();
        assert_eq!(&glb[..4], b"glTF");
        let files = export_frame_files(input(&o, None, "green", &[0.0, 1.0], &poses), "obj", "w", &mut |_| {}).unwrap();
        assert_eq!(files.iter().map(|f| f.0.as_str()).collect::<Vec<_>>(), ["w0.obj", "w1.obj", "wcage_0.obj", "wcage_1.obj"]);
        // Scaling the cage by 1.5 scales the character by 1.5 (affine reproduction).
        let m = io::read_bytes(&files[1].1, "x.obj").unwrap();
        assert!((m.positions[0] - DVec3::new(0.75, 0.0, 0.0)).length() < 1e-5);
        let e = |r: Result<Vec<u8>, String>| r.unwrap_err();
        let glb = |i: ExportInput, interp: &str| export_glb_bytes(i, interp, false, &mut |_| {});
        assert!(e(glb(input(&o, None, "mvc", &[], &[]), "linear")).contains("no keyframes"));
        assert!(e(glb(input(&o, None, "mvc", &[0.0, 1.0], &poses[3..]), "linear")).contains("numbers"));
        assert!(e(glb(input(&o, None, "mvc", &[1.0, 0.0], &poses), "linear")).contains("increasing"));
        assert!(e(glb(input(&o, Some(vec![0.0; 5]), "mvc", &[0.0, 1.0], &poses), "linear")).contains("weights"));
        assert!(e(glb(input(&o, None, "mvc", &[0.0, 1.0], &poses), "cubic")).contains("interpolation"));
        assert_eq!(stem("a/b/beast.obj"), "beast");
    }
}
