//! *Auto cage* on the shared meshes, fully automatic: per model the cage size, VALID, volume
//! ratio, distances, clearance, symmetry error, fallback path and stage times.
//! `cargo run --release -p cagelab-cage --example cage_auto_bench [model…]` (any profile works).

use cagelab_cage::pipeline::{auto_cage, AutoOptions};

const MODELS: [&str; 18] = [
    "animal", "arm", "armadillo", "beast", "bunny", "cat", "cheburashka", "cow", "dance", "dinopet", "elephant", "homer",
    "homer_simple", "horse", "knight", "lion", "ogre", "spot",
];

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let names: Vec<&str> = if args.is_empty() { MODELS.to_vec() } else { args.iter().map(|s| s.as_str()).collect() };
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/meshes");
    println!(
        "{:<13} {:>6} {:>4} {:>4} {:>5} {:>7} {:>6} {:>7} {:>7} {:>9} {:>8} {:>5} {:>7} {:<10} stages ms",
        "model", "M_f", "BN", "C_v", "C_f", "valid", "vol", "mean d", "max d", "clear", "sym", "iter", "total s", "path"
    );
    let mut ratios = Vec::new();
    for name in names {
        let mesh = cagelab_mesh::io::read_path(format!("{data}/{name}.obj")).unwrap();
        let t = std::time::Instant::now();
        match auto_cage(&mesh, &options(), &mut |_, _| {}, &|| false) {
            Ok(a) => {
                let r = &a.report;
                let secs = t.elapsed().as_secs_f64();
                ratios.push(r.volume_ratio);
                let stages: Vec<String> = a.stage_ms.iter().map(|(s, ms)| format!("{s} {ms:.0}")).collect();
                println!(
                    "{name:<13} {:>6} {:>4} {:>4} {:>5} {:>7} {:>6.3} {:>7.4} {:>7.4} {:>9.2e} {:>8.1e} {:>5} {:>7.2} {:<10} {}",
                    mesh.num_faces(),
                    a.bending.len(),
                    a.cage.num_vertices(),
                    a.cage.polygons.len(),
                    if r.valid { "VALID" } else { "INVALID" },
                    r.volume_ratio,
                    r.mean_distance,
                    r.max_distance,
                    r.min_clearance / r.mesh_diagonal,
                    r.symmetry_error.unwrap_or(f64::NAN),
                    a.inflate_iterations,
                    secs,
                    a.path.describe(),
                    stages.join(", ")
                );
                println!("    path: {}", a.path_text());
                for p in &r.problems {
                    println!("    {p}");
                }
            }
            Err(e) => println!("{name:<13} {:>6} error: {e}", mesh.num_faces()),
        }
    }
    ratios.sort_by(f64::total_cmp);
    if !ratios.is_empty() {
        println!("volume ratio: median {:.3}, max {:.3}", ratios[ratios.len() / 2], ratios[ratios.len() - 1]);
    }
}

/// The defaults, with the field's settings overridable for experiments: CAGE_FIELD_TOL,
/// CAGE_FIELD_MAXU (coarse unknowns), CAGE_FIELD_CPR (cells per radius), CAGE_PATIENCE (the inflation's).
fn options() -> AutoOptions {
    let mut o = AutoOptions::default();
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
    if let Some(t) = env("CAGE_FIELD_TOL") {
        o.field.tol = t;
    }
    if let Some(u) = env("CAGE_FIELD_MAXU") {
        o.field.max_unknowns = u as usize;
    }
    if let Some(c) = env("CAGE_FIELD_CPR") {
        o.field.cells_per_radius = c;
    }
    if let Some(p) = env("CAGE_PATIENCE") {
        o.inflate.patience = p as usize;
    }
    o
}
