//! `cagelab deform --coords mvc|green|qmvc|harmonic MESH CAGE DEFORMED_CAGE -o OUT.obj`: bind MESH to CAGE, pose the cage
//! as DEFORMED_CAGE (same vertices, same order) and write the deformed mesh as OBJ.

use crate::args::Args;
use crate::cmd::weights::{compute, coords_kind, warn_outside};
use cagelab_coords::{deform, Cage};
use cagelab_mesh::{io, TriMesh};

pub fn run(a: Args) -> Result<(), String> {
    let kind = coords_kind(&a)?;
    let mesh_path = a.pos(0, "MESH")?;
    let cage_path = a.pos(1, "CAGE")?;
    let posed_path = a.pos(2, "DEFORMED_CAGE")?;
    let out = a.out()?;
    let mesh = io::read_path(mesh_path).map_err(|e| format!("{mesh_path}: {e}"))?;
    let cage = Cage::read_path(cage_path).map_err(|e| format!("{cage_path}: {e}"))?;
    let posed = Cage::read_path(posed_path).map_err(|e| format!("{posed_path}: {e}"))?;
    if posed.num_vertices() != cage.num_vertices() {
        return Err(format!(
            "the deformed cage {posed_path} has {} vertices but the cage {cage_path} has {}; \
             they must have the same vertices in the same order",
            posed.num_vertices(),
            cage.num_vertices()
        ));
    }
    if posed.triangles != cage.triangles {
        eprintln!("warning: the deformed cage's faces differ from the cage's; only its vertex positions are used");
    }
    warn_outside(&cage, &mesh.positions);
    let t0 = std::time::Instant::now();
    let w = compute(kind, &cage, &mesh.positions)?;
    let bind_ms = t0.elapsed().as_secs_f64() * 1e3;
    let moved = deform::deform_cage(kind, &w, &cage, &posed.positions).map_err(|e| e.to_string())?;
    let result = TriMesh::new(moved, mesh.triangles.clone());
    std::fs::write(out, io::obj::write(&result)).map_err(|e| format!("{out}: {e}"))?;
    println!("{} deformation of {} vertices written to {out} (bind {bind_ms:.0} ms)", kind.name(), mesh.num_vertices());
    Ok(())
}
