//! Benchmark of the automatic curve skeleton on every shared mesh:
//! `cargo run --release -p cagelab-skeleton --example auto_bench [RESOLUTION] [NAME…]`
//! (env: RUNS, PRUNE, COLLAPSE, PROTRUDE, REACH=0|1, REFINE=0|1 override the defaults; MESHES=DIR
//! reads DIR's .obj files instead of the shared meshes, e.g. a 200k-face mesh from
//! `cargo run --release -p cagelab-cage --example subdivide`; SKEL_OUT=DIR writes each skeleton
//! there as NAME.tgf).
//! Prints per model: faces, time (best of `RUNS`, default 1), nodes, branches, leaves, branching
//! nodes, nodes outside, edges leaving the mesh (31 winding-number samples per edge), then the tip
//! table: reference tips (`cagelab_testkit::tips`, tube / sheet), tip recall, leaf precision,
//! suggested bending nodes (total, most on one branch, mean per leaf branch).

use cagelab_mesh::query::MeshQuery;
use cagelab_skeleton::{auto, branches};

#[path = "../tests/common/tip_table.rs"]
mod tip_table;
use std::time::Instant;

fn main() {
    let dir = std::env::var("MESHES").unwrap_or(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/meshes").into());
    let args: Vec<String> = std::env::args().skip(1).collect();
    let res: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(96);
    let only: Vec<&String> = args.iter().filter(|a| a.parse::<usize>().is_err()).collect();
    let mut names: Vec<String> = std::fs::read_dir(&dir)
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
    let runs: usize = std::env::var("RUNS").ok().and_then(|v| v.parse().ok()).unwrap_or(1);
    let mut table = Vec::new();
    for name in names {
        let mesh = cagelab_mesh::io::read_path(format!("{dir}/{name}.obj")).unwrap();
        let q = MeshQuery::new(&mesh);
        let prune = std::env::var("PRUNE").ok().and_then(|v| v.parse().ok()).unwrap_or(auto::AutoOptions::default().prune);
        let collapse_thin = std::env::var("COLLAPSE").ok().and_then(|v| v.parse().ok()).unwrap_or(auto::AutoOptions::default().collapse_thin);
        let d = auto::AutoOptions::default();
        let protrude = std::env::var("PROTRUDE").ok().and_then(|v| v.parse().ok()).unwrap_or(d.protrude);
        let reach_tips = std::env::var("REACH").map_or(d.reach_tips, |v| v != "0");
        let refine = std::env::var("REFINE").map_or(d.refine, |v| v != "0");
        let opts = auto::AutoOptions { resolution: res, prune, collapse_thin, protrude, reach_tips, refine, ..d };
        let (mut total, mut marks, mut s) = (f64::INFINITY, [0.0f64; 4], None);
        for _ in 0..runs.max(1) {
            let t0 = Instant::now();
            // phase ends reported by the progress callback: voxelise 0.2, EDT 0.3, thinning 0.7, graph 0.8
            let mut mk = [0.0f64; 4];
            let sk = auto::skeletonize_with(&mesh, &q, &opts, &mut |f| {
                for (k, m) in [0.2, 0.3, 0.7, 0.8].iter().enumerate() {
                    if f >= *m && mk[k] == 0.0 {
                        mk[k] = t0.elapsed().as_secs_f64() * 1e3;
                    }
                }
            })
            .unwrap();
            let t = t0.elapsed().as_secs_f64() * 1e3;
            if t < total {
                (total, marks) = (t, mk);
            }
            s = Some(sk);
        }
        let s = s.unwrap();
        if let Ok(dir) = std::env::var("SKEL_OUT") {
            cagelab_skeleton::io::write_path(&s, &format!("{dir}/{name}.tgf")).unwrap();
        }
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
        table.push(tip_row(&name, &mesh, &q, &s, total));
    }
    println!("\n{} {:>8}", tip_table::HEADER, "ms");
    for r in table {
        println!("{r}");
    }
}

/// One row of the tip table for skeleton `s` of `mesh`, with the time.
fn tip_row(name: &str, mesh: &cagelab_mesh::TriMesh, q: &MeshQuery, s: &cagelab_skeleton::Skeleton, ms: f64) -> String {
    let reference = cagelab_testkit::tips::find(mesh, &Default::default());
    let (text, sc) = tip_table::row(name, &reference, q, s);
    if std::env::var("TIPS_VERBOSE").is_ok() {
        let diag = mesh.bbox_diagonal();
        let leaves = tip_table::leaves(s);
        for t in &reference.tips {
            let near = leaves.iter().map(|l| (*l - t.position).length()).fold(f64::INFINITY, f64::min);
            println!(
                "  {name} tip{} {:.3?} P/limb {:.1} limb {:.4} r {:.4} sheet {:.2}{} nearest leaf {:.2} r ({:.3} diag)",
                if sc.missed.contains(&t.position) { " MISSED" } else { "" },
                t.position, t.prominence / t.limb_radius, t.limb_radius / diag, t.radius / diag, t.sheetness,
                if t.sheet { " SHEET" } else { "" }, near / t.radius, near / diag
            );
        }
        for l in &sc.stray {
            println!("  {name} stray leaf {l:.3?}");
        }
    }
    format!("{text} {ms:>8.1}")
}
