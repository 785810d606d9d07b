//! `cagelab weights --coords mvc|green|qmvc|harmonic MESH CAGE -o W.txt`: bind a character to a cage and write the
//! CageLab weight file (one row per mesh vertex; MVC: #C columns; Green: #C φ then #F ψ columns).

use crate::args::Args;
use cagelab_coords::{enclosure, weights_file, Cage, CoordsKind};
use cagelab_mesh::io;

pub fn run(a: Args) -> Result<(), String> {
    let kind = coords_kind(&a)?;
    let mesh_path = a.pos(0, "MESH")?;
    let cage_path = a.pos(1, "CAGE")?;
    let out = a.out()?;
    let mesh = io::read_path(mesh_path).map_err(|e| format!("{mesh_path}: {e}"))?;
    let cage = Cage::read_path(cage_path).map_err(|e| format!("{cage_path}: {e}"))?;
    warn_outside(&cage, &mesh.positions);
    let t0 = std::time::Instant::now();
    let w = compute(kind, &cage, &mesh.positions)?;
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    let cols = kind.columns(cage.num_vertices(), cage.num_triangles());
    std::fs::write(out, weights_file::write(&w, cols)).map_err(|e| format!("{out}: {e}"))?;
    println!(
        "{} weights: {} rows × {} columns written to {out} ({ms:.0} ms)",
        kind.name(),
        mesh.num_vertices(),
        cols
    );
    Ok(())
}

/// `--coords mvc|green|qmvc|harmonic|harmonic` (default mvc).
pub fn coords_kind(a: &Args) -> Result<CoordsKind, String> {
    let s = a.flag("--coords").unwrap_or("mvc");
    CoordsKind::parse(s).ok_or_else(|| format!("--coords: `{s}` is not one of mvc, green, qmvc, harmonic"))
}

pub fn compute(kind: CoordsKind, cage: &Cage, pts: &[glam::DVec3]) -> Result<Vec<f64>, String> {
    cagelab_coords::bind(kind, cage, pts, &mut |_| {}).map_err(|e| e.to_string())
}

pub fn warn_outside(cage: &Cage, pts: &[glam::DVec3]) {
    let n = enclosure::count_outside(cage, pts, &mut |_| {});
    if n > 0 {
        eprintln!(
            "warning: {n} of {} mesh vertices ({:.1} %) are outside the cage",
            pts.len(),
            100.0 * n as f64 / pts.len().max(1) as f64
        );
    }
}
