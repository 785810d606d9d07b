//! `cagelab validate MESH CAGE [--clearance C] [--genus G] [--report R.json]`: is CAGE a VALID cage
//! for MESH (issue 16's definition, exact tests)? Prints the figures and the problems; exit status
//! 0 only when VALID (1 when INVALID or on an error).

use crate::args::Args;
use cagelab_cage::validity::{check, ValidityOptions, ValidityReport, DEFAULT_CLEARANCE};
use cagelab_cage::Cage;
use cagelab_mesh::{io, query::MeshQuery};

pub fn run(a: Args) -> Result<(), String> {
    let mesh_path = a.pos(0, "MESH")?;
    let cage_path = a.pos(1, "CAGE")?;
    let clearance: f64 = a.num("--clearance", DEFAULT_CLEARANCE)?;
    if clearance.is_nan() || clearance < 0.0 {
        return Err("--clearance must be a number ≥ 0 (a fraction of the mesh's bbox diagonal)".into());
    }
    let expected_genus = match a.flag("--genus") {
        None => None,
        Some(g) => Some(g.parse::<i64>().map_err(|_| format!("--genus: `{g}` is not an integer"))?),
    };
    let mesh = io::read_path(mesh_path).map_err(|e| format!("{mesh_path}: {e}"))?;
    mesh.validate().map_err(|e| format!("{mesh_path}: {e}"))?;
    let cage = Cage::read_path(cage_path).map_err(|e| e.to_string())?;
    let t0 = std::time::Instant::now();
    let q = MeshQuery::new(&mesh);
    let r = check(&cage, &q, &ValidityOptions { clearance, expected_genus, mirror: None });
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    print_report(&r);
    println!("time                 {ms:.1} ms");
    if let Some(path) = a.flag("--report") {
        let mut j = r.to_json();
        j["time_ms"] = ms.into();
        j["mesh"] = mesh_path.into();
        j["cage"] = cage_path.into();
        std::fs::write(path, serde_json::to_string_pretty(&j).unwrap_or_default()).map_err(|e| format!("{path}: {e}"))?;
        println!("wrote {path}");
    }
    if r.valid {
        Ok(())
    } else {
        Err(format!("INVALID: {}", r.problems.join("; ")))
    }
}

/// The human-readable report (also used by `cagelab cage`).
pub fn print_report(r: &ValidityReport) {
    let yn = |b: bool| if b { "yes" } else { "no" };
    println!("result               {}", if r.valid { "VALID" } else { "INVALID" });
    println!("cage                 {} vertices, {} polygons, {} triangles", r.cage_vertices, r.cage_polygons, r.cage_triangles);
    println!("closed / manifold    {} / {}", yn(r.closed), yn(r.manifold));
    println!("oriented (outward)   {} ({})", yn(r.oriented), yn(r.outward));
    match (r.genus, r.expected_genus) {
        (g, Some(e)) => println!("genus                {g:?} (expected {e})"),
        (g, None) => println!("genus                {g:?}"),
    }
    println!("self-intersecting    {} triangle pairs", r.self_intersections.len());
    println!("crossing the mesh    {} cage triangles ({} pairs)", r.triangles_crossing_mesh.len(), r.mesh_crossing_pairs);
    println!("mesh vertices out    {}", r.outside.len());
    println!("too close            {} (clearance {:.3e})", r.too_close.len(), r.clearance);
    println!("min clearance        {:.3e}", r.min_clearance);
    println!("volume ratio         {:.4}", r.volume_ratio);
    println!("distance mean / max  {:.5} / {:.5} of the diagonal", r.mean_distance, r.max_distance);
    if let Some(s) = r.symmetry_error {
        println!("symmetry error       {s:.2e} of the diagonal");
    }
    for p in &r.problems {
        println!("problem              {p}");
    }
}
