//! `cagelab bending MESH SKELETON -o BN.txt [--smooth S] [--threshold T] [--extrema | --steepest]`:
//! suggested bending nodes (thesis §4.2), one per line `branch_id t x y z`.

use crate::args::Args;
use cagelab_mesh::query::MeshQuery;
use cagelab_skeleton::{bending, branches, io, radius};

pub fn run(a: Args) -> Result<(), String> {
    let mesh_path = a.pos(0, "MESH")?;
    let skel_path = a.pos(1, "SKELETON")?;
    let out = a.out()?;
    let d = bending::SuggestOptions::default();
    let opts = bending::SuggestOptions {
        smoothing: a.num("--smooth", d.smoothing)?,
        threshold: a.num("--threshold", d.threshold)?,
        criterion: if a.switch("--steepest") {
            bending::Criterion::Steepest
        } else if a.switch("--extrema") {
            bending::Criterion::Extrema
        } else {
            bending::Criterion::Both
        },
        ..d
    };
    let mesh = cagelab_mesh::io::read_path(mesh_path).map_err(|e| e.to_string())?;
    let mut s = io::read_path(skel_path).map_err(|e| e.to_string())?;
    let t0 = std::time::Instant::now();
    let q = MeshQuery::new(&mesh);
    if s.radii.is_none() {
        // a rig: straight bones become polylines (spacing half the local radius), then r is sampled
        s = radius::resample_by_radius(&s, &q, 0.5, mesh.bbox_diagonal() / 400.0).map_err(|e| e.to_string())?;
    } else {
        let (lo, hi) = mesh.bbox();
        cagelab_skeleton::bounds::check_near_box(&s, lo, hi).map_err(|e| e.to_string())?;
    }
    let bn = bending::suggest_inside(&s, &q, &opts).map_err(|e| e.to_string())?;
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    std::fs::write(out, bending::write_txt(&bn)).map_err(|e| format!("cannot write `{out}`: {e}"))?;
    println!("skeleton        {skel_path} ({} nodes, {} branches)", s.nodes.len(), branches::branches(&s).len());
    println!("bending nodes   {}", bn.len());
    for n in &bn {
        println!("  branch {:>3}  t {:.3}  at {:.4} {:.4} {:.4}", n.branch, n.t, n.position.x, n.position.y, n.position.z);
    }
    println!("time            {ms:.1} ms");
    println!("wrote           {out}");
    Ok(())
}
