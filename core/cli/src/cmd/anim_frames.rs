//! `cagelab anim-frames --coords mvc|green|qmvc|harmonic|none MESH CAGE ANIM.txt --format obj|ply --prefix P -o DIR`:
//! one file per keyframe for the deformed character (`P<time>.<ext>`) and the posed cage
//! (`Pcage_<time>.<ext>`, polygons kept), as CageLab's Export Character / Export Cage.

use crate::args::Args;
use crate::cmd::export_gltf::load_and_bake;
use cagelab_anim::frames::{frame_files, FrameFormat};

pub fn run(a: Args) -> Result<(), String> {
    let dir = std::path::Path::new(a.out()?);
    let f = a.flag("--format").unwrap_or("obj");
    let format = FrameFormat::parse(f).ok_or_else(|| format!("--format: `{f}` is not one of obj, ply"))?;
    let prefix = a.flag("--prefix").unwrap_or("");
    if prefix.contains(['/', '\\']) {
        return Err("--prefix: a file name prefix, without folders (use -o DIR for the folder)".into());
    }
    let t0 = std::time::Instant::now();
    let b = load_and_bake(&a)?;
    let files = frame_files(prefix, &b.times, &b.mesh, &b.keys, &b.cage, &b.poses, format).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut bytes = 0;
    for (name, data) in &files {
        let p = dir.join(name);
        std::fs::write(&p, data).map_err(|e| format!("{}: {e}", p.display()))?;
        bytes += data.len();
    }
    println!(
        "{} files ({} keys × character + cage, {bytes} bytes) written to {} ({:.0} ms)",
        files.len(),
        b.times.len(),
        dir.display(),
        t0.elapsed().as_secs_f64() * 1e3
    );
    Ok(())
}
