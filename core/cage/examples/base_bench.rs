//! Base-complex timing per shared mesh, with the skeleton, bending nodes and field precomputed
//! (issue goal ≤ 50 ms native for 20k–50k faces). Best of `RUNS` runs; also the symmetry
//! detection alone (part of the base complex in `Auto` mode). Run:
//! `cargo run --release -p cagelab-cage --example base_bench [model…]`; with `SIDES=3,5,8,12` it
//! only checks that those side counts build (one line per model and n).

use cagelab_cage::{base_complex, symmetry, BaseOptions};
use cagelab_field::{Field, FieldOptions};
use cagelab_mesh::query::MeshQuery;
use cagelab_skeleton::{auto, bending};
use std::time::Instant;

const MODELS: [&str; 18] = [
    "animal",
    "arm",
    "armadillo",
    "beast",
    "bunny",
    "cat",
    "cheburashka",
    "cow",
    "dance",
    "dinopet",
    "elephant",
    "homer",
    "homer_simple",
    "horse",
    "knight",
    "lion",
    "ogre",
    "spot",
];
const RUNS: usize = 5;

fn total(b: &cagelab_cage::BaseComplex) -> f64 {
    b.report.stage_ms.iter().map(|s| s.1).sum()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let names: Vec<&str> = if args.is_empty() { MODELS.to_vec() } else { args.iter().map(|s| s.as_str()).collect() };
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/meshes");
    println!(
        "{:<13} {:>6} {:>7} {:>7} {:>4} {:>5} {:>5} {:>8} {:>8} {:>8} {:>8}",
        "model", "faces", "skel ms", "fieldms", "CN", "C_v4", "C_f4", "sym ms", "base4 ms", "base6 ms", "sym err"
    );
    for name in names {
        let mesh = cagelab_mesh::io::read_path(format!("{data}/{name}.obj")).unwrap();
        let q = MeshQuery::new(&mesh);
        let t = Instant::now();
        let s = auto::skeletonize_with(&mesh, &q, &auto::AutoOptions::default(), &mut |_| {}).unwrap();
        let bn = bending::suggest_inside(&s, &q, &bending::SuggestOptions::default()).unwrap();
        let t_skel = t.elapsed().as_secs_f64() * 1e3;
        let t = Instant::now();
        let field = Field::build(&mesh, &s, &FieldOptions::default(), &mut |_| {}).unwrap();
        let t_field = t.elapsed().as_secs_f64() * 1e3;
        // PROFILE=k: only k base complexes (n = 4), for `perf record`.
        if let Some(k) = std::env::var("PROFILE").ok().and_then(|v| v.parse::<usize>().ok()) {
            for _ in 0..k {
                std::hint::black_box(base_complex(&mesh, &s, &field, &bn, &BaseOptions::default(), &mut |_, _| {}).ok());
            }
            continue;
        }
        if let Ok(list) = std::env::var("SIDES") {
            for sides in list.split(',').filter_map(|x| x.trim().parse::<usize>().ok()) {
                let opts = BaseOptions { sides, ..Default::default() };
                match base_complex(&mesh, &s, &field, &bn, &opts, &mut |_, _| {}) {
                    Ok(bc) => println!(
                        "{name:<13} n={sides:<2} {} vertices, {} faces, genus {}",
                        bc.report.vertices, bc.report.faces, bc.report.genus
                    ),
                    Err(e) => println!("{name:<13} n={sides:<2} error: {e}"),
                }
            }
            continue;
        }
        let best = |f: &mut dyn FnMut()| {
            (0..RUNS)
                .map(|_| {
                    let t = Instant::now();
                    f();
                    t.elapsed().as_secs_f64() * 1e3
                })
                .fold(f64::INFINITY, f64::min)
        };
        let t_sym = best(&mut || {
            std::hint::black_box(symmetry::detect(&mesh, field.mesh_query(), 600));
        });
        let mut last: Option<Result<cagelab_cage::BaseComplex, cagelab_cage::CageError>> = None;
        let mut t_base = [0.0; 2];
        for (k, sides) in [4, 6].into_iter().enumerate() {
            let opts = BaseOptions { sides, ..Default::default() };
            t_base[k] = best(&mut || {
                let bc = base_complex(&mesh, &s, &field, &bn, &opts, &mut |_, _| {});
                let better = match (&last, &bc) {
                    (Some(Ok(a)), Ok(b)) => total(b) < total(a),
                    _ => true,
                };
                if sides == 4 && better {
                    last = Some(bc);
                }
            });
        }
        match last.unwrap() {
            Ok(bc) => {
                let r = &bc.report;
                println!(
                    "{name:<13} {:>6} {t_skel:>7.0} {t_field:>7.0} {:>4} {:>5} {:>5} {t_sym:>8.1} {:>8.1} {:>8.1} {:>8.4}",
                    mesh.num_faces(),
                    r.control_nodes,
                    r.vertices,
                    r.faces,
                    t_base[0],
                    t_base[1],
                    r.symmetry_error.unwrap_or(f64::NAN)
                );
                let st: Vec<String> = r.stage_ms.iter().map(|(s, t)| format!("{s} {t:.1}")).collect();
                // A digest of the cage's coordinates, to tell whether a speed-up changed the cage.
                let digest = bc.cage.positions.iter().flat_map(|p| p.to_array()).fold(0u64, |h, x| {
                    (h.rotate_left(7) ^ x.to_bits()).wrapping_mul(0x100000001b3)
                });
                println!("{:<13} stages of the best n=4 run (ms): {}; digest {digest:016x}", "", st.join(", "));
            }
            Err(e) => println!("{name:<13} {:>6} error: {e}", mesh.num_faces()),
        }
    }
}
