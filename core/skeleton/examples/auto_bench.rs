//! Benchmark of the automatic curve skeleton on every shared mesh:
//! `cargo run --release -p cagelab-skeleton --example auto_bench [RESOLUTION] [NAME…]`.
//! Prints per model: faces, time, nodes, branches, leaves, branching nodes, nodes outside, edges
//! leaving the mesh (31 winding-number samples per edge).

use cagelab_mesh::query::MeshQuery;
use cagelab_skeleton::{auto, branches};
use std::time::Instant;

fn main() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/meshes");
    let args: Vec<String> = std::env::args().skip(1).collect();
    let res: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(96);
    let only: Vec<&String> = args.iter().filter(|a| a.parse::<usize>().is_err()).collect();
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("shared meshes")
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".obj"))
        .map(|n| n.trim_end_matches(".obj").to_string())
        .filter(|n| only.is_empty() || only.contains(&n))
        .collect();
    names.sort();
    println!(
        "{:<13} {:>6} {:>9} {:>22} {:>9} {:>6} {:>5} {:>6} {:>6} {:>4} {:>9}",
        "model", "faces", "total ms", "vox/edt/thin/graph ms", "radii ms", "nodes", "br", "leaves", "branch", "out", "edges out"
    );
    for name in names {
        let mesh = cagelab_mesh::io::read_path(format!("{dir}/{name}.obj")).unwrap();
        let q = MeshQuery::new(&mesh);
        let prune = std::env::var("PRUNE").ok().and_then(|v| v.parse().ok()).unwrap_or(auto::AutoOptions::default().prune);
        let collapse_thin = std::env::var("COLLAPSE").ok().and_then(|v| v.parse().ok()).unwrap_or(auto::AutoOptions::default().collapse_thin);
        let opts = auto::AutoOptions { resolution: res, prune, collapse_thin, ..Default::default() };
        let t0 = Instant::now();
        // phase ends reported by the progress callback: voxelise 0.2, EDT 0.3, thinning 0.7, graph 0.8
        let mut marks = [0.0f64; 4];
        let s = auto::skeletonize_with(&mesh, &q, &opts, &mut |f| {
            for (k, m) in [0.2, 0.3, 0.7, 0.8].iter().enumerate() {
                if f >= *m && marks[k] == 0.0 {
                    marks[k] = t0.elapsed().as_secs_f64() * 1e3;
                }
            }
        })
        .unwrap();
        let total = t0.elapsed().as_secs_f64() * 1e3;
        let t1 = Instant::now();
        let _ = cagelab_skeleton::radius::radii(&s, &q);
        let rad = t1.elapsed().as_secs_f64() * 1e3;
        let (leaves, branching) = branches::node_kinds(&s);
        let nb = branches::branches(&s).len();
        let out = s.nodes.iter().filter(|&&p| q.winding_number(p) <= 0.5 || q.distance(p) <= 0.0).count();
        let edges_out = s
            .edges
            .iter()
            .filter(|e| (1..32).any(|k| !q.is_inside(s.nodes[e[0] as usize].lerp(s.nodes[e[1] as usize], k as f64 / 32.0))))
            .count();
        let phases = format!("{:.0}/{:.0}/{:.0}/{:.0}", marks[0], marks[1] - marks[0], marks[2] - marks[1], marks[3] - marks[2]);
        println!(
            "{:<13} {:>6} {:>9.1} {:>22} {:>9.1} {:>6} {:>5} {:>6} {:>6} {:>4} {:>9}",
            name,
            mesh.num_faces(),
            total,
            phases,
            rad,
            s.nodes.len(),
            nb,
            leaves,
            branching,
            out,
            edges_out
        );
    }
}
