//! Symmetry-plane detection alone per shared mesh: the plane, its error, best-of-`RUNS` time.
//! `cargo run --release -p cagelab-cage --example sym_bench [model…]` (the base_bench "sym ms"
//! column is the same call inside the full set-up).

use cagelab_cage::symmetry;
use cagelab_mesh::query::MeshQuery;
use std::time::Instant;

const RUNS: usize = 7;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/meshes");
    let names: Vec<String> = if args.is_empty() {
        let mut v: Vec<String> = std::fs::read_dir(data)
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().to_str()?.strip_suffix(".obj").map(String::from))
            .collect();
        v.sort();
        v
    } else {
        args
    };
    println!("{:<13} {:>6} {:>28} {:>9} {:>8} {:>7}", "model", "faces", "normal", "offset/d", "error", "ms");
    for name in names {
        let mesh = cagelab_mesh::io::read_path(format!("{data}/{name}.obj")).unwrap();
        let q = MeshQuery::new(&mesh);
        let diag = mesh.bbox_diagonal();
        let mut best = f64::INFINITY;
        let mut det = None;
        for _ in 0..RUNS {
            let t = Instant::now();
            det = std::hint::black_box(symmetry::detect(&mesh, &q, 400));
            best = best.min(t.elapsed().as_secs_f64() * 1e3);
        }
        match det {
            Some(d) => {
                let n = d.plane.normal * d.plane.normal.abs().max_element().signum();
                let n = if n[n.abs().max_position()] < 0.0 { -n } else { n };
                let o = if n.dot(d.plane.normal) < 0.0 { -d.plane.offset } else { d.plane.offset };
                println!(
                    "{name:<13} {:>6} ({:>7.4} {:>7.4} {:>7.4}) {:>9.4} {:>8.5} {best:>7.1}",
                    mesh.num_faces(),
                    n.x,
                    n.y,
                    n.z,
                    o / diag,
                    d.error
                );
            }
            None => println!("{name:<13} none"),
        }
    }
}
