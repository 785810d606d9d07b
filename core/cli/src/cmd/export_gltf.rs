//! `cagelab export-gltf --coords mvc|green|qmvc|harmonic|none MESH CAGE ANIM.txt -o OUT.glb [--interp linear|smooth]
//! [--with-cage] [--no-normals]`: bind MESH to CAGE, bake every keyframe of the CageLab animation
//! ANIM.txt and write a .glb with one morph target per keyframe and a weights animation.

use crate::args::Args;
use cagelab_anim::bake::{bake, parse_coords, Weights};
use cagelab_anim::gltf_export::{write_glb, GlbCage, GlbScene};
use cagelab_anim::{anim_text, Interpolation};
use cagelab_coords::{Cage, CoordsKind};
use cagelab_mesh::{io, DVec3, TriMesh};

/// What both animation commands load: mesh, rest cage, keyframe times and poses, baked character keys.
pub struct Baked {
    pub mesh: TriMesh,
    pub cage: Cage,
    pub times: Vec<f64>,
    pub poses: Vec<Vec<DVec3>>,
    pub keys: Vec<Vec<DVec3>>,
    pub kind: Option<CoordsKind>,
}

/// Read MESH CAGE ANIM.txt (positionals 0..3) and bake the keys with `--coords` (default mvc).
pub fn load_and_bake(a: &Args) -> Result<Baked, String> {
    let kind = parse_coords(a.flag("--coords").unwrap_or("mvc")).map_err(|e| format!("--coords: {e}"))?;
    let mesh_path = a.pos(0, "MESH")?;
    let cage_path = a.pos(1, "CAGE")?;
    let anim_path = a.pos(2, "ANIM.txt")?;
    let mesh = io::read_path(mesh_path).map_err(|e| format!("{mesh_path}: {e}"))?;
    let cage = Cage::read_path(cage_path).map_err(|e| format!("{cage_path}: {e}"))?;
    let text = std::fs::read_to_string(anim_path).map_err(|e| format!("{anim_path}: {e}"))?;
    let anim = anim_text::read(&text, cage.num_vertices()).map_err(|e| format!("{anim_path}: {e}"))?;
    let poses = anim.poses(&cage.positions).map_err(|e| e.to_string())?;
    if kind.is_some() {
        crate::cmd::weights::warn_outside(&cage, &mesh.positions);
    }
    let keys = bake(&mesh.positions, &cage, kind, Weights::Compute, &poses, &mut |_| {}).map_err(|e| e.to_string())?;
    Ok(Baked { mesh, cage, times: anim.times, poses, keys, kind })
}

pub fn run(a: Args) -> Result<(), String> {
    let out = a.out()?;
    let interp = a.flag("--interp").unwrap_or("linear");
    let interpolation =
        Interpolation::parse(interp).ok_or_else(|| format!("--interp: `{interp}` is not one of linear, smooth"))?;
    let t0 = std::time::Instant::now();
    let b = load_and_bake(&a)?;
    let bake_ms = t0.elapsed().as_secs_f64() * 1e3;
    let name = std::path::Path::new(a.pos(0, "MESH")?)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "character".into());
    let (k, nv) = (b.times.len(), b.mesh.num_vertices());
    let t1 = std::time::Instant::now();
    let scene = GlbScene {
        name,
        mesh: b.mesh,
        keys: b.keys,
        times: b.times,
        interpolation,
        cage: a.switch("--with-cage").then_some(GlbCage { rest: b.cage, keys: b.poses }),
        normals: !a.switch("--no-normals"),
    };
    let bytes = write_glb(&scene).map_err(|e| e.to_string())?;
    let write_ms = t1.elapsed().as_secs_f64() * 1e3;
    std::fs::write(out, &bytes).map_err(|e| format!("{out}: {e}"))?;
    println!(
        "{} keys, {nv} vertices, {} coordinates, {} interpolation{}: {} bytes written to {out} \
         (bind + bake {bake_ms:.0} ms, glb {write_ms:.0} ms)",
        k,
        b.kind.map_or("no", |c| c.name()),
        interpolation.name(),
        if scene.cage.is_some() { ", with cage" } else { "" },
        bytes.len()
    );
    Ok(())
}
